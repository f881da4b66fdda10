"""Output paths checked before a long run: one usage error instead of a traceback
after the work is done."""
from __future__ import annotations

import os
from pathlib import Path


def _existing_ancestor(path: Path) -> Path:
    p = path
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def check_file(option: str, path: str) -> None:
    """``path`` can be written as a file (its folder is created if missing).

    Raises:
        ValueError: It is a folder, a file stands where a folder is needed, or the
            folder is not writable.
    """
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{option} {path}: is a folder, not a file")
    base = _existing_ancestor(p.parent if str(p.parent) else Path("."))
    if not base.is_dir():
        raise ValueError(f"{option} {path}: {base} is a file, not a folder")
    if not os.access(base, os.W_OK | os.X_OK):
        raise ValueError(f"{option} {path}: cannot write into {base} (permission denied)")


def check_folder(option: str, path: str) -> None:
    """``path`` is, or can be created as, a writable folder.

    Raises:
        ValueError: A file of that name exists, a file stands where a parent folder is
            needed, or the folder is not writable.
    """
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{option} {path}: a file of that name exists (a folder is needed)")
    base = _existing_ancestor(p)
    if not base.is_dir():
        raise ValueError(f"{option} {path}: {base} is a file, not a folder")
    if not os.access(base, os.W_OK | os.X_OK):
        raise ValueError(f"{option} {path}: cannot write into {base} (permission denied)")
