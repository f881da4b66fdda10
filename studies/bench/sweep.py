"""Wall time of a batched sweep (``python -m sim sweep``) and where it goes.

Target: 1000 runs of the 40 s sine scenario at 1 kHz RK4 in at most 60 s on the
2-core reference machine (the verdict is rendered by :mod:`studies.bench.page`).
Reported against a reference measured in the same run: one run alone (batch of
one) over a shorter horizon, scaled, gives the speed-up of batching. A cProfile
of a short sweep splits the time between the generated functions and the rest of
the engine. The same sweep on the C backends (``--backend c``, ``c-float``: the
generated C in a shared library, its threads over the runs) is timed in the same run,
after the library is built, and reported as a ratio against the NumPy backend, with the
load average of the machine before and after (other jobs share its cores).
"""
from __future__ import annotations

import cProfile
import os
import pstats
import time

import numpy as np

from sim.run.options import RunOptions
from sim.sweeps.runner import design, run_sweep

TARGET_S = 60.0
C_TARGET_S = 5.0  # the same sweep on --backend c
OPTS = RunOptions(scenario="sine", integrator="rk4", rate=1000.0, t_final=40.0)
VARY = ["phi0_deg=-30:30", "Omega2_scale=0.8:1.2"]


def _timed(opts: RunOptions, runs: int) -> tuple[float, float]:
    """(wall, CPU) seconds of a sweep of ``runs`` runs in one batch."""
    table = design([], VARY, runs, seed=0)
    start, cpu = time.perf_counter(), time.process_time()
    res = run_sweep(opts, table, batch=runs)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    if not np.all(np.isfinite(res["final_err_thb"])):
        raise RuntimeError("bench sweep: a run became non-finite")
    return wall, cpu


def _profile(runs: int, t_final: float) -> dict[str, float]:
    """Shares of the time of a sweep: the generated kernels (the law and the plant), the
    generated wrappers' search for non-finite entries (made only where a result or a
    status bit asks for it), the rest."""
    prof = cProfile.Profile()
    table = design([], VARY, runs, seed=0)
    prof.runcall(run_sweep, OPTS.replace(t_final=t_final), table, runs)
    stats = pstats.Stats(prof).stats
    total = sum(v[2] for v in stats.values())  # sum of tottime = the whole run

    def cum(name: str) -> float:
        return sum(v[3] for (_, _, fn), v in stats.items() if fn == name) / total

    share = {k: cum(f"_{k}_chunk") for k in ("controller", "plant", "flat_outputs")}
    share["validation"] = cum("_nonfinite_error")
    share["rest"] = 1.0 - sum(share.values())
    return share


def _c_backends(runs: int) -> dict:
    """Wall and CPU time of the sweep on each C backend (the library built beforehand)."""
    from sim.cengine.engine import threads
    from sim.cengine.library import load

    load()
    out = {"threads": min(threads(), runs), "target_s": C_TARGET_S}
    for backend in ("c", "c-float"):
        out[backend] = dict(zip(("wall", "cpu"), _timed(OPTS.replace(backend=backend), runs)))
    return out


def run(runs: int = 1000) -> dict:
    """Sweep wall and CPU time, one run alone (scaled to the sweep's horizon), the
    profile's shares and the C backends; the page's lines are
    :func:`studies.bench.page.sweep_lines`."""
    load = [os.getloadavg()[0]]
    single_horizon = 2.0
    single = _timed(OPTS.replace(t_final=single_horizon), 1)[0] * OPTS.t_final / single_horizon
    wall, cpu = _timed(OPTS, runs)
    c = _c_backends(runs)
    load.append(os.getloadavg()[0])
    return {"runs": runs, "target_s": TARGET_S, "wall": wall, "cpu": cpu,
            "single_horizon": single_horizon, "single": single,
            "share": _profile(runs, 1.0), "c_backends": c, "load": load}
