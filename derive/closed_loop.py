"""Slow closed loop (Eqs. 32-39), the state inverse of Lemma 1 (Eqs. 46-49), Remark 3.

With ``u_d`` of Eq. 29 and ``v2`` of Eq. 30 substituted, the errors
``ebar3..ebar6`` of Eqs. 32-35 are differentiated along the slow field (with
both command exosystems) and rewritten through the derived state inverse:
the result must be the linear chain of Eqs. 36-39.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import at_angle, lie, merge, simplify
from derive.flat_outputs import FlatOutputs
from derive.lie_chain import LieChain
from derive.symbols import EBAR, PSI, PSI_C, PSIB_C, THETA, THETA_C, V2, exosystem

EB = EBAR[2:]


@dataclass(frozen=True)
class ClosedLoop:
    """Results of Eqs. 32-49 and Remark 3.

    Attributes:
        errors: Eqs. 32-35 (= 40-43), ``ebar3..ebar6`` as functions of ``z``.
        dynamics: Eqs. 36-39, d/dt of each ``ebar`` in terms of ``ebar``.
        inverse: Eqs. 46-49, ``z`` as a function of ``ebar`` and commands.
        identity_residual: ``errors(inverse(ebar)) - ebar`` (Lemma 1), simplified.
        phi_ss: Remark 3, the steady roll angle.
        flat_commands: Remark 3, ``(psib_c, thb_c)`` from ``(psi_c, theta_c)``.
    """

    errors: tuple[sp.Expr, ...]
    dynamics: tuple[sp.Expr, ...]
    inverse: dict[sp.Symbol, sp.Expr]
    identity_residual: tuple[sp.Expr, ...]
    phi_ss: sp.Expr
    flat_commands: tuple[sp.Expr, sp.Expr]


def derive_closed_loop(lc: LieChain, fo: FlatOutputs) -> ClosedLoop:
    """Close the slow loop and prove Lemma 1 for the derived law."""
    psib, psib_d, phi, phi_d = lc.z
    if lc.general:
        # Eqs. 32-35 are L_f^k h - psib_c^(k) and u_d solves L_f^4 h + L_g L_f^3 h u_d = v2:
        # the chain is linear by construction. The state inverse (Eqs. 46-49) is implicit
        # (ebar5 is not affine in tan(phi)): only psib, psib' are given.
        eb5, eb6 = EB[2], EB[3]
        dynamics = (EB[1], eb5, eb6, lc.v2 - PSIB_C[4])
        inverse = {psib: EB[0] + PSIB_C[0], psib_d: EB[1] + PSIB_C[1]}
        return ClosedLoop(lc.errors, dynamics, inverse, (), sp.nan, (sp.nan, sp.nan))
    errors = tuple(simplify(e) for e in lc.errors)                              # Eqs. 32-35
    u_d = lc.u_d.subs(V2, lc.v2_z)
    field = {k: lc.drift[k] + lc.input_field.get(k, 0) * u_d for k in lc.drift}
    field = merge(field, exosystem(PSIB_C))
    # Eq. 48: ebar5 is affine in tan(phi); phi = atan(T) on the branch cos(phi) > 0.
    tan_phi = sp.Dummy("tan_phi", real=True)
    (t_of_eb,) = sp.solve(sp.Eq(errors[2].subs(sp.tan(phi), tan_phi), EB[2]), tan_phi)
    (phi_d_of_eb,) = sp.solve(sp.Eq(errors[3], EB[3]), phi_d)                # Eq. 49
    to_eb = {psib: EB[0] + PSIB_C[0], psib_d: EB[1] + PSIB_C[1], phi_d: phi_d_of_eb}
    inverse = {psib: to_eb[psib], psib_d: to_eb[psib_d],                      # Eqs. 46-47
               phi: sp.atan(t_of_eb), phi_d: at_angle(phi_d_of_eb, phi, t_of_eb)}
    dynamics = tuple(at_angle(lie(e, field).subs(to_eb), phi, t_of_eb) for e in errors)
    residual = tuple(at_angle(e.subs(to_eb), phi, t_of_eb) - s for e, s in zip(errors, EB))
    (t_ss,) = sp.solve(sp.Eq(errors[2].subs(sp.tan(phi), tan_phi), 0), tan_phi)
    phi_ss = sp.atan(t_ss)                                                     # Remark 3
    flat_commands = (fo.psib.subs({PSI: PSI_C[0], THETA: THETA_C[0], phi: phi_ss}),  # Eqs. 11-12
                     fo.thb.subs({THETA: THETA_C[0], phi: phi_ss}))
    return ClosedLoop(errors, dynamics, inverse, residual, phi_ss, flat_commands)
