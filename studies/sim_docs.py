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

from heli3dof.outdir import OutputDir, OutputError
from studies.pages import page_main, study_parser
from studies.results import blocks, dumps, fill, load, results_path
from studies.sim_render import RENDER, render_blocks

NAME = "sim-docs"
PAGE = "docs/simulation.md"
__all__ = ["main", "render_blocks", "write"]


def _page_text(page: Path) -> str:
    """The page, with every block the study fills.

    Raises:
        OutputError: The page cannot be read, or lacks one of the blocks.
    """
    try:
        text = page.read_text()
    except OSError as exc:
        raise OutputError(f"cannot read the page {page}: {exc.strerror}") from None
    missing = [name for name in RENDER if name not in blocks(text)]
    if len(missing) == len(RENDER):
        raise OutputError(f"{page} has no measured blocks (<!-- results NAME: ... --> ... "
                          f"<!-- /results NAME -->) to fill: nothing written")
    if missing:
        raise OutputError(f"{page} lacks the measured block(s) {missing}: nothing written")
    return text


def _command(args) -> str:
    if args.out == PAGE and args.size == "full":
        return f"make {NAME}"
    return f"python -m studies.sim_docs --out {args.out} --size {args.size}"


def _rendered(data: dict, source: Path) -> dict[str, str]:
    """:func:`render_blocks` of ``data``; a file without this study's results is refused.

    Raises:
        OutputError: ``data`` lacks an entry the blocks need.
    """
    try:
        return render_blocks(data)
    except (KeyError, TypeError, IndexError) as exc:
        raise OutputError(f"{source} does not hold this study's results ({type(exc).__name__}: "
                          f"{exc}): run without --render") from None


def write(args, job) -> Path:
    """Measures (unless ``--render``), saves the results file, fills the page's blocks.

    Raises:
        OutputError: Before any run: a page without the blocks, a results file the study's
            manifest does not list (without ``--force``), or (``--render``) no results file.
    """
    from studies.footer import run_record
    from studies.sim_jobs import collect

    page = Path(args.out)
    text = _page_text(page)
    res = results_path(page)
    folder = OutputDir(page.parent, args.force, NAME, shared=True)
    folder.prepare()
    folder.claim([res.name])
    if args.render:
        try:
            data = load(res)
        except (OSError, ValueError) as exc:
            raise OutputError(f"--render: cannot read {res} ({exc}): run without --render") \
                from None
    else:
        load_avg = os.getloadavg()
        start = time.perf_counter()
        data = collect(args.size, workers=2, on_done=job.done)
        data["run"] = run_record(_command(args), time.perf_counter() - start,
                                 [f"2 worker processes; load average at the start "
                                  f"{load_avg[0]:.2f}"])
    bodies = _rendered(data, res)
    if args.render:
        folder.record([res.name])
    else:
        folder.write_files({res.name: dumps(data)})
    page.write_text(fill(text, bodies))
    folder.finish()
    return page


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.sim_docs [--out PAGE] [--size full|smoke] [--render] [--force]``."""
    from studies.sim_jobs import jobs

    parser = study_parser("python -m studies.sim_docs", __doc__, PAGE, unclamped=False)
    return page_main(parser, argv, NAME, len(jobs("full")), write)


if __name__ == "__main__":
    sys.exit(main())
