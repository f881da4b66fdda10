"""Nominal and worst-case estimated cycles per call of the float functions a firmware calls each
tick, on the Cortex-M4F under QEMU (studies/bench/m4count.py's method and cycle model).

Usage: python -m studies.bench.m4worst [--out FILE.json] [--rows N] [--t-final S]

Builds studies/bench/m4cases_driver.c with the generated float sources (arm-none-eabi-gcc
-O2, ISO C), runs the cases of studies/bench/m4cases.py one call each between two marks,
and counts each call. With ``--out firmware/worst-case.results.json`` it also renders
firmware/README.md's ``worst-case`` and ``roll-sweep`` blocks (studies/bench/m4page.py).
Exit status 0, 1 when a nominal call returned a non-zero status or a class its status
does not match (the cases are then not what their labels say) or a build or run failed,
2 on bad usage, 3 without the ARM toolchain or QEMU.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

from studies.bench import cbuild, m4cases, m4count

DRIVER = Path(__file__).with_name("m4cases_driver.c")
WIDTH = 11
RESULTS = cbuild.REPO / "firmware" / "worst-case.results.json"


def write_table(cases: list[m4cases.Case], path: Path) -> None:
    """m4cases_table.h: the function id and the float arguments of every case."""
    def num(v: float) -> str:
        return "NAN" if np.isnan(v) else f"{np.float32(v).item():.9e}f"
    ids = [f"#define M4_FN_{fn} {i}\n" for i, fn in enumerate(m4cases.FUNCTIONS)]
    rows = []
    for c in cases:
        args = ["{" + ", ".join(num(v) for v in a) + "}" for a in c.args]
        rows.append("{" + ", ".join(args) + "}")
    path.write_text(
        "/* Written by studies/bench/m4worst.py; do not edit. */\n#include <math.h>\n"
        + "".join(ids) + f"#define M4_NCASES {len(cases)}\n#define M4_WIDTH {WIDTH}\n"
        + "static const int M4_FN[M4_NCASES] = {"
        + ", ".join(f"M4_FN_{c.function}" for c in cases) + "};\n"
        + "static const float M4_ARGS[M4_NCASES][5][M4_WIDTH] = {\n" + ",\n".join(rows) + "};\n")


def _own(sym: str) -> bool:
    """The generated code (the function, its general path, its static helpers), not libm."""
    return sym.startswith("heli3dof_") or sym.endswith("_")


def measure(cases: list[m4cases.Case], out_dir: Path, timeout: float = 300.0) -> list[dict]:
    """One record per case: function, class, instructions, cycles, libm instructions and
    their cycles, status.

    Raises:
        m4count.M4Missing: Without the ARM toolchain or QEMU.
        RuntimeError: A build or the run failed.
    """
    write_table(cases, out_dir / "m4cases_table.h")
    sources = [DRIVER] + [cbuild.GEN_C / f"heli3dof_f32_{fn}.c" for fn in m4cases.FUNCTIONS]
    elf = m4count.build_elf(out_dir, sources, [out_dir, cbuild.GEN_C])
    log = out_dir / "trace.log"
    printed = m4count.trace(elf, log, timeout)
    line = next((ln for ln in printed.splitlines() if ln.startswith("STATUS")), None)
    if line is None:
        raise RuntimeError(f"the case driver printed no STATUS line: {printed[-500:]!r}")
    status = [int(v, 16) for v in line.split()[1:]]
    calls = m4count.intervals(log, m4count.disassembly(elf, "arm-none-eabi-objdump"),
                              "bench_mark", {"bench_mark", "m4_call", "pil_run"}, _own)[0::2]
    if len(calls) != len(cases) or len(status) != len(cases):
        raise RuntimeError(f"{len(cases)} cases, {len(calls)} counted calls, {len(status)} statuses")
    return [{"function": c.function, "class": c.label, "instructions": n.instructions,
             "cycles": n.cycles, "libm": n.libm, "libm_cycles": n.libm_cycles, "status": s}
            for c, n, s in zip(cases, calls, status)]


def mislabelled(records: list[dict]) -> list[str]:
    """Cases whose status contradicts their class: a nominal call not OK, a guard that did
    not fire, a non-finite input not reported as such."""
    bad = []
    for r in records:
        st, cls = r["status"], r["class"]
        wrong = ((cls == "nominal" and st != 0) or (cls == "non-finite" and st != 1)
                 or (cls.startswith("guard") and st in (0, 1)))
        if wrong:
            bad.append(f"{r['function']} {cls}: status {st}")
    return bad


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="Worst-case cycles per call on the Cortex-M4F.")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--rows", type=int, default=16)
    ap.add_argument("--t-final", type=float, default=40.0)
    args = ap.parse_args(argv)
    if args.rows < 1 or not args.t_final > 2.5:
        print("m4worst: --rows must be at least 1 and --t-final above 2.5 s", file=sys.stderr)
        return 2
    try:
        with tempfile.TemporaryDirectory() as tmp:
            records = measure(m4cases.cases(args.rows, args.t_final), Path(tmp))
    except m4count.M4Missing as exc:
        print(f"m4worst: {exc}", file=sys.stderr)
        return 3
    except RuntimeError as exc:
        print(f"m4worst: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 1
    from studies.bench import m4page

    res = {"command": "python -m studies.bench.m4worst --out firmware/worst-case.results.json",
           "rows": args.rows, "t_final": args.t_final, "cases": records}
    print(m4page.worst_table(res))
    if args.out:
        from studies.results import save

        save(args.out, res)
        if args.out.resolve() == RESULTS.resolve():
            m4page.write_readme(res)
    bad = mislabelled(records)
    for msg in bad:
        print(f"m4worst: {msg}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
