"""``python -m studies.comparison [--out FILE] [--cost FILE]`` (``make comparison``)."""
from __future__ import annotations


from heli3dof.cli import Parser
from studies.comparison.measure import sweeps
from studies.comparison.report import write
from studies.pages import page_main


def main(argv: list[str] | None = None) -> int:
    """Writes docs/comparison.md and its figures; returns the exit status."""
    ap = Parser(prog="python -m studies.comparison", description=__doc__)
    ap.add_argument("--out", default="docs/comparison.md", help="report (figures go next to it)")
    ap.add_argument("--cost", default="build/comparison_cost.json", metavar="FILE",
                    help="instruction counts from python -m studies.bench.comparison --json FILE")
    return page_main(ap, argv, "comparison", 4 + len(sweeps()),
                     lambda args, job: write(args.out, args.cost, job=job, force=args.force))


if __name__ == "__main__":
    raise SystemExit(main())
