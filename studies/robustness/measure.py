"""``make robustness``: the sweeps behind docs/robustness.md (the two-timescale law).

RK4 at 100 Hz (held inputs: plant steps of at most 5 ms), default gains (eps1 =
0.2, k1 = 1, k2 = 2, slow poles at -1 rad/s). Errors are flat-output errors over
the last quarter of each run (largest value, and RMS under noise); noise is a
Monte Carlo over ``SEEDS`` seeds per level.
"""
from __future__ import annotations

import math

from sim.run.feasibility import infeasible_rows
from sim.run.options import RunOptions
from studies.jobs import Design
from studies.plan import Sweep, group_key, hover, measure, sweep_command

RATE = 100.0  # Hz, RK4 step of the continuous-control runs (200 Hz agrees to 1e-11 rad)
NOISE_RATE = 200.0  # Hz, sample rate of the noise runs
SEEDS = 20
NOISE_SEED = 1000  # noise runs use seeds NOISE_SEED + i, i = 0, 1, ... (their own jobs)
#: (the sweeps run 40 s, so that their window, 30-40 s, starts after the start-up transient)
SIZES = {"full": {"sine": 40.0, "short": 40.0, "roll": 5.0, "runs": 200, "seeds": SEEDS},
         "smoke": {"sine": 1.0, "short": 1.0, "roll": 1.0, "runs": 4, "seeds": 3}}
ROLL_RATE = 1000.0  # Hz: RK4 near |phi| = 90 deg, where a coarser step decides the loss
EDGE = "phi0_deg=-89.95,-89.9,-89.5,-89,-88,88,89,89.5,89.9,89.95"
TT = Design("two-timescale", "two-timescale")
THRUST_FACTORS = (0.95, 1.05, 1.2, 1.5, 2.0, 4.0)


def sweeps(size: str = "full", unclamped: str | None = None) -> list[Sweep]:
    """Every sweep of the page (``unclamped``: a folder emitted with ``--guard-floor``)."""
    z = SIZES[size]
    sine = RunOptions(scenario="sine", integrator="rk4", rate=RATE, t_final=z["sine"])
    short = sine.replace(t_final=z["short"])
    step = short.replace(scenario="step")
    held = short.replace(hold=True)
    noisy = held.replace(seed=NOISE_SEED, rate=NOISE_RATE)
    mm = ("Omega2_scale=0.8,0.9,1,1.1,1.2", "epsilon_scale=0.5,1,2")
    rates = "rate=1,2,5,10,20,50,200" if size == "full" else "rate=10,200"
    noise = ("noise_angle=0.0001,0.001,0.003", "noise_rate=0.001,0.01,0.03")
    both = (TT,) + ((Design("two-timescale, no clamp", "two-timescale",
                            {"law_dir": unclamped}),) if unclamped else ())
    thrust = ("thrust_max=" + ",".join(f"{f * hover():.6g}" for f in THRUST_FACTORS),)
    return [
        Sweep("mismatch_lab", sine, mm, (TT,)),
        Sweep("mismatch_vtol", sine.replace(params="vtol"), mm, (TT,)),
        Sweep("monte_carlo", sine.replace(seed=1), (), (TT,),
              vary=("Omega2_scale=0.8:1.2", "epsilon_scale=0.5:2", "phi0_deg=-30:30"),
              runs=z["runs"]),
        Sweep("sampling", held, (rates, "delay=0,1,2,4"), (TT,)),
        Sweep("noise_lab", noisy, noise, (TT,), z["seeds"]),
        Sweep("noise_vtol", noisy.replace(params="vtol"), noise, (TT,), z["seeds"]),
        Sweep("attraction", short.replace(rate=ROLL_RATE, t_final=z["roll"]),
              (EDGE, "eps1=0.05,0.1,0.2,0.5"), both),
        Sweep("thrust_step", step, thrust, (TT,)),
        Sweep("thrust_sine", short, thrust, (TT,)),
    ]


def collect(size: str = "full", unclamped: str | None = None, job=None) -> dict:
    """Every measurement of the page, as its results file holds them."""
    from sim.cli.progress import Sections

    job = Sections("robustness", enabled=False) if job is None else job
    plan = sweeps(size, unclamped)
    g = RunOptions().gains_obj
    data: dict = {"size": size, "rate": RATE, "noise_rate": NOISE_RATE, "seeds": SIZES[size]["seeds"], "eps1": g.eps1,
                  "durations": {k: SIZES[size][k] for k in ("sine", "short", "roll")},
                  "roll_rate": ROLL_RATE,
                  "noise_seed": NOISE_SEED,
                  "k1": g.k1, "hover": hover(), "thrust_factors": list(THRUST_FACTORS),
                  "Omega2": {p: RunOptions(params=p).controller_params.Omega2 for p in ("lab", "vtol")},
                  "commands": {s.name: sweep_command(s, TT) for s in plan}}
    with job.section("closed-loop runs", total=len({group_key(s, d) for s in plan for d in s.designs})) as bar:
        data["sweeps"] = measure(plan, bar)
    for s in plan:
        if s.name.startswith("thrust"):
            t = s.table()
            data["sweeps"][s.name]["feasible"] = (~infeasible_rows(s.opts, t)).tolist()
    data["cos_phi_clamp_deg"] = math.degrees(math.acos(0.01))
    return data
