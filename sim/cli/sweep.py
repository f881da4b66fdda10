"""``python -m sim sweep``: a design of runs, simulated in batches, and its outputs."""
from __future__ import annotations

import argparse
import bisect
import itertools
import sys
import time
from pathlib import Path
from typing import TextIO

import numpy as np

from heli3dof.outdir import OutputDir, OutputError
from sim.cli.outputs import check_folder, written
from sim.cli.progress import Progress
from sim.run.feasibility import infeasible_rows
from sim.run.metrics import TRACK_TOL, tracked
from sim.run.options import RunOptions
from sim.sweeps.runner import chunks, design, parse_assignment, run_sweep, work


def sweep_command(opts: RunOptions, args: argparse.Namespace, parser,
                  stream: TextIO | None = None) -> int:
    """Runs the sweep of ``args``; returns the exit status (0 once it has run).

    ``stream`` receives the progress (default stderr): a start and an end line, and a
    bar of the batches and runs done with an ETA on a terminal.

    Raises:
        ValueError: A malformed design or an output folder that cannot be written
            (reported as a usage error).
    """
    folder = None
    if args.out:
        from sim.sweeps.outputs import OUTPUT_NAMES

        check_folder("--out", args.out)
        folder = OutputDir(args.out, args.force, "sweep")
        try:
            folder.prepare()
            folder.claim(OUTPUT_NAMES)
        except OutputError as exc:
            raise ValueError(f"--out {exc}") from None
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
    sizes = [work(o, rows) for o, _, rows in plan]
    ends = list(itertools.accumulate(sizes))
    counts = list(itertools.accumulate(len(rows) for _, _, rows in plan))
    total, n_runs = ends[-1], counts[-1]

    def detail(done: float, _total: float) -> str:
        k = bisect.bisect_right(ends, done + 1e-9)
        return f"batch {min(k + 1, len(plan))}/{len(plan)}, {counts[k - 1] if k else 0}/{n_runs} runs done"

    progress = Progress(total, "sweep", stream, detail=detail,
                        start=f"{n_runs} runs in {len(plan)} batch{'es' if len(plan) > 1 else ''}")
    start = time.perf_counter()
    if args.dask:
        from sim.sweeps.distributed import run_sweep_dask

        results = run_sweep_dask(opts, table, batch, args.dask, args.workers, progress)
    else:
        results = run_sweep(opts, table, batch, progress)
    progress.close()
    wall = time.perf_counter() - start
    tol = getattr(args, "track_tol", TRACK_TOL)
    results["tracked"] = tracked(results, tol)
    r = len(results["lost_control"])
    lost = results["lost_control"].astype(bool)
    law = opts.law_obj.label
    print(f"{r} runs of {opts.scenario} / {law} / {opts.controller_params.description}, rk4, "
          f"{wall:.1f} s wall ({'dask ' + args.dask if args.dask else 'in process'}"
          f"{', ' + opts.backend + ' backend' if opts.backend != 'numpy' else ''})")
    from sim.run.rig_options import rig_line

    rig = rig_line(opts, set(table))
    if rig:
        print(rig)
    print(f"lost control: {int(lost.sum())} of {r}; tracked to {tol:g} rad over the last "
          f"quarter: {int(results['tracked'].sum())} of {r}")
    for key in ("max_err_psib", "max_err_thb"):
        v = np.abs(results[key][~lost])
        if v.size:
            print(f"{key} (largest over the last quarter) of the runs that kept control: "
                  f"median {np.median(v):.3e}, max {np.max(v):.3e} rad")
    if args.out:
        from sim.sweeps.outputs import write_outputs

        grid = [parse_assignment(g, ",")[0] for g in args.grid]
        ranges = dict(parse_assignment(v, ":") for v in args.vary)
        vary = list(ranges)
        for path in written("--out", args.out,
                            lambda: write_outputs(results, grid, vary, args.out, ranges, rig)):
            folder.record([path.name])
            print(f"wrote {path}")
        for stale in written("--out", args.out, folder.finish):
            print(f"removed {Path(args.out) / stale} (written by an earlier sweep, not by this one)")
    return 0
