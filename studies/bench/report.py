"""Markdown tables of the benchmark results (docs/bench-results.md and stdout)."""
from __future__ import annotations

from collections.abc import Sequence

from studies.footer import first_line, footer
from studies.bench.callgrind import Count
from studies.bench.ctime import CTiming
from studies.bench.m4count import M4Count
from studies.bench.pytime import Timing

# (row label, generated function, hand-written function)
PAIRS = (
    ("controller, double", "heli3dof_controller", "ref_controller"),
    ("controller, float", "heli3dof_f32_controller", "ref_f32_controller"),
    ("plant, double", "heli3dof_plant", "ref_plant"),
    ("plant, float", "heli3dof_f32_plant", "ref_f32_plant"),
)
# The limit: the law written by hand with no check at all (studies/bench/lean_controller.c).
LEAN = {"heli3dof_controller": "lean_controller",
        "heli3dof_f32_controller": "lean_f32_controller"}
# The limit with every contract check, hand-written (studies/bench/lean_checked.c).
CHECKED = {"heli3dof_controller": "lean_checked_controller",
           "heli3dof_f32_controller": "lean_checked_f32_controller"}


def environment() -> list[str]:
    """One line each: compiler, C library, valgrind (the footer adds date, machine, source)."""
    return [f"compiler: {first_line(['gcc', '--version'])}",
            f"C library: {first_line(['ldd', '--version'])}",
            f"valgrind: {first_line(['valgrind', '--version'])}"]


def c_table(counts: dict[str, Count], diffs: dict[str, float]) -> list[str]:
    """Instructions per call, generated vs hand-written (same checks) and vs the lean limit."""
    lines = ["| function | generated Ir/call | hand-written, same checks | ratio "
             "| lean, no checks | ratio gen/lean | of which libm (gen / hand) "
             "| max rel. diff of outputs |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, gen, ref in PAIRS:
        g, r = counts[gen], counts[ref]
        lean = counts.get(LEAN.get(gen, ""))
        lean_cols = (f"{lean.per_call:.1f} | **{g.per_call / lean.per_call:.3f}**" if lean
                     else "- | -")
        lines.append(f"| {label} (`{gen}` vs `{ref}`) | {g.per_call:.1f} | {r.per_call:.1f} "
                     f"| **{g.per_call / r.per_call:.3f}** | {lean_cols} | {g.libm_per_call:.1f}"
                     f" / {r.libm_per_call:.1f} | {diffs.get(gen, float('nan')):.2g} |")
    for gen in LEAN:
        so, static = counts.get(f"{gen} (.so)"), counts[gen]
        if so:
            lines.append(f"| the same, `{gen}` in a `-fPIC -shared` library | {so.per_call:.1f} "
                         f"| | | | **{so.per_call / counts[LEAN[gen]].per_call:.3f}** "
                         f"| {so.libm_per_call:.1f} | (static build: {static.per_call:.1f}) |")
    lines += ["", "| function | generated | lean, every contract check | lean, no checks "
              "| generated / checked | checked / lean | generated / lean |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    for gen, chk in CHECKED.items():
        g, c, n = counts[gen], counts[chk], counts[LEAN[gen]]
        lines.append(f"| `{gen}` vs `{chk}` | {g.per_call:.1f} | {c.per_call:.1f} | {n.per_call:.1f} "
                     f"| **{g.per_call / c.per_call:.3f}** | **{c.per_call / n.per_call:.3f}** "
                     f"| **{g.per_call / n.per_call:.3f}** |")
    return lines


def ctime_table(timings: Sequence[CTiming]) -> list[str]:
    """Interleaved wall time per call, generated (and lean with every check) vs lean."""
    lines = ["| function | mode | ns/call | lean ns/call | ratio (median of rounds) |",
             "|---|---|---:|---:|---:|"]
    for t in timings:
        lines.append(f"| `{t.a}` vs `{t.b}` | {t.mode} | {t.ns_a:.2f} | {t.ns_b:.2f} "
                     f"| **{t.ratio:.3f}** |")
    return lines


def m4_table(counts: Sequence[M4Count]) -> list[str]:
    """Cortex-M4F per call: instructions (QEMU trace) and the cycle estimate, generated,
    lean with every check, lean."""
    gen, checked, lean = counts
    lines = ["| Cortex-M4F, float | instructions/call | of which libm | est. cycles/call "
             "| share of a 1 kHz loop at 168 MHz |", "|---|---:|---:|---:|---:|"]
    for c in counts:
        lines.append(f"| `{c.name}` | {c.instructions:.1f} | {c.libm:.1f} | {c.cycles:.1f} "
                     f"| {c.cycles / 168e3:.3%} |")
    for a, b in ((gen, lean), (checked, lean), (gen, checked)):
        lines.append(f"| ratio `{a.name}` / `{b.name}` | **{a.instructions / b.instructions:.3f}** "
                     f"| | **{a.cycles / b.cycles:.3f}** | |")
    return lines


def py_table(timings: Sequence[Timing]) -> list[str]:
    """Median wall times, generated NumPy module vs hand-written NumPy."""
    lines = ["| case | `generated.controller` | `ref_numpy.controller` | ratio gen/hand "
             "| repeats |", "|---|---:|---:|---:|---:|"]
    for t in timings:
        lines.append(f"| {t.case} | {_fmt(t.generated)} | {_fmt(t.reference)} "
                     f"| **{t.ratio:.2f}** | {t.repeats} |")
    return lines


def _fmt(seconds: float) -> str:
    """Seconds in us, ms or s with one decimal."""
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} us"
    return f"{seconds * 1e3:.1f} ms" if seconds < 1 else f"{seconds:.2f} s"


def document(c_lines: list[str], t_lines: list[str], m4_lines: list[str], py_lines: list[str],
             verdict: str, settings: str) -> str:
    """The whole of docs/bench-results.md."""
    head = ["<!-- Generated by `make bench` (python -m studies.bench, studies/bench/report.py); overwritten "
            "on every run. Do not edit; see docs/benchmarks.md for the method. -->",
            "# Benchmark results", "", f"Settings: {settings}", "",
            "## C: instructions per call (callgrind, gcc -std=c99 -O2)", ""]
    foot = footer("make bench", extra=environment())
    t_head = ["", "## C: wall time per call, interleaved with the lean controller", ""]
    m4_head = ["", "## Cortex-M4F (QEMU mps2-an386, arm-none-eabi-gcc -O2): per call", ""]
    py_head = ["", "## Python: wall time, medians (noisy: shared 2-core machine)", ""]
    return "\n".join([*head, *c_lines, "", verdict, *t_head, *t_lines, *m4_head, *m4_lines,
                      *py_head, *py_lines, *foot]) + "\n"
