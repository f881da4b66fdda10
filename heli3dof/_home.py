"""The installation's own top-level ``generated`` package, even when another one shadows it.

The wheel installs ``generated`` (for ``from generated import controller``) next to
``heli3dof``. A user's own package of that name earlier on ``sys.path`` (a folder
``generated/`` in the working directory, say) wins the plain import; ``heli3dof``
then loads its sibling by path, under the name ``heli3dof.generated``, so that
``heli3dof.controller`` is always this project's. Either way the package is in
``sys.modules`` as ``heli3dof.generated``: the product's own modules import it as
``from heli3dof.generated import ...``, the one guarded path. The generated package imports
only NumPy, so the second copy is complete.
"""
from __future__ import annotations

import importlib
import importlib.util
import sys
from pathlib import Path
from types import ModuleType

HOME = Path(__file__).resolve().parents[1]


def own_package(name: str) -> ModuleType:
    """The package ``name`` installed next to ``heli3dof`` (``import name`` if that is it)."""
    init = HOME / name / "__init__.py"
    alias = f"heli3dof.{name}"
    found = importlib.util.find_spec(name)
    if found is not None and found.origin and Path(found.origin).resolve() == init:
        sys.modules.setdefault(alias, importlib.import_module(name))
    elif alias not in sys.modules:
        spec = importlib.util.spec_from_file_location(alias, init,
                                                      submodule_search_locations=[str(init.parent)])
        if spec is None or not init.is_file():
            raise ImportError(f"heli3dof: its '{name}' package is missing ({init} not found); "
                              "reinstall heli3dof")
        module = importlib.util.module_from_spec(spec)
        sys.modules[alias] = module
        spec.loader.exec_module(module)
    return sys.modules[alias]
