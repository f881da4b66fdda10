"""The closed-loop runs behind docs/simulation.md, each reduced to plain numbers and lines.

A run the page quotes as a command line is built from that command line by the
simulator's own parser (:func:`cli_options`), so the quoted command and the measured run
cannot differ; :func:`measure` reduces it to what the page shows, with the lines the
command prints (thrusts, warnings, loss of control) composed by the command's own code.
The other runs are the Python calls the page shows (:mod:`studies.sim_jobs`).
"""
from __future__ import annotations

import dataclasses
import re

import numpy as np

from sim.run.integrate import run
from sim.run.metrics import TRACK_TOL
from sim.run.summary import exit_status, loss_line, summary_lines, tracking_line
from studies.sim_metrics import settling_time, window_max

SETTLE_TOLS = (1e-3, 1e-6)  # rad, the two levels of the timescale sentence


def cli_options(argv: list[str]):
    """The :class:`sim.run.options.RunOptions` of ``python -m sim simulate ARGV``."""
    from sim.cli.main import parse

    return parse(["simulate", *argv], "python -m sim")[2]


def command(argv: list[str]) -> str:
    """The command line as the page quotes it."""
    return " ".join(["python -m sim simulate", *argv])


def measure(r, opts=None, window: tuple[float, float] | None = None,
            lines: bool = False) -> dict:
    """The page's figures of one run ``r`` (with ``opts``: also what its command prints).

    Args:
        r: The :class:`sim.run.result.SimResult`.
        opts: Its run options when it is a command line's run: the command's feasibility
            check, its thrust and loss lines and its exit status are added.
        window: (t1, t2): also the largest original-output errors over it, and over its
            two halves (whether they still decay).
        lines: Also keep the summary the command prints (its wall time left out).
    """
    s, flat = r.summary, r.flat_error
    out = {"scenario": r.scenario.name, "params": r.plant.name, "t_final": float(r.t[-1]),
           "final_err": [abs(float(v)) for v in flat[-1]],
           "max_roll_deg": float(s["max_abs_phi_deg"]),
           "max_u": [float(s["max_abs_u_s"]), float(s["max_abs_u_d"])],
           "settle": {f"{tol:g}": [settling_time(r.t, flat[:, k], tol) for k in (0, 1)]
                      for tol in SETTLE_TOLS},
           "lost_at": r.lost_at, "final_roll_deg": abs(float(np.degrees(r.x[-1, 4])))}
    if window is not None:
        t1, t2 = window
        mid = 0.5 * (t1 + t2)
        out["window"] = [t1, t2]
        out["window_err"] = {name: [window_max(r.t, r.output_error[:, k], *span)
                                    for span in ((t1, t2), (t1, mid), (mid, t2))]
                             for k, name in enumerate(("yaw", "pitch"))}
    if opts is not None:
        out.update(_printed(r, opts, lines))
    return out


def _printed(r, opts, lines: bool) -> dict:
    """What ``python -m sim simulate`` prints for the run, and its exit status."""
    from sim.cli.simulate import command_check, run_warning

    limits = opts.thrust_limits or (opts.physical[4:6] if opts.physical is not None else None)
    check_line, violation = command_check(opts, limits) if limits is not None else (None, None)
    applied = run_warning(r, opts, limits)
    summary = summary_lines(r, opts)
    thrust = [ln for ln in summary if ln.startswith("rotor thrusts:")]
    return {"check_line": check_line, "limits": limits and list(limits),
            "thrust_line": thrust[0] if thrust else None,
            "max_thrust": max(float(r.summary[f"max_F{j}"]) for j in (1, 2)) if thrust else None,
            "applied_warning": applied, "loss": loss_line(r),
            "not_tracking": tracking_line(r, TRACK_TOL),
            "status": exit_status(r, TRACK_TOL, bool(violation or applied)),
            "summary": [re.sub(r", [0-9.]+ s wall$", ", ...", ln) for ln in summary]
            if lines else None}


def run_command(argv: list[str], window=None, lines: bool = False,
                shown: list[str] | None = None, source: str | None = None) -> dict:
    """Runs ``python -m sim simulate ARGV``; the page quotes it as ``shown`` (default ARGV),
    with the rig file named ``source`` in the summary (default as given)."""
    opts = cli_options(argv)
    if source is not None:
        opts = opts.replace(rig=dataclasses.replace(opts.rig, source=source))
    return {"command": command(shown or argv), **measure(run(opts), opts, window, lines)}
