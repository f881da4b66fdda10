"""``python -m sim simulate``: one run, its summary, ``--plot`` and ``--out``."""
from __future__ import annotations

import sys

from sim.run.export import write_run
from sim.run.feasibility import check
from sim.run.integrate import run
from sim.run.result import SimulationError
from sim.run.summary import EXIT_INFEASIBLE, EXIT_LOST, EXIT_OK, loss_line, summary_lines
from sim.run.options import RunOptions


def simulate_command(opts: RunOptions, plot: str | None, out: str | None) -> int:
    """Runs ``opts``; returns the exit status.

    Raises:
        ValueError: An inconsistent option (reported as a usage error).
    """
    if out is not None and not out.endswith((".csv", ".npz")):
        raise ValueError(f"--out {out}: the file name must end in .csv or .npz")
    infeasible = None
    if opts.thrust_limits is not None:
        need = check(opts)
        infeasible = need.violation(*opts.thrust_limits)
        if infeasible:
            print(f"warning: infeasible command: {infeasible}", file=sys.stderr)
        else:
            print(f"feasible: {need.needs()}, inside the limits {list(opts.thrust_limits)} N")
    try:
        r = run(opts)
    except SimulationError as exc:
        print(f"loss of control: {exc}", file=sys.stderr)
        return EXIT_LOST
    print("\n".join(summary_lines(r, opts)))
    if plot:
        from sim.run.plots import plot_run

        print(f"wrote {plot_run(r, plot)}")
    if out:
        print(f"wrote {write_run(r, out)}")
    lost = loss_line(r)
    if lost:
        print(lost, file=sys.stderr)
        return EXIT_LOST
    return EXIT_INFEASIBLE if infeasible else EXIT_OK
