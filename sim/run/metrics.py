"""Per-run figures of merit, accumulated while a batch is integrated.

Errors are sampled at the times of :func:`sim.run.engine.sample_steps` (0.01 s
apart at the default rates): flat outputs minus the flat-output command
(Eqs. 11-12 with the controller's epsilon: what the law regulates, and what one
computes from measurements when the true epsilon is unknown)
and original outputs minus the original-output command. Peaks of the applied
inputs and thrusts are taken at every step. Loss of control is the first time
``|phi| >= 90 deg`` or ``|theta| >= 90 deg``, a non-finite state, or (dynamic
extension) ``|ubar_s| < UBAR_MIN``, the singularity of its decoupling matrix
(``t_singular``); ``lost_why`` says which (``LOST_REASONS``). Tracking is judged
on the last quarter of the run: ``max_err_psib``, ``max_err_thb`` are the largest
absolute flat-output errors at the samples with ``t >= 3/4 t_final``
(:func:`tracked` compares them with a tolerance), ``tail_rms_err_psib``,
``tail_rms_err_thb`` their RMS over those samples.

Guard activity (``guard_cos_phi``, ``guard_a``, ``guard_ubar``): the fraction of the
error samples at which the law's status carries ``E_COS_PHI`` (2: ``|cos phi| <
COS_PHI_MIN``, the law runs with cos phi clamped), ``E_THRUST`` (4: the divisor of
Eq. 58 floored at ``A_MIN``) or ``E_UBAR_S`` (64: the dynamic extension's
determinant floored at ``UBAR_MIN``), one status evaluation per sample of the
state, controller state and command the law sees there. Only the samples up to the
loss of control count (``t <= t_lost``: a run that is lost at t = 0, the dynamic
extension started inside its singularity, has one sample). A law without a guard
reports 0 for it.
"""
from __future__ import annotations

import math

import numpy as np

from heli3dof.generated import E_COS_PHI, E_THRUST, E_UBAR_S, flat_outputs

from sim.model.thrust import apply_matrix

SETTLE_TOL = 1e-3  # rad: settling time = last time an error exceeds this
HALF_PI = 0.5 * math.pi
TRACK_TOL = 1e-2  # rad: default --track-tol
#: ``lost_why`` codes: 0 not lost.
LOST_REASONS = {1: "|phi| reached 90 deg", 2: "|theta| reached 90 deg",
                3: "the state became non-finite", 4: "the controller became singular"}

#: Guard-activity summary keys and the status bit each counts.
GUARDS = {"guard_cos_phi": E_COS_PHI, "guard_a": E_THRUST, "guard_ubar": E_UBAR_S}
_GUARD_BITS = np.array(list(GUARDS.values()))


def tracked(summary: dict[str, np.ndarray], tol: float = TRACK_TOL) -> np.ndarray:
    """Runs that kept control and whose flat-output errors over the last quarter of
    the run stay within ``tol`` rad (exit status 0 of ``simulate``); bool array."""
    with np.errstate(invalid="ignore"):
        ok = (np.asarray(summary["max_err_psib"]) <= tol) & (np.asarray(summary["max_err_thb"]) <= tol)
    return ok & ~np.asarray(summary["lost_control"], bool)


class Metrics:
    """Running RMS, final values, settling times, peaks and loss of control of R runs."""

    def __init__(self, ref: np.ndarray, cmd: np.ndarray, p_ctrl: np.ndarray,
                 thrust_matrix: np.ndarray | None = None, t_tail: float = 0.0,
                 flat=flat_outputs):
        """Args:
            ref: Flat-output command at the sample times, (Ns, 10).
            cmd: Original-output command at the sample times, (Ns, 6).
            p_ctrl: Controller parameter rows (R, 9); their epsilon defines the flat outputs.
            thrust_matrix: ``F = A u`` to report thrust peaks, or None.
            t_tail: Start of the last quarter of the run (s): ``max_err_*`` are taken
                over the error samples from then on.
            flat: ``flat(x, p)``, the flat outputs of the law's plant (default Eqs. 11-12).
        """
        r = len(p_ctrl)
        self.ref, self.cmd, self.p, self.A = ref, cmd, p_ctrl, thrust_matrix
        self.flat = flat
        self.sq = np.zeros((r, 4))  # sums of squares: flat psib, thb, original psi, theta
        self.count = 0
        self.last = np.full((r, 4), np.nan)
        self.settle = np.zeros((r, 4))
        self.peak_phi = np.zeros(r)
        self.peak_theta = np.zeros(r)
        self.t_tail = t_tail
        self.tail = np.zeros((r, 2))  # largest |flat error| over the last quarter
        self.tail_sq = np.zeros((r, 2))  # and its sums of squares
        self.tail_count = 0
        self.why = np.zeros(r, int)
        self.peak_u = np.zeros((r, 2))
        self.f_range = np.tile([np.inf, -np.inf], (r, 2)) if thrust_matrix is not None else None
        self.t_lost = np.full(r, np.nan)
        self.t_singular = np.full(r, np.nan)
        self.dead = np.zeros(r, bool)
        self.frozen = np.zeros((r, 6))
        self.guard_samples = np.zeros(r)  # samples before loss of control
        self.guard_on = np.zeros((r, len(GUARDS)))  # of those, with each guard's bit set

    def errors(self, j: int, x: np.ndarray) -> np.ndarray:
        """(flat psib, thb, original psi, theta) errors of states x (R, 6) at sample j."""
        y = self.flat(np.where(self.dead[:, None], 0.0, x), self.p)
        ref, cmd = self.ref[j], self.cmd[j]
        e = np.stack([y[:, 0] - ref[0], y[:, 2] - ref[5], x[:, 0] - cmd[0], x[:, 2] - cmd[3]], 1)
        return np.where(self.dead[:, None], np.nan, e)

    def update(self, t: float, x: np.ndarray, u: np.ndarray, sample: bool) -> None:
        """Takes the state and applied input of a step at time t (an error sample if ``sample``)."""
        dead = self.dead.any()
        au = np.abs(u)
        if dead:
            au[self.dead] = np.nan  # fmax/fmin skip NaN: frozen runs keep their peaks
        np.fmax(self.peak_u, au, out=self.peak_u)
        if self.A is not None:
            f = apply_matrix(self.A, u)
            if dead:
                f[self.dead] = np.nan
            lo, hi = self.f_range[:, 0::2], self.f_range[:, 1::2]
            np.fmin(lo, f, out=lo)
            np.fmax(hi, f, out=hi)
        if not sample:
            return
        e = self.errors(self.count, x)
        with np.errstate(over="ignore", invalid="ignore"):  # a blowing-up run: inf, then lost
            self.sq += np.where(np.isnan(e), 0.0, e * e)
        self.count += 1
        self.last = e
        if t >= self.t_tail - 1e-12:
            np.fmax(self.tail, np.abs(e[:, :2]), out=self.tail)
            with np.errstate(over="ignore", invalid="ignore"):
                self.tail_sq += np.where(np.isnan(e[:, :2]), 0.0, e[:, :2] ** 2)
            self.tail_count += 1
        self.settle = np.where(np.abs(e) > SETTLE_TOL, t, self.settle)

    def guards(self, bits: np.ndarray, t: float) -> None:
        """Takes the law's status bits (R,) at the error sample at time t: counts, for the
        runs not lost before t, the sample and each guard whose bit is set."""
        with np.errstate(invalid="ignore"):
            live = ~(self.t_lost < t - 1e-12)
        self.guard_samples += live
        self.guard_on += live[:, None] & ((np.asarray(bits)[:, None] & _GUARD_BITS) != 0)

    def check(self, x: np.ndarray, t: float) -> np.ndarray:
        """Flags runs lost at time t; returns x with blown-up runs frozen at their last state."""
        finite = np.all(np.isfinite(x), axis=1)
        newly = ~self.dead & ~finite
        self.dead |= newly
        x = np.where(self.dead[:, None], self.frozen, x)
        self.frozen = x
        phi = np.where(self.dead, 0.0, np.abs(x[:, 4]))
        theta = np.where(self.dead, 0.0, np.abs(x[:, 2]))
        self.peak_phi = np.maximum(self.peak_phi, phi)
        self.peak_theta = np.maximum(self.peak_theta, theta)
        first = np.isnan(self.t_lost)
        why = np.select([newly, phi >= HALF_PI, theta >= HALF_PI], [3, 1, 2], 0)
        lost = why > 0
        self.why = np.where(lost & first, why, self.why)
        self.t_lost = np.where(lost & first, t, self.t_lost)
        return x

    def singular(self, mask: np.ndarray, t: float) -> None:
        """Flags runs whose controller is at its singularity at time t (loss of control)."""
        mask = mask & ~self.dead
        if mask.any():
            self.t_singular = np.where(mask & np.isnan(self.t_singular), t, self.t_singular)
            self.why = np.where(mask & np.isnan(self.t_lost), 4, self.why)
            self.t_lost = np.where(mask & np.isnan(self.t_lost), t, self.t_lost)

    def summary(self) -> dict[str, np.ndarray]:
        """Per-run arrays: final, RMS and settling of the four errors, peaks, loss.

        Errors and settling times of runs whose state became non-finite are NaN.
        """
        tail = np.where(self.dead[:, None], np.nan, self.tail)
        rms = np.sqrt(self.sq / max(self.count, 1))
        rms[self.dead] = np.nan
        settle = np.where(self.dead[:, None], np.nan, self.settle)
        tail_rms = np.where(self.dead[:, None], np.nan,
                            np.sqrt(self.tail_sq / max(self.tail_count, 1)))
        out = {"lost_control": ~np.isnan(self.t_lost), "t_lost": self.t_lost,
               "t_singular": self.t_singular,
               "lost_why": self.why,
               "nonfinite": self.dead, "max_abs_phi_deg": np.degrees(self.peak_phi),
               "max_abs_theta_deg": np.degrees(self.peak_theta),
               "max_err_psib": tail[:, 0], "max_err_thb": tail[:, 1],
               "tail_rms_err_psib": tail_rms[:, 0], "tail_rms_err_thb": tail_rms[:, 1],
               "max_abs_u_s": self.peak_u[:, 0], "max_abs_u_d": self.peak_u[:, 1]}
        for i, name in enumerate(("psib", "thb", "psi", "theta")):
            out[f"final_err_{name}"] = self.last[:, i]
            out[f"rms_err_{name}"] = rms[:, i]
            out[f"settle_{name}"] = settle[:, i]
        frac = self.guard_on / np.maximum(self.guard_samples, 1.0)[:, None]
        out.update({name: frac[:, i] for i, name in enumerate(GUARDS)})
        if self.f_range is not None:
            out.update(min_F1=self.f_range[:, 0], max_F1=self.f_range[:, 1],
                       min_F2=self.f_range[:, 2], max_F2=self.f_range[:, 3])
        return out
