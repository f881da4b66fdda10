"""docs/comparison.md from its results file alone (:func:`render`).

Every table and every figure quoted in the text is computed here from the
results of :func:`studies.comparison.measure.collect`; the page's measured blocks
carry markers, so that a test renders the page again and compares.
"""
from __future__ import annotations

from studies.comparison import noise, text
from studies.results import block
from studies.tables import err_cell, grid_table, num, table

SOURCE = "docs/comparison.results.json by python -m studies.comparison"
TRACK_COLS = ("max e_psib", "max e_thb", "RMS e_psib", "RMS e_thb", "settle psib (s)",
              "settle thb (s)", "max roll (deg)", "max abs u_s", "cos-phi clamp", "result")


def _track_row(r: dict) -> list[str]:
    guard = r.get("guard_cos_phi", [None])[0]
    res = "tracked" if r["tracked"][0] else (err_cell(r, 0) if r["lost_control"][0] else
                                             "not tracking")
    return [num(r["max_err_psib"][0]), num(r["max_err_thb"][0]), num(r["rms_err_psib"][0], ".2e"),
            num(r["rms_err_thb"][0], ".2e"), num(r["settle_psib"][0], ".3g"),
            num(r["settle_thb"][0], ".3g"), num(r["max_abs_phi_deg"][0], ".3g"),
            num(r["max_abs_u_s"][0], ".3g"), "n/a" if guard is None else f"{100 * guard:.1f} %", res]


def tracking(d: dict, name: str) -> str:
    s = d["sweeps"][name]
    return table(["design", *TRACK_COLS], [[lb, *_track_row(r)] for lb, r in s["designs"].items()])


def cost(d: dict) -> str:
    c = d.get("cost")
    if c is None:
        return "Not measured in this run (no instruction counts given)."
    rows = []
    for law, (lb, fn, n) in text.COST_LAWS.items():
        m4 = c["m4"][f"heli3dof_f32_{fn}"]
        rows.append([lb, str(n), f"{c['x86'][f'heli3dof_{fn}']:.0f}",
                     f"{c['x86'][f'heli3dof_f32_{fn}']:.0f}", f"{m4['instructions']:.0f}",
                     f"{m4['cycles']:.0f}", str(c["flash"][law])])
    return table(["law", "controller states", "x86 instr./call (double)", "x86 instr./call (float)",
                  "M4F instr./call", "M4F cycles (est.)", "M4F flash (B)"], rows)


def sweep_block(d: dict, name: str, axis: str) -> str:
    s = d["sweeps"][name]
    return (f"```sh\n{d['commands'][name]}\n```\n\n"
            + grid_table(s, axis, list(s["designs"])))


def render(d: dict, footer: list[str]) -> str:
    """The page. ``footer``: the lines that say what wrote it (command, date, machine)."""
    parts = [text.INTRO.format(rate=d["rate"]), block("designs", text.designs(d), SOURCE),
             "## Order and cost", "", block("cost", cost(d), SOURCE), "", text.COST_NOTE,
             "## Tracking from rest", "", text.TRACK_NOTE,
             "### The paper's step ({step}; window {w_step})".format(**text.durations(d)), "",
             block("tracking-step", tracking(d, "tracking_step"), SOURCE), "",
             "### The paper's sine ({sine}; window {w_sine})".format(**text.durations(d)), "",
             block("tracking-sine", tracking(d, "tracking_sine"), SOURCE), "",
             "## The equal-footing rule moved", "", block("rules", text.rules(d), SOURCE), "",
             "## Design or gains: the ablations", "", block("ablations", text.ablations(d), SOURCE), ""]
    for name, axis, title in text.SWEEPS:
        parts += [f"## {title.format(**text.durations(d))}", "",
                  block(name, sweep_block(d, name, axis), SOURCE), ""]
        if name == "mismatch":
            parts += [block("mismatch-offsets", text.offsets(d), SOURCE), ""]
    parts += ["## Measurement noise (Monte Carlo)", "", block("noise", noise.section(d), SOURCE), "",
              "## What the tables show", "", block("findings", text.findings(d), SOURCE), ""]
    return "\n".join(parts + footer)
