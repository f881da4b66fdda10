"""The control laws a closed-loop run can use.

A static law is ``u = function(x, command, p)``; a stateful one (the comparison
controllers) is ``u, s_dot = function(x, s, ref, p)`` with a controller state
``s`` of ``n_state`` entries that the run integrates with the plant: ``xi =
(ubar_s, ubar_s')`` of the dynamic extension, started by ``dynext_init``, and the
error integrals ``z`` of the integral law and the angle-error integrals of the LQR
law (``lqr-integral``, the rig vendor's lab controller, :mod:`sim.model.lqr_law`,
the one law not from the generated package), both started at 0. Each law comes with its
status function (the C status bits per row) and the kind of command it takes:
the flat-output ``ref`` (10 entries) or the original-output ``cmd`` (6, the
baseline of Eq. 5).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from heli3dof import generated
from heli3dof.generated import E_NONFINITE, E_OVERFLOW, E_PARAM, UBAR_MIN

_LAWS = {  # name -> (generated function, command kind, controller states, start function)
    "two-timescale": ("controller", "ref", 0, None),
    "printed": ("printed_controller", "ref", 0, None),  # Eq. 58 as printed: the wrong-sign law
    "baseline": ("baseline", "cmd", 0, None),
    "dynext": ("dynext_controller", "ref", 2, "dynext_init"),  # Remark 1, xi = (ubar_s, ubar_s')
    "integral": ("integral_controller", "ref", 2, None),  # z = error integrals, z(0) = 0
    "lqr-integral": ("lqr_controller", "ref", 2, None),  # sim.model.lqr_law, z(0) = 0
}
LAWS = tuple(_LAWS)


@dataclass(frozen=True)
class Law:
    """A control law of the generated package.

    Attributes:
        name: Command-line name (one of ``LAWS``).
        function: The generated function, batched over rows.
        status: The matching ``<function>_status`` (C status bits per row).
        kind: "ref" (flat-output command, 10) or "cmd" (original outputs, 6).
        n_state: Controller states (0 for a static law).
        init: ``s0 = init(x, ref, p)`` for a stateful law started from the plant state,
            None if it starts at s = 0.
        plant, plant_status: The plant ``x' = plant(x, u, p)`` the law was derived for
            (with the law's ``p``), and its status function.
        flat_outputs: ``(psib, psib', thb, thb') = flat_outputs(x, p)`` of that plant.
        p_names: The entries of the law's parameter vector (its module's ``P_NAMES``).
        folder: The folder of a law emitted with ``python -m derive --out`` (``--law-dir``),
            None for the laws of the generated package.
    """

    name: str
    function: Callable[..., np.ndarray]
    status: Callable[..., np.ndarray]
    kind: str
    n_state: int = 0
    init: Callable[..., np.ndarray] | None = None
    plant: Callable[..., np.ndarray] = generated.plant
    plant_status: Callable[..., np.ndarray] = generated.plant_status
    flat_outputs: Callable[..., np.ndarray] = generated.flat_outputs
    p_names: tuple = tuple(generated.P_NAMES)
    folder: str | None = None

    @property
    def label(self) -> str:
        """The name, and the folder of an emitted law (``--law-dir``)."""
        return self.name if self.folder is None else f"{self.name} law of {self.folder}"

    def start(self, x: np.ndarray, c: np.ndarray, p: np.ndarray) -> np.ndarray:
        """The controller state at t = 0 for rows x (R, 6), shape (R, n_state)."""
        if self.init is None:
            return np.zeros((len(x), self.n_state))
        return guarded(self.init, getattr(generated, self.init.__name__ + "_status"), x, c, p)

    def evaluate(self, x: np.ndarray, s: np.ndarray, c: np.ndarray,
                 p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(u, s_dot)`` of rows that may have blown up (those come back NaN, see
        :func:`guarded`); ``s_dot`` is (R, 0) for a static law."""
        if not self.n_state:
            return guarded(self.function, self.status, x, c, p), s
        out = guarded(lambda *a: np.concatenate(self.function(*a), axis=-1), self.status,
                      x, s, c, p)
        return out[:, :2], out[:, 2:]

    def singular(self, s: np.ndarray) -> np.ndarray:
        """Rows whose controller state makes the law singular: the dynamic extension's
        ``|ubar_s| = |xi[0]| < UBAR_MIN`` (status bit 64); none for the other laws."""
        if self.name != "dynext":
            return np.zeros(len(s), dtype=bool)
        return np.abs(s[:, 0]) < UBAR_MIN

    def status_of(self, x: np.ndarray, s: np.ndarray, c: np.ndarray, p: np.ndarray):
        """Status bits of rows of states x and controller states s."""
        return self.status(x, s, c, p) if self.n_state else self.status(x, c, p)


def get_law(name: str) -> Law:
    """Returns the named law.

    Raises:
        ValueError: Unknown name (the message lists the available ones), or
            ``lqr-integral`` without python-control (the message names the extra).
    """
    if name not in LAWS:
        raise ValueError(f"unknown law {name!r}; choose one of {list(LAWS)}")
    fn, kind, n_state, init = _LAWS[name]
    if name == "lqr-integral":
        from sim.model import lqr, lqr_law

        lqr.require_control()
        return Law(name, lqr_law.lqr_controller, lqr_law.lqr_controller_status, kind, n_state,
                   p_names=lqr_law.P_NAMES)
    return Law(name, getattr(generated, fn), getattr(generated, fn + "_status"), kind, n_state,
               getattr(generated, init) if init else None)


_FOLDER_LAWS: dict = {}
_NEEDED = ("controller", "controller_status", "plant", "plant_status", "flat_outputs", "P_NAMES")


def folder_law(folder: str, name: str = "two-timescale") -> Law:
    """The two-timescale law of a folder emitted by ``python -m derive --plant P --out folder``,
    with that folder's plant (its NumPy module, loaded by path; read once per process).

    Raises:
        ValueError: One line: the folder holds no emitted law, the module does not load,
            or ``name`` is not the two-timescale law.
    """
    if name != "two-timescale":
        raise ValueError(f"--law-dir simulates the two-timescale law of the folder; "
                         f"--law {name} is not available with it")
    key = str(Path(folder).resolve())
    if key not in _FOLDER_LAWS:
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
            raise ValueError(f"--law-dir {folder}: holds no emitted law (its module lacks "
                             f"{missing})")
        _FOLDER_LAWS[key] = Law("two-timescale", module.controller, module.controller_status,
                                "ref", plant=module.plant, plant_status=module.plant_status,
                                flat_outputs=module.flat_outputs,
                                p_names=tuple(module.P_NAMES), folder=str(folder))
    return _FOLDER_LAWS[key]


def guarded(function: Callable[..., np.ndarray], status: Callable[..., np.ndarray],
            *args: np.ndarray) -> np.ndarray:
    """Evaluates a generated function on a batch whose rows may have blown up.

    The generated functions reject a whole batch when one row is non-finite or
    overflows (at states of order 1e200 the status can also carry the invalid-
    parameter bit: the parameters are checked before simulating, so that bit
    means a blown-up row here). Such rows are found with the status function,
    evaluated at a zero state instead, and returned as NaN (the caller marks
    them lost); all other rows are exactly what ``function`` returns for them.

    Args:
        function: A generated function; its first argument is per row (N, k).
        status: Its status function.
        *args: The arguments; the first must be 2-D and the last is ``p``.
    """
    try:
        return function(*args)
    except ValueError:
        bits = np.atleast_1d(status(*args))
        bad = (bits & (E_NONFINITE | E_PARAM | E_OVERFLOW)) != 0
        if not np.any(bad):
            raise
        safe = [np.where(bad[:, None], 0.0, a) if a.ndim == 2 else a for a in args[:-1]]
        out = function(*safe, args[-1])
        out[bad] = np.nan
        return out
