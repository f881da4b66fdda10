"""The speed goals of the emitted code, each against the leanest correct hand-written code
of the same run, and where each stands (the ``goals`` block of docs/bench-results.md).

Every goal is a ratio ``generated / reference`` with an upper limit. The reference is the
lean law with no check (studies/bench/lean_controller.c) for C, the hand-written NumPy
law (studies/reference) for Python. The row "the contract's checks alone" gives, for each
C goal, what the per-call checks of the contract cost when written by hand into the lean
law (studies/bench/lean_checked.c): a goal below it asks for checks cheaper than the
leanest hand-written ones.
"""
from __future__ import annotations

from studies.bench import report

#: (goal, limit, where in the results file: ("counts", generated, lean) instructions,
#: ("times", generated, lean, mode) wall time, ("m4", generated, lean) estimated cycles,
#: ("python", case index) wall time).
GOALS = (
    ("x86 instructions, double controller", 1.15, ("counts", "heli3dof_controller", "lean_controller")),
    ("x86 instructions, float controller", 1.15, ("counts", "heli3dof_f32_controller", "lean_f32_controller")),
    ("x86 time, double, throughput", 1.10, ("times", "heli3dof_controller", "lean_controller", "throughput")),
    ("x86 time, double, latency", 1.10, ("times", "heli3dof_controller", "lean_controller", "latency")),
    ("x86 time, float, throughput", 1.10, ("times", "heli3dof_f32_controller", "lean_f32_controller", "throughput")),
    ("x86 time, float, latency", 1.10, ("times", "heli3dof_f32_controller", "lean_f32_controller", "latency")),
    ("Cortex-M4F estimated cycles, float controller", 1.10, ("m4", "heli3dof_f32_controller", "lean_f32_controller")),
    ("Python, one call", 0.3, ("python", 0)),
    ("Python, batch of 10^6 rows", 0.3, ("python", 1)),
)

#: The hand-written lean law with every per-call check of the contract, per lean law.
CHECKED = {report.LEAN[g]: c for g, c in report.CHECKED.items()}


def _ratio(data: dict, where: tuple, gen: str | None = None) -> float | None:
    """``where``'s ratio in ``data`` (None where that part was skipped); ``gen`` replaces
    the generated function's name (the checked lean law in its place)."""
    kind, *key = where
    part = data.get({"counts": "counts", "times": "c_times", "m4": "m4", "python": "python"}[kind])
    if part is None or isinstance(part, dict) and "skipped" in part:
        return None
    if kind == "python":
        row = part[key[0]]
        return row["generated"] / row["reference"]
    a, b = gen or key[0], key[1]
    if kind == "counts":
        return part[a]["per_call"] / part[b]["per_call"]
    if kind == "m4":
        m = {r["name"]: r["cycles"] for r in part}
        return m[a] / m[b] if a in m and b in m else None
    t = [r["ratio"] for r in part if r["a"] == a and r["b"] == b and r["mode"] == key[2]]
    return t[0] if t else None


def goal_lines(data: dict) -> list[str]:
    """The goals table: limit, measured ratio, PASS/FAIL, and the checks' own cost."""
    lines = ["| goal | limit | measured | verdict | the contract's checks alone, hand-written |",
             "|---|---:|---:|---|---:|"]
    for name, limit, where in GOALS:
        r = _ratio(data, where)
        checked = _ratio(data, where, CHECKED[where[2]]) if where[0] != "python" else None
        shown = "-" if r is None else f"**{r:.3f}**"
        verdict = "(skipped)" if r is None else ("PASS" if r <= limit else "FAIL")
        lines.append(f"| {name} | {limit:g} | {shown} | {verdict} | "
                     f"{'-' if checked is None else f'{checked:.3f}'} |")
    return lines
