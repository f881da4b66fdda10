"""The summary ``simulate`` prints, and its exit status.

Exit status (:func:`exit_status`): 0 tracked; 1 loss of control (``|phi| >= 90
deg`` or ``|theta| >= 90 deg`` at any time, a non-finite state, or the dynamic
extension's ``|ubar_s| < UBAR_MIN``); 2 usage error (the command line's); 3 the
command, or the thrusts as applied, outside the limits (``--thrust-limits``, else
the physical set's ``F_min, F_max``); 4 bounded but not tracking: a flat-output
error above the tolerance in the last quarter of the run. 1 takes precedence over
3, 3 over 4.
"""
from __future__ import annotations

import numpy as np

from sim.model.rigfile import PHYSICAL_NAMES, PHYSICAL_UNITS
from sim.run.result import SimResult
from sim.run.options import RunOptions
from sim.run.rig_options import rig_line

from sim.run.metrics import LOST_REASONS, TRACK_TOL, tracked

EXIT_OK, EXIT_LOST, EXIT_USAGE, EXIT_INFEASIBLE, EXIT_NOT_TRACKING = 0, 1, 2, 3, 4
ROWS = (("flat", "psib", "psib - psib_c"), ("flat", "thb", "thb - thb_c"),
        ("original", "psi", "psi - psi_c"), ("original", "theta", "theta - theta_c"))


def _settled(t: float, t_final: float) -> str:
    return "not settled" if not t < t_final - 1e-9 else f"{t:.3g} s"


def summary_lines(r: SimResult, opts: RunOptions) -> list[str]:
    """The summary: errors, settling times, peaks as applied, loss of control."""
    s, tf = r.summary, r.t[-1]
    how = opts.integrator if opts.integrator == "adaptive" else (
        f"rk4 {opts.rate:g} Hz" + (", held" if opts.hold else "")
        + (f", delay {opts.delay}" if opts.delay else "")
        + (f", noise {opts.noise[0]:g} rad, {opts.noise[1]:g} rad/s" if any(opts.noise) else "")
        + (f", {opts.backend} backend" if opts.backend != "numpy" else ""))
    lines = [f"{r.scenario.name} / {r.law_label} / {r.plant.description} / {how}, "
             f"t = 0..{tf:g} s, {r.wall_time:.2f} s wall"]
    if opts.rig is not None or opts.model or opts.law_dir is not None:
        rig = opts.rig_obj
        lines.append(f"rig: {rig.name}" + (f" ({rig.source})" if rig.source else "")
                     + f": {rig.description}")
        lines.append("controller model: " + ", ".join(f"{k} = {v:.6g}"
                                                      for k, v in opts.model_values.items()))
    rig_loop = rig_line(opts)
    if rig_loop:
        lines.append(rig_loop)
    if opts.physical is not None:
        lines.append("physical set: " + ", ".join(
            f"{n} = {v:.6g} {u}" for n, v, u in zip(PHYSICAL_NAMES[:6], opts.physical,
                                                    PHYSICAL_UNITS)))
    if opts.law_dir is not None:
        ctrl, plant = opts.model_values, opts.plant_values
        diff = [k for k in ctrl if plant[k] != ctrl[k]]
        if diff:
            lines.append("plant: " + ", ".join(f"{k} = {plant[k]:.6g}" for k in diff)
                         + " (controller: " + ", ".join(f"{ctrl[k]:.6g}" for k in diff) + ")")
    elif r.p_plant is not None and np.any(r.p_plant[:2] != r.p[:2]):
        lines.append(f"plant: epsilon = {r.p_plant[0]:.6g}, Omega^2 = {r.p_plant[1]:.6g} "
                     f"(controller: {r.p[0]:.6g}, {r.p[1]:.6g})")
    lines.append(f"{'error (rad)':<27}{'final':>12}{'RMS':>12}   settled to 1e-3 rad")
    if s["nonfinite"]:
        lines.append("(the state became non-finite: no errors at the end)")
    for kind, key, label in ROWS:
        lines.append(f"{kind + ' ' + label:<27}{s[f'final_err_{key}']:>12.3e}"
                     f"{s[f'rms_err_{key}']:>12.3e}   {_settled(s[f'settle_{key}'], tf)}")
    if not s["nonfinite"]:
        lines.append(f"max |flat error| over the last quarter (t >= {0.75 * tf:.4g} s): "
                     f"psib {s['max_err_psib']:.3e}, thb {s['max_err_thb']:.3e} rad")
    applied = "held input, as applied" if opts.hold else "as applied"
    lines.append(f"max |roll| = {s['max_abs_phi_deg']:.4g} deg, max |u_s| = {s['max_abs_u_s']:.4g}, "
                 f"max |u_d| = {s['max_abs_u_d']:.4g} rad/s^2 ({applied})")
    if "max_F1" in s:
        lines.append(f"rotor thrusts: F1 in [{s['min_F1']:.4g}, {s['max_F1']:.4g}] N, "
                     f"F2 in [{s['min_F2']:.4g}, {s['max_F2']:.4g}] N")
    lines.append(guard_line(s, opts.dt_out))
    bits = sorted(set(np.unique(r.status).tolist()) - {0})
    if bits:
        lines.append(f"controller status bits seen: {bits}")
    return lines


def guard_line(s: dict, dt_out: float) -> str:
    """The guard-activity fractions of a run's summary (sampled every ``dt_out`` s), in one line."""
    cut = " up to the loss of control" if not np.isnan(s["t_lost"]) else ""
    return (f"guards active (share of the samples every {dt_out:g} s{cut}): "
            f"|cos phi| < COS_PHI_MIN {s['guard_cos_phi']:.3g}, divisor < A_MIN "
            f"{s['guard_a']:.3g}, |ubar_s| < UBAR_MIN {s['guard_ubar']:.3g}")


def loss_line(r: SimResult) -> str | None:
    """One line saying when control was lost, or None."""
    if r.lost_at is None:
        return None
    why = int(r.summary.get("lost_why", 0))
    what = LOST_REASONS.get(why, "the state became non-finite")
    if why == 4 or r.summary.get("t_singular") == r.lost_at:
        what = f"|ubar_s| fell below {r.ubar_min:g} (the dynamic extension is singular)"
    return f"loss of control: {what} at t = {r.lost_at:.4g} s"


def tracking_line(r: SimResult, tol: float = TRACK_TOL) -> str | None:
    """One line saying which flat-output error exceeds ``tol`` over the last quarter of
    the run, or None when the run tracks (or lost control: :func:`loss_line`)."""
    s = r.summary
    if r.lost_at is not None or bool(tracked(s, tol)):
        return None
    worst = max(("psib", "thb"), key=lambda k: -np.inf if np.isnan(s[f"max_err_{k}"])
                else s[f"max_err_{k}"])
    t0 = 0.75 * r.t[-1]
    return (f"not tracking: |{worst} - {worst}_c| reaches {s[f'max_err_{worst}']:.3g} rad "
            f"after t = {t0:.4g} s (the last quarter of the run), above --track-tol {tol:g} rad")


def exit_status(r: SimResult, tol: float = TRACK_TOL, infeasible: bool = False) -> int:
    """The exit status of ``simulate`` for the run ``r`` (see the module docstring)."""
    if r.lost_at is not None:
        return EXIT_LOST
    if infeasible:
        return EXIT_INFEASIBLE
    return EXIT_OK if bool(tracked(r.summary, tol)) else EXIT_NOT_TRACKING
