"""``make figures``: every figure of docs/figures/ from its closed-loop runs.

Figures run at ``rtol = 1e-8`` (plots need no more); the accuracy claims are
checked at tight tolerances in tests/test_sim.py.
"""
from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Sequence

from heli3dof.cli import Parser
from heli3dof.outdir import OutputDir, OutputError
from sim.run.plots import plot_baseline_comparison, plot_remark3, plot_run
from studies.footer import check_source
from studies.pages import add_force_option
from sim.run.integrate import SimResult, simulate
from heli3dof.models import PLANAR_VTOL, PlantParams, get_params
from sim.model.scenarios import get_scenario

FIGURE_TOL = {"rtol": 1e-8, "atol": 1e-10}
BASELINE_HORIZON = 20.0  # s; the eps > 0 roll has spun many turns by then
REMARK3_HORIZON = 40.0  # s


def _run(scenario: str, params: PlantParams | str, original: bool = False,
         iterations: int = 1, law: str = "two-timescale", t_final: float | None = None,
         **tol: float) -> SimResult:
    sc = get_scenario(scenario, original=original, t_final=t_final, iterations=iterations)
    pp = get_params(params) if isinstance(params, str) else params
    return simulate(sc, pp, law=law, **{**FIGURE_TOL, **tol})


def _paper(name: str, scenario: str, params: str, out: Path) -> Path:
    return plot_run(_run(scenario, params), out / name)


def _baseline(name: str, out: Path) -> Path:
    neg = PlantParams("vtol-neg", -PLANAR_VTOL.epsilon, PLANAR_VTOL.Omega2,
                      f"planar VTOL with epsilon = {-PLANAR_VTOL.epsilon}")
    h = BASELINE_HORIZON
    eps = PLANAR_VTOL.epsilon
    runs = [
        (f"baseline Eq. 5, eps = {eps}:\nroll runs away (saddle, Eq. 10)",
         _run("sine", "vtol", law="baseline", t_final=h)),
        (f"baseline Eq. 5, eps = {neg.epsilon}:\nundamped roll oscillation (center)",
         _run("sine", neg, law="baseline", t_final=h)),
        (f"two-timescale + Remark 3, eps = {eps}:\nroll bounded",
         _run("sine", "vtol", original=True, t_final=h)),
    ]
    return plot_baseline_comparison(runs, out / name)


def _remark3(name: str, out: Path) -> Path:
    tight = {"rtol": 1e-10, "atol": 1e-12, "t_final": REMARK3_HORIZON}
    runs = [
        ("no conversion: flat command = original command", _run("sine", "vtol", **tight)),
        ("Remark 3, phi_ss from psi_c'' (0 iterations)",
         _run("sine", "vtol", original=True, iterations=0, **tight)),
        ("Remark 3, 1 fixed-point iteration", _run("sine", "vtol", original=True, **tight)),
    ]
    return plot_remark3(runs, out / name)


JOBS = [  # longest first, so that two workers finish together
    (_remark3, "remark3_original_outputs.png"),
    (_baseline, "baseline_vs_two_timescale.png"),
    (_paper, "sine_lab.png", "sine", "lab"),  # Figs. 4-6
    (_paper, "sine_vtol.png", "sine", "vtol"),
    (_paper, "smooth_step_lab.png", "smooth-step", "lab"),
    (_paper, "step_lab.png", "step", "lab"),  # Figs. 2-3
    (_paper, "step_vtol.png", "step", "vtol"),
]
FIGURES = [job[1] for job in JOBS]


def _job(index: int, out: Path) -> tuple[Path, float]:
    start = time.perf_counter()
    fn, *args = JOBS[index]
    return fn(*args, out), time.perf_counter() - start


def make_figures(out: str | Path, workers: int = 2,
                 only: Sequence[str] | None = None, on_done=None) -> list[tuple[Path, float]]:
    """Writes the figures into ``out``; returns (path, seconds) per figure.

    Args:
        out: Output directory (created).
        workers: Parallel processes; 1 runs in this process.
        only: Subset of ``FIGURES`` (file names); default all.
        on_done: Called as ``on_done(path, seconds)`` as each figure is written.

    Raises:
        ValueError: A name in ``only`` that is not in ``FIGURES``.
    """
    unknown = sorted(set(only or ()) - set(FIGURES))
    if unknown:
        raise ValueError(f"unknown figure(s) {unknown}; choose from {FIGURES}")
    jobs = [i for i, name in enumerate(FIGURES) if only is None or name in only]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report = on_done or (lambda path, seconds: None)
    done: dict[int, tuple[Path, float]] = {}
    if workers <= 1 or len(jobs) == 1:
        for i in jobs:
            done[i] = _job(i, out)
            report(*done[i])
        return [done[i] for i in jobs]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {pool.submit(_job, i, out): i for i in jobs}
        for future in as_completed(futures):
            done[futures[future]] = future.result()
            report(*done[futures[future]])
    return [done[i] for i in jobs]


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.figures [--out DIR] [--workers N]`` (``make figures``)."""
    ap = Parser(prog="python -m studies.figures", description=__doc__)
    ap.add_argument("--out", default="docs/figures", help="output directory (default docs/figures)")
    ap.add_argument("--workers", type=int, default=2, help="parallel processes (default 2)")
    add_force_option(ap)
    args = ap.parse_args(argv)
    if args.workers < 1:
        ap.error("--workers must be >= 1")
    folder = OutputDir(args.out, args.force, "figures", shared=True)
    try:
        check_source(args.out, args.allow_dirty)
        folder.prepare()
        folder.claim(FIGURES)
    except OutputError as exc:
        ap.error(str(exc))
    from sim.cli.progress import Sections

    job = Sections("figures", total=len(FIGURES))
    for path, _ in make_figures(args.out, workers=args.workers,
                                on_done=lambda path, seconds: job.done(path.name, seconds)):
        print(f"wrote {path}")
        folder.record([path.name])
    folder.finish()
    job.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
