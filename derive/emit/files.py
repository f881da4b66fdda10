"""Writing generated/ and checking it for drift (unified diff)."""
from __future__ import annotations

import difflib
from pathlib import Path

Files = dict[str, str | bytes]


def write_files(files: Files, root: Path) -> None:
    """Write every file under ``root`` and remove generated files no longer produced."""
    for old in sorted(root.rglob("*")):
        rel = old.relative_to(root).as_posix()
        if old.is_file() and rel not in files and "__pycache__" not in rel:
            old.unlink()
    for rel, content in sorted(files.items()):
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8", newline="\n")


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
