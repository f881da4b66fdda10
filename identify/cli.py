"""``heli3dof-identify LOG.csv [LOG2.csv ...] --out RIG.toml``: the command line.

Exit status 0 with the rig file written; 2 with one line for a log it cannot use or a bad
option (nothing written).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from heli3dof.cli import Parser
from identify.log import LAB_COUNTS, read_log
from identify.model import MODEL_NAMES, PARAMETERS, nominal
from identify.run import Settings, check_log, identify, summary


def _numbers(n: int, kind=float):
    def parse(text: str):
        try:
            values = tuple(kind(v) for v in text.split(","))
        except ValueError:
            raise ValueError(f"expected {n} comma-separated numbers, got {text!r}") from None
        if len(values) != n or not all(np.isfinite(values)) or not all(v > 0 for v in values):
            raise ValueError(f"expected {n} comma-separated numbers > 0, got {text!r}")
        return values
    parse.__name__ = f"{n} numbers"
    return parse


def parser(prog: str) -> Parser:
    ap = Parser(prog=prog, description="Identify a rig's quanser_full model and rotor lag from "
                "its logs (t,psi_counts,theta_counts,phi_counts,V1,V2) and write a rig file.")
    ap.add_argument("logs", nargs="+", type=Path, help="log files (CSV, one row per tick)")
    ap.add_argument("--out", type=Path, required=True, help="the rig file to write (TOML)")
    ap.add_argument("--rig", type=Path, help="base rig file: lengths, limits, K_f and starting "
                    "values (default the lab rig)")
    ap.add_argument("--counts", type=_numbers(3, int), default=LAB_COUNTS,
                    help="encoder counts per revolution, travel,elevation,roll (default "
                    + ",".join(map(str, LAB_COUNTS)) + ")")
    ap.add_argument("--theta-rest", type=float, default=0.0,
                    help="elevation at the start of each log, rad (default 0)")
    ap.add_argument("--plot", type=Path, help="figure of the held-out validation (PNG)")
    ap.add_argument("--holdout", type=float, default=0.25,
                    help="fraction at the end of each log kept out of the fit (default 0.25)")
    ap.add_argument("--window", type=float, default=1.0,
                    help="smoothing kernel applied to both sides of each equation, s (default 1)")
    ap.add_argument("--smooth", type=float, default=0.2,
                    help="window of the angles' smoothing and differentiation, s (default 0.2)")
    ap.add_argument("--force", action="store_true", help="replace --out and --plot if they exist")
    return ap


def _base(rig: Path | None):
    """Starting values (PARAMETERS order), the physical set and the rig's name."""
    from sim.model.rigfile import base_rig, load_rig

    base = base_rig("lab")
    if rig is not None:
        base = load_rig(rig, base)
        unknown = sorted(set(base.model) - set(MODEL_NAMES))
        if unknown:
            raise ValueError(f"--rig {rig} [model]: unknown name(s) {unknown}")
    if base.physical is None:
        raise ValueError(f"--rig {rig}: needs a [physical] section")
    values = nominal(base.physical, base.model)
    return np.array([values[n] for n in PARAMETERS]), base.physical, base.name


def main(argv=None, prog: str = "heli3dof-identify") -> int:
    ap = parser(prog)
    args = ap.parse_args(argv)
    if not 0.0 <= args.holdout < 0.9:
        ap.error(f"--holdout must be in [0, 0.9), got {args.holdout!r}")
    if not (args.window > 0 and args.smooth > 0 and np.isfinite(args.window + args.smooth)):
        ap.error("--window and --smooth must be times > 0 s")
    for path in (args.out, args.plot):
        if path is not None and path.exists() and not args.force:
            ap.error(f"{path} exists: give --force to replace it")
    start = time.perf_counter()
    try:
        base, physical, name = _base(args.rig)
        logs = [read_log(p) for p in args.logs]
        for log, p in zip(logs, args.logs):
            check_log(log, (physical[7], physical[8]), str(p))
        settings = Settings(args.counts, args.theta_rest, args.holdout, args.smooth, args.window)
        result, checks = identify(logs, base, settings)
    except ValueError as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    from identify.rigfile import rig_text, write_rig

    write_rig(args.out, rig_text(result, physical, args.out.stem, [p.name for p in args.logs]))
    for line in summary(result, checks):
        print(line)
    if args.plot is not None and checks:
        from identify.validate import plot

        plot(checks[0][1], str(args.plot), f"heli3dof-identify: {checks[0][0]}, held-out part")
    print(f"{prog}: wrote {args.out} ({name} base) in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
