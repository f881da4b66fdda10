"""Emitted thrust maps, the definitions under Eq. 3: ``thrusts(u, physical)`` and its inverse.

``u_s = l1/I_thetatheta (F1 + F2)`` and ``u_d = d/I_phiphi (F1 - F2)``, solved for the
rotor thrusts by derive.physical. Both functions set ``E_THRUST_LIMIT`` when a
thrust is outside ``[F_min, F_max]`` (the last two entries of ``physical``).
"""
from __future__ import annotations

import sympy as sp

from derive.emit.contract import STATUS
from derive.emit.spec import FunctionSpec
from derive.physical import F1, F2, INPUTS, PHYSICAL, PHYSICAL_NAMES, thrusts
from derive.symbols import U_D, U_S

#: ``physical`` as emitted-function arguments (real symbols: the positivity of the
#: derivation's symbols is checked at run time, status E_PARAM).
ARGS = tuple(sp.Symbol(n, real=True) for n in PHYSICAL_NAMES)
TO_ARGS = dict(zip(PHYSICAL, ARGS))
F_MIN, F_MAX = ARGS[4], ARGS[5]
PARAM_RULE = "physical[0..3] (l1, d, I_thetatheta, I_phiphi) must be > 0 and F_min <= F_max"
_PARAM_FLAGS = tuple((STATUS["E_PARAM"], sp.Le(a, 0)) for a in ARGS[:4]) + (
    (STATUS["E_PARAM"], sp.Lt(F_MAX, F_MIN)),)


def _outside(f: sp.Expr) -> sp.Basic:
    """``f < F_min or F_max < f`` (strict: a thrust at a limit is inside)."""
    return sp.Or(sp.Lt(f, F_MIN), sp.Lt(F_MAX, f))


def _clamp(f: sp.Expr) -> sp.Expr:
    return sp.Piecewise((F_MIN, sp.Lt(f, F_MIN)), (sp.Piecewise((F_MAX, sp.Lt(F_MAX, f)), (f, True)), True))


def thrusts_spec() -> FunctionSpec:
    """Rotor thrusts ``F = (F1, F2)`` for ``u``, clamped to ``[F_min, F_max]``."""
    sol = thrusts()
    raw = sp.symbols("F1_raw F2_raw", real=True)
    steps = tuple((r, sol[f].subs(TO_ARGS)) for r, f in zip(raw, (F1, F2)))
    return FunctionSpec(
        "thrusts", "Rotor thrusts F = (F1, F2) that produce u (definitions under Eq. 3), "
                   "clamped to [F_min, F_max]; status E_THRUST_LIMIT when one was clamped",
        (("u", (U_S, U_D)), ("physical", ARGS)), ("F", ("F1", "F2")), steps,
        tuple(_clamp(r) for r in raw),
        ((STATUS["E_THRUST_LIMIT"], _outside(raw[0])), (STATUS["E_THRUST_LIMIT"], _outside(raw[1])))
        + _PARAM_FLAGS, PARAM_RULE)


def inputs_from_thrusts_spec() -> FunctionSpec:
    """``u = (u_s, u_d)`` produced by the thrusts ``F`` (not clamped; flagged when outside)."""
    return FunctionSpec(
        "inputs_from_thrusts", "Inputs u = (u_s, u_d) produced by the rotor thrusts F "
                               "(definitions under Eq. 3; inverse of thrusts); status "
                               "E_THRUST_LIMIT when an F is outside [F_min, F_max]",
        (("F", (F1, F2)), ("physical", ARGS)), ("u", ("u_s", "u_d")), (),
        tuple(INPUTS[s].subs(TO_ARGS) for s in (U_S, U_D)),
        ((STATUS["E_THRUST_LIMIT"], _outside(F1)), (STATUS["E_THRUST_LIMIT"], _outside(F2)))
        + _PARAM_FLAGS, PARAM_RULE)
