"""The measured blocks of docs/quanser_rig.md, rendered from its results file alone.

``docs/quanser_rig.results.json`` (written by :mod:`studies.rig_docs`) holds::

    {"t_final": 40.0,
     "laws": [{"name": "paper", "measured": true,          # the table's column order
               "instructions": 97}, ...],   # the emitted controller's, after CSE (or null)
     "rows": [{"command": "sine", "nu": 0.0, "c_theta": 0.0, "c_psi": 0.0,
               "yaw": [...], "pitch": [...], "roll": [...]}, ...],   # deg, one per law
     "notes": ["the quanser_full law (no folder given)", ...],       # laws not measured
     "mechanics": "## quanser_full from the rig's Lagrangian ...",
     "run": {...}}                                   # studies.footer.run_record

A value of a measured law is ``null`` when its run did not stay finite; every value of a
law that was not measured is ``null`` too and shows as ``n/a``.
"""
from __future__ import annotations

from studies.footer import footer_lines

SOURCE = "quanser_rig.results.json by python -m studies.rig_docs (make rig-docs)"
TABLE, MECHANICS = "rig-table", "mechanics"
RENDERED = (TABLE, MECHANICS)


def _cell(values: list, measured: list[bool], fmt: str) -> str:
    """One cell: the laws' values joined by " / " (n/a: not measured)."""
    return " / ".join("n/a" if not m else "non-finite" if v is None else format(v, fmt)
                      for v, m in zip(values, measured))


def render_table(data: dict) -> str:
    """The rig table, the notes on laws not measured, and the run's footer."""
    names = " / ".join(law["name"] for law in data["laws"])
    measured = [law["measured"] for law in data["laws"]]
    lines = [f"| command | nu | c_theta, c_psi | yaw error, {names} | pitch error, {names} "
             f"| peak roll, {names} |",
             "|---|---:|---:|---:|---:|---:|"]
    for r in data["rows"]:
        lines.append(f"| {r['command']} | {r['nu']:g} | {r['c_theta']:g}, {r['c_psi']:g} "
                     f"| {_cell(r['yaw'], measured, '.2g')} deg "
                     f"| {_cell(r['pitch'], measured, '.2g')} deg "
                     f"| {_cell(r['roll'], measured, '.1f')} deg |")
    sizes = [f"{law['name']} {law['instructions']}" for law in data["laws"]
             if law.get("instructions") is not None]
    if sizes:
        lines += ["", "The emitted controllers, CasADi instructions after CSE: "
                  + ", ".join(sizes) + "."]
    if data["notes"]:
        lines += [""] + [f"Not measured: {n}." for n in data["notes"]]
    return "\n".join(lines + footer_lines(data["run"])).rstrip()


def render_blocks(data: dict) -> dict[str, str]:
    """Name -> body of each measured block of docs/quanser_rig.md."""
    return {TABLE: render_table(data), MECHANICS: data["mechanics"].rstrip()}
