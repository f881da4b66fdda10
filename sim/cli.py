"""Command line: ``python -m sim simulate ...`` and ``python -m sim figures --out DIR``."""
from __future__ import annotations

import argparse
import sys
import time
from typing import Sequence

import numpy as np

from .integrate import INTEGRATORS, LAWS, SimulationError, simulate
from .params import PARAM_SETS, get_params
from .scenarios import SCENARIOS, get_scenario

RAD2DEG = 180.0 / np.pi


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (value > 0.0 and np.isfinite(value)):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m sim", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    fig = sub.add_parser("figures", help="write every figure of the docs (make figures)")
    fig.add_argument("--out", default="docs/figures",
                     help="output directory (default docs/figures)")
    fig.add_argument("--workers", type=int, default=2, help="parallel processes (default 2)")
    run = sub.add_parser("simulate", help="simulate one scenario and print a summary")
    run.add_argument("--scenario", required=True, choices=sorted(SCENARIOS))
    run.add_argument("--params", default="lab", choices=sorted(PARAM_SETS),
                     help="physical parameters (default lab)")
    run.add_argument("--law", default="two-timescale", choices=LAWS)
    run.add_argument("--integrator", default="adaptive", choices=INTEGRATORS)
    run.add_argument("--rate", type=_positive, default=None, help="RK4 rate in Hz (default 1000)")
    run.add_argument("--hold", action="store_true",
                     help="RK4: hold the control over each step (sampled-data firmware)")
    run.add_argument("--remark3", action="store_true",
                     help="treat the commands as (psi_c, theta_c) and convert them (Remark 3)")
    run.add_argument("--t-final", type=_positive, default=None, help="duration in s")
    run.add_argument("--plot", default=None, help="write a PNG of the run")
    return parser


def _simulate(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    if args.integrator != "rk4" and (args.rate is not None or args.hold):
        parser.error("--rate and --hold apply to --integrator rk4 only")
    scenario = get_scenario(args.scenario, original=args.remark3, t_final=args.t_final)
    try:
        r = simulate(scenario, get_params(args.params), law=args.law, integrator=args.integrator,
                     rate=args.rate or 1000.0, hold=args.hold)
    except SimulationError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    flat, orig = np.abs(r.flat_error[-1]) * RAD2DEG, np.abs(r.output_error[-1]) * RAD2DEG
    print(f"{scenario.name} / {r.law} / {r.plant.description} / {r.integrator}, "
          f"t = 0..{r.t[-1]:g} s, {r.wall_time:.2f} s wall")
    print(f"final flat-output error  |psib - psib_c| = {flat[0]:.3e} deg, "
          f"|thb - thb_c| = {flat[1]:.3e} deg")
    print(f"final output error       |psi - psi_c|   = {orig[0]:.3e} deg, "
          f"|theta - theta_c| = {orig[1]:.3e} deg")
    print(f"max |roll| = {np.max(np.abs(r.x[:, 4])) * RAD2DEG:.4g} deg, "
          f"max |u_s| = {np.max(np.abs(r.u[:, 0])):.4g}, "
          f"max |u_d| = {np.max(np.abs(r.u[:, 1])):.4g}")
    if np.any(r.status):
        print(f"controller status bits seen: {sorted(set(np.unique(r.status)) - {0})}")
    if args.plot:
        from .figures import plot_run

        print(f"wrote {plot_run(r, args.plot)}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the process exit status."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command == "simulate":
        return _simulate(args, parser)
    if args.workers < 1:
        parser.error("--workers must be >= 1")
    from .gallery import make_figures

    start = time.perf_counter()
    for path, seconds in make_figures(args.out, workers=args.workers):
        print(f"wrote {path} ({seconds:.1f} s)")
    print(f"figures done in {time.perf_counter() - start:.1f} s")
    return 0
