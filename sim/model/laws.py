"""The control laws a closed-loop run can use, all taken from one emitted NumPy module:
the generated package, or a folder emitted by ``python -m derive --out DIR``
(:mod:`sim.model.folder_laws`, ``--law-dir``).

A static law is ``u = function(x, command, p)``; a stateful one (the comparison
controllers) is ``u, s_dot = function(x, s, ref, p)`` with a controller state
``s`` of ``n_state`` entries that the run integrates with the plant: ``xi =
(ubar_s, ubar_s')`` of the dynamic extension, started by ``dynext_init``, and the
error integrals ``z`` of the integral law and the angle-error integrals of the LQR
law (``lqr-integral``, the rig vendor's lab controller, :mod:`sim.model.lqr_law`,
the one law not from an emitted module), all started at 0. ``integral-aw`` is the
integral law with its anti-windup rule (``integral_antiwindup``, conditional
integration): under thrust limits the run passes it the applied input at every
evaluation and integrates the rule's ``z_dot``. Each law comes with its
status function (the C status bits per row) and the kind of command it takes:
the flat-output ``ref`` (10 entries) or the original-output ``cmd`` (6, the
baseline of Eq. 5).
"""
from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType
from typing import Callable

import numpy as np

from heli3dof import generated
from heli3dof.generated import E_NONFINITE, E_OVERFLOW, E_PARAM, UBAR_MIN

_LAWS = {  # name -> (generated function, command kind, controller states, start function[,
    #           anti-windup rule])
    "two-timescale": ("controller", "ref", 0, None),
    "printed": ("printed_controller", "ref", 0, None),  # Eq. 58 as printed: the wrong-sign law
    "baseline": ("baseline", "cmd", 0, None),
    "dynext": ("dynext_controller", "ref", 2, "dynext_init"),  # Remark 1, xi = (ubar_s, ubar_s')
    "integral": ("integral_controller", "ref", 2, None),  # z = error integrals, z(0) = 0
    "integral-aw": ("integral_controller", "ref", 2, None, "integral_antiwindup"),
    "lqr-integral": ("lqr_controller", "ref", 2, None),  # sim.model.lqr_law, z(0) = 0
}
#: The laws whose parameters are the integral law's (eps1, k1..k6, ki_psi, ki_th).
INTEGRAL_LAWS = ("integral", "integral-aw")
LAWS = tuple(_LAWS)
#: The laws an emitted module holds (all but the LQR law, which sim.model.lqr designs).
EMITTED_LAWS = tuple(n for n in LAWS if n != "lqr-integral")
#: The tuning entries of each law's ``p`` after the plant's parameters (the module's
#: ``P_NAMES`` holds the main law's: the plant's, then ``eps1, k1..k6``).
TUNING = {"dynext": ("a0", "a1", "a2", "a3", "b0", "b1", "b2", "b3"),
          "integral": ("eps1", "k1", "k2", "k3", "k4", "k5", "k6", "ki_psi", "ki_th")}
TUNING["integral-aw"] = TUNING["integral"]
_MAIN_TUNING = ("eps1", "k1", "k2", "k3", "k4", "k5", "k6")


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
        init_status: The status function of ``init``.
        plant, plant_status: The plant ``x' = plant(x, u, p)`` the law was derived for
            (``p`` with the entries ``plant_p_names``), and its status function.
        flat_outputs: ``(psib, psib', thb, thb') = flat_outputs(x, p)`` of that plant.
        p_names: The entries of the law's own parameter vector.
        plant_p_names: The entries of the plant's ``p`` (the module's ``P_NAMES``: the
            plant's parameters, then the main law's ``eps1, k1..k6``).
        ubar_min: The module's ``UBAR_MIN`` (the dynamic extension's singular rule).
        folder: The folder of a law emitted with ``python -m derive --out`` (``--law-dir``),
            None for the laws of the generated package.
        antiwindup: ``s_dot = antiwindup(x, s, ref, p, u_applied)``, the rule that replaces
            the law's ``s_dot`` where the applied input differs from the law's, and its
            status function (``antiwindup_status``); None: none.
        module: The emitted module the law comes from, whose estimators and lag command
            run with it in the rig loop (its plant's; None: the generated package).
    """

    name: str
    function: Callable[..., np.ndarray]
    status: Callable[..., np.ndarray]
    kind: str
    n_state: int = 0
    init: Callable[..., np.ndarray] | None = None
    init_status: Callable[..., np.ndarray] | None = None
    plant: Callable[..., np.ndarray] = generated.plant
    plant_status: Callable[..., np.ndarray] = generated.plant_status
    flat_outputs: Callable[..., np.ndarray] = generated.flat_outputs
    p_names: tuple = tuple(generated.P_NAMES)
    plant_p_names: tuple = tuple(generated.P_NAMES)
    ubar_min: float = UBAR_MIN
    folder: str | None = None
    antiwindup: Callable[..., np.ndarray] | None = None
    antiwindup_status: Callable[..., np.ndarray] | None = None
    module: ModuleType | None = None

    @property
    def label(self) -> str:
        """The name, and the folder of an emitted law (``--law-dir``)."""
        return self.name if self.folder is None else f"{self.name} law of {self.folder}"

    def start(self, x: np.ndarray, c: np.ndarray, p: np.ndarray) -> np.ndarray:
        """The controller state at t = 0 for rows x (R, 6), shape (R, n_state)."""
        if self.init is None:
            return np.zeros((len(x), self.n_state))
        return guarded(self.init, self.init_status, x, c, p)

    def evaluate(self, x: np.ndarray, s: np.ndarray, c: np.ndarray,
                 p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(u, s_dot)`` of rows that may have blown up (those come back NaN, see
        :func:`guarded`); ``s_dot`` is (R, 0) for a static law."""
        if not self.n_state:
            return guarded(self.function, self.status, x, c, p), s
        out = guarded(lambda *a: np.concatenate(self.function(*a), axis=-1), self.status,
                      x, s, c, p)
        return out[:, :2], out[:, 2:]

    def antiwindup_rates(self, x: np.ndarray, s: np.ndarray, c: np.ndarray, p: np.ndarray,
                         u_applied: np.ndarray) -> np.ndarray:
        """The anti-windup rule's ``s_dot`` for rows given the input ``u_applied`` (R, 2)
        the rotors deliver (blown-up rows come back NaN, see :func:`guarded`)."""
        rule, status = self.antiwindup, self.antiwindup_status
        return guarded(lambda *a: rule(*a[:3], a[4], a[3]), lambda *a: status(*a[:3], a[4], a[3]),
                       x, s, c, u_applied, p)  # p last, as guarded wants it

    def singular(self, s: np.ndarray) -> np.ndarray:
        """Rows whose controller state makes the law singular: the dynamic extension's
        ``|ubar_s| = |xi[0]| < UBAR_MIN`` (the module's, :attr:`ubar_min`); none for the
        other laws."""
        if self.name != "dynext":
            return np.zeros(len(s), dtype=bool)
        return np.abs(s[:, 0]) < self.ubar_min

    def status_of(self, x: np.ndarray, s: np.ndarray, c: np.ndarray, p: np.ndarray):
        """Status bits of rows of states x and controller states s."""
        return self.status(x, s, c, p) if self.n_state else self.status(x, c, p)


def get_law(name: str) -> Law:
    """Returns the named law of the generated package.

    Raises:
        ValueError: Unknown name (the message lists the available ones), or
            ``lqr-integral`` without python-control (the message names the extra).
    """
    if name not in LAWS:
        raise ValueError(f"unknown law {name!r}; choose one of {list(LAWS)}")
    if name == "lqr-integral":
        from sim.model import lqr, lqr_law

        lqr.require_control()
        return Law(name, lqr_law.lqr_controller, lqr_law.lqr_controller_status, "ref", 2,
                   p_names=lqr_law.P_NAMES)
    return law_of(generated, name)


def module_function(name: str) -> str:
    """The emitted function of law ``name`` (``controller``, ``dynext_controller`` ...)."""
    return _LAWS[name][0]


def law_of(module: ModuleType, name: str, folder: str | None = None) -> Law:
    """Law ``name`` of an emitted NumPy module (which must define its functions)."""
    fn, kind, n_state, init, *aw = _LAWS[name]
    main = tuple(module.P_NAMES)
    plant_names = tuple(n for n in main if n not in _MAIN_TUNING)
    p_names = plant_names + TUNING["dynext"] if name == "dynext" else (
        main + ("ki_psi", "ki_th") if name in INTEGRAL_LAWS else main)
    return Law(name, getattr(module, fn), getattr(module, fn + "_status"), kind, n_state,
               getattr(module, init) if init else None,
               getattr(module, init + "_status") if init else None,
               plant=module.plant, plant_status=module.plant_status,
               flat_outputs=module.flat_outputs, p_names=p_names, plant_p_names=main,
               ubar_min=float(getattr(module, "UBAR_MIN", UBAR_MIN)), folder=folder,
               antiwindup=getattr(module, aw[0]) if aw else None,
               antiwindup_status=getattr(module, aw[0] + "_status") if aw else None,
               module=module)


def folder_law(folder: str, name: str = "two-timescale") -> Law:
    """Law ``name`` of a folder emitted by ``python -m derive [--plant P] --out folder``, with
    that folder's plant (see :func:`sim.model.folder_laws.load_folder_law`).

    Raises:
        ValueError: One line: the folder holds no emitted law, the module does not load,
            or it does not emit law ``name``.
    """
    from sim.model.folder_laws import load_folder_law

    return load_folder_law(folder, name)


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
