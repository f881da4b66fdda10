"""``python -m studies.comparison`` (``make comparison``): docs/comparison.md and its results file.

``--size smoke`` runs every sweep for a second of simulated time (the test's);
``--render`` writes the page again from its results file without running anything.
"""
from __future__ import annotations

from studies.comparison.measure import collect
from studies.comparison.report import render
from studies.pages import page_main, study_parser, write_study


def main(argv: list[str] | None = None) -> int:
    """Writes docs/comparison.md and its results file; returns the exit status."""
    ap = study_parser("python -m studies.comparison", __doc__, "docs/comparison.md")
    ap.add_argument("--cost", default=None, metavar="FILE",
                    help="instruction counts from python -m studies.bench.comparison --json FILE")
    return page_main(ap, argv, "comparison", 2, lambda a, job: write_study(
        a.out, "comparison", lambda: collect(a.cost, a.size, a.unclamped, job), render,
        force=a.force, render_only=a.render, allow_dirty=a.allow_dirty))


if __name__ == "__main__":
    raise SystemExit(main())
