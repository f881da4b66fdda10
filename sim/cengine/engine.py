""":func:`run_batch` of :mod:`sim.run.engine` on the generated C (``--backend c``,
``c-float``).

The library (``loop.c``, ``metrics.c``, ``law.c``) runs every run and step of the batch: the law, the plant, RK4,
sampled control with hold and delay, thrust limits, and what
:class:`sim.run.metrics.Metrics` accumulates (peaks of the inputs and thrusts, loss of
control, frozen runs at every step; errors, RMS, settling and guard activity at the
error samples, the flat outputs by the generated C), operation for operation as the
NumPy engine, and stops where it stops; this module puts the figures into ``Metrics``.
It is called in chunks of steps: the noise is drawn here, by the NumPy engine's
generator, and passed down per chunk, and with ``record`` the chunk's samples come back.
``c-float`` evaluates the law (its start and anti-windup rule too) in the target's float
code; the plant, thrust allocation and integration stay double.

A law of a folder (``--law-dir``) runs on a library built on the folder's C
(:mod:`sim.cengine.build`). Under sampled control the batch's
:class:`sim.run.rig_io.RigLoop` (encoders, the module's estimator and lag command, the
rotor lag, the plant rig's input gains) runs in ``rig.c`` in double, as in NumPy.
"""
from __future__ import annotations

import math
import os

import numpy as np

from sim.cengine.library import SIM_MAX_EST, Run
from sim.model.laws import Law
from sim.model.voltage import VoltageLimits
from sim.run.engine import MAX_SUBSTEP, Batch, _Noise, sample_steps, steps
from sim.run.metrics import GUARDS, SETTLE_TOL, Metrics

LAW_CODES = {"two-timescale": 0, "printed": 1, "baseline": 2, "dynext": 3, "integral": 4,
             "integral-aw": 4}
EST_CODES = {"none": 0, "observer": 1, "differentiator": 2}
#: What Metrics accumulates at the error samples (the library updates them in place).
SAMPLED = ("sq", "last", "settle", "tail", "tail_sq", "guard_samples", "guard_on")
CHUNK_VALUES = 1 << 18  # run-steps per call of the library (bounds the noise and records)


def threads() -> int:
    """Threads of the library: ``$HELI3DOF_THREADS``, else every core of the machine (the
    runs are independent; each thread takes a share of them)."""
    text = os.environ.get("HELI3DOF_THREADS", "")
    if text.strip():
        try:
            n = int(text)
        except ValueError:
            n = 0
        if n < 1:
            raise ValueError(f"HELI3DOF_THREADS must be a positive integer, got {text!r}")
        return n
    return os.cpu_count() or 1


def setup(law: Law, commands: np.ndarray, batch: Batch, metrics: Metrics, t_final: float,
          rate: float, hold: bool, max_substep: float, stop_when_lost: bool,
          backend: str) -> Run:
    """The library's record of the batch, its runs at t = 0."""
    r, n, h = len(batch), steps(t_final, rate), 1.0 / rate
    pc = batch.p_ctrl if batch.p_law is None else batch.p_law
    buf_len = int(batch.delay.max()) + 1
    ns, rig, lim = law.n_state, batch.rig if hold else None, batch.limits
    est = "none" if rig is None else rig.estimator
    n_se = rig.module.ESTIMATOR_NS if est != "none" else 1
    if n_se > SIM_MAX_EST or (rig is not None and rig.p.shape[1] != batch.p_plant.shape[1]):
        raise ValueError(f"--backend {backend}: the rig loop's estimator does not fit the "
                         f"library (state of {n_se} entries, p of {rig.p.shape[1]})")
    ints = dict(law=LAW_CODES[law.name], f32=backend == "c-float", r=r, n=n, n_state=ns,
                n_p=pc.shape[1], n_cmd=commands.shape[1], hold=hold,
                sub=max(1, math.ceil(h / max_substep - 1e-9)) if hold else 1,
                buf_len=buf_len, stop_when_lost=stop_when_lost,
                antiwindup=law.antiwindup is not None, threads=threads(),
                n_pp=batch.p_plant.shape[1], est=EST_CODES[est],
                n_q=0 if rig is None else rig.q.shape[1], n_se=n_se,
                volts=isinstance(lim, VoltageLimits))
    gain = (1.0, 1.0) if rig is None else rig.gain
    arrays = dict(commands=commands, p_law=pc, p_plant=batch.p_plant,
                  rig=None if lim is None else lim.rig, thrust_a=metrics.A,
                  delay=batch.delay.astype(np.int64),
                  steps=None if rig is None else rig.steps,
                  q=None if rig is None else rig.q, p_est=None if rig is None else rig.p,
                  tau=None if rig is None or not rig.lagged else rig.tau,
                  x=batch.x0.astype(float),
                  s=np.zeros((r, max(ns, 1))), frozen=np.zeros((r, 6)),
                  buf=np.zeros((r, buf_len, 2)), u0=np.zeros((r, 2)), sd=np.zeros((r, 2)),
                  ui=np.zeros((r, 2)), ud=np.zeros((r, 2)),
                  s_est=np.zeros((r, n_se)),
                  dead_from=np.full(r, n + 1, np.int64), peak_u=np.zeros((r, 2)),
                  f_range=np.tile([np.inf, -np.inf], (r, 2)), peak_phi=np.zeros(r),
                  peak_theta=np.zeros(r), t_lost=np.full(r, np.nan),
                  t_singular=np.full(r, np.nan), why=np.zeros(r, np.int64),
                  ref_s=metrics.ref, cmd_s=metrics.cmd, p_flat=metrics.p,
                  guard_bits=np.array(list(GUARDS.values()), np.int64),
                  **{name: getattr(metrics, name).astype(float) for name in SAMPLED})
    return Run(ints, dict(h=h, ubar_min=law.ubar_min, t_tail=metrics.t_tail,
                          settle_tol=SETTLE_TOL, gain_s=gain[0], gain_d=gain[1]), arrays,
               law.folder)


def run_batch(law: Law, commands: np.ndarray, batch: Batch, metrics: Metrics, t_final: float,
              rate: float, hold: bool, record: bool = False, dt_out: float = 0.01,
              progress=None, max_substep: float = MAX_SUBSTEP, stop_when_lost: bool = False,
              backend: str = "c") -> dict[str, np.ndarray]:
    """:func:`sim.run.engine.run_batch` on the generated C; ``backend`` "c" or "c-float".

    With ``record`` the output also holds ``u_written`` (R, Ns, 2: before the rotor lag
    and the input gains) and ``status``, the law's status bits (R, Ns) at the samples,
    on what the law saw there (the float code's for ``c-float``).
    """
    run = setup(law, commands, batch, metrics, t_final, rate, hold, max_substep,
                stop_when_lost, backend)
    r, n, h, ns = len(batch), run.c.n, 1.0 / rate, law.n_state
    ks = sample_steps(t_final, rate, dt_out)
    slot_of = np.full(n + 1, -1, np.int64)
    slot_of[ks] = np.arange(len(ks))
    noise = _Noise(batch) if hold else None
    chunk = max(1, CHUNK_VALUES // r)
    keep = {"x": [], "u": [], "u_written": [], "s": [], "status": []}
    k0, end, j0 = 0, -1, 0
    while end < 0:
        k1 = min(k0 + chunk, n + 1)
        slot = slot_of[k0:k1].copy()
        m = int(np.count_nonzero(slot >= 0))
        rec = None
        if record:
            rec = {"x": np.empty((m, r, 6)), "u": np.empty((m, r, 2)),
                   "u_written": np.empty((m, r, 2)), "s": np.empty((m, r, ns)),
                   "status": np.empty((m, r), np.int64)}
        draws = None
        if noise is not None and noise.on:
            draws = np.ascontiguousarray([noise.sample(k) for k in range(k0, k1)], float)
        end = run.advance(k0, k1, draws, slot, rec, j0)
        done = m if end < 0 else int(np.count_nonzero(ks[j0:j0 + m] <= end))
        if record:
            for key, v in rec.items():
                keep[key].append(v[:done])
        if progress is not None:
            progress(((end if end >= 0 else k1) - k0) * r)
        j0 += done
        k0 = k1
    _finish(metrics, run, ks[:j0], h)
    out = {"t": ks * h}
    if record:
        out.update(_records(keep, run, len(ks) - j0, ns))
    return out


def _finish(metrics: Metrics, run: Run, k_done: np.ndarray, h: float) -> None:
    """What the library accumulated, into ``metrics``; ``k_done``: the steps of the error
    samples the batch reached."""
    metrics.dead = run["dead_from"] <= run.c.n
    metrics.frozen = run["frozen"].copy()
    for name in ("peak_u", "peak_phi", "peak_theta", "t_lost", "t_singular"):
        setattr(metrics, name, run[name].copy())
    metrics.why = run["why"].astype(int)
    if metrics.f_range is not None:
        metrics.f_range = run["f_range"].copy()
    for name in SAMPLED:
        setattr(metrics, name, run[name].copy())
    if len(k_done):  # the last error of a run frozen at the last sample is NaN; the
        # library keeps the last live one (its threads may run frozen runs past the end)
        metrics.last[run["dead_from"] <= k_done[-1]] = np.nan
    metrics.count = len(k_done)
    metrics.tail_count = int(np.count_nonzero(k_done * h >= metrics.t_tail - 1e-12))


def _records(keep: dict, run: Run, missing: int, ns: int) -> dict[str, np.ndarray]:
    """x (R, Ns, 6), u and u_written (R, Ns, 2), s (R, Ns, ns) and status (R, Ns); after an early
    stop the rest stay at the last state, u NaN, as in the NumPy engine."""
    r = run.c.r
    tail = {"x": np.broadcast_to(run["x"], (missing, r, 6)),
            "u": np.full((missing, r, 2), np.nan), "u_written": np.full((missing, r, 2), np.nan),
            "s": np.broadcast_to(run["s"][:, :ns], (missing, r, ns)),
            "status": np.zeros((missing, r), np.int64)}
    return {k: np.swapaxes(np.concatenate(v + [tail[k]]), 0, 1) for k, v in keep.items()}
