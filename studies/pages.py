"""Where a study writes: its page in docs/ and its figures in docs/figures/.

Both folders are shared with hand-written pages and with the other studies, so each
study keeps its own manifest in each (:class:`heli3dof.outdir.OutputDir` with
``shared=True``): a run deletes only the figures that its previous run wrote and no
longer writes, and refuses (one line, exit 2) to overwrite a page it did not write
unless ``--force`` is given. A study's figure names carry its name
(``robustness_*.png``, ``comparison_*.png``), so they meet no other writer's.
"""
from __future__ import annotations

import re
from pathlib import Path

from heli3dof.outdir import OutputDir, OutputError

_FIGURE = re.compile(r"\]\(figures/([^)\s]+)\)")


class Page:
    """One study's page and the figures it references.

    Args:
        page: The Markdown page (``docs/robustness.md``); its figures go to
            ``figures/`` beside it.
        tool: The study's name, in both manifests.
        force: Overwrite files that the study's manifests do not list.
        extra: Other files the study writes beside the page (its results file).
    """

    def __init__(self, page: Path | str, tool: str, force: bool = False, extra=()) -> None:
        self.page = Path(page)
        self.extra = list(extra)
        self.figures = self.page.parent / "figures"
        self._dirs = (OutputDir(self.page.parent, force, tool, shared=True),
                      OutputDir(self.figures, force, tool, shared=True))

    def prepare(self) -> None:
        """Check both folders before the study runs (a refusal comes at once).

        Raises:
            OutputError: A folder that cannot be written, or (with the page) a file the
                study did not write, without ``force``.
        """
        for out in self._dirs:
            out.prepare()
        self._dirs[0].claim([self.page.name, *self.extra])

    def write_extra(self, files: dict[str, str]) -> None:
        """Writes files beside the page (named in ``extra``)."""
        self._dirs[0].write_files(files)

    def keep_extra(self) -> None:
        """Keeps the files named in ``extra`` as this run's (a run that only reads them)."""
        self._dirs[0].record(self.extra)

    def finish(self, text: str) -> list[str]:
        """Write the page, record the figures it references (written by the study into
        :attr:`figures`), write both manifests; returns the stale files deleted."""
        docs, figs = self._dirs
        docs.write_files({self.page.name: text})
        figs.record(_FIGURE.findall(text))
        return docs.finish() + figs.finish()


def add_force_option(parser) -> None:
    """``--force`` and ``--allow-dirty`` on a study's command line."""
    parser.add_argument("--force", action="store_true",
                        help="write into docs/ and docs/figures/ without this study's "
                             "manifests (.heli3dof-manifest-STUDY); a page or figure they "
                             "do not list is still never replaced, nothing it did not write "
                             "ever deleted")
    parser.add_argument("--allow-dirty", action="store_true",
                        help="measure from a checkout with uncommitted changes (refused "
                             "otherwise: a page names the commit it comes from)")


def page_main(parser, argv, name: str, sections: int, write) -> int:
    """The entry of a study that writes one page: ``--force``, progress on stderr, and a
    refused output folder as one usage line (exit 2).

    Args:
        parser: The study's ``argparse`` parser (its own options added).
        argv: The arguments (None: ``sys.argv``).
        name: The study's name in its progress lines.
        sections: How many sections it reports.
        write: ``write(args, job) -> Path``, the study itself.
    """
    from sim.cli.progress import Sections

    add_force_option(parser)
    args = parser.parse_args(argv)
    job = Sections(name, total=sections)
    try:
        path = write(args, job)
    except OutputError as exc:
        parser.error(str(exc))
    job.close()
    print(f"wrote {path}")
    return 0


def write_study(out: Path | str, name: str, collect, render, figures=None, force: bool = False,
                render_only: bool = False, allow_dirty: bool = False) -> Path:
    """Measures, saves the results file beside the page and renders page and figures from it.

    Args:
        out: The page.
        name: The study (its manifests, and ``make NAME`` in the page's footer).
        collect: ``collect() -> dict``, the measurements (JSON-able).
        render: ``render(results, footer_lines) -> str``, the page.
        figures: ``figures(results, folder) -> names`` draws the page's figures, or None.
        force: See :class:`Page`.
        render_only: Render again from the existing results file, without measuring.
        allow_dirty: Measure from a checkout with uncommitted changes.

    Raises:
        OutputError: Before any run, for an output the study may not write or a dirty
            checkout (:func:`studies.footer.check_source`).
    """
    from studies.footer import check_source, footer_lines, run_record
    from studies.results import dumps, load, results_path

    import time

    out = Path(out)
    page = Page(out, name, force, extra=[results_path(out).name])
    page.prepare()
    if render_only:
        data = load(results_path(out))
        page.keep_extra()
    else:
        check_source(out, allow_dirty)
        start = time.perf_counter()
        data = collect()
        data["run"] = run_record(f"make {name}", time.perf_counter() - start)
        page.write_extra({results_path(out).name: dumps(data)})
    if figures is not None:
        page.figures.mkdir(parents=True, exist_ok=True)
        figures(data, page.figures)
    page.finish(render(data, footer_lines(data["run"])))
    return out


def study_parser(prog: str, doc: str, page: str, unclamped: bool = True):
    """The shared command line of a results-file study: ``--out``, ``--size``, ``--render``,
    and (``unclamped``) ``--unclamped``."""
    from heli3dof.cli import Parser

    ap = Parser(prog=prog, description=doc)
    ap.add_argument("--out", default=page, help="page (its results file and figures go beside it)")
    ap.add_argument("--size", choices=("full", "smoke"), default="full",
                    help="smoke: every sweep for about a second of simulated time (the tests')")
    ap.add_argument("--render", action="store_true",
                    help="render the page again from its results file, without running")
    if not unclamped:
        return ap
    ap.add_argument("--unclamped", default=None, metavar="DIR",
                    help="laws emitted with python -m derive --guard-floor V --out DIR "
                         "(the rows without the clamps)")
    return ap


def marked_page(page: Path, names) -> str:
    """A hand-written page that holds every measured block ``names`` (its text).

    Raises:
        OutputError: The page cannot be read, or lacks one of the blocks.
    """
    from studies.results import blocks

    try:
        text = page.read_text()
    except OSError as exc:
        raise OutputError(f"cannot read the page {page}: {exc.strerror}") from None
    missing = [name for name in names if name not in blocks(text)]
    if len(missing) == len(names):
        raise OutputError(f"{page} has no measured blocks (<!-- results NAME: ... --> ... "
                          f"<!-- /results NAME -->) to fill: nothing written")
    if missing:
        raise OutputError(f"{page} lacks the measured block(s) {missing}: nothing written")
    return text


def fill_study(page: Path | str, name: str, names, measure, render_blocks, force: bool = False,
               render_only: bool = False, allow_dirty: bool = False) -> Path:
    """Fills the measured blocks of a hand-written page from its results file.

    Args:
        page: The page; its results file goes beside it, the study's manifest (which
            lists only that file) into its folder.
        name: The study (its manifest).
        names: The blocks the study fills; the page must hold them all.
        measure: ``measure() -> dict``, the results (with their ``run`` record).
        render_blocks: ``render_blocks(results) -> {block: body}``.
        force, render_only, allow_dirty: As for :func:`write_study`.

    Raises:
        OutputError: Before any run: a page without the blocks, a results file the
            manifest does not list (without ``force``); with ``render_only``, a results
            file that cannot be read or is not this study's.
    """
    from studies.footer import check_source
    from studies.results import dumps, fill, load, results_path

    page = Path(page)
    text = marked_page(page, names)
    res = results_path(page)
    folder = OutputDir(page.parent, force, name, shared=True)
    folder.prepare()
    folder.claim([res.name])
    if render_only:
        try:
            bodies = render_blocks(load(res))
        except (OSError, ValueError, KeyError, TypeError, IndexError) as exc:
            raise OutputError(f"--render: {res} is not this study's results "
                              f"({type(exc).__name__}: {exc}): run without --render") from None
        folder.record([res.name])
    else:
        check_source(page, allow_dirty)
        data = measure()
        bodies = render_blocks(data)
        folder.write_files({res.name: dumps(data)})
    page.write_text(fill(text, bodies))
    folder.finish()
    return page
