"""firmware/README.md's cost tables, rendered from firmware/rig-bench.results.json
(firmware/rig_bench.py writes both)."""
from __future__ import annotations

import sys
from pathlib import Path

README = Path(__file__).resolve().parent / "README.md"
BLOCKS = ("rig-bench", "rig-bench-functions")


def tables(res: dict) -> dict[str, str]:
    """``{block: table}``: the tick per build, and the cycles and frame per function."""
    builds = res["builds"]
    head = "| figure | " + " | ".join(f"`{o}`" for o in builds) + " |"
    rule = "|---|" + "---:|" * len(builds)
    pct = lambda r: f"{100 * r['share_ws']:.2f} %"  # noqa: E731
    figures = [
        ("estimated cycles a tick, mean / max", lambda r: f"{r['cycles_mean']:.0f} / {r['cycles_max']}"),
        ("instructions a tick", lambda r: f"{r['instructions_mean']:.0f}"),
        (f"largest tick with {res['wait_states']} flash wait states a taken branch", lambda r: f"{r['cycles_ws_max']}"),
        ("share of a 1 ms tick at 168 MHz, with wait states", pct),
        ("flash: `rig_loop.o`, `rig_encoder.o` and the 8 float functions (text + data, no libm)",
         lambda r: f"{r['flash_bytes']} B"),
        ("stack of a tick, below the interrupt (plus the 104 B FPU exception frame)",
         lambda r: f"{r['stack_bytes']} B"),
    ]
    tick = [head, rule] + [f"| {name} | " + " | ".join(f(r) for r in builds.values()) + " |"
                           for name, f in figures]
    names = sorted({k for r in builds.values() for k in r["functions"]})
    fhead = ("| function | " + " | ".join(f"cycles `{o}`" for o in builds) + " | "
             + " | ".join(f"frame `{o}`" for o in builds) + " |")
    frule = "|---|" + "---:|" * (2 * len(builds))

    def cell(r, k, key, unit=""):
        v = r["functions"].get(k, {}).get(key)
        return "-" if v is None else f"{v:.0f}{unit}"
    func = [fhead, frule] + [
        f"| {k} | " + " | ".join(cell(r, k, "cycles") for r in builds.values()) + " | "
        + " | ".join(cell(r, k, "frame_bytes", " B") for r in builds.values()) + " |"
        for k in names]
    return {BLOCKS[0]: "\n".join(tick), BLOCKS[1]: "\n".join(func)}


def write_readme(res: dict, readme: Path = README) -> None:
    """Fill the README's cost blocks from ``res``."""
    sys.path.insert(0, str(readme.resolve().parents[1]))
    from studies.results import fill

    readme.write_text(fill(readme.read_text(), tables(res)))
