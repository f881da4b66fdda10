"""``python -m sim simulate``: one run, its summary, ``--plot`` and ``--out``."""
from __future__ import annotations

import sys

from sim.run.export import write_run
from sim.run.feasibility import check
from sim.run.integrate import run
from sim.run.result import SimulationError
from sim.run.summary import EXIT_INFEASIBLE, EXIT_LOST, EXIT_OK, loss_line, summary_lines
from sim.run.options import RunOptions


def simulate_command(opts: RunOptions, plot: str | None, out: str | None,
                     allow_infeasible: bool = False) -> int:
    """Runs ``opts``; returns the exit status.

    The command is checked against the thrust limits before simulating:
    ``opts.thrust_limits`` when given, else ``F_min, F_max`` of the physical set
    (none for a set without one, vtol). Outside them: a warning line on stderr and
    exit status 3 after the run (1 takes precedence), or only the warning with
    ``allow_infeasible``. Without ``opts.thrust_limits`` nothing clips the thrusts:
    a run whose applied thrusts (the transient from ``x0`` included) leave the
    physical set's limits is infeasible too, with its own warning line.

    Raises:
        ValueError: An inconsistent option (reported as a usage error).
    """
    if out is not None and not out.endswith((".csv", ".npz")):
        raise ValueError(f"--out {out}: the file name must end in .csv or .npz")
    infeasible = None
    limits = opts.thrust_limits or (opts.physical[4:] if opts.physical is not None else None)
    if limits is not None and opts.law_dir is not None:
        print("feasibility: with --law-dir the command is not checked before the run (the "
              "check uses the flat-output model of Eqs. 11-16); the thrusts as applied are")
    elif limits is not None:
        need = check(opts)
        infeasible = need.violation(*limits)
        if infeasible:
            print(f"warning: infeasible command: {infeasible}", file=sys.stderr)
        else:
            print(f"feasible: {need.needs()}, inside the limits {list(limits)} N")
        if allow_infeasible:
            infeasible = None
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
    applied = None if opts.thrust_limits or limits is None else applied_violation(r, limits)
    if applied:
        print(f"warning: infeasible run: {applied} ({opts.rig_obj.name}); clip them with "
              f"--thrust-limits FMIN,FMAX or pass --allow-infeasible", file=sys.stderr)
        if not allow_infeasible:
            infeasible = applied
    return EXIT_INFEASIBLE if infeasible else EXIT_OK


def applied_violation(r, limits) -> str | None:
    """One line naming the rotors whose thrusts as applied left ``limits``, or None."""
    s, (f_min, f_max) = r.summary, limits
    if "max_F1" not in s:
        return None
    bad = [f"F{j} in [{s[f'min_F{j}']:.4g}, {s[f'max_F{j}']:.4g}] N" for j in (1, 2)
           if s[f"min_F{j}"] < f_min or s[f"max_F{j}"] > f_max]
    if not bad:
        return None
    return (f"the run needs rotor thrusts {', '.join(bad)} as applied, outside the limits "
            f"[{f_min:g}, {f_max:g}] N of the physical set")
