"""Checking an output folder such as generated/ for drift (unified diff).

Writing goes through :class:`heli3dof.outdir.OutputDir` (a manifest of what was written;
nothing else is ever deleted).
"""
from __future__ import annotations

import difflib
from pathlib import Path

Files = dict[str, str | bytes]


def diff_files(files: Files, root: Path) -> str:
    """Unified diff from what is in ``root`` to what would be written ('' if none)."""
    out: list[str] = []
    on_disk = {p.relative_to(root).as_posix() for p in root.rglob("*")
               if p.is_file() and "__pycache__" not in p.parts}
    for rel in sorted(set(files) | on_disk):
        path = root / rel
        new = files.get(rel)
        old = path.read_bytes() if path.exists() else b""
        new_bytes = new.encode() if isinstance(new, str) else (new or b"")
        if old == new_bytes:
            continue
        try:
            old_text, new_text = old.decode("utf-8"), new_bytes.decode("utf-8")
        except UnicodeDecodeError:
            out.append(f"Binary file generated/{rel} differs\n")
            continue
        if not path.exists() or new is None:
            out.append(f"{'Only on disk' if new is None else 'Missing'}: generated/{rel}\n")
        out.extend(difflib.unified_diff(old_text.splitlines(True), new_text.splitlines(True),
                                        f"a/generated/{rel}", f"b/generated/{rel}"))
    return "".join(out)
