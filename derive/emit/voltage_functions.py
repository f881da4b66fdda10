"""Emitted motor-voltage maps: ``voltages(u, physical)`` and ``inputs_from_voltages``.

Each rotor's thrust is ``F = K_f V`` (``physical[6]``), so the voltages of ``u`` are the
thrusts of the input map under Eq. 3 (derive.physical.thrusts) divided by ``K_f``,
clamped to the amplifier's range ``[V_min, V_max]`` (``physical[7..8]``). Where
``V_min < 0`` a rotor pushes both ways (reverse thrust). ``F_min, F_max`` are the
thrust functions' limits and play no part here.
"""
from __future__ import annotations

import sympy as sp

from derive.emit.spec import FunctionSpec
from derive.emit.thrust_functions import (ARGS, TO_ARGS, clamped_map_spec, flagged_inverse_spec,
                                          param_flags)
from derive.physical import F1, F2, INPUTS, thrusts
from derive.symbols import U_D, U_S

K_F, V_MIN, V_MAX = ARGS[6], ARGS[7], ARGS[8]
#: The voltages as arguments of inputs_from_voltages.
VOLTS = sp.symbols("V1 V2", real=True)
PARAM_RULE = ("physical[0..3] (l1, d, I_thetatheta, I_phiphi) and physical[6] (K_f) must be > 0 "
              "and V_min <= V_max")
_PARAM_FLAGS = param_flags(ARGS[:4] + (K_F,), V_MIN, V_MAX)


def voltages_spec() -> FunctionSpec:
    """Motor voltages ``V = (V1, V2)`` for ``u``, clamped to ``[V_min, V_max]``."""
    sol = thrusts()
    return clamped_map_spec(
        "voltages", "Motor voltages V = (V1, V2) that produce u (F = K_f V, definitions under "
                    "Eq. 3), clamped to [V_min, V_max]; status E_THRUST_LIMIT when one was clamped",
        ("V", ("V1", "V2")), tuple(sol[f].subs(TO_ARGS) / K_F for f in (F1, F2)), V_MIN, V_MAX,
        _PARAM_FLAGS, PARAM_RULE)


def inputs_from_voltages_spec() -> FunctionSpec:
    """``u`` produced by the voltages ``V`` (not clamped; flagged when outside the range)."""
    to_volts = {F1: K_F * VOLTS[0], F2: K_F * VOLTS[1]}
    return flagged_inverse_spec(
        "inputs_from_voltages", "Inputs u = (u_s, u_d) produced by the motor voltages V "
                                "(F = K_f V; inverse of voltages); status E_THRUST_LIMIT when "
                                "a V is outside [V_min, V_max]",
        ("V", VOLTS), tuple(INPUTS[s].subs(TO_ARGS).subs(to_volts) for s in (U_S, U_D)),
        V_MIN, V_MAX, _PARAM_FLAGS, PARAM_RULE)
