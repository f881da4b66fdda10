"""Output folders that keep what is not theirs: a manifest of the files a tool wrote.

Every ``--out DIR`` of the project (``python -m derive``, ``sim simulate``/``sweep`` and the
studies) writes through :class:`OutputDir`. The folder gets a manifest,
:data:`MANIFEST`, naming the tool on its first line and then one relative path per line
(sorted, no timestamp: the same output gives the same manifest). A later run deletes
only files that the previous manifest lists and that it no longer produces, and never
anything else: a user's ``main.c`` or ``drivers/uart.c`` beside the generated files stays.

A folder that is not empty and has no manifest of the tool is refused (the caller exits
2 with the one-line message of :class:`OutputError`) unless ``force`` is given; with
``force`` the tool writes into it, but it never replaces a file its manifest does not list
(refused by name, before anything is written) and deletes nothing it did not write. A
path that is an existing regular file is refused always.

Where several tools write into one folder (the studies into docs/ and docs/figures/,
beside hand-written pages), each keeps its own manifest, ``.heli3dof-manifest-TOOL``
(``shared=True``): a tool then reads and deletes only what its own manifest lists.

generated/ (the checkout's default output of ``python -m derive``) is not special: it
carries its manifest, committed with it, and the drift check compares the manifest too
(the emitted files stay byte-identical; the manifest is the one file more).

Stdlib only: the installed package uses it without the derivation's dependencies.
"""
from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from pathlib import Path, PurePosixPath

#: The manifest's file name, in the output folder itself.
MANIFEST = ".heli3dof-manifest"
_HEADER = "# heli3dof manifest: tool {tool}. A later run of it deletes only the files listed here."
_HEADER_RE = re.compile(r"# heli3dof manifest: tool (\S+)\. ")
#: Never treated as content (Python's byte-code caches of an importable output folder).
_IGNORED = "__pycache__"


class OutputError(Exception):
    """A refused output folder; ``str()`` is the one-line message (the caller exits 2)."""


def manifest_text(tool: str, paths: Iterable[str]) -> str:
    """The manifest listing ``paths`` (relative, POSIX) as written by ``tool``."""
    return "\n".join([_HEADER.format(tool=tool), *sorted(set(paths))]) + "\n"


def manifest_name(tool: str, shared: bool = False) -> str:
    """The manifest's file name: :data:`MANIFEST`, or ``MANIFEST-tool`` in a shared folder."""
    return f"{MANIFEST}-{tool}" if shared else MANIFEST


def read_manifest(folder: Path, name: str = MANIFEST) -> tuple[str, list[str]] | None:
    """``(tool, paths)`` of ``folder``'s manifest, or None where it has none (or not one of ours)."""
    path = Path(folder) / name
    if not path.is_file():
        return None
    lines = path.read_text(encoding="utf-8").splitlines()
    m = _HEADER_RE.match(lines[0] if lines else "")
    if not m:
        return None
    return m.group(1), [line for line in lines[1:] if _is_safe(line)]


def _is_safe(rel: str) -> bool:
    """A relative path inside the folder (a hand-edited manifest never reaches outside it)."""
    p = PurePosixPath(rel)
    return (bool(rel) and not p.is_absolute() and ".." not in p.parts
            and not p.name.startswith(MANIFEST))


class OutputDir:
    """One tool's output folder: refuses what is not its own, deletes only what it wrote.

    Usage: ``out = OutputDir(path, force, tool); out.prepare()`` (before the work, so a
    refusal comes at once), then ``out.write_files({rel: text or bytes})`` or, for files a
    library writes itself, ``out.record([rel, ...])``; finally ``out.finish()``.

    Args:
        path: The folder (created with its parents where missing).
        force: Write into a non-empty folder without this tool's manifest.
        tool: The tool's name, on the manifest's first line (``derive``, ``sweep``, ...).
        shared: The folder is shared with other tools and hand-written files (docs/):
            the manifest is ``.heli3dof-manifest-TOOL``.
    """

    def __init__(self, path: Path | str, force: bool = False, tool: str = "derive",
                 shared: bool = False) -> None:
        self.path, self.force, self.tool = Path(path), force, tool
        self.manifest = manifest_name(tool, shared)
        self.previous: set[str] = set()
        self.written: set[str] = set()

    def prepare(self) -> None:
        """Check the folder and read its manifest; create it where missing.

        Raises:
            OutputError: ``path`` is a file, or a non-empty folder without this tool's
                manifest (and ``force`` is not given).
        """
        self.check_not_a_file()
        manifest = read_manifest(self.path, self.manifest) if self.path.is_dir() else None
        if manifest and manifest[0] == self.tool:
            self.previous = set(manifest[1])
        elif not self.force and self._content():
            owner = (f"written by {manifest[0]}, not {self.tool}" if manifest
                     else f"no {self.manifest}")
            raise OutputError(f"{self.path} is not empty and not an output folder of {self.tool} "
                              f"({owner}): nothing written; pass --force to write into it "
                              "(it deletes only files it wrote)")
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(f"cannot create the folder {self.path}: {exc.strerror}") from None

    def check_not_a_file(self) -> None:
        """Raises: OutputError: ``path`` exists and is not a folder."""
        if self.path.exists() and not self.path.is_dir():
            raise OutputError(f"{self.path} is a file, not a folder: give a folder for --out")

    def _content(self) -> list[Path]:
        return [p for p in self.path.iterdir() if p.name != _IGNORED] if self.path.is_dir() else []

    def write_files(self, files: Mapping[str, str | bytes]) -> None:
        """Write ``{relative path: text (UTF-8, LF) or bytes}`` and record the paths.

        Raises:
            OutputError: One of the paths is a file this tool did not write (checked for
                all before anything is written), with or without ``force``.
        """
        self.claim(files)
        for rel, content in sorted(files.items()):
            target = self.path / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            if isinstance(content, bytes):
                target.write_bytes(content)
            else:
                target.write_text(content, encoding="utf-8", newline="\n")
        self.record(files)

    def claim(self, paths: Iterable[str]) -> None:
        """Check, before writing them, that the files ``paths`` (relative) may be written.

        ``force`` lets the tool write into a folder that is not its own, never over a file
        it did not write: that needs the user to move the file.

        Raises:
            OutputError: One of them exists and this tool's manifest does not list it
                (checked for all before anything is written).
        """
        for rel in sorted(paths):
            if rel not in self.previous and (self.path / rel).exists():
                raise OutputError(f"{self.path / rel} exists and was not written by "
                                  f"{self.tool} (its manifest does not list it): nothing "
                                  f"written; move it away first")

    def record(self, paths: Iterable[str]) -> None:
        """Record files (relative POSIX paths) the caller wrote into the folder itself."""
        for rel in paths:
            if not _is_safe(rel):
                raise ValueError(f"not a relative path inside the output folder: {rel!r}")
            self.written.add(rel)

    def finish(self) -> list[str]:
        """Delete the stale files (listed before, not written now), write the manifest.

        Returns:
            The relative paths deleted.
        """
        stale = sorted(self.previous - self.written)
        for rel in stale:
            target = self.path / rel
            if target.is_file() or target.is_symlink():
                target.unlink()
                self._prune(target.parent)
        (self.path / self.manifest).write_text(manifest_text(self.tool, self.written),
                                          encoding="utf-8", newline="\n")
        return stale

    def _prune(self, folder: Path) -> None:
        """Remove folders emptied by a deletion, up to (not including) the output folder."""
        while folder != self.path and folder.is_dir() and not any(folder.iterdir()):
            folder.rmdir()
            folder = folder.parent
