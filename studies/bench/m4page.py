"""The worst-case tables of firmware/README.md, rendered from firmware/worst-case.results.json
(written by studies/bench/m4worst.py)."""
from __future__ import annotations

from pathlib import Path

from studies.bench import m4cases

README = Path(__file__).resolve().parents[2] / "firmware" / "README.md"
MHZ = 168.0


def summary(res: dict, function: str) -> dict:
    """Nominal mean and max, the largest of each other class, and the worst call with its class."""
    rows = [r for r in res["cases"] if r["function"] == function
            and not r["class"].startswith("sweep")]
    nominal = [r["cycles"] for r in rows if r["class"] == "nominal"]

    def largest(pred) -> int | None:
        hit = [r["cycles"] for r in rows if pred(r["class"])]
        return max(hit) if hit else None
    worst = max(rows, key=lambda r: r["cycles"])
    return {"mean": sum(nominal) / len(nominal), "max": max(nominal),
            "guard": largest(lambda c: c.startswith("guard")),
            "nonfinite": largest(lambda c: c == "non-finite"),
            "absurd": largest(lambda c: c.startswith("phi=")),
            "worst": worst["cycles"], "worst_class": worst["class"]}


def _cell(v: int | None) -> str:
    return "-" if v is None else str(v)


def worst_table(res: dict) -> str:
    """Per function: nominal mean / max, the largest call of each class, the worst and its class."""
    head = ["| function | nominal mean / max | guard fires (largest) | non-finite input "
            "| absurd roll (largest) | worst case (class) | worst at 168 MHz |",
            "|---|---:|---:|---:|---:|---|---:|"]
    body = []
    for fn in m4cases.FUNCTIONS:
        if not any(r["function"] == fn for r in res["cases"]):
            continue
        s = summary(res, fn)
        body.append(f"| `heli3dof_f32_{fn}` | {s['mean']:.0f} / {s['max']} | {_cell(s['guard'])} "
                    f"| {_cell(s['nonfinite'])} | {_cell(s['absurd'])} "
                    f"| {s['worst']} ({s['worst_class']}) | {s['worst'] / MHZ:.1f} us |")
    return "\n".join(head + body)


def sweep_table(res: dict) -> str:
    """The controller's cycles against the roll angle (the rest of nominal row 0)."""
    rows = [r for r in res["cases"] if r["class"].startswith("sweep")]
    head = ["| phi (rad) | estimated cycles | of which sinf/cosf | status |",
            "|---:|---:|---:|---:|"]
    return "\n".join(head + [f"| {r['class'].split('=', 1)[1]} | {r['cycles']} "
                             f"| {r['libm_cycles']} | {r['status']} |" for r in rows])


def controller_lines(res: dict) -> str:
    """What the tables say of the controller, as ratios: a guarded call, its own part
    (without ``sinf``/``cosf``) and a NaN against the nominal mean; the library's pair
    beyond its cheap reduction against below pi/4 and up to 200 rad; the worst call."""
    rows = [r for r in res["cases"] if r["function"] == "controller"]
    s = summary(res, "controller")
    mean = s["mean"]
    nominal = [r for r in rows if r["class"] == "nominal"]
    own = sum(r["cycles"] - r["libm_cycles"] for r in nominal) / len(nominal)
    guards = [r for r in rows if r["class"].startswith("guard")]
    at_nominal_roll = [r["cycles"] for r in guards if r["class"] != "guard cos phi"]
    nan = max(r["cycles"] for r in rows if r["class"] == "non-finite")
    sweep = {float(r["class"].split("=", 1)[1]): r["libm_cycles"] for r in rows
             if r["class"].startswith("sweep")}
    far = [c for phi, c in sweep.items() if abs(phi) > 201]
    near = [c for phi, c in sweep.items() if 3 <= abs(phi) <= 200]
    small = [c for phi, c in sweep.items() if abs(phi) < 0.8]
    return "\n".join([
        f"- a fired guard: up to {max(r['cycles'] for r in guards) / mean:.1f} times the "
        f"nominal mean call; the guards at a nominal roll (thrust, `eps1`) up to "
        f"{max(at_nominal_roll) / mean:.1f} times; the law's own part of a guarded call "
        f"(without `sinf`/`cosf`) up to "
        f"{max(r['cycles'] - r['libm_cycles'] for r in guards) / own:.1f} times its nominal part;",
        f"- a NaN input: {nan / mean:.1f} times the nominal mean call;",
        f"- the `sinf`/`cosf` pair beyond 201 rad: {min(far)} to {max(far)} cycles, "
        f"{min(far) / max(small):.0f} to {max(far) / min(small):.0f} times its cost below "
        f"pi/4 and {min(far) / max(near):.0f} to {max(far) / min(near):.0f} times its cost "
        f"from 3 to 200 rad;",
        f"- the largest call: {s['worst']} cycles ({s['worst_class']}), "
        f"{s['worst'] / MHZ:.1f} us at 168 MHz, {s['worst'] / (MHZ * 10):.1f} % of a 1 ms tick."])


def write_readme(res: dict, readme: Path = README) -> None:
    """Fill the README's ``worst-case``, ``controller-worst`` and ``roll-sweep`` blocks
    from ``res``."""
    from studies.results import fill

    readme.write_text(fill(readme.read_text(), {"worst-case": worst_table(res),
                                                "controller-worst": controller_lines(res),
                                                "roll-sweep": sweep_table(res)}))
