"""Emitted motor-voltage maps: ``voltages(u, physical)`` and ``inputs_from_voltages``.

Each rotor's thrust is ``F = K_f V`` (``physical[6]``), so the voltages of ``u`` are the
thrusts of the input map under Eq. 3 (derive.physical.thrusts) divided by ``K_f``,
clamped to the amplifier's range ``[V_min, V_max]`` (``physical[7..8]``). Where
``V_min < 0`` a rotor pushes both ways (reverse thrust). ``F_min, F_max`` are the
thrust functions' limits and play no part here.
"""
from __future__ import annotations

import sympy as sp

from derive.emit.contract import STATUS
from derive.emit.spec import FunctionSpec
from derive.emit.thrust_functions import ARGS, TO_ARGS
from derive.physical import F1, F2, INPUTS, thrusts
from derive.symbols import U_D, U_S

K_F, V_MIN, V_MAX = ARGS[6], ARGS[7], ARGS[8]
#: The voltages as arguments of inputs_from_voltages.
VOLTS = sp.symbols("V1 V2", real=True)
PARAM_RULE = ("physical[0..3] (l1, d, I_thetatheta, I_phiphi) and physical[6] (K_f) must be > 0 "
              "and V_min <= V_max")
_PARAM_FLAGS = tuple((STATUS["E_PARAM"], sp.Le(a, 0)) for a in ARGS[:4] + (K_F,)) + (
    (STATUS["E_PARAM"], sp.Lt(V_MAX, V_MIN)),)


def _outside(v: sp.Expr) -> sp.Basic:
    """``v < V_min or V_max < v`` (strict: a voltage at a limit is inside)."""
    return sp.Or(sp.Lt(v, V_MIN), sp.Lt(V_MAX, v))


def _clamp(v: sp.Expr) -> sp.Expr:
    return sp.Piecewise((V_MIN, sp.Lt(v, V_MIN)), (sp.Piecewise((V_MAX, sp.Lt(V_MAX, v)), (v, True)), True))


def voltages_spec() -> FunctionSpec:
    """Motor voltages ``V = (V1, V2)`` for ``u``, clamped to ``[V_min, V_max]``."""
    sol = thrusts()
    raw = sp.symbols("V1_raw V2_raw", real=True)
    steps = tuple((r, sol[f].subs(TO_ARGS) / K_F) for r, f in zip(raw, (F1, F2)))
    return FunctionSpec(
        "voltages", "Motor voltages V = (V1, V2) that produce u (F = K_f V, definitions under "
                    "Eq. 3), clamped to [V_min, V_max]; status E_THRUST_LIMIT when one was clamped",
        (("u", (U_S, U_D)), ("physical", ARGS)), ("V", ("V1", "V2")), steps,
        tuple(_clamp(r) for r in raw),
        ((STATUS["E_THRUST_LIMIT"], _outside(raw[0])), (STATUS["E_THRUST_LIMIT"], _outside(raw[1])))
        + _PARAM_FLAGS, PARAM_RULE)


def inputs_from_voltages_spec() -> FunctionSpec:
    """``u`` produced by the voltages ``V`` (not clamped; flagged when outside the range)."""
    to_volts = {F1: K_F * VOLTS[0], F2: K_F * VOLTS[1]}
    return FunctionSpec(
        "inputs_from_voltages", "Inputs u = (u_s, u_d) produced by the motor voltages V "
                                "(F = K_f V; inverse of voltages); status E_THRUST_LIMIT when "
                                "a V is outside [V_min, V_max]",
        (("V", VOLTS), ("physical", ARGS)), ("u", ("u_s", "u_d")), (),
        tuple(INPUTS[s].subs(TO_ARGS).subs(to_volts) for s in (U_S, U_D)),
        ((STATUS["E_THRUST_LIMIT"], _outside(VOLTS[0])), (STATUS["E_THRUST_LIMIT"], _outside(VOLTS[1])))
        + _PARAM_FLAGS, PARAM_RULE)
