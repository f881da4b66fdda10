"""docs/bench-results.md, rendered from docs/bench-results.results.json alone.

The results file (written by ``python -m studies.bench``) holds plain JSON::

    {"settings": {"table_rows": 64, "seed": ..., "calls": 1024, "cflags": [...]},
     "max_ratio": 1.0,
     "agree": true,                       # generated and hand-written C agree
     "diffs": {function: max rel. diff},  # null: not finite
     "counts": {function: {"per_call", "libm_per_call", "once"}},   # callgrind
     "c_times": [{"a", "b", "mode", "ns_a", "ns_b", "ratio"}, ...],
     "m4": [{"name", "instructions", "cycles", "libm"}, ...] or {"skipped": why},
     "python": [{"case", "generated", "reference", "repeats"}, ...] or {"skipped": why},
     "sweep": {"runs", "target_s", "wall", "cpu", "single_horizon", "single", "share",
               "c_backends": {"threads", "target_s", "c": {"wall", "cpu"},
                              "c-float": {...}}, "load": [before, after]}
              or null,
     "run": {...}}    # studies.footer.run_record; its "extra" are the compiler lines

Every measured figure of the page is in a ``<!-- results NAME: ... -->`` block.
"""
from __future__ import annotations

from studies.bench import report
from studies.bench.goals import goal_lines
from studies.footer import footer_lines
from studies.results import block

SOURCE = "bench-results.results.json by python -m studies.bench (make bench)"


def verdict(data: dict) -> tuple[bool, str]:
    """(passed, the verdict line): the double controller's ratio against ``max_ratio``,
    the agreement of the C implementations, and the lean limits."""
    per = {n: c["per_call"] for n, c in data["counts"].items()}
    ratio = per["heli3dof_controller"] / per["ref_controller"]
    ok = ratio <= data["max_ratio"] and data["agree"]
    text = (f"{'PASS' if ok else 'FAIL'}: double controller generated/hand-written = "
            f"{ratio:.3f} (limit --max-ratio {data['max_ratio']:g})")
    if not data["agree"]:
        text += "; FAIL: generated and hand-written C outputs or status codes disagree"
    lean = [f"{g} / {n} = {per[g] / per[n]:.3f}" for g, n in report.LEAN.items()]
    checked = [f"{c} / {report.LEAN[g]} = {per[c] / per[report.LEAN[g]]:.3f}"
               for g, c in report.CHECKED.items()]
    return ok, (text + "; limit row (lean, no checks), instructions: " + ", ".join(lean)
                + "; the checks alone (lean with every check / lean): " + ", ".join(checked))


def settings_line(s: dict) -> str:
    return (f"{s['table_rows']}-row input table (seed {s['seed']}), {s['calls']} and "
            f"{2 * s['calls']} calls per function, per call = difference / {s['calls']}; "
            f"flags {' '.join(s['cflags'])}")


def sweep_lines(s: dict) -> list[str]:
    """The batched sweep: wall time against the target, batching speed-up, profile."""
    runs, wall, share = s["runs"], s["wall"], s["share"]
    verdict = ("PASS" if wall <= s["target_s"] else "FAIL") if runs == 1000 else "(no verdict)"
    return [
        "| sweep (40 s sine, 1 kHz RK4, continuous control) | wall time |", "|---|---:|",
        f"| {runs} runs together (one batch) | {wall:.1f} s |",
        f"| the same, CPU time of this process (what the load of other jobs does not inflate) "
        f"| {s['cpu']:.1f} s |",
        f"| one run alone, scaled from {s['single_horizon']:g} s of simulated time "
        f"| {s['single']:.2f} s |",
        f"| speed-up of batching ({runs} x alone / together) | {runs * s['single'] / wall:.0f}x |",
        *c_rows(s, wall),
        "", f"{verdict}: {runs} runs in {wall:.1f} s (target: 1000 runs in {s['target_s']:g} s "
        f"on 2 cores)", *c_verdict(s), "",
        f"Where the time goes ({runs} runs over 1 s under cProfile): generated kernels "
        f"controller {share['controller']:.0%}, plant {share['plant']:.0%}, flat_outputs "
        f"{share['flat_outputs']:.0%}; the generated wrappers' search for non-finite inputs "
        f"(only where a result or status bit asks) {share['validation']:.0%}; the rest (RK4 "
        f"arithmetic, metrics, argument handling) {share['rest']:.0%}."]


def c_rows(s: dict, wall: float) -> list[str]:
    """The sweep's rows of the C backends (``--backend c``, ``c-float``), as ratios against
    the NumPy backend's wall time of the same run (none in an older results file)."""
    c = s.get("c_backends")
    if c is None:
        return []
    return [f"| the same, --backend {b} ({c['threads']} threads): wall, CPU; NumPy wall / this "
            f"| {c[b]['wall']:.1f} s, {c[b]['cpu']:.1f} s CPU; {wall / c[b]['wall']:.1f}x |"
            for b in ("c", "c-float")]


def c_verdict(s: dict) -> list[str]:
    """The C backend's verdict line and the machine's load (none in an older file)."""
    c = s.get("c_backends")
    if c is None:
        return []
    ok = c["c"]["wall"] <= c["target_s"]
    verdict = ("PASS" if ok else "FAIL") if s["runs"] == 1000 else "(no verdict)"
    load = s.get("load", [float("nan")] * 2)
    return ["", f"{verdict}: --backend c {s['runs']} runs in {c['c']['wall']:.1f} s (target: "
                f"1000 runs in {c['target_s']:g} s); load average (1 min) {load[0]:.2f} before, "
                f"{load[1]:.2f} after the sweeps"]


def sections(data: dict) -> dict[str, list[str]]:
    """Block name -> its lines, in the page's order (also what the run prints)."""
    def part(key, table):
        return [f"(skipped: {data[key]['skipped']})"] if "skipped" in data[key] \
            else table(data[key])
    py = part("python", report.py_table)
    if data["sweep"] is not None:
        py += [""] + sweep_lines(data["sweep"])
    return {"settings": [f"Settings: {settings_line(data['settings'])}"],
            "goals": goal_lines(data),
            "c-counts": report.c_table(data["counts"], data["diffs"]) + ["", verdict(data)[1]],
            "c-times": report.ctime_table(data["c_times"]),
            "m4": part("m4", report.m4_table), "python": py,
            "run": footer_lines(data["run"])[1:]}


def document(data: dict) -> str:
    """The whole of docs/bench-results.md."""
    b = {name: block(name, "\n".join(lines), SOURCE) for name, lines in sections(data).items()}
    return "\n".join([
        "<!-- Written by `make bench` (python -m studies.bench): every measured figure is "
        "rendered from bench-results.results.json (studies/bench/page.py). Do not edit; see "
        "docs/benchmarks.md for the method. -->",
        "# Benchmark results", "", b["settings"], "",
        "## Goals: each a ratio against the leanest correct hand-written code of this run", "",
        b["goals"], "",
        "## C: instructions per call (callgrind, gcc -std=c99 -O2)", "", b["c-counts"], "",
        "## C: wall time per call, interleaved with the lean controller", "", b["c-times"], "",
        "## Cortex-M4F (QEMU mps2-an386, arm-none-eabi-gcc -O2): per call", "", b["m4"], "",
        "## Python: wall time, medians (noisy: shared 2-core machine)", "", b["python"], "",
        b["run"]]) + "\n"
