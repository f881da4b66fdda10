"""The footer of every page a study writes: the command, the date and the machine.

A measured figure is only as good as the run behind it: each page says which
command wrote it, when, on what machine and from which source revision, so that a
reader can tell a stale page from a fresh one and reproduce it.
"""
from __future__ import annotations

import datetime
import platform
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]   # the checkout whose pages the studies write


def first_line(cmd: list[str]) -> str:
    """First line of a command's output, or '?' when it cannot run."""
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    except OSError:
        return "?"
    out = (res.stdout or res.stderr).strip()
    return out.splitlines()[0].strip() if out else "?"


def machine() -> str:
    """The processor's model name and core count (Linux), the architecture and the kernel."""
    try:
        names = [line.split(":", 1)[1].strip() for line in
                 Path("/proc/cpuinfo").read_text().splitlines() if line.startswith("model name")]
    except OSError:
        names = []
    cpu = f"{names[0]}, {len(names)} cores, " if names else ""
    return f"{cpu}{platform.machine()}, {platform.system()} {platform.release()}"


def _is_output(path: str) -> bool:
    """A file the studies write (the pages, their results files and figures), which a
    measurement does not depend on."""
    return path.startswith("docs/") or (path.startswith("firmware/")
                                        and path.endswith((".md", ".results.json")))


def revision() -> str:
    """``git describe --always`` of the checkout, with ``-dirty`` when a tracked file other
    than the studies' outputs has uncommitted changes (so that ``make docs`` runs one study
    after the other from one commit); '?' outside a checkout."""
    head = first_line(["git", "-C", str(REPO), "describe", "--always"])
    if head == "?":
        return head
    res = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                         capture_output=True, text=True, check=False)
    changed = [line[3:].split(" -> ")[-1] for line in res.stdout.splitlines()]
    return head + ("-dirty" if any(not _is_output(p) for p in changed) else "")


def check_source(out: Path | str, allow_dirty: bool = False) -> None:
    """Refuses to measure for a page of the project (``out`` inside :data:`REPO`) from a
    checkout with uncommitted changes: a page names the commit its figures come from, and a
    dirty one cannot be checked out. A page written elsewhere (a trial run) is not refused.

    Raises:
        OutputError: One line naming the revision, unless ``allow_dirty``.
    """
    from heli3dof.outdir import OutputError

    if allow_dirty or not Path(out).resolve().is_relative_to(REPO):
        return
    rev = revision()
    if rev.endswith("-dirty"):
        raise OutputError(f"the checkout has uncommitted changes ({rev}): a page names the "
                          f"commit it was measured from; commit first, or pass --allow-dirty "
                          f"(the footer then says {rev})")


def run_record(command: str, seconds: float | None = None, extra: list[str] = ()) -> dict:
    """What a results file keeps of the run that wrote it (the footer's facts)."""
    return {"command": command, "date": datetime.date.today().isoformat(), "seconds": seconds,
            "machine": machine(), "python": platform.python_version(), "extra": list(extra),
            "source": revision()}


def footer_lines(run: dict) -> list[str]:
    """The footer of a :func:`run_record`: a rule, then command, date, wall time, machine,
    source (and its extra lines)."""
    took = f", {run['seconds']:.0f} s" if run.get("seconds") is not None else ""
    return ["", "---", "", f"Written by `{run['command']}` on {run['date']}{took}.",
            "", f"- machine: {run['machine']}", f"- Python {run['python']}",
            *(f"- {e}" for e in run["extra"]), f"- source: git {run['source']}", ""]


def footer(command: str, seconds: float | None = None, extra: list[str] = ()) -> list[str]:
    """The footer lines of a run that ends now (see :func:`footer_lines`)."""
    return footer_lines(run_record(command, seconds, extra))
