"""``python -m sim sweep``: a design of runs, simulated in batches, and its outputs."""
from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from sim.run.feasibility import infeasible_rows
from sim.cli.progress import Progress
from sim.run.options import RunOptions
from sim.sweeps.runner import chunks, design, parse_assignment, run_sweep, work


def sweep_command(opts: RunOptions, args: argparse.Namespace, parser) -> int:
    """Runs the sweep of ``args``; returns the exit status (0 once it has run).

    Raises:
        ValueError: A malformed design (reported as a usage error).
    """
    if opts.integrator != "rk4":
        raise ValueError("sweep runs the batched fixed-step engine: use --integrator rk4")
    if opts.law == "baseline" and opts.controller_params.epsilon == 0.0:
        raise ValueError("the baseline of Eq. 5 needs epsilon != 0")
    table = design(args.grid, args.vary, args.runs, opts.seed)
    sampled = {"delay", "noise_angle", "noise_rate"} & set(table)
    if sampled and not opts.hold:
        raise ValueError(f"{sorted(sampled)} act on sampled control: add --hold")
    infeasible = infeasible_rows(opts, table)
    if infeasible.any():
        print(f"warning: infeasible command: {int(infeasible.sum())} of {len(infeasible)} runs "
              f"need rotor thrusts outside their limits", file=sys.stderr)
    batch = int(args.batch)
    plan = list(chunks(opts, table, batch))  # also checks the values
    total = sum(work(o, rows) for o, _, rows in plan)
    progress = Progress(total)
    start = time.perf_counter()
    if args.dask:
        from sim.sweeps.distributed import run_sweep_dask

        results = run_sweep_dask(opts, table, batch, args.dask, args.workers, progress)
    else:
        results = run_sweep(opts, table, batch, progress)
    progress.close()
    wall = time.perf_counter() - start
    r = len(results["lost_control"])
    lost = results["lost_control"].astype(bool)
    law = opts.law_obj.label
    print(f"{r} runs of {opts.scenario} / {law} / {opts.controller_params.description}, rk4, "
          f"{wall:.1f} s wall ({'dask ' + args.dask if args.dask else 'in process'})")
    print(f"lost control: {int(lost.sum())} of {r}")
    for key in ("final_err_psib", "final_err_thb"):
        v = np.abs(results[key][~lost])
        if v.size:
            print(f"|{key}| of the runs that kept control: median {np.median(v):.3e}, "
                  f"max {np.max(v):.3e} rad")
    if args.out:
        from sim.sweeps.figures import write_outputs

        grid = [parse_assignment(g, ",")[0] for g in args.grid]
        vary = [parse_assignment(v, ":")[0] for v in args.vary]
        for path in write_outputs(results, grid, vary, args.out):
            print(f"wrote {path}")
    return 0
