"""Markdown tables of the benchmark's measurements, from their plain-JSON form (the entries of
docs/bench-results.results.json; see :mod:`studies.bench.page`)."""
from __future__ import annotations

from collections.abc import Sequence

from studies.footer import first_line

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


def c_table(counts: dict[str, dict], diffs: dict[str, float]) -> list[str]:
    """Instructions per call, generated vs hand-written (same checks) and vs the lean limit.

    Args:
        counts: Function -> ``{"per_call", "libm_per_call", "once"}`` (callgrind.Count).
        diffs: Generated function -> max relative difference of its outputs.
    """
    def per(name: str) -> float:
        return counts[name]["per_call"]

    lines = ["| function | generated Ir/call | hand-written, same checks | ratio "
             "| lean, no checks | ratio gen/lean | of which libm (gen / hand) "
             "| max rel. diff of outputs |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, gen, ref in PAIRS:
        g, r = counts[gen], counts[ref]
        lean = LEAN.get(gen)
        lean_cols = (f"{per(lean):.1f} | **{per(gen) / per(lean):.3f}**" if lean in counts
                     else "- | -")
        lines.append(f"| {label} (`{gen}` vs `{ref}`) | {g['per_call']:.1f} | {r['per_call']:.1f} "
                     f"| **{g['per_call'] / r['per_call']:.3f}** | {lean_cols} "
                     f"| {g['libm_per_call']:.1f} / {r['libm_per_call']:.1f} "
                     f"| {_diff(diffs.get(gen))} |")
    for gen in LEAN:
        so = counts.get(f"{gen} (.so)")
        if so:
            lines.append(f"| the same, `{gen}` in a `-fPIC -shared` library | {so['per_call']:.1f} "
                         f"| | | | **{so['per_call'] / per(LEAN[gen]):.3f}** "
                         f"| {so['libm_per_call']:.1f} | (static build: {per(gen):.1f}) |")
    lines += ["", "| function | generated | lean, every contract check | lean, no checks "
              "| generated / checked | checked / lean | generated / lean |",
              "|---|---:|---:|---:|---:|---:|---:|"]
    for gen, chk in CHECKED.items():
        g, c, n = per(gen), per(chk), per(LEAN[gen])
        lines.append(f"| `{gen}` vs `{chk}` | {g:.1f} | {c:.1f} | {n:.1f} "
                     f"| **{g / c:.3f}** | **{c / n:.3f}** | **{g / n:.3f}** |")
    return lines


def ctime_table(timings: Sequence[dict]) -> list[str]:
    """Interleaved wall time per call, generated (and lean with every check) vs lean
    (each a ctime.CTiming as a dict)."""
    lines = ["| function | mode | ns/call | lean ns/call | ratio (median of rounds) |",
             "|---|---|---:|---:|---:|"]
    for t in timings:
        lines.append(f"| `{t['a']}` vs `{t['b']}` | {t['mode']} | {t['ns_a']:.2f} "
                     f"| {t['ns_b']:.2f} | **{t['ratio']:.3f}** |")
    return lines


def m4_table(counts: Sequence[dict]) -> list[str]:
    """Cortex-M4F per call: instructions (QEMU trace) and the cycle estimate, generated,
    lean with every check, lean (each an m4count.M4Count as a dict)."""
    gen, checked, lean = counts
    lines = ["| Cortex-M4F, float | instructions/call | of which libm | est. cycles/call "
             "| share of a 1 kHz loop at 168 MHz |", "|---|---:|---:|---:|---:|"]
    for c in counts:
        lines.append(f"| `{c['name']}` | {c['instructions']:.1f} | {c['libm']:.1f} "
                     f"| {c['cycles']:.1f} | {c['cycles'] / 168e3:.3%} |")
    for a, b in ((gen, lean), (checked, lean), (gen, checked)):
        lines.append(f"| ratio `{a['name']}` / `{b['name']}` "
                     f"| **{a['instructions'] / b['instructions']:.3f}** "
                     f"| | **{a['cycles'] / b['cycles']:.3f}** | |")
    return lines


def py_table(timings: Sequence[dict]) -> list[str]:
    """Median wall times, generated NumPy module vs hand-written NumPy (pytime.Timing as dicts)."""
    lines = ["| case | `generated.controller` | `ref_numpy.controller` | ratio gen/hand "
             "| repeats |", "|---|---:|---:|---:|---:|"]
    for t in timings:
        lines.append(f"| {t['case']} | {_fmt(t['generated'])} | {_fmt(t['reference'])} "
                     f"| **{t['generated'] / t['reference']:.2f}** | {t['repeats']} |")
    return lines


def _diff(v: float | None) -> str:
    """A relative difference (None: the driver's was not finite)."""
    return "non-finite" if v is None else f"{v:.2g}"


def _fmt(seconds: float) -> str:
    """Seconds in us, ms or s with one decimal."""
    if seconds < 1e-3:
        return f"{seconds * 1e6:.1f} us"
    return f"{seconds * 1e3:.1f} ms" if seconds < 1 else f"{seconds:.2f} s"
