"""Command line: ``python -m sim {simulate,sweep}`` (also ``heli3dof-sim``).

``simulate`` runs one closed loop and prints a summary; ``sweep`` runs grids and
Monte Carlo sets of runs together. Progress goes to stderr (a bar on a terminal).

Exit status of ``simulate``:
  0  tracked: control kept, flat-output errors within ``--track-tol`` over the
     last quarter of the run;
  1  loss of control (``|phi| >= 90 deg`` or ``|theta| >= 90 deg`` at any time,
     a non-finite state, a singular dynamic extension), one line saying when;
  2  usage error, one line (a bad value, an output path that cannot be written);
  3  the command, or the thrusts as applied, outside ``--thrust-limits`` or, without
     it, outside ``F_min, F_max`` of the physical set (``--allow-infeasible``: warn only);
  4  bounded but not tracking: a flat-output error above ``--track-tol`` in the
     last quarter of the run, one line saying which.
``sweep`` exits 0 once it has run (the per-run outcomes are in results.csv), 2 on
a usage error.
"""
from __future__ import annotations

import argparse
import os
import sys
from typing import Sequence

from heli3dof.cli import Parser
from sim.cli.args import add_run_options, nonnegative_int, positive, program_name, run_options


def _parser(prog: str | None = None) -> Parser:
    parser = Parser(prog=prog or program_name(), description=__doc__,
                    formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    run = sub.add_parser("simulate", help="simulate one run and print a summary")
    add_run_options(run, integrator="adaptive")
    run.add_argument("--plot", default=None, metavar="FILE.png", help="write a PNG of the run")
    run.add_argument("--out", default=None, metavar="FILE.csv|FILE.npz", help="write the run")
    run.add_argument("--log-out", default=None, metavar="FILE.csv",
                     help="write the run as a rig's log (t, encoder counts, voltages; one row "
                          "per control tick, --integrator rk4 --hold): what heli3dof-identify "
                          "reads")
    run.add_argument("--force", action="store_true",
                     help="overwrite an existing --out or --plot file (refused without it)")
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
    sw.add_argument("--out", default=None, metavar="DIR",
                    help="write DIR/results.csv and figures, and DIR/.heli3dof-manifest: a later "
                         "sweep into DIR deletes only files it lists; a non-empty folder without "
                         "it is refused unless --force")
    sw.add_argument("--force", action="store_true",
                    help="write into a non-empty --out folder without a sweep's manifest "
                         "(nothing it did not write is deleted)")
    sw.add_argument("--batch", type=positive, default=1000,
                    help="runs integrated together as one array (default 1000)")
    sw.add_argument("--dask", default=None, metavar="local|ADDRESS",
                    help="spread the batches over a dask.distributed cluster: 'local' starts "
                         "one on this machine, else the scheduler address (tcp://host:8786)")
    sw.add_argument("--workers", type=nonnegative_int, default=2,
                    help="worker processes of --dask local (default 2)")
    return parser


def parse(argv: Sequence[str] | None = None, prog: str | None = None):
    """``(args, subparser, opts)`` of a command line: the parsed arguments, the parser of
    its command (``simulate`` or ``sweep``: its usage errors exit 2) and the run the
    options describe (:func:`sim.cli.args.run_options`)."""
    parser = _parser(prog)
    args = parser.parse_args(argv)
    sub = parser._subparsers._group_actions[0].choices[args.command]
    return args, sub, run_options(args, sub)


def main(argv: Sequence[str] | None = None, prog: str | None = None) -> int:
    """Entry point; returns the process exit status (usage errors exit 2 via SystemExit).

    Args:
        argv: The arguments (default ``sys.argv[1:]``).
        prog: The program name of the messages (default: ``heli3dof-sim`` when run as
            the console script, else ``python -m sim``).
    """
    args, sub, opts = parse(argv, prog)
    try:
        if args.command == "simulate":
            from sim.cli.simulate import simulate_command

            return simulate_command(opts, args.plot, args.out, track_tol=args.track_tol,
                                    allow_infeasible=args.allow_infeasible, force=args.force,
                                    log_out=args.log_out)
        from sim.cli.sweep import sweep_command

        return sweep_command(opts, args, sub)
    except (ValueError, OSError) as exc:
        sub.error(_one_line(exc))
    except Exception as exc:  # a bug or an unforeseen environment: still one line
        if os.environ.get("HELI3DOF_TRACEBACK"):
            raise
        sub.error(f"unexpected {type(exc).__name__}: {_one_line(exc)} "
                  f"(HELI3DOF_TRACEBACK=1 shows the traceback)")
    return 2  # not reached: error() exits


def _one_line(exc: BaseException) -> str:
    """The message of ``exc`` on one line (OSError: its strerror and file name)."""
    if isinstance(exc, OSError) and exc.strerror:
        text = f"{exc.filename}: {exc.strerror}" if exc.filename else exc.strerror
    else:
        text = str(exc) or type(exc).__name__
    return " ".join(text.split())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
