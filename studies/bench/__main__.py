"""`python -m studies.bench` (`make bench`): generated vs hand-written C and NumPy controller costs.

Saves every measurement (plain JSON) in docs/bench-results.results.json and renders
docs/bench-results.md from that file alone (:mod:`studies.bench.page`); ``--render``
renders the page again from the file without measuring.

Exit status: 0 when the generated double controller costs at most --max-ratio
times the hand-written one in callgrind instructions per call; 1 when it costs
more, or when the two C implementations disagree (a FAIL line is printed and
the page is still written); 2 when valgrind or gcc is missing or fails, or for a
refused output folder or (``--render``) a missing or foreign results file.
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import subprocess
import time
import sys
import tempfile
from pathlib import Path

from heli3dof.cli import Parser
from heli3dof.outdir import OutputDir, OutputError
from studies.bench import callgrind, cbuild, ctime, m4count, page, pytime, report
from studies.footer import check_source, run_record
from studies.pages import add_force_option
from studies.results import dumps, load, results_path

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
    ap.add_argument("--out", type=Path, default=RESULTS,
                    help="the page (docs/bench-results.md); its results file goes beside it")
    ap.add_argument("--render", action="store_true",
                    help="render the page again from its results file, without measuring")
    add_force_option(ap)
    ns = ap.parse_args(argv)
    ns.argv = list(sys.argv[1:] if argv is None else argv)
    if ns.calls <= 0 or ns.calls % cbuild.TABLE_ROWS:
        ap.error(f"--calls must be a positive multiple of {cbuild.TABLE_ROWS}")
    ns.folder = OutputDir(ns.out.parent, ns.force, "bench", shared=True)
    try:
        if not ns.render:
            check_source(ns.out, ns.allow_dirty)
        ns.folder.prepare()
        ns.folder.claim([ns.out.name, results_path(ns.out).name])
    except OutputError as exc:
        ap.error(str(exc))
    return ns


def _c_part(calls: int) -> dict:
    """Builds the driver, checks agreement, counts every function of report.PAIRS and the
    lean ones, times the controllers against the lean ones (the results' C entries)."""
    with tempfile.TemporaryDirectory(prefix="heli3dof-bench-") as tmp:
        exe = cbuild.build_driver(Path(tmp))
        chk = subprocess.run([str(exe), "check"], capture_output=True, text=True, check=False)
        pairs = {(a, b): float(v) for a, b, v in (ln.split() for ln in chk.stdout.splitlines())}
        diffs = {a: v if math.isfinite(v) else None for (a, b), v in pairs.items()
                 if not b.startswith("lean")}
        agree = chk.returncode == 0 and all(
            diffs[gen] is not None and diffs[gen] <= DOUBLE_TOL
            for label, gen, _ in report.PAIRS if "double" in label)
        names = ([n for _, gen, ref in report.PAIRS for n in (gen, ref)] + list(report.LEAN.values())
                 + list(report.CHECKED.values()))
        counts = {n: callgrind.count(exe, n, calls, Path(tmp)) for n in names}
        shared = cbuild.build_driver(Path(tmp), shared=True)
        counts |= {f"{n} (.so)": callgrind.count(shared, n, calls, Path(tmp))
                   for n in report.LEAN}
        times = [ctime.run(exe, a, report.LEAN[gen], mode) for gen in report.LEAN
                 for a in (gen, report.CHECKED[gen]) for mode in ("throughput", "latency")]
    return {"agree": agree, "diffs": diffs,
            "counts": {n: dataclasses.asdict(c) for n, c in counts.items()},
            "c_times": [dataclasses.asdict(t) for t in times]}


def _measure(ns: argparse.Namespace, job) -> dict:
    """Every measurement, printing each part's table as it comes.

    Raises:
        callgrind.ValgrindMissing, cbuild.BuildError, RuntimeError: the C part failed.
    """
    data = {"settings": {"table_rows": cbuild.TABLE_ROWS, "seed": cbuild.SEED,
                         "calls": ns.calls, "cflags": list(cbuild.CFLAGS)},
            "max_ratio": ns.max_ratio}
    callgrind.require_valgrind()
    with job.section("C: build, callgrind counts, timings"):
        data |= _c_part(ns.calls)
    with job.section("Cortex-M4 counts"):
        try:
            with tempfile.TemporaryDirectory(prefix="heli3dof-m4-") as tmp:
                data["m4"] = [dataclasses.asdict(c)
                              for c in m4count.build_and_count(Path(tmp))]
        except (m4count.M4Missing, RuntimeError) as exc:
            data["m4"] = {"skipped": str(exc)}
    data["python"] = {"skipped": "--no-python"}
    if not ns.no_python:
        with job.section("NumPy wall time"):
            data["python"] = [dataclasses.asdict(t) for t in
                              pytime.run(batch_rows=ns.batch_rows,
                                         batch_repeats=ns.batch_repeats)]
    data["sweep"] = None
    if ns.sweep_runs > 0:
        from studies.bench import sweep

        with job.section(f"batched sweep of {ns.sweep_runs} runs"):
            data["sweep"] = sweep.run(ns.sweep_runs)
    return data


def _saved(ns: argparse.Namespace) -> dict | None:
    """The results file's measurements, or None (one line on stderr) when it cannot be
    read or is not this study's."""
    res = results_path(ns.out)
    try:
        data = load(res)
        page.document(data)
    except (OSError, ValueError, KeyError, TypeError, IndexError) as exc:
        print(f"python -m studies.bench: error: --render: {res} is not this study's results "
              f"({type(exc).__name__}: {exc}): run without --render", file=sys.stderr)
        return None
    return data


def main(argv: list[str] | None = None) -> int:
    """Runs the benchmark; returns the exit status described in the module docstring."""
    from sim.cli.progress import Sections

    ns = _args(argv)
    if ns.render:
        data = _saved(ns)
        if data is None:
            return 2
        ns.folder.record([results_path(ns.out).name])
    else:
        job = Sections("bench", total=2 + (not ns.no_python) + (ns.sweep_runs > 0))
        start = time.perf_counter()
        try:
            data = _measure(ns, job)
        except (callgrind.ValgrindMissing, cbuild.BuildError, RuntimeError) as exc:
            print(f"bench: {exc}", file=sys.stderr)
            return 2
        command = " ".join(["python -m studies.bench", *ns.argv]) if ns.argv else "make bench"
        data["run"] = run_record(command, time.perf_counter() - start, report.environment())
        ns.folder.write_files({results_path(ns.out).name: dumps(data)})
        job.close()
    for lines in list(page.sections(data).values())[1:-1]:
        print("\n".join(lines), flush=True)
    ns.folder.write_files({ns.out.name: page.document(data)})
    ns.folder.finish()
    print(f"wrote {ns.out} and {results_path(ns.out).name}")
    return 0 if page.verdict(data)[0] else 1


if __name__ == "__main__":
    sys.exit(main())
