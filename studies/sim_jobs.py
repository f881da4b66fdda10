"""The jobs of :mod:`studies.sim_docs`: every closed-loop run docs/simulation.md quotes.

Each job returns plain numbers and lines (:mod:`studies.sim_runs`); :func:`collect` runs
them in worker processes, longest first. The runs use the adaptive integrator (DOP853)
except the RK4 rows of the integrator table and the 5 Hz example: one RK4 run steps the
batched engine at about 2 ms per step, 10x slower than DOP853 on these smooth runs.
"""
from __future__ import annotations

import inspect
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from heli3dof.models import PLANAR_VTOL, get_params
from sim.model.scenarios import get_scenario
from sim.run.integrate import run, simulate
from studies.sim_metrics import linear_chain_defect
from studies.sim_runs import measure, run_command

SMOKE_T = 0.5  # s: every run of --size smoke
RIG_TOML = """\
name = "bench"                          # optional: summaries and titles (default: the file name)
description = "bench rig, short arm"    # optional
[model]                                 # the law's plant-parameter entries of p
epsilon = 0.01
Omega2 = 0.8                            # rad/s^2
[physical]                              # all six: thrust allocation and limits
l1 = 0.5                                # m, pitch axis to rotor
d = 0.15                                # m, roll axis to rotor
I_thetatheta = 0.6                      # kg m^2
I_phiphi = 0.03                         # kg m^2
F_min = 0.0                             # N, per rotor
F_max = 3.0                             # N, per rotor
"""
RK4_ROWS = ((1000.0, False), (1000.0, True), (250.0, False), (250.0, True), (50.0, True))
REFERENCE = {"rtol": 1e-12, "atol": 1e-13}     # DOP853, the integrator table's reference
BASELINE_TOL = {"rtol": 1e-8, "atol": 1e-10}   # the baseline figure's (studies.figures)


def adaptive_defaults() -> dict:
    """The tolerances of ``sim.run.integrate.run`` (and of ``python -m sim simulate``)."""
    sig = inspect.signature(run).parameters
    return {"rtol": sig["rtol"].default, "atol": sig["atol"].default}


def _t(size: str, t: float) -> float:
    return t if size == "full" else SMOKE_T


def _tf(size: str, t: float | None = None) -> list[str]:
    """``--t-final`` of a quoted command: none at full size when the scenario's own is meant."""
    if size == "full":
        return [] if t is None else ["--t-final", f"{t:g}"]
    return ["--t-final", f"{SMOKE_T:g}"]


def integrators(size: str) -> dict:
    """RK4, continuous and held, against DOP853 on the first seconds of the raw steps."""
    t_final = _t(size, 2.0)
    sc = get_scenario("step", t_final=t_final)
    ref = simulate(sc, dt_out=1e-3, **REFERENCE)
    rows = []
    for rate, hold in RK4_ROWS:
        r = simulate(sc, integrator="rk4", rate=rate, hold=hold, dt_out=1.0 / rate)
        stride = int(round(1000.0 / rate))
        if not np.allclose(r.t, ref.t[::stride]):
            raise RuntimeError(f"the RK4 steps at {rate:g} Hz miss the reference's samples")
        d = np.abs(r.x - ref.x[::stride])
        rows.append({"rate": rate, "hold": hold, "angle": float(d[:, [0, 2, 4]].max()),
                     "rate_err": float(d[:, [1, 3, 5]].max())})
    return {"t_final": t_final, "reference": REFERENCE, "rows": rows}


def law_on_sine(size: str, law: str) -> dict:
    """The page's Python example: the 40 s lab sine under ``law``, adaptive defaults."""
    t_final, chain = _t(size, 40.0), (6.0, 10.0) if size == "full" else (0.5 * SMOKE_T, SMOKE_T)
    r = simulate(get_scenario("sine", t_final=t_final), law=law)
    return {**measure(r), "chain": list(chain), "chain_defect": linear_chain_defect(r, *chain)}


def remark3(size: str, iterations: int) -> dict:
    sc = get_scenario("sine", original=True, iterations=iterations, t_final=_t(size, 40.0))
    return measure(simulate(sc, PLANAR_VTOL), window=_window(size))


def baseline(size: str, params: str) -> dict:
    sc = get_scenario("sine", t_final=_t(size, 20.0))
    return {**measure(simulate(sc, get_params(params), law="baseline", **BASELINE_TOL)),
            "tol": BASELINE_TOL}


def rig_example(size: str) -> dict:
    """``python -m sim simulate --scenario sine --rig myrig.toml`` with :data:`RIG_TOML`."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "myrig.toml"
        path.write_text(RIG_TOML)
        argv = ["--scenario", "sine", *_tf(size), "--rig"]
        out = run_command([*argv, str(path)], shown=[*argv, path.name], source=path.name,
                          lines=True)
    return {**out, "rig_file": RIG_TOML}


def _window(size: str) -> tuple[float, float]:
    return (30.0, 40.0) if size == "full" else (0.5 * SMOKE_T, SMOKE_T)


def jobs(size: str) -> list[tuple[str, object, tuple]]:
    """(key, function, arguments) of every job, longest first (their wall times at full size)."""
    def cli(key: str, *argv: str, t: float | None = None, window=None):
        return key, run_command, ([*argv, *_tf(size, t)], window)

    return [cli("sine-lab", "--scenario", "sine"),                                    # 38 s
            ("rig", rig_example, (size,)),                                            # 38 s
            ("integrators", integrators, (size,)),                                    # 25 s
            ("remark3-1", remark3, (size, 1)), ("remark3-0", remark3, (size, 0)),     # 20 s
            cli("sine-vtol", "--scenario", "sine", "--params", "vtol", t=40.0,
                window=_window(size)),                                                # 16 s
            ("printed-two-timescale", law_on_sine, (size, "two-timescale")),          # 15 s
            ("printed-printed", law_on_sine, (size, "printed")),
            ("baseline-lab", baseline, (size, "lab")),                                # 13 s
            ("baseline-vtol", baseline, (size, "vtol")),
            cli("exit-sampled", "--scenario", "step", "--integrator", "rk4", "--rate", "5",
                "--hold"),                                                            # 11 s
            cli("exit-baseline", "--scenario", "sine", "--law", "baseline", t=5.0),   # 6 s
            cli("smooth-step-lab", "--scenario", "smooth-step", "--params", "lab"),   # 4 s
            cli("step-lab", "--scenario", "step", "--params", "lab"),
            cli("step-vtol", "--scenario", "step", "--params", "vtol")]


def _job(size: str, index: int) -> tuple[str, dict, float]:
    start = time.perf_counter()
    key, fn, args = jobs(size)[index]
    return key, fn(*args), time.perf_counter() - start


def collect(size: str, workers: int = 2, on_done=None) -> dict:
    """Every job's results by key (in the order of :func:`jobs`); ``on_done(key, seconds)``
    as each ends."""
    keys = [key for key, _, _ in jobs(size)]
    done: dict[str, dict] = {}
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(_job, size, i) for i in range(len(keys))]
        for future in as_completed(futures):
            key, value, seconds = future.result()
            done[key] = value
            if on_done is not None:
                on_done(key, seconds)
    return {"size": size, "adaptive": adaptive_defaults(), **{k: done[k] for k in keys}}
