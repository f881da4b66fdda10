"""`python -m studies.bench` (`make bench`): generated vs hand-written C and NumPy controller costs.

Exit status: 0 when the generated double controller costs at most --max-ratio
times the hand-written one in callgrind instructions per call; 1 when it costs
more, or when the two C implementations disagree (a FAIL line is printed and
docs/bench-results.md is still written); 2 when valgrind or gcc is missing or fails.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from heli3dof.cli import Parser
from heli3dof.outdir import OutputDir, OutputError
from studies.pages import add_force_option
from studies.bench import callgrind, cbuild, ctime, m4count, pytime, report

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "bench-results.md"
DOUBLE_TOL = 1e-9  # max relative difference of generated vs hand-written double outputs


def _args(argv: list[str] | None) -> argparse.Namespace:
    ap = Parser(prog="python -m studies.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--max-ratio", type=float, default=1.0,
                    help="fail if generated/hand-written Ir per call of the double controller "
                         "exceeds this (default 1.0)")
    ap.add_argument("--calls", type=int, default=1024,
                    help=f"calls of the shorter callgrind run, a multiple of "
                         f"{cbuild.TABLE_ROWS} (default 1024; the longer run makes twice as many)")
    ap.add_argument("--batch-rows", type=int, default=1_000_000, help="rows of the NumPy batch")
    ap.add_argument("--batch-repeats", type=int, default=3, help="timed batches (median)")
    ap.add_argument("--no-python", action="store_true", help="skip the NumPy wall-time part")
    ap.add_argument("--sweep-runs", type=int, default=1000,
                    help="runs of the batched sweep benchmark (0 skips it; default 1000)")
    ap.add_argument("--out", type=Path, default=RESULTS, help="results file (docs/bench-results.md)")
    add_force_option(ap)
    ns = ap.parse_args(argv)
    if ns.calls <= 0 or ns.calls % cbuild.TABLE_ROWS:
        ap.error(f"--calls must be a positive multiple of {cbuild.TABLE_ROWS}")
    ns.folder = OutputDir(ns.out.parent, ns.force, "bench", shared=True)
    try:
        ns.folder.prepare()
        ns.folder.claim([ns.out.name])
    except OutputError as exc:
        ap.error(str(exc))
    return ns


def _c_part(calls: int) -> tuple[dict[str, callgrind.Count], dict[str, float], bool,
                                 list[ctime.CTiming]]:
    """Builds the driver, checks agreement, counts every function of report.PAIRS and the
    lean ones, times the controllers against the lean ones."""
    with tempfile.TemporaryDirectory(prefix="heli3dof-bench-") as tmp:
        exe = cbuild.build_driver(Path(tmp))
        chk = subprocess.run([str(exe), "check"], capture_output=True, text=True, check=False)
        pairs = {(a, b): float(v) for a, b, v in (ln.split() for ln in chk.stdout.splitlines())}
        diffs = {a: v for (a, b), v in pairs.items() if not b.startswith("lean")}
        agree = chk.returncode == 0 and all(
            diffs[gen] <= DOUBLE_TOL for label, gen, _ in report.PAIRS if "double" in label)
        names = ([n for _, gen, ref in report.PAIRS for n in (gen, ref)] + list(report.LEAN.values())
                 + list(report.CHECKED.values()))
        counts = {n: callgrind.count(exe, n, calls, Path(tmp)) for n in names}
        shared = cbuild.build_driver(Path(tmp), shared=True)
        counts |= {f"{n} (.so)": callgrind.count(shared, n, calls, Path(tmp))
                   for n in report.LEAN}
        times = [ctime.run(exe, a, report.LEAN[gen], mode) for gen in report.LEAN
                 for a in (gen, report.CHECKED[gen]) for mode in ("throughput", "latency")]
    return counts, diffs, agree, times


def main(argv: list[str] | None = None) -> int:
    """Runs the benchmark; returns the exit status described in the module docstring."""
    from sim.cli.progress import Sections

    ns = _args(argv)
    job = Sections("bench", total=2 + (not ns.no_python) + (ns.sweep_runs > 0))
    try:
        callgrind.require_valgrind()
        with job.section("C: build, callgrind counts, timings"):
            counts, diffs, agree, times = _c_part(ns.calls)
    except (callgrind.ValgrindMissing, cbuild.BuildError, RuntimeError) as exc:
        print(f"bench: {exc}", file=sys.stderr)
        return 2
    c_lines = report.c_table(counts, diffs)
    print("\n".join(c_lines), flush=True)
    gen, ref = counts["heli3dof_controller"], counts["ref_controller"]
    ratio = gen.per_call / ref.per_call
    ok = ratio <= ns.max_ratio and agree
    verdict = (f"{'PASS' if ok else 'FAIL'}: double controller generated/hand-written = "
               f"{ratio:.3f} (limit --max-ratio {ns.max_ratio:g})")
    if not agree:
        verdict += "; FAIL: generated and hand-written C outputs or status codes disagree"
    lean = [f"{gen} / {lean_fn} = {counts[gen].per_call / counts[lean_fn].per_call:.3f}"
            for gen, lean_fn in report.LEAN.items()]
    verdict += "; limit row (lean, no checks), instructions: " + ", ".join(lean)
    checked = [f"{c} / {report.LEAN[g]} = {counts[c].per_call / counts[report.LEAN[g]].per_call:.3f}"
               for g, c in report.CHECKED.items()]
    verdict += "; the checks alone (lean with every check / lean): " + ", ".join(checked)
    print(verdict, flush=True)
    t_lines = report.ctime_table(times)
    print("\n".join(t_lines), flush=True)
    with job.section("Cortex-M4 counts"):
        try:
            with tempfile.TemporaryDirectory(prefix="heli3dof-m4-") as tmp:
                m4_lines = report.m4_table(m4count.build_and_count(Path(tmp)))
        except (m4count.M4Missing, RuntimeError) as exc:
            m4_lines = [f"(skipped: {exc})"]
    print("\n".join(m4_lines), flush=True)
    py_lines = ["(skipped: --no-python)"]
    if not ns.no_python:
        with job.section("NumPy wall time"):
            py_lines = report.py_table(pytime.run(batch_rows=ns.batch_rows,
                                                    batch_repeats=ns.batch_repeats))
        print("\n".join(py_lines))
    if ns.sweep_runs > 0:
        from studies.bench import sweep

        with job.section(f"batched sweep of {ns.sweep_runs} runs"):
            sweep_lines = sweep.run(ns.sweep_runs)
        print("\n".join(sweep_lines))
        py_lines = py_lines + [""] + sweep_lines
    settings = (f"settings: {cbuild.TABLE_ROWS}-row input table (seed {cbuild.SEED}), "
                f"{ns.calls} and {2 * ns.calls} calls per function, per call = difference / "
                f"{ns.calls}; flags {' '.join(cbuild.CFLAGS)}")
    ns.folder.write_files({ns.out.name: report.document(c_lines, t_lines, m4_lines, py_lines,
                                                         verdict, settings)})
    ns.folder.finish()
    print(f"wrote {ns.out}")
    job.close()
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
