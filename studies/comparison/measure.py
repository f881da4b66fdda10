"""``make comparison``: the sweeps and costs behind docs/comparison.md.

Lab set, RK4 at 100 Hz (held inputs: plant steps of at most 5 ms), every design of
:mod:`studies.comparison.designs`. Every error is a flat-output error (rad) over a
stated window, the last quarter of each run (the contract's ``max_err_*``), never
one sample; noise is a Monte Carlo over ``SEEDS`` seeds.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

from sim.model.laws import LAWS, get_law
from sim.run.options import RunOptions
from studies.comparison import designs as D
from studies.plan import Sweep, group_key, hover, measure, sweep_command

RATE = 100.0  # Hz, RK4 step of the continuous-control runs (200 Hz agrees to 1e-11 rad)
NOISE_RATE = 200.0  # Hz, sample rate of the noise runs
SEEDS = 20  # noise seeds per Monte Carlo point
NOISE_SEED = 1000  # the noise runs of a design use seeds NOISE_SEED + i (a job of their own)
THRUST_FACTORS = (0.95, 1.0, 1.05, 1.2, 1.5, 2.0, 4.0, 8.0)  # x hover
REPO = Path(__file__).resolve().parents[2]
#: Durations (s) of the full study and of its reduced size (the test's)
#: (the sine and its sweeps run 40 s, so that their window, 30-40 s, starts after the start-up
#: transient has decayed: over 15-20 s it still dominates the yaw error at high rates)
SIZES = {"full": {"step": 20.0, "sine": 40.0, "sweep": 40.0, "roll": 5.0},
         "smoke": {"step": 1.0, "sine": 1.0, "sweep": 1.0, "roll": 1.0}}
#: Hz: RK4 of the initial-roll runs; near |phi| = 90 deg a coarser step decides the loss
#: (the unclamped integral law from 88 deg: lost at 100 and 200 Hz, kept at 1 kHz)
ROLL_RATE = 1000.0


def available(design: D.Design) -> bool:
    """A design whose law this checkout has (the LQR and anti-windup laws may be missing)."""
    return design.law in LAWS


def _unclamped(designs, folder: str | None):
    return tuple(D.Design(d.label + ", no clamp", d.law, dict(d.changes, law_dir=folder), d.p_law)
                 for d in designs)


def sweeps(size: str = "full", unclamped: str | None = None) -> list[Sweep]:
    """Every sweep of the page (``unclamped``: a folder emitted with ``--guard-floor``)."""
    t = SIZES[size]
    sine = RunOptions(scenario="sine", integrator="rk4", rate=RATE, t_final=t["sine"])
    step = RunOptions(scenario="step", integrator="rk4", rate=RATE, t_final=t["step"])
    short = sine.replace(t_final=t["sweep"])
    held = short.replace(hold=True)
    tt, (in_ab, tt_ab) = D.two_timescale(), D.ablations()
    own, slow = (D.integral("own"), D.dynext("own")), (D.integral("slowest"), D.dynext("slowest"))
    aw = D.Design("integral (own), anti-windup", "integral-aw", own[0].changes)
    main = (tt, *own, *slow, D.LQR)
    everything = (tt, D.PRINTED, *own, *slow, in_ab, tt_ab, aw, D.LQR)
    h = hover()
    rates = "rate=1,2,5,10,20" if size == "full" else "rate=5,20"  # 50 Hz: the delay sweep
    roll = (tt, D.PRINTED, own[0], slow[1], D.LQR)
    out = [
        Sweep("tracking_step", step, ("phi0_deg=0",), everything),
        Sweep("tracking_sine", sine, ("phi0_deg=0",), everything),
        Sweep("mismatch", sine, ("Omega2_scale=0.5,0.8,0.9,1.1,1.2,1.5",), main),
        Sweep("epsilon", sine, ("epsilon_scale=0.5,2",), main),
        Sweep("sampling", held, (rates,), main),
        Sweep("delay", held.replace(rate=50.0), ("delay=0,1,2,3,4,6,8,12,16",),
              main + (in_ab, tt_ab)),
        Sweep("noise", held.replace(seed=NOISE_SEED, rate=NOISE_RATE),
              ("noise_angle=0.001,0.01", "noise_rate=0.01,0.1"), main, SEEDS),
        Sweep("thrust", short,
              ("thrust_max=" + ",".join(f"{f * h:.6g}" for f in THRUST_FACTORS),),
              (tt, own[0], in_ab, aw, *slow[1:], own[1], D.LQR)),
        Sweep("roll", step.replace(rate=ROLL_RATE, t_final=t["roll"]),
              ("phi0_deg=60,80,85,88,88.5,89,89.5,89.9",),
              roll + (_unclamped((tt, own[0], slow[1]), unclamped) if unclamped else ())),
    ]
    return [Sweep(s.name, s.opts, s.grid, tuple(d for d in s.designs if available(d)),
                  s.seeds) for s in out]


def code_size(laws=("two-timescale", "printed", "integral", "dynext")) -> dict[str, int]:
    """Flash bytes (.text + .data, arm-none-eabi-size) of each law's float object at -O2,
    built by the firmware's rule; the dynamic extension with its start function."""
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


def collect(cost: str | Path | None, size: str = "full", unclamped: str | None = None,
            job=None) -> dict:
    """Every measurement of the page, as a results file holds them.

    Args:
        cost: JSON of ``python -m studies.bench.comparison --json``, or None (no cost table).
        size: "full" (the page) or "smoke" (seconds: the test's).
        unclamped: Folder of the laws emitted with ``python -m derive --guard-floor``.
        job: A :class:`sim.cli.progress.Sections` told of each section.
    """
    from sim.cli.progress import Sections

    job = Sections("comparison", enabled=False) if job is None else job
    tt = RunOptions()
    data: dict = {"size": size, "hover": hover(), "seeds": SEEDS, "rate": RATE,
                  "noise_rate": NOISE_RATE, "roll_rate": ROLL_RATE,
                  "noise_seed": NOISE_SEED, "durations": SIZES[size],
                  "Omega2": tt.controller_params.Omega2, "eps1": tt.gains_obj.eps1,
                  "k1": tt.gains_obj.k1}
    if cost is not None:
        counts = json.loads(Path(cost).read_text())
        with job.section("code size"):
            data["cost"] = {"x86": counts["x86"], "m4": counts["m4"], "flash": code_size()}
    plan = sweeps(size, unclamped)
    data["designs"] = {d.label: {"law": d.law, "changes": {k: v for k, v in d.changes.items()
                                                           if k != "law_dir"},
                                 "p_law": [v for _, v in d.p_law]}
                       for s in plan for d in s.designs}
    n_jobs = len({group_key(s, d) for s in plan for d in s.designs})
    with job.section("closed-loop runs", total=n_jobs) as bar:
        data["sweeps"] = measure(plan, bar)
    data["commands"] = {s.name: sweep_command(s) for s in plan}
    return data
