"""``python -m studies.rig_owner`` (``make rig-owner``): the measured blocks of docs/rig-owner.md.

Each row runs its printed command (:func:`sweep_of`: the simulator's own parser), so the
page's commands reproduce its table. The lab sine at 1 kHz as the firmware sees it (``python -m sim sweep`` options: RK4 plant,
zero-order hold, one sample of delay, the default encoders, the emitted estimators), with
and without a rotor lag of 1/6 s, and the set-point scenario from rest to (1.0, 0.3) rad
through ``reference_update`` with the lab's +-24 V. Saved in docs/rig-owner.results.json;
the page's ``<!-- results NAME -->`` blocks are rendered from it (:func:`render_blocks`).
``--size smoke`` runs 0.5 s of each; ``--render`` renders again without running.
"""
from __future__ import annotations

import math
import os
import re
import shlex
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Sequence

from studies.pages import fill_study, page_main, study_parser

NAME = "rig-owner"
PAGE = "docs/rig-owner.md"
LAG = 1.0 / 6.0
ROWS = (("full", "ideal", "none"), ("differentiator", "encoders", "differentiator"),
        ("observer", "encoders", "observer"))
KEYS = ("max_err_psib", "max_err_thb", "lost_control", "max_abs_phi_deg", "min_F1", "max_F1",
        "min_F2", "max_F2")
COMMAND = ("python -m sim sweep --scenario {scenario} --integrator rk4 --hold --delay 1 "
           "--sensors {sensors} --estimator {estimator}{extra} --grid motor_lag=0,{lag!r}")
#: Each estimator's bandwidths swept alike (Hz, every axis), through the encoders.
BANDWIDTHS = (("differentiator", (5.0, 10.0, 20.0, 50.0, 100.0, 200.0)),
              ("observer", (0.5, 1.0, 2.0, 5.0, 10.0)))


def sweep_of(command: str):
    """``(opts, table)`` of a printed ``python -m sim sweep ...`` command, by the simulator's
    own parser: what the command runs."""
    from sim.cli.main import parse
    from sim.sweeps.runner import design

    args, _, opts = parse(shlex.split(command)[3:])
    return opts, design(args.grid, args.vary, args.runs, args.seed)


def _job(command: str) -> dict:
    """One batch (no lag, lag) of a row, run as its printed command: the figures of merit."""
    from sim.sweeps.runner import run_sweep

    res = run_sweep(*sweep_of(command))
    return {k: [float(v) if math.isfinite(v) else None for v in res[k]] for k in KEYS}


def collect(size: str, on_done=None) -> dict:
    """Every batch, on two worker processes."""
    t_sine, t_sp = (40.0, 20.0) if size == "full" else (0.5, 0.5)
    commands = [COMMAND.format(scenario="sine", sensors=s, estimator=e, extra="", lag=LAG)
                + f" --t-final {t_sine:g}" for _, s, e in ROWS]
    commands.append(COMMAND.format(scenario="setpoint", sensors="encoders", estimator="observer",
                                   lag=LAG, extra=" --voltage-limits -24,24")
                    + f" --t-final {t_sp:g}")
    swept = [(e, f, COMMAND.format(
        scenario="sine", sensors="encoders", estimator=e, lag=LAG,
        extra=f" --estimator-settings f_psi={f:g},f_theta={f:g},f_phi={f:g} --backend c")
        + f" --t-final {t_sine:g}") for e, fs in BANDWIDTHS for f in fs]
    start = time.perf_counter()
    with ProcessPoolExecutor(2) as pool:
        out = list(pool.map(_job, commands + [c for _, _, c in swept]))
    if on_done is not None:
        on_done("the lab sine and the set-point run", time.perf_counter() - start)
    n = len(commands)
    return {"size": size, "t_sine": t_sine, "t_setpoint": t_sp, "lag": LAG,
            "sine": {name: r for (name, _, _), r in zip(ROWS, out)}, "setpoint": out[n - 1],
            "commands": commands,
            "bandwidths": [{"estimator": e, "f": f, "command": c, **r}
                           for (e, f, c), r in zip(swept, out[n:])]}


def _table(res: dict) -> str:
    lines = ["| law sees | yaw `psib` (rad) | pitch `thb` (rad) | yaw, rotor lag 1/6 s | "
             "pitch, rotor lag 1/6 s |", "|---|---|---|---|---|"]
    label = {"full": "full state (no encoders)", "differentiator": "differentiator 20 Hz "
             "(default)", "observer": "**observer 2 Hz (default)**"}
    for name, r in res["sine"].items():
        cells = [f"{r['max_err_psib'][i]:.2e}" + (" (lost)" if r["lost_control"][i] else "")
                 for i in (0, 1)]
        th = [f"{r['max_err_thb'][i]:.2e}" for i in (0, 1)]
        lines.append(f"| {label[name]} | {cells[0]} | {th[0]} | {cells[1]} | {th[1]} |")
    return "\n".join(lines)


def _goals(res: dict) -> str:
    obs = res["sine"]["observer"]
    ok = lambda v, lim: "met" if v <= lim else "**missed**"
    out = []
    for i, what in ((0, "without a rotor lag"), (1, "with the rotor lag of 1/6 s")):
        out.append(f"- {what}: yaw {obs['max_err_psib'][i]:.2e} rad against 7.7e-4 "
                   f"({ok(obs['max_err_psib'][i], 7.7e-4)}), pitch {obs['max_err_thb'][i]:.2e} "
                   f"rad against 1.5e-3 ({ok(obs['max_err_thb'][i], 1.5e-3)})")
    return "\n".join(out)


def _setpoint(res: dict) -> str:
    sp, lines = res["setpoint"], []
    for i, what in ((0, "no rotor lag"), (1, "rotor lag 1/6 s")):
        f = (min(sp["min_F1"][i], sp["min_F2"][i]), max(sp["max_F1"][i], sp["max_F2"][i]))
        inside = -2.8512 - 1e-9 <= f[0] and f[1] <= 2.8512 + 1e-9
        lines.append(f"| {what} | {'lost' if sp['lost_control'][i] else 'kept'} | "
                     f"{sp['max_abs_phi_deg'][i]:.3g} | {f[0]:.3g} .. {f[1]:.3g} "
                     f"({'inside' if inside else 'outside'} +-2.85) | {sp['max_err_psib'][i]:.2e} "
                     f"| {sp['max_err_thb'][i]:.2e} |")
    head = ["| run | control | max roll (deg) | rotor thrust (N) | yaw error, last quarter "
            "(rad) | pitch error, last quarter (rad) |", "|---|---|---|---|---|---|"]
    return "\n".join(head + lines)


def _ratio_at(rows: list, f_diff: float, f_obs: float) -> float:
    """The differentiator's yaw error at ``f_diff`` over the observer's at ``f_obs`` (the
    larger of the two runs each)."""
    at = {(r["estimator"], r["f"]): r["max_err_psib"] for r in rows}
    return max(at[("differentiator", f_diff)]) / max(at[("observer", f_obs)])


def _bandwidths(res: dict) -> str:
    """Each estimator's bandwidth sweep, and the best of each (lowest yaw without a lag)."""
    rows = res["bandwidths"]
    template = re.sub(r"f_psi=\S+,f_theta=\S+,f_phi=\S+", "f_psi=F,f_theta=F,f_phi=F",
                      rows[0]["command"]).replace(f"--estimator {rows[0]['estimator']}",
                                                  "--estimator EST")
    lines = ["```sh", template, "```", "",
             "| estimator | bandwidth (Hz) | yaw `psib` (rad) | pitch `thb` (rad) | yaw, rotor "
             "lag 1/6 s | pitch, rotor lag 1/6 s |", "|---|---|---|---|---|---|"]
    for r in rows:
        cells = ["lost" if r["lost_control"][i] or r[k][i] is None else f"{r[k][i]:.2e}"
                 for i in (0, 1) for k in ("max_err_psib", "max_err_thb")]
        lines.append(f"| {r['estimator']} | {r['f']:g} | " + " | ".join(cells) + " |")
    def worst(r: dict) -> float | None:
        """The larger yaw error of the two runs (without and with the lag), None if lost."""
        v = r["max_err_psib"]
        return None if any(r["lost_control"]) or None in v else max(v)

    best = {}
    for r in rows:
        e, w = r["estimator"], worst(r)
        if w is not None and (e not in best or w < worst(best[e])):
            best[e] = r
    lines += ["", "Tuned, each at the bandwidth whose larger yaw error of the two runs (without "
              "and with the lag) is the lowest: " + "; ".join(
                  f"the {e} at {b['f']:g} Hz, yaw {b['max_err_psib'][0]:.2e} and "
                  f"{b['max_err_psib'][1]:.2e} rad" for e, b in best.items()) + "."]
    if {"differentiator", "observer"} <= set(best):
        ratio = worst(best["differentiator"]) / worst(best["observer"])
        lines[-1] += (f" The tuned differentiator's yaw error is {ratio:.2g} times the tuned "
                      "observer's; at their defaults (20 and 2 Hz) the ratio is "
                      f"{_ratio_at(rows, 20.0, 2.0):.2g}.")
    return "\n".join(lines)


def _commands(res: dict) -> str:
    return "```sh\n" + "\n".join(res["commands"]) + "\n```"


def _footer(res: dict) -> str:
    from studies.footer import footer_lines

    return "\n".join(footer_lines(res["run"])).strip()


RENDER = {"rig-commands": _commands, "rig-table": _table, "rig-goals": _goals,
          "rig-bandwidths": _bandwidths, "rig-setpoint": _setpoint, "rig-footer": _footer}


def render_blocks(results: dict) -> dict[str, str]:
    """The page's blocks from the results alone."""
    return {name: fn(results) for name, fn in RENDER.items()}


def write(args, job):
    from studies.footer import run_record

    def measure() -> dict:
        load, start = os.getloadavg(), time.perf_counter()
        data = collect(args.size, job.done)
        command = "make rig-owner" if args.out == PAGE and args.size == "full" else \
            f"python -m studies.rig_owner --out {args.out} --size {args.size}"
        data["run"] = run_record(command, time.perf_counter() - start,
                                 [f"2 worker processes; load average at the start {load[0]:.2f}"])
        return data

    return fill_study(args.out, NAME, RENDER, measure, render_blocks, args.force, args.render,
                      args.allow_dirty)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.rig_owner [--out PAGE] [--size full|smoke] [--render] [--force]``."""
    parser = study_parser("python -m studies.rig_owner", __doc__, PAGE, unclamped=False)
    return page_main(parser, argv, NAME, 1, write)


if __name__ == "__main__":
    sys.exit(main())
