"""``python -m studies.robustness`` (``make robustness``): docs/robustness.md, its results
file and figures.

``--size smoke`` runs every sweep for a second of simulated time (the test's);
``--render`` writes the page and figures again from the results file without running.
"""
from __future__ import annotations

from studies.pages import page_main, study_parser, write_study
from studies.robustness.measure import collect
from studies.robustness.report import figures, render


def main(argv: list[str] | None = None) -> int:
    """Writes docs/robustness.md, its results file and figures; returns the exit status."""
    ap = study_parser("python -m studies.robustness", __doc__, "docs/robustness.md")
    return page_main(ap, argv, "robustness", 1, lambda a, job: write_study(
        a.out, "robustness", lambda: collect(a.size, a.unclamped, job), render, figures,
        force=a.force, render_only=a.render, allow_dirty=a.allow_dirty))


if __name__ == "__main__":
    raise SystemExit(main())
