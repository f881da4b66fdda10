"""Batched fixed-step closed loop: R runs advanced together as (R, 6) arrays.

Continuous control (``hold=False``): classic RK4 at ``rate`` Hz with the law
evaluated at every stage. Sampled control (``hold=True``): at each sample
``t_k = k / rate`` the law sees the state plus white noise, its output is
delayed by ``delay`` samples (before the first delayed output arrives the first
computed input is applied) and held while the plant is integrated with RK4
substeps of at most 1 ms. Thrust (or voltage) limits clip what the rotors deliver.

A batch with a :class:`sim.run.rig_io.RigLoop` (sampled control only) shows the law
the rig as its firmware sees it: encoder angles and an emitted estimator's state in
place of the state, the estimator fed with the input written over the previous
sample (after delay and limits); with a rotor lag the delivered input is two more
entries of the integrated state, starting at the first input written, and it is
what the records and peaks show.

A stateful law's controller state ``s`` (``law.n_state`` entries) starts at
``law.start`` on the state the law sees at t = 0. Under continuous control it is
part of the RK4 state (its derivative from the law at every stage); under
sampled control it is updated once per sample by forward Euler, ``s += s_dot / rate``
with ``s_dot`` computed at the sample from the measured state (what a firmware
loop does); the delay acts on the applied input only, not on ``s``. A law with an
anti-windup rule (``integral-aw``) under thrust limits gets, at every evaluation
(each RK4 stage, each sample), the input the rotors deliver for the ``u`` it just
computed (``u`` itself where no rotor saturates) and integrates the rule's
``s_dot`` instead of the law's; without limits it is the law. A dynamic
extension with ``|ubar_s| < UBAR_MIN`` at a step (its status bit 64: the
decoupling matrix is singular and the law is no longer the designed one) counts
as loss of control, recorded as ``t_singular``.

At each error sample (every ``dt_out``) the law's status is evaluated once, on what
the law sees there, for the guard-activity fractions (:meth:`Metrics.guards`).

A run whose state becomes non-finite is frozen (lost); runs that pass
``|phi| = 90 deg`` or ``|theta| = 90 deg`` are flagged lost but keep being integrated. Every row is
computed exactly as it would be alone, so one run gives the same numbers in a
batch of one (``simulate``) and in a sweep.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.model.laws import Law, guarded
from sim.run.metrics import Metrics
from sim.model.thrust import ThrustLimits
from sim.run.rig_io import RigLoop

MAX_SUBSTEP = 1e-3  # s: plant integration step under a held input
NOISE_BLOCK = 1 << 21  # noise values drawn per block (over all runs)


@dataclass
class Batch:
    """R runs: controller and plant parameters, initial state, sampling imperfections."""

    p_ctrl: np.ndarray  # (R, n) the plant's p with the controller's values (9 entries for Eqs. 1-3)
    p_plant: np.ndarray  # (R, 9) the plant's epsilon, Omega2 in entries 0, 1
    x0: np.ndarray  # (R, 6)
    delay: np.ndarray  # (R,) samples
    noise: np.ndarray  # (R, 2) std of angle (rad) and rate (rad/s) noise
    seed: np.ndarray  # (R,) noise seed of each run
    limits: ThrustLimits | None = None
    p_law: np.ndarray | None = None  # (R, n) the law's parameters (default p_ctrl)
    rig: RigLoop | None = None  # sensors, estimator, rotor lag (sampled control)

    def __len__(self) -> int:
        return len(self.x0)


class _Noise:
    """White measurement noise; each run draws from its own seeded stream."""

    def __init__(self, batch: Batch):
        self.scale = np.repeat(batch.noise, 3, axis=1)[:, [0, 3, 1, 4, 2, 5]]  # angle, rate
        self.on = bool(np.any(batch.noise > 0.0))
        self.rngs = [np.random.default_rng(int(s)) for s in batch.seed] if self.on else []
        self.block = max(1, NOISE_BLOCK // (6 * len(batch)))
        self.k0, self.draws = 0, np.zeros((0, len(batch), 6))

    def sample(self, k: int) -> np.ndarray | float:
        if not self.on:
            return 0.0
        if k - self.k0 >= len(self.draws):
            self.k0 = k
            self.draws = np.stack([g.standard_normal((self.block, 6)) for g in self.rngs], axis=1)
        return self.scale * self.draws[k - self.k0]


def run_batch(law: Law, commands: np.ndarray, batch: Batch, metrics: Metrics, t_final: float,
              rate: float, hold: bool, record: bool = False, dt_out: float = 0.01,
              progress=None, max_substep: float = MAX_SUBSTEP,
              stop_when_lost: bool = False) -> dict[str, np.ndarray]:
    """Simulates the batch; feeds ``metrics`` at its sample times.

    Args:
        law: The control law.
        commands: ``law.kind`` commands at the half steps ``j h / 2``, shape (2 n + 1, k).
        batch: The runs.
        metrics: Accumulator of errors and peaks (updated in place).
        t_final: Duration in s; the grid of n = ceil(t_final rate) steps reaches it.
        rate: Control (and, without hold, RK4) rate in Hz.
        hold: Sampled control (zero-order hold, delay, noise).
        dt_out: Sample period of errors and records in s.
        progress: Called as ``progress(units)`` with the run-steps done since the last call.
        max_substep: Longest RK4 step of the plant under a held input (s).
        stop_when_lost: End the run once every row has lost control (the final values
            of lost rows are then those of that time; a study that reports lost runs
            by their time of loss only).
        record: Also return the trajectory ``x`` (R, Ns, 6), applied ``u`` (R, Ns, 2),
            the input as written ``u_written`` (R, Ns, 2: before the rotor lag) and the
            controller state ``s`` (R, Ns, n_state) at the Ns sample times.

    Returns:
        ``t``, the sample times (Ns,), and, with ``record``, ``x``, ``u`` and ``s``.
    """
    n = steps(t_final, rate)
    h, pp, lim = 1.0 / rate, batch.p_plant, batch.limits
    pc = batch.p_ctrl if batch.p_law is None else batch.p_law
    sub = max(1, math.ceil(h / max_substep - 1e-9)) if hold else 1
    rows = np.arange(len(batch))
    buf = np.zeros((int(batch.delay.max()) + 1, len(batch), 2))
    noise = _Noise(batch)
    ns = len(sample_steps(t_final, rate, dt_out))
    xs = np.empty((len(batch), ns, 6)) if record else None
    us = np.empty((len(batch), ns, 2)) if record else None
    uw = np.empty((len(batch), ns, 2)) if record else None   # as written (before the lag)
    ss = np.empty((len(batch), ns, law.n_state)) if record else None

    def control(y: np.ndarray, s: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return limited_control(law, lim, y, s, c, pc, None if rig is None else rig.command)

    def f(y: np.ndarray, u: np.ndarray) -> np.ndarray:
        return guarded(law.plant, law.plant_status, y, u, pp)

    x = metrics.check(batch.x0.astype(float).copy(), 0.0)
    s = None
    rig = batch.rig if hold else None
    lagged = rig is not None and rig.lagged
    u_prev = ud = None
    is_sample = np.zeros(n + 1, bool)
    is_sample[sample_steps(t_final, rate, dt_out)] = True
    j = 0
    for k in range(n + 1):
        c0 = commands[2 * k]
        xm = x + noise.sample(k) if hold else x
        if rig is not None:
            xm = rig.sees(xm, u_prev)
        if s is None:
            s = law.start(xm, c0, pc)
        metrics.singular(law.singular(s), k * h)
        if hold:
            buf[k % len(buf)], s_dot = control(xm, s, c0)
            u_prev = u0 = buf[np.maximum(k - batch.delay, 0) % len(buf), rows]
            u_in = u0 if rig is None else rig.delivers(u0)   # what the rotors settle to
            if lagged:
                ud = u_in.copy() if ud is None else np.where(rig.tau[:, None] > 0.0, ud, u_in)
        else:
            u0, s_dot = control(x, s, c0)
        u_out = ud if lagged else (u_in if hold else u0)
        metrics.update(k * h, x, u_out, is_sample[k])
        if is_sample[k]:
            metrics.guards(law.status_of(xm, s, c0, pc), k * h)
        if record and is_sample[k]:
            xs[:, j], us[:, j], uw[:, j], ss[:, j] = x, u_out, u0, s
            j += 1
        if k == n:
            break
        all_lost = stop_when_lost and not np.isnan(metrics.t_lost).any()
        if all_lost or metrics.dead.all():  # the rest of the records stay frozen
            if record:
                xs[:, j:], us[:, j:], ss[:, j:] = x[:, None], np.nan, s[:, None]
                uw[:, j:] = np.nan
            break
        if progress is not None and k % 200 == 199:
            progress(200 * len(batch))
        if hold:
            for _ in range(sub):
                if lagged:
                    x, ud = _rk4_lagged(f, rig, x, ud, u_in, h / sub)
                else:
                    x = _rk4(lambda y: f(y, u_in), x, h / sub)
                x = metrics.check(x, (k + 1) * h)
            s = s + h * s_dot
        else:
            c1, c2 = commands[2 * k + 1], commands[2 * k + 2]
            k1, l1 = f(x, u0), s_dot
            u, l2 = control(x + h / 2 * k1, s + h / 2 * l1, c1)
            k2 = f(x + h / 2 * k1, u)
            u, l3 = control(x + h / 2 * k2, s + h / 2 * l2, c1)
            k3 = f(x + h / 2 * k2, u)
            u, l4 = control(x + h * k3, s + h * l3, c2)
            k4 = f(x + h * k3, u)
            x = metrics.check(x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), (k + 1) * h)
            s = s + h / 6 * (l1 + 2 * l2 + 2 * l3 + l4)
        if law.n_state:
            s = np.where(metrics.dead[:, None], 0.0, s)  # frozen runs: no NaN into the law
    if progress is not None:
        progress((n % 200) * len(batch))  # the steps after the last report
    out = {"t": sample_steps(t_final, rate, dt_out) * h}
    if record:
        out.update(x=xs, u=us, s=ss, u_written=uw)
    return out


def limited_control(law: Law, lim: ThrustLimits | None, x: np.ndarray, s: np.ndarray,
                    c: np.ndarray, p: np.ndarray, command=None) -> tuple[np.ndarray, np.ndarray]:
    """``(u_applied, s_dot)`` of rows: the law's input as the rotors deliver it, and the
    controller state's rate (the anti-windup rule's, given ``u_applied``, for a law that
    has one; it gets ``u`` itself where no rotor saturates). ``command`` maps the law's
    input to the one written before the limits (the rig loop's lag compensation)."""
    u, s_dot = law.evaluate(x, s, c, p)
    if command is not None:
        u = command(u)
    if lim is None:
        return u, s_dot
    u_a = lim.apply(u)
    if law.antiwindup is not None:
        s_dot = law.antiwindup_rates(x, s, c, p, np.where(lim.saturated(u)[:, None], u_a, u))
    return u_a, s_dot


def steps(t_final: float, rate: float) -> int:
    """Number of steps of the grid ``k / rate`` that reaches ``t_final``."""
    return int(math.ceil(t_final * rate - 1e-9))


def sample_steps(t_final: float, rate: float, dt_out: float = 0.01) -> np.ndarray:
    """The steps at which errors are sampled: every ``dt_out`` (or every step if
    the step is longer), and the last step."""
    n, stride = steps(t_final, rate), max(1, round(dt_out * rate))
    ks = np.arange(0, n + 1, stride)
    return ks if ks[-1] == n else np.append(ks, n)


def _rk4_lagged(f, rig: RigLoop, x: np.ndarray, ud: np.ndarray, u: np.ndarray,
                h: float) -> tuple[np.ndarray, np.ndarray]:
    """One RK4 step of the plant and the rotor lag: ``x' = f(x, ud)``, ``ud' = (u - ud) / tau``."""
    def g(z: np.ndarray) -> np.ndarray:
        return np.concatenate([f(z[:, :6], z[:, 6:]), rig.lag_rate(z[:, 6:], u)], axis=1)

    z = _rk4(g, np.concatenate([x, ud], axis=1), h)
    return z[:, :6], z[:, 6:]


def _rk4(g, x: np.ndarray, h: float) -> np.ndarray:
    k1 = g(x)
    k2 = g(x + h / 2 * k1)
    k3 = g(x + h / 2 * k2)
    k4 = g(x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
