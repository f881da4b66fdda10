""":func:`run_batch` of :mod:`sim.run.engine` on the generated C (``--backend c``, ``c-float``).

The library (``loop.c``) runs every run and step of the batch: the law, the plant, RK4,
sampled control with hold and delay, thrust limits, and the per-step figures of
:class:`sim.run.metrics.Metrics` (peaks of the inputs and thrusts, loss of control,
frozen runs). It stops where the NumPy engine stops. It hands back, in chunks of steps,
the state, applied input, controller state and law status at the error samples, which
this module feeds to ``Metrics`` (errors, RMS, settling, guard activity) exactly as the
NumPy engine does; the noise is drawn here, by the NumPy engine's generator, and
passed down per chunk. ``c-float`` evaluates the law (its start and anti-windup rule
too) in the target's float code; the plant, thrust allocation and integration stay double.
"""
from __future__ import annotations

import math

import numpy as np

from sim.cengine.library import Run
from sim.model.laws import Law
from sim.run.engine import MAX_SUBSTEP, Batch, _Noise, sample_steps, steps
from sim.run.metrics import Metrics

LAW_CODES = {"two-timescale": 0, "printed": 1, "baseline": 2, "dynext": 3, "integral": 4,
             "integral-aw": 4}
CHUNK_VALUES = 1 << 18  # run-steps per call of the library (bounds the noise and records)


def setup(law: Law, commands: np.ndarray, batch: Batch, metrics: Metrics, t_final: float,
          rate: float, hold: bool, max_substep: float, stop_when_lost: bool,
          backend: str) -> Run:
    """The library's record of the batch, its runs at t = 0."""
    r, n, h = len(batch), steps(t_final, rate), 1.0 / rate
    pc = batch.p_ctrl if batch.p_law is None else batch.p_law
    buf_len = int(batch.delay.max()) + 1
    ns = law.n_state
    ints = dict(law=LAW_CODES[law.name], f32=backend == "c-float", r=r, n=n, n_state=ns,
                n_p=pc.shape[1], n_cmd=commands.shape[1], hold=hold,
                sub=max(1, math.ceil(h / max_substep - 1e-9)) if hold else 1,
                buf_len=buf_len, stop_when_lost=stop_when_lost,
                antiwindup=law.antiwindup is not None)
    lim = batch.limits
    arrays = dict(commands=commands, p_law=pc, p_plant=batch.p_plant,
                  rig=None if lim is None else lim.rig, thrust_a=metrics.A,
                  delay=batch.delay.astype(np.int64), x=batch.x0.astype(float),
                  s=np.zeros((r, max(ns, 1))), frozen=np.zeros((r, 6)),
                  buf=np.zeros((r, buf_len, 2)), u0=np.zeros((r, 2)), sd=np.zeros((r, 2)),
                  dead_from=np.full(r, n + 1, np.int64), peak_u=np.zeros((r, 2)),
                  f_range=np.tile([np.inf, -np.inf], (r, 2)), peak_phi=np.zeros(r),
                  peak_theta=np.zeros(r), t_lost=np.full(r, np.nan),
                  t_singular=np.full(r, np.nan), why=np.zeros(r, np.int64))
    return Run(ints, dict(h=h, ubar_min=law.ubar_min), arrays)


def run_batch(law: Law, commands: np.ndarray, batch: Batch, metrics: Metrics, t_final: float,
              rate: float, hold: bool, record: bool = False, dt_out: float = 0.01,
              progress=None, max_substep: float = MAX_SUBSTEP, stop_when_lost: bool = False,
              backend: str = "c") -> dict[str, np.ndarray]:
    """:func:`sim.run.engine.run_batch` on the generated C; ``backend`` "c" or "c-float".

    With ``record`` the output also holds ``status``, the law's status bits (R, Ns) at
    the samples, on what the law saw there (the float code's for ``c-float``).
    """
    run = setup(law, commands, batch, metrics, t_final, rate, hold, max_substep,
                stop_when_lost, backend)
    r, n, h, ns = len(batch), run.c.n, 1.0 / rate, law.n_state
    ks = sample_steps(t_final, rate, dt_out)
    slot_of = np.full(n + 1, -1, np.int64)
    slot_of[ks] = np.arange(len(ks))
    noise = _Noise(batch) if hold else None
    chunk = max(1, CHUNK_VALUES // r)
    keep = {"x": [], "u": [], "s": [], "status": []}
    k0, end, j_done = 0, -1, 0
    while end < 0:
        k1 = min(k0 + chunk, n + 1)
        slot = slot_of[k0:k1].copy()
        js = slot[slot >= 0]
        slot[slot >= 0] -= j_done
        m = len(js)
        rec = {"x": np.empty((m, r, 6)), "u": np.empty((m, r, 2)), "s": np.empty((m, r, ns)),
               "status": np.empty((m, r), np.int64)}
        draws = None
        if noise is not None and noise.on:
            draws = np.ascontiguousarray([noise.sample(k) for k in range(k0, k1)], float)
        end = run.advance(k0, k1, draws, slot, rec)
        done = m if end < 0 else int(np.count_nonzero(ks[j_done:j_done + m] <= end))
        _feed(metrics, run, ks[j_done:j_done + done], h, {k: v[:done] for k, v in rec.items()})
        if record:
            for k, v in rec.items():
                keep[k].append(v[:done])
        if progress is not None:
            progress(((end if end >= 0 else k1) - k0) * r)
        j_done += done
        k0 = k1
    _finish(metrics, run)
    out = {"t": ks * h}
    if record:
        out.update(_records(keep, run, len(ks) - j_done, ns))
    return out


def _feed(metrics: Metrics, run: Run, ks: np.ndarray, h: float, rec: dict) -> None:
    """The sample parts of ``Metrics.update`` and ``Metrics.guards`` at steps ks."""
    metrics.t_lost = run["t_lost"].copy()  # losses up to the chunk's end: guards want < t
    for i, k in enumerate(ks):
        metrics.dead = run["dead_from"] <= k
        metrics.update(k * h, rec["x"][i], rec["u"][i], True)
        metrics.guards(rec["status"][i], k * h)


def _finish(metrics: Metrics, run: Run) -> None:
    """The per-step figures the library accumulated, into ``metrics``."""
    metrics.dead = run["dead_from"] <= run.c.n
    metrics.frozen = run["frozen"].copy()
    for name in ("peak_u", "peak_phi", "peak_theta", "t_lost", "t_singular"):
        setattr(metrics, name, run[name].copy())
    metrics.why = run["why"].astype(int)
    if metrics.f_range is not None:
        metrics.f_range = run["f_range"].copy()


def _records(keep: dict, run: Run, missing: int, ns: int) -> dict[str, np.ndarray]:
    """x (R, Ns, 6), u (R, Ns, 2), s (R, Ns, ns) and status (R, Ns); after an early
    stop the rest stay at the last state, u NaN, as in the NumPy engine."""
    r = run.c.r
    tail = {"x": np.broadcast_to(run["x"], (missing, r, 6)),
            "u": np.full((missing, r, 2), np.nan),
            "s": np.broadcast_to(run["s"][:, :ns], (missing, r, ns)),
            "status": np.zeros((missing, r), np.int64)}
    return {k: np.swapaxes(np.concatenate(v + [tail[k]]), 0, 1) for k, v in keep.items()}
