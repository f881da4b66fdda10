"""Command line: ``python -m sim {simulate,sweep}``.

``simulate`` runs one closed loop and prints a summary; ``sweep`` runs grids and
Monte Carlo sets of runs together.
Exit status: 0 tracked and bounded, 1 loss of control, 2 usage error, 3 the
command needs rotor thrusts outside ``--thrust-limits`` or, without it, outside
``F_min, F_max`` of the physical set (``--allow-infeasible``: warn only).
"""
from __future__ import annotations

import sys
from typing import Sequence

from sim.cli.args import Parser, add_run_options, nonnegative_int, positive, run_options


def _parser() -> Parser:
    parser = Parser(prog="python -m sim", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    run = sub.add_parser("simulate", help="simulate one run and print a summary")
    add_run_options(run, integrator="adaptive")
    run.add_argument("--plot", default=None, metavar="FILE.png", help="write a PNG of the run")
    run.add_argument("--out", default=None, metavar="FILE.csv|FILE.npz", help="write the run")
    run.add_argument("--allow-infeasible", action="store_true",
                     help="a command that needs thrusts outside the physical set's limits "
                          "still warns, but the exit status is that of the simulation")
    sw = sub.add_parser("sweep", help="grids and Monte Carlo sets of runs, simulated together")
    add_run_options(sw, integrator="rk4")
    sw.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2,...",
                    help="values of one name (repeatable: cartesian product)")
    sw.add_argument("--vary", action="append", default=[], metavar="NAME=LO:HI",
                    help="uniform random values of one name (repeatable), with --runs")
    sw.add_argument("--runs", type=nonnegative_int, default=None, help="Monte Carlo runs")
    sw.add_argument("--out", default=None, metavar="DIR", help="write DIR/results.csv and figures")
    sw.add_argument("--batch", type=positive, default=1000,
                    help="runs integrated together as one array (default 1000)")
    sw.add_argument("--dask", default=None, metavar="local|ADDRESS",
                    help="spread the batches over a dask.distributed cluster: 'local' starts "
                         "one on this machine, else the scheduler address (tcp://host:8786)")
    sw.add_argument("--workers", type=nonnegative_int, default=2,
                    help="worker processes of --dask local (default 2)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the process exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    sub = parser._subparsers._group_actions[0].choices[args.command]
    opts = run_options(args, sub)
    try:
        if args.command == "simulate":
            from sim.cli.simulate import simulate_command

            return simulate_command(opts, args.plot, args.out, args.allow_infeasible)
        from sim.cli.sweep import sweep_command

        return sweep_command(opts, args, sub)
    except ValueError as exc:
        sub.error(str(exc))
    return 2  # not reached: error() exits


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
