"""``python -m studies.comparison [--out FILE] [--cost FILE]`` (``make comparison``)."""
from __future__ import annotations

import argparse

from heli3dof.outdir import OutputError
from studies.pages import add_force_option

from sim.cli.progress import Sections
from studies.comparison.measure import sweeps
from studies.comparison.report import write


def main(argv: list[str] | None = None) -> int:
    """Writes docs/comparison.md and its figures; returns the exit status."""
    ap = argparse.ArgumentParser(prog="python -m studies.comparison", description=__doc__)
    ap.add_argument("--out", default="docs/comparison.md", help="report (figures go next to it)")
    ap.add_argument("--cost", default="build/comparison_cost.json", metavar="FILE",
                    help="instruction counts from python -m studies.bench.comparison --json FILE")
    add_force_option(ap)
    args = ap.parse_args(argv)
    job = Sections("comparison", total=4 + len(sweeps()))
    try:
        path = write(args.out, args.cost, job=job, force=args.force)
    except OutputError as exc:
        ap.error(str(exc))
    job.close()
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
