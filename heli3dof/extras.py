"""Optional dependencies: one clear error naming the extra that provides them."""
from __future__ import annotations

import importlib.util
import sys
from typing import Sequence

from heli3dof.cli import interruptible, program_name

#: The extras of pyproject.toml and what each provides.
EXTRAS = {"derive": "the derivation and code generation (derive, heli3dof-derive)",
          "sim": "the closed-loop simulation and its figures (sim, heli3dof-sim)",
          "identify": "the identification of a rig from its logs (identify, heli3dof-identify)",
          "control": "the python-control systems (heli3dof.iosys)"}

#: The modules each extra installs that heli3dof checks for.
MODULES = {"derive": ("sympy", "casadi", "jinja2"), "sim": ("scipy", "matplotlib"),
           "identify": ("sympy", "scipy", "matplotlib"),
           "control": ("control",)}


class MissingExtra(ImportError):
    """An optional dependency of heli3dof is not installed."""


def require_extra(extra: str, *modules: str) -> None:
    """Raise :class:`MissingExtra` naming ``extra`` if one of ``modules`` is not importable."""
    missing = [m for m in modules if importlib.util.find_spec(m) is None]
    if missing:
        raise MissingExtra(f"{EXTRAS[extra]} needs {', '.join(missing)}: "
                           f"pip install 'heli3dof[{extra}]'")


def sim_main(argv: Sequence[str] | None = None) -> int:
    """``heli3dof-sim``: the simulation command line, or one line naming the missing extra."""
    prog = program_name("heli3dof-sim", "heli3dof-sim")  # called from Python: the script's name
    try:
        from sim.cli.main import main
    except MissingExtra as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    return interruptible(prog, lambda: main(argv, prog=prog))


def derive_main(argv: Sequence[str] | None = None) -> int:
    """``heli3dof-derive``: the derivation's command line, or one line naming the missing extra."""
    try:
        require_extra("derive", *MODULES["derive"])
    except MissingExtra as exc:
        print(f"heli3dof-derive: {exc}", file=sys.stderr)
        return 2
    from derive.__main__ import main
    return interruptible("heli3dof-derive", main, None if argv is None else list(argv))


def identify_main(argv: Sequence[str] | None = None) -> int:
    """``heli3dof-identify``: a rig file from logs, or one line naming the missing extra."""
    prog = program_name("heli3dof-identify", "heli3dof-identify")
    try:
        require_extra("identify", *MODULES["identify"])
    except MissingExtra as exc:
        print(f"{prog}: {exc}", file=sys.stderr)
        return 2
    from identify.cli import main
    return interruptible(prog, main, None if argv is None else list(argv), prog)
