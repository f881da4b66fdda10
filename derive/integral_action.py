"""Integral action on the flat-output errors: the two-timescale law with controller state ``z``.

``z = (z_psi, z_th)`` integrates the flat-output errors, ``z' = (psib - psib_c,
thb - thb_c)``. The fast law of Eq. 57 gains ``-ki_th ebar0`` with the scaled
integral ``ebar0 = z_th / eps1^3`` (so that ``eps1 ebar0' = ebar1``, like
Eqs. 19-22), the slow law of Eq. 30 gains ``-ki_psi z_psi``; ``u_s`` and ``u_d``
are then Eqs. 55-56 and 29 of the derived steps. The closed-loop error
dynamics are derived the same way as Eqs. 21-22 and 36-39 and come out one
order higher each. :mod:`derive.integral_offset` shows that a constant model
error leaves no steady offset.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import is_zero, lie, merge, simplify
from derive.dynamic_extension_law import companion_poly
from derive.flat_outputs import UBAR_S, FlatOutputs
from derive.lie_chain import LieChain
from derive.model import Plant
from derive.symbols import EBAR, EPS1, K, PSIB_C, THB_C, V1, V2, exosystem
from derive.two_timescale import EB1, EB2, TwoTimescale

Z_PSI, Z_TH = sp.symbols("z_psi z_th", real=True)
KI_PSI, KI_TH = sp.symbols("ki_psi ki_th", real=True)
EB0 = sp.Symbol("ebar0", real=True)          # z_th / eps1^3
EB3, EB4, EB5, EB6 = EBAR[2:]


@dataclass(frozen=True)
class IntegralLaw:
    """The two-timescale law with integrators, and its closed-loop error dynamics.

    Attributes:
        z_dot: ``(psib - psib_c, thb - thb_c)`` as functions of the state.
        ebar0: The scaled pitch integral ``z_th / eps1^3``.
        v1: Eq. 57 with the integral term, in ``ebar0, ebar1, ebar2``.
        v2: Eq. 30 with the integral term, in ``z_psi, ebar3..ebar6``.
        u_s: Eqs. 55-56 with this ``v1`` (``v1`` kept as a symbol).
        u_d: Eq. 29 with this ``v2`` (``v2`` kept as a symbol).
        u_s_x, u_d_x: The same in closed form: state, ``z`` and commands.
        fast: ``eps1 d/dt (ebar0, ebar1, ebar2)`` of the closed loop, in ``ebar0..ebar2``.
        slow: ``d/dt (z_psi, ebar3..ebar6)`` of the closed slow loop, in ``z_psi, ebar3..ebar6``.
        char_polys: Pitch (fast time) and yaw error polynomials.
    """

    z_dot: tuple[sp.Expr, sp.Expr]
    ebar0: sp.Expr
    v1: sp.Expr
    v2: sp.Expr
    u_s: sp.Expr
    u_d: sp.Expr
    u_s_x: sp.Expr
    u_d_x: sp.Expr
    fast: tuple[sp.Expr, ...]
    slow: tuple[sp.Expr, ...]
    char_polys: tuple[sp.Expr, sp.Expr]


def derive_integral_law(plant: Plant, fo: FlatOutputs, tt: TwoTimescale,
                        lc: LieChain) -> IntegralLaw:
    """Add integrators to the fast and slow loops and close both.

    Raises:
        ValueError: If a closed-loop error derivative still depends on the state.
    """
    if lc.general:
        raise NotImplementedError("the slow model is not -a(commands) tan(phi) (it depends on "
                                  "psib' or on phi otherwise): the integral law is derived for "
                                  "that form only")
    k1, k2, k3, k4, k5, k6 = K
    z_dot = (fo.psib - PSIB_C[0], fo.thb - THB_C[0])
    v1 = tt.v1_ebar - KI_TH * EB0                                               # Eq. 57 + integral
    v2 = lc.v2 - KI_PSI * Z_PSI                                                 # Eq. 30 + integral
    u_s = fo.u_s_of_ubar.subs(UBAR_S, tt.ubar_s)                               # Eqs. 55-56
    # Fast loop, as Eqs. 21-22: along the plant with u_s, the exosystem and z_th' = thb - thb_c.
    ebar = (Z_TH / EPS1**3,) + tt.ebar
    v1_x = v1.subs({EB0: ebar[0], EB1: ebar[1], EB2: ebar[2]})
    field = merge({k: f.subs(plant.u[0], u_s.subs(V1, v1_x)) for k, f in plant.f.items()},
                  exosystem(THB_C), {Z_TH: z_dot[1]})
    theta, theta_d = plant.outputs[1], plant.f[plant.outputs[1]]
    to_ebar = {Z_TH: EPS1**3 * EB0, theta: sp.solve(sp.Eq(ebar[1], EB1), theta)[0]}
    to_ebar[theta_d] = sp.solve(sp.Eq(ebar[2], EB2).subs(to_ebar), theta_d)[0]
    fast = tuple(simplify((EPS1 * lie(e, field)).subs(to_ebar)) for e in ebar)
    # Slow loop, as Eqs. 36-39: along the slow field with u_d of Eq. 29 and z_psi' = ebar3.
    errors = (Z_PSI,) + tuple(lc.errors)
    v2_z = v2.subs(dict(zip((EB3, EB4, EB5, EB6), lc.errors)))
    u_d = lc.u_d.subs(V2, v2_z)
    slow_field = {k: lc.drift[k] + lc.input_field.get(k, 0) * u_d for k in lc.drift}
    slow_field = merge(slow_field, exosystem(PSIB_C), {Z_PSI: lc.errors[0]})
    # Each derivative must be the next error; the last must reduce to v2 - psib_c''''.
    slow = tuple(errors[1:]) + (v2 - PSIB_C[4],)
    for e, s in zip(errors, slow):
        residual = lie(e, slow_field) - s.subs(dict(zip((EB3, EB4, EB5, EB6), lc.errors)))
        if not is_zero(residual):
            raise ValueError(f"slow closed loop with integral is not the linear chain: {residual}")
    state = set(plant.x) | {Z_TH}
    for e in fast:
        if e.free_symbols & state:
            raise ValueError(f"fast closed loop with integral depends on the state: {e}")
    slow_syms = (EB3, EB4, EB5, EB6, sp.expand(v2 - PSIB_C[4]))
    to_x = {lc.z[0]: fo.psib, lc.z[1]: fo.psib_d}
    return IntegralLaw(z_dot, ebar[0], v1, v2, u_s, lc.u_d, u_s.subs(V1, v1_x), u_d.subs(to_x),
                       fast, slow_syms,
                       (companion_poly((KI_TH, k1, k2)), companion_poly((KI_PSI, k3, k4, k5, k6))))
