"""``python -m studies.sim_docs`` (``make sim-docs``): the measured figures of docs/simulation.md.

docs/simulation.md is written by hand, but the figures it quotes from closed-loop runs
(the integrator table, the Results table and the timescales, the exit-status and
infeasibility examples, the rig example, the baseline's runaway, the printed law's
residuals, the Remark 3 table) sit between ``<!-- results NAME: ... -->`` markers. This
study runs those runs (:mod:`studies.sim_jobs`, two worker processes), saves what it
measured in ``docs/simulation.results.json``, and replaces the body of each marked block
with the text :func:`render_blocks` renders from that file; the prose around the blocks
is left as it is. Its manifest in docs/ (``.heli3dof-manifest-sim-docs``) lists the results
file only: the page is not the study's, only its blocks are.

``--size smoke`` runs every run for 0.5 s (the tests'); ``--render`` fills the blocks again
from the results file without running.
"""
from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import Sequence

from studies.pages import fill_study, page_main, study_parser
from studies.sim_render import RENDER, render_blocks

NAME = "sim-docs"
PAGE = "docs/simulation.md"
__all__ = ["main", "render_blocks", "write"]


def _command(args) -> str:
    if args.out == PAGE and args.size == "full":
        return f"make {NAME}"
    return f"python -m studies.sim_docs --out {args.out} --size {args.size}"


def write(args, job) -> Path:
    """Measures (unless ``--render``), saves the results file, fills the page's blocks
    (:func:`studies.pages.fill_study`, whose OutputError comes before any run)."""
    from studies.footer import run_record
    from studies.sim_jobs import collect

    def measure() -> dict:
        load_avg = os.getloadavg()
        start = time.perf_counter()
        data = collect(args.size, workers=2, on_done=job.done)
        data["run"] = run_record(_command(args), time.perf_counter() - start,
                                 [f"2 worker processes; load average at the start "
                                  f"{load_avg[0]:.2f}"])
        return data

    return fill_study(args.out, NAME, RENDER, measure, render_blocks, args.force, args.render,
                      args.allow_dirty)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.sim_docs [--out PAGE] [--size full|smoke] [--render] [--force]``."""
    from studies.sim_jobs import jobs

    parser = study_parser("python -m studies.sim_docs", __doc__, PAGE, unclamped=False)
    return page_main(parser, argv, NAME, len(jobs("full")), write)


if __name__ == "__main__":
    sys.exit(main())
