"""Markdown tables and cells of a study's results (:mod:`studies.plan`'s layout).

A sweep's results are ``{"grid": {NAME: [...]}, "designs": {label: {metric: [...]}}}``;
a cell shows a run's largest flat-output errors over the window, or why it was lost.
"""
from __future__ import annotations

import math

from sim.run.metrics import LOST_REASONS


def window(t: float) -> str:
    """The window of a run of t seconds, its last quarter, in words."""
    return f"{0.75 * t:g}-{t:g} s"


def num(v, fmt: str = ".1e") -> str:
    """A number, or "n/a" for a missing one."""
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, fmt)


def lost_text(r: dict, i: int) -> str | None:
    """"lost at T s (why)" for a lost run, else None."""
    if not r["lost_control"][i]:
        return None
    why = LOST_REASONS.get(int(r["lost_why"][i]), "lost")
    short = {"|phi| reached 90 deg": "roll", "|theta| reached 90 deg": "pitch",
             "the state became non-finite": "blew up",
             "the controller became singular": "singular"}.get(why, why)
    return f"lost at {num(r['t_lost'][i], '.3g')} s ({short})"


def err_cell(r: dict, i: int) -> str:
    """``max|e_psib| / max|e_thb|`` over the window, marked when not tracked, or the loss."""
    lost = lost_text(r, i)
    if lost:
        return lost
    cell = f"{num(r['max_err_psib'][i])} / {num(r['max_err_thb'][i])}"
    return cell if r["tracked"][i] else cell + " (not tracking)"


def table(head: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows])


def grid_table(sweep: dict, name: str, labels, cell=err_cell, fmt: str = "g") -> str:
    """One row per grid value of ``name``, one column per design."""
    labels = [lb for lb in labels if lb in sweep["designs"]]
    values = sweep["grid"][name]
    rows = [[format(v, fmt)] + [cell(sweep["designs"][lb], i) for lb in labels]
            for i, v in enumerate(values)]
    return table([name] + labels, rows)


def limit(sweep: dict, name: str, label: str, walk: str, ok: str = "tracked") -> float:
    """How far the design goes: from the easiest grid value (the highest for ``walk="down"``,
    the lowest for ``"up"``) towards the hardest, the last value before the first run that
    fails ``ok`` ("tracked", or "kept" for keeping control); NaN if the easiest fails."""
    r, vals = sweep["designs"][label], sweep["grid"][name]
    order = sorted(range(len(vals)), key=lambda i: vals[i], reverse=walk == "down")
    last = math.nan
    for i in order:
        good = r["tracked"][i] if ok == "tracked" else not r["lost_control"][i]
        if not good:
            break
        last = vals[i]
    return last
