"""What every command line of the project shares (stdlib only): the program name as the
user typed it, the package's version, and a parser whose usage errors are one line with
exit status 2 and which answers ``--version``."""
from __future__ import annotations

import argparse
import os
import re
import sys

#: What argparse takes for a negative number rather than an option: also comma lists
#: (``-5,-5,-1``), exponents and complex values (``-1e-3``, ``-1+2j``).
NEGATIVE = re.compile(r"^-\.?\d[\d.,:eE+\-j]*$")


def program_name(script: str, module: str, argv0: str | None = None) -> str:
    """``script`` (e.g. ``heli3dof-sim``) when run as that console script, else ``module``
    (``python -m sim``, also when called from Python)."""
    name = os.path.basename(sys.argv[0] if argv0 is None else argv0)
    return name if name.startswith(script) else module


#: The exit status after Ctrl-C (128 + SIGINT, as a shell reports it).
INTERRUPTED = 130


def interruptible(prog: str, fn, *args) -> int:
    """``fn(*args)``, or, on Ctrl-C, one line naming ``prog`` and exit status 130 (no
    traceback)."""
    try:
        return fn(*args)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return INTERRUPTED


def version() -> str:
    """The installed package's version (its metadata; pyproject.toml in a checkout that
    was never installed)."""
    from importlib import metadata
    from pathlib import Path

    try:
        return metadata.version("heli3dof")
    except metadata.PackageNotFoundError:
        text = (Path(__file__).resolve().parents[1] / "pyproject.toml").read_text()
        return re.search(r'^version = "([^"]+)"', text, re.M).group(1)


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line on stderr, exit status 2, which
    takes values starting with a negative number (``--poles -5,-5,...``) as values, and
    which prints ``PROG VERSION`` for ``--version``."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE
        if self.add_help:
            self.add_argument("--version", action="version", version=f"%(prog)s {version()}")

    def error(self, message: str):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(2)
