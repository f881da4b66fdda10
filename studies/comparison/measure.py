"""``make comparison``: the measurements of docs/comparison.md.

The paper's law (``two-timescale``), the printed law (reference row), the
integral-action law and the dynamic extension, on the same runs: the paper's
step and sine from rest, then the sweeps of :mod:`sim.sweeps.runner` (mismatch,
sampling, delay, noise, thrust limits, initial roll). Every law uses its default
gains (:mod:`sim.model.law_gains`: the same pole options). Lab set, RK4.
"""
from __future__ import annotations

import json
import subprocess
import time
from pathlib import Path

import numpy as np

from sim.run.integrate import run
from sim.model.laws import get_law
from sim.run.engine import run_batch
from sim.run.options import RunOptions, build
from sim.sweeps.runner import design, run_sweep
from sim.model.thrust import apply_matrix, thrust_matrix

LAWS = ("two-timescale", "printed", "integral", "dynext")
RATE = 200.0  # Hz, RK4 step (continuous control) and default sample rate
T_SWEEP = 20.0  # s of the sine per sweep run
SCENARIOS = {"step": 20.0, "sine": 40.0}  # the paper's scenarios and their durations (s)
REPO = Path(__file__).resolve().parents[2]


def _hover() -> float:
    om2 = RunOptions().controller_params.Omega2
    return float(apply_matrix(thrust_matrix("lab"), np.array([[om2, 0.0]]))[0, 0])


def sweeps() -> dict[str, tuple[dict, tuple[str, ...]]]:
    """Sweep name -> (options, grid) on the sine (initial roll: the step, from rest)."""
    sine = RunOptions(scenario="sine", integrator="rk4", rate=RATE, t_final=T_SWEEP)
    held = sine.replace(hold=True)
    hover = _hover()
    return {
        "mismatch": (sine, ("Omega2_scale=0.8,1,1.2", "epsilon_scale=0.5,1,2")),
        "sampling": (held, ("rate=10,20,50,100",)),
        "delay": (held.replace(rate=50.0), ("delay=1,2,4",)),
        "noise": (held, ("noise_angle=0.001,0.003", "noise_rate=0.01")),
        "thrust": (sine, ("thrust_max=" + ",".join(f"{f * hover:.6g}" for f in (1.2, 1.5, 2, 4)),)),
        "roll": (sine.replace(scenario="step"), ("phi0_deg=60,80,85,88,89,89.5,89.9",)),
    }


def sweep_command(opts: RunOptions, grid) -> str:
    """The ``python -m sim sweep`` command line of one sweep (``--law`` added per law)."""
    parts = [f"python -m sim sweep --scenario {opts.scenario} --integrator rk4",
             f"--rate {opts.rate:g} --t-final {opts.t_final:g}"] + (["--hold"] if opts.hold else [])
    return " ".join(parts + [f"--grid {g}" for g in grid])


def tracking(law: str, scenario: str) -> tuple[dict, object]:
    """Summary and result of one law on one of the paper's scenarios (from rest)."""
    r = run(RunOptions(scenario=scenario, law=law, integrator="rk4", rate=RATE,
                       t_final=SCENARIOS[scenario], dt_out=0.05))
    return r.summary, r


def sweep(law: str, name: str) -> dict[str, np.ndarray]:
    opts, grid = sweeps()[name]
    return run_sweep(opts.replace(law=law), design(list(grid), [], None, 0))


def code_size(laws=LAWS) -> dict[str, int]:
    """Flash bytes (.text + .data, arm-none-eabi-size) of each law's float object at -O2,
    built by the firmware's rule (``make build/firmware/arm/<name>.o``); the dynamic
    extension with its start function."""
    names = {law: [f"heli3dof_f32_{get_law(law).function.__name__}"] for law in laws}
    names["dynext"].append("heli3dof_f32_dynext_init")
    objs = {n: f"build/firmware/arm/{n}.o" for ns in names.values() for n in ns}
    subprocess.run(["make", "--no-print-directory", *objs.values()], cwd=REPO, check=True,
                   capture_output=True)
    out = {}
    for law, ns in names.items():
        rows = subprocess.run(["arm-none-eabi-size", *(objs[n] for n in ns)], cwd=REPO, check=True,
                              capture_output=True, text=True).stdout.splitlines()[1:]
        out[law] = sum(int(r.split()[0]) + int(r.split()[1]) for r in rows)
    return out


def fast_dynext() -> dict:
    """Summary of the dynamic extension with all four pitch poles fast, ``(s+5)^4``, on the
    paper's step (the gains are set on the batch: no option places them)."""
    opts = RunOptions(scenario="step", law="dynext", integrator="rk4", rate=RATE,
                      t_final=SCENARIOS["step"])
    law, commands, batch, metrics = build(opts, {}, 1)
    batch.p_law[:, 6:] = np.poly([-5.0] * 4)[:0:-1]
    run_batch(law, commands, batch, metrics, SCENARIOS["step"], RATE, False)
    return {k: v[0] for k, v in metrics.summary().items()}


def collect(cost: str | Path, job=None) -> dict:
    """Every measurement of the document (a few minutes on two cores).

    Args:
        cost: JSON of the instruction counts, written by ``python -m studies.bench.comparison --json``.
        job: A :class:`sim.cli.progress.Sections` told of each section (stderr), or None.
    """
    from sim.cli.progress import Sections

    job = Sections("comparison", enabled=False) if job is None else job
    counts = json.loads(Path(cost).read_text())
    data: dict = {"wall": {}, "instructions": counts["x86"], "m4": counts["m4"]}
    start = time.perf_counter()
    with job.section("code size"):
        data["flash"] = code_size()
    runs = [(law, sc) for law in LAWS for sc in SCENARIOS]
    with job.section("tracking", total=len(runs)) as bar:
        data["tracking"] = {}
        for law, sc in runs:
            data["tracking"][(law, sc)] = tracking(law, sc)
            bar.advance(1)
    with job.section("fast dynext"):
        data["fast_dynext"] = fast_dynext()
    data["wall"]["tracking"] = time.perf_counter() - start
    for name in sweeps():
        t0 = time.perf_counter()
        with job.section(f"{name} sweeps", total=len(LAWS)) as bar:
            data[name] = {}
            for law in LAWS:
                data[name][law] = sweep(law, name)
                bar.advance(1)
        data["wall"][name] = time.perf_counter() - t0
    return data
