"""Emitted thrust maps, the definitions under Eq. 3: ``thrusts(u, physical)`` and its inverse.

``u_s = l1/I_thetatheta (F1 + F2)`` and ``u_d = d/I_phiphi (F1 - F2)``, solved for the
rotor thrusts by derive.physical. Both functions set ``E_THRUST_LIMIT`` when a
thrust is outside ``[F_min, F_max]`` (the last two entries of ``physical``).
The same shape of function, a clamped forward map and its flagged inverse, serves the
motor voltages (derive.emit.voltage_functions): :func:`clamped_map_spec`,
:func:`flagged_inverse_spec`.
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


def param_flags(positive: tuple[sp.Symbol, ...], lo: sp.Symbol, hi: sp.Symbol) -> tuple:
    """``E_PARAM`` when an entry of ``positive`` is not ``> 0`` or when ``hi < lo``."""
    return tuple((STATUS["E_PARAM"], sp.Le(a, 0)) for a in positive) + (
        (STATUS["E_PARAM"], sp.Lt(hi, lo)),)


def _limit_flags(values, lo: sp.Symbol, hi: sp.Symbol) -> tuple:
    """``E_THRUST_LIMIT`` per value ``v < lo or hi < v`` (strict: a value at a limit is
    inside)."""
    return tuple((STATUS["E_THRUST_LIMIT"], sp.Or(sp.Lt(v, lo), sp.Lt(hi, v))) for v in values)


def _clamp(v: sp.Expr, lo: sp.Symbol, hi: sp.Symbol) -> sp.Expr:
    return sp.Piecewise((lo, sp.Lt(v, lo)), (sp.Piecewise((hi, sp.Lt(hi, v)), (v, True)), True))


def clamped_map_spec(name: str, doc: str, out: tuple[str, tuple[str, str]], raw: tuple, lo: sp.Symbol,
                     hi: sp.Symbol, flags: tuple, rule: str) -> FunctionSpec:
    """``out = clamp(raw, lo, hi)`` of ``u``, ``E_THRUST_LIMIT`` when one was clamped.

    Args:
        out: The output's name and entries (``("F", ("F1", "F2"))``).
        raw: The unclamped outputs, expressions of ``u`` and ``physical``.
        flags: The function's ``E_PARAM`` conditions (:func:`param_flags`).
    """
    tmp = sp.symbols(" ".join(f"{o}_raw" for o in out[1]), real=True)
    return FunctionSpec(name, doc, (("u", (U_S, U_D)), ("physical", ARGS)), out,
                        tuple(zip(tmp, raw)), tuple(_clamp(r, lo, hi) for r in tmp),
                        _limit_flags(tmp, lo, hi) + flags, rule)


def flagged_inverse_spec(name: str, doc: str, arg: tuple[str, tuple], u: tuple, lo: sp.Symbol,
                         hi: sp.Symbol, flags: tuple, rule: str) -> FunctionSpec:
    """``u`` of the actuator values ``arg`` (not clamped; flagged when outside ``[lo, hi]``)."""
    return FunctionSpec(name, doc, (arg, ("physical", ARGS)), ("u", ("u_s", "u_d")), (), u,
                        _limit_flags(arg[1], lo, hi) + flags, rule)


def thrusts_spec() -> FunctionSpec:
    """Rotor thrusts ``F = (F1, F2)`` for ``u``, clamped to ``[F_min, F_max]``."""
    sol = thrusts()
    return clamped_map_spec(
        "thrusts", "Rotor thrusts F = (F1, F2) that produce u (definitions under Eq. 3), "
                   "clamped to [F_min, F_max]; status E_THRUST_LIMIT when one was clamped",
        ("F", ("F1", "F2")), tuple(sol[f].subs(TO_ARGS) for f in (F1, F2)), F_MIN, F_MAX,
        param_flags(ARGS[:4], F_MIN, F_MAX), PARAM_RULE)


def inputs_from_thrusts_spec() -> FunctionSpec:
    """``u = (u_s, u_d)`` produced by the thrusts ``F`` (not clamped; flagged when outside)."""
    return flagged_inverse_spec(
        "inputs_from_thrusts", "Inputs u = (u_s, u_d) produced by the rotor thrusts F "
                               "(definitions under Eq. 3; inverse of thrusts); status "
                               "E_THRUST_LIMIT when an F is outside [F_min, F_max]",
        ("F", (F1, F2)), tuple(INPUTS[s].subs(TO_ARGS) for s in (U_S, U_D)), F_MIN, F_MAX,
        param_flags(ARGS[:4], F_MIN, F_MAX), PARAM_RULE)
