"""``python -m sim simulate``: one run, its summary, ``--plot`` and ``--out``."""
from __future__ import annotations

import sys
from typing import TextIO

from sim.cli.outputs import check_file, written
from sim.cli.progress import Progress
from sim.run.export import write_run
from sim.run.feasibility import check
from sim.run.integrate import progress_total, run
from sim.run.result import SimulationError
from sim.run.summary import (EXIT_INFEASIBLE, EXIT_LOST, exit_status, loss_line, summary_lines,
                             tracking_line)
from sim.run.metrics import TRACK_TOL
from sim.run.options import RunOptions


def simulate_command(opts: RunOptions, plot: str | None, out: str | None,
                     track_tol: float = TRACK_TOL, stream: TextIO | None = None) -> int:
    """Runs ``opts``; returns the exit status (see :mod:`sim.cli.main`).

    ``stream`` receives the progress of the integration (default stderr; drawn only
    on a terminal).

    Raises:
        ValueError: An inconsistent option or an output path that cannot be written
            (reported as a usage error).
    """
    if out is not None and not out.endswith((".csv", ".npz")):
        raise ValueError(f"--out {out}: the file name must end in .csv or .npz")
    for option, path in (("--out", out), ("--plot", plot)):
        if path is not None:
            check_file(option, path)
    infeasible = None
    if opts.thrust_limits is not None:
        need = check(opts)
        infeasible = need.violation(*opts.thrust_limits)
        if infeasible:
            print(f"warning: infeasible command: {infeasible}", file=sys.stderr)
        else:
            print(f"feasible: {need.needs()}, inside the limits {list(opts.thrust_limits)} N")
    progress = _progress(opts, stream)
    try:  # off a terminal the bar draws nothing: not even its calls are made
        r = run(opts, progress=progress if progress.tty else None)
    except SimulationError as exc:
        progress.close(None)
        print(f"loss of control: {exc}", file=sys.stderr)
        return EXIT_LOST
    progress.close(None)
    print("\n".join(summary_lines(r, opts)))
    if plot:
        from sim.run.plots import plot_run

        print(f"wrote {written('--plot', plot, lambda: plot_run(r, plot))}")
    if out:
        print(f"wrote {written('--out', out, lambda: write_run(r, out))}")
    status = exit_status(r, track_tol, bool(infeasible))
    if status == EXIT_LOST:
        print(loss_line(r), file=sys.stderr)
    elif status != EXIT_INFEASIBLE:
        line = tracking_line(r, track_tol)
        if line:
            print(line, file=sys.stderr)
    return status


def _progress(opts: RunOptions, stream: TextIO | None) -> Progress:
    """A bar of the simulated time (on a terminal only: nothing in logs and tests)."""
    total = progress_total(opts)
    t_final = opts.scenario_obj.t_final
    scale = t_final / total

    def detail(done: float, _total: float) -> str:
        return f"t = {done * scale:.3g} / {t_final:g} s"

    return Progress(total, "simulate", stream, lines=False, detail=detail)
