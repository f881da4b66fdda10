"""The laws of a folder emitted by ``python -m derive [--plant P] [--guard-floor V] --out DIR``
(``--law-dir DIR``): every law its NumPy module emits, each with the folder's plant.

A folder of the paper's plant emits all of :data:`sim.model.laws.EMITTED_LAWS` (``printed``
only exists for it); another plant's folder emits those its derivation could build
(the two-timescale law and the baseline always). A folder emitted with
``--guard-floor 1e-12`` gives the laws practically without their singular-state
clamps, for studies that report results with and without them. The module is
loaded by path once per process and folder.
"""
from __future__ import annotations

from pathlib import Path
from types import ModuleType

from sim.model.laws import LAWS, Law, law_of, module_function

_MODULES: dict[str, ModuleType] = {}
_NEEDED = ("controller", "controller_status", "plant", "plant_status", "flat_outputs", "P_NAMES")


def _module(folder: str) -> ModuleType:
    """The folder's emitted NumPy module (cached by resolved path).

    Raises:
        ValueError: One line: no such folder, no emitted law in it, or it does not load.
    """
    key = str(Path(folder).resolve())
    if key in _MODULES:
        return _MODULES[key]
    from sim.model.rig import load_law

    if not Path(folder).is_dir():
        raise ValueError(f"--law-dir {folder}: no such folder")
    try:
        module = load_law(Path(folder))
    except FileNotFoundError:
        raise ValueError(f"--law-dir {folder}: holds no emitted law (no __init__.py; emit "
                         f"one with python -m derive --plant PLANT --out {folder})") from None
    except Exception as exc:  # noqa: BLE001 - any import failure is one line
        raise ValueError(f"--law-dir {folder}: its __init__.py does not load as an emitted "
                         f"law ({type(exc).__name__}: {exc})".splitlines()[0]) from None
    missing = [n for n in _NEEDED if not hasattr(module, n)]
    if missing:
        raise ValueError(f"--law-dir {folder}: holds no emitted law (its module lacks {missing})")
    _MODULES[key] = module
    return module


def c_prefix(folder: str | Path) -> str:
    """The C prefix of a law folder: ``PFX`` of its one ``c/PFX_f32.h``.

    Raises:
        ValueError: The folder's ``c/`` holds no such header, or more than one.
    """
    heads = sorted((Path(folder) / "c").glob("*_f32.h"))
    if len(heads) != 1:
        raise ValueError(f"{Path(folder) / 'c'} holds no emitted C of one prefix (found "
                         f"{len(heads)} *_f32.h headers; emit the folder with "
                         f"heli3dof-derive --out)")
    return heads[0].name[:-len("_f32.h")]


def folder_laws(folder: str) -> tuple[str, ...]:
    """The names of the laws the folder emits, in the order of ``LAWS``.

    Raises:
        ValueError: As :func:`load_folder_law`, for the folder.
    """
    module = _module(folder)
    return tuple(n for n in LAWS if hasattr(module, module_function(n))
                 and hasattr(module, module_function(n) + "_status"))


def load_folder_law(folder: str, name: str = "two-timescale") -> Law:
    """Law ``name`` of the folder, on the folder's plant.

    Raises:
        ValueError: One line: the folder holds no emitted law, its module does not load,
            ``name`` is not a law, or the folder does not emit it.
    """
    if name not in LAWS:
        raise ValueError(f"unknown law {name!r}; choose one of {list(LAWS)}")
    available = folder_laws(folder)
    if name not in available:
        raise ValueError(f"--law-dir {folder} emits no {module_function(name)}: --law {name} "
                         f"is not available with it (it emits {list(available)})")
    return law_of(_module(folder), name, folder=str(folder))
