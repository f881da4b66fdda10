"""Output paths checked before a long run: one usage error instead of a traceback
after the work is done.

The folder that receives an output must exist: ``simulate --out/--plot FILE``
writes into FILE's folder (an existing FILE only with ``--force``), ``sweep --out
DIR`` creates DIR (not its parents) and keeps a manifest in it
(:class:`heli3dof.outdir.OutputDir`).
"""
from __future__ import annotations

import os
from pathlib import Path


def _writable_folder(option: str, path: str, folder: Path) -> None:
    if not folder.exists():
        raise ValueError(f"{option} {path}: the folder {folder} does not exist")
    if not folder.is_dir():
        raise ValueError(f"{option} {path}: {folder} is a file, not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"{option} {path}: cannot write into {folder} (permission denied)")


def check_file(option: str, path: str, force: bool = False) -> None:
    """``path`` can be written as a file (an existing one only with ``force``).

    Raises:
        ValueError: It is a folder, an existing file (without ``force``), or its folder
            is missing, a file or not writable.
    """
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{option} {path}: is a folder, not a file")
    if p.exists() and not force:
        raise ValueError(f"{option} {path}: the file exists: nothing written; pass --force "
                         "to overwrite it")
    _writable_folder(option, path, p.parent)


def check_folder(option: str, path: str) -> None:
    """``path`` is a writable folder, or can be created as one.

    Raises:
        ValueError: A file of that name exists, or the folder that would hold it is
            missing, a file or not writable.
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{option} {path}: a file of that name exists (a folder is needed)")
    _writable_folder(option, path, p if p.is_dir() else p.parent)


def written(option: str, path, write):
    """``write()``, with an OSError turned into one line naming ``option`` (ValueError)."""
    try:
        return write()
    except OSError as exc:
        why = exc.strerror or str(exc)
        raise ValueError(f"{option} {path}: cannot write: {why}") from None
