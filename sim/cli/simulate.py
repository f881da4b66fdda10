"""``python -m sim simulate``: one run, its summary, ``--plot`` and ``--out``."""
from __future__ import annotations

import sys
from typing import TextIO

from sim.cli.outputs import check_file, written
from sim.cli.progress import Progress
from sim.run.export import write_log, write_run
from sim.run.feasibility import check
from sim.run.integrate import progress_total, run
from sim.run.result import SimulationError
from sim.run.summary import (EXIT_INFEASIBLE, EXIT_LOST, exit_status, loss_line, summary_lines,
                             tracking_line)
from sim.run.metrics import TRACK_TOL
from sim.run.options import RunOptions


def simulate_command(opts: RunOptions, plot: str | None, out: str | None,
                     track_tol: float = TRACK_TOL, allow_infeasible: bool = False,
                     stream: TextIO | None = None, force: bool = False,
                     log_out: str | None = None) -> int:
    """Runs ``opts``; returns the exit status (see :mod:`sim.cli.main`).

    The command is checked against the thrust limits before simulating:
    ``opts.thrust_limits`` when given, else ``K_f`` times ``opts.voltage_limits``,
    else ``F_min, F_max`` of the physical set (none for a set without one, vtol). Outside them: a warning line on stderr and
    exit status 3 after the run (1 takes precedence), or only the warning with
    ``allow_infeasible``. Without thrust or voltage limits nothing clips the thrusts:
    a run whose applied thrusts (the transient from ``x0`` included) leave the
    physical set's limits is infeasible too, with its own warning line. ``stream``
    receives the progress of the integration (default stderr; drawn only on a terminal).
    An existing ``--out``, ``--plot`` or ``--log-out`` file is refused unless ``force``.
    ``log_out``: the run in the log format, one row per control tick (sampled control
    only; the records are then taken every tick).

    Raises:
        ValueError: An inconsistent option or an output path that cannot be written
            (reported as a usage error).
    """
    if out is not None and not out.endswith((".csv", ".npz")):
        raise ValueError(f"--out {out}: the file name must end in .csv or .npz")
    for option, path in (("--out", out), ("--plot", plot), ("--log-out", log_out)):
        if path is not None:
            check_file(option, path, force)
    if log_out is not None:
        if not (opts.integrator == "rk4" and opts.hold):
            raise ValueError("--log-out writes one row per control tick: it needs sampled "
                             "control, --integrator rk4 --hold")
        if opts.physical is None:
            raise ValueError("--log-out writes voltages: it needs a physical set (--params lab "
                             "or --rig FILE with [physical])")
        opts = opts.replace(dt_out=1.0 / opts.rate)
    infeasible = None
    limits = opts.limits_range
    if limits is not None and opts.law_dir is not None:
        print("feasibility: with --law-dir the command is not checked before the run (the "
              "check uses the flat-output model of Eqs. 11-16); the thrusts as applied are")
    elif limits is not None:
        line, infeasible = command_check(opts, limits)
        print(line, file=sys.stderr if infeasible else sys.stdout)
        if allow_infeasible:
            infeasible = None
    if getattr(opts.scenario_obj, "name", "") == "excitation":
        print("\n".join(excitation_lines(opts)))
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
        from sim.run.rig_options import rig_line

        caption = rig_line(opts)
        print(f"wrote {written('--plot', plot, lambda: plot_run(r, plot, caption=caption))}")
    if out:
        print(f"wrote {written('--out', out, lambda: write_run(r, out))}")
    if log_out:
        log = written("--log-out", log_out,
                      lambda: write_log(r, log_out, opts.physical, opts.encoder_counts))
        print(f"wrote {log}")
    applied = run_warning(r, opts, limits)
    if applied:
        print(applied, file=sys.stderr)
        if not allow_infeasible:
            infeasible = applied
    status = exit_status(r, track_tol, bool(infeasible))
    if status == EXIT_LOST:
        print(loss_line(r), file=sys.stderr)
    elif status != EXIT_INFEASIBLE:
        line = tracking_line(r, track_tol)
        if line:
            print(line, file=sys.stderr)
    return status


def excitation_lines(opts: RunOptions) -> list[str]:
    """What heli3dof-identify can expect of this flight (:mod:`identify.design`): the nominal
    values are the lab rig's, the run's model entries and, with a physical set, its gains
    ``a = l1 K_f / I_thetatheta`` and ``b = d K_f / I_phiphi``; the encoders' counts."""
    import numpy as np

    from heli3dof import generated
    from heli3dof.extras import MODULES, MissingExtra, require_extra

    try:
        require_extra("identify", *MODULES["identify"])
    except MissingExtra as exc:
        return [f"excitation: no expected errors printed: {exc}"]
    from identify.design import expected, lines
    from identify.model import nominal

    physical = opts.physical if opts.physical is not None else tuple(generated.LAB_PHYSICAL)
    sc, dt = opts.scenario_obj, 1.0 / opts.rate
    t = np.arange(0.0, sc.t_final, dt)
    return lines(expected(sc.reference(t, opts.controller_params), dt,
                          nominal(physical, opts.model_values), opts.encoder_counts))


def command_check(opts: RunOptions, limits) -> tuple[str, str | None]:
    """The line the check of the command before the run prints (stdout when feasible, a
    warning on stderr when not) and the violation (None: feasible)."""
    need = check(opts)
    bad = need.violation(*limits)
    if bad:
        return f"warning: infeasible command: {bad}", bad
    return f"feasible: {need.needs()}, inside the limits {list(limits)} N", None


def run_warning(r, opts: RunOptions, limits) -> str | None:
    """The warning line on the thrusts as applied when nothing clipped them and they left
    ``limits``, or None (also for a lost run: its thrusts say nothing more)."""
    clipped = opts.thrust_limits or opts.voltage_limits is not None
    if clipped or limits is None or r.lost_at is not None:
        return None
    applied = applied_violation(r, limits)
    return applied and (f"warning: infeasible run: {applied} ({opts.rig_obj.name}); clip them "
                        f"with --thrust-limits FMIN,FMAX or pass --allow-infeasible")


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


def _progress(opts: RunOptions, stream: TextIO | None) -> Progress:
    """A bar of the simulated time (on a terminal only: nothing in logs and tests)."""
    total = progress_total(opts)
    t_final = opts.scenario_obj.t_final
    scale = t_final / total

    def detail(done: float, _total: float) -> str:
        return f"t = {done * scale:.3g} / {t_final:g} s"

    return Progress(total, "simulate", stream, lines=False, detail=detail)
