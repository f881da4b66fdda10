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
    """

    def __init__(self, page: Path | str, tool: str, force: bool = False) -> None:
        self.page = Path(page)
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
        self._dirs[0].claim([self.page.name])

    def finish(self, text: str) -> list[str]:
        """Write the page, record the figures it references (written by the study into
        :attr:`figures`), write both manifests; returns the stale files deleted."""
        docs, figs = self._dirs
        docs.write_files({self.page.name: text})
        figs.record(_FIGURE.findall(text))
        return docs.finish() + figs.finish()


def add_force_option(parser) -> None:
    """``--force`` on a study's command line."""
    parser.add_argument("--force", action="store_true",
                        help="overwrite a page or figure that this study's manifests "
                             "(.heli3dof-manifest-STUDY in docs/ and docs/figures/) do not "
                             "list; nothing it did not write is ever deleted")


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
