"""Anti-windup of the integral law: conditional integration derived from the law itself.

When the rotors saturate, the input applied to the plant ``u_a`` differs from the
law's output ``u``. Integrating ``z_i`` changes the commanded input at the rate
``(du/dz_i) z_dot_i``; the integrator winds up when that rate points along the
excess ``u - u_a``, i.e. pushes the command further past the limit. The rule
stops integrator ``i`` exactly then:

    z_dot_i^aw = 0        where (u - u_a) . (du/dz_i) z_dot_i > 0,
    z_dot_i^aw = z_dot_i  otherwise (in particular wherever u_a = u).

The law is affine in ``z`` (``z_th`` enters ``v1`` through ``ebar0``, ``z_psi``
enters ``v2``), so ``du/dz`` is a function of the state, commands and gains only.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import simplify
from derive.integral_action import Z_PSI, Z_TH, IntegralLaw
from derive.symbols import U_D, U_S

#: The applied (saturated) input, the rule's extra argument.
UA_S, UA_D = sp.symbols("u_s_applied u_d_applied", real=True)


def push(excess: tuple[sp.Expr, ...], du_dz_i: tuple[sp.Expr, ...], z_dot_i: sp.Expr) -> sp.Expr:
    """``(u - u_a) . (du/dz_i) z_dot_i``: positive where integrating ``z_i`` drives the
    command further past the limit."""
    return sp.Add(*[e * d for e, d in zip(excess, du_dz_i)]) * z_dot_i


def gated(push_i: sp.Expr, z_dot_i: sp.Expr) -> sp.Expr:
    """The rule's ``z_dot_i``: zero where ``push_i > 0``, else ``z_dot_i``."""
    return sp.Piecewise((sp.Integer(0), sp.StrictGreaterThan(push_i, 0)), (z_dot_i, True))


@dataclass(frozen=True)
class AntiWindup:
    """Conditional integration of the integral law.

    Attributes:
        du_dz: Entry ``(j, i)`` is ``d u_j / d z_i`` (``u = (u_s, u_d)``,
            ``z = (z_psi, z_th)``) of the closed-form law (no guards).
        push: ``(u - u_a) . (du/dz_i) z_dot_i`` for each integrator, in the law's
            outputs ``u_s, u_d``, the applied ``u_s_applied, u_d_applied`` and the state.
        z_dot: The rule's integrator rates (:func:`gated`).
    """

    du_dz: sp.Matrix
    push: tuple[sp.Expr, sp.Expr]
    z_dot: tuple[sp.Expr, sp.Expr]


def derive_antiwindup(ia: IntegralLaw) -> AntiWindup:
    """The conditional-integration rule of ``ia``.

    Raises:
        ValueError: If the law is not affine in ``z`` (``du/dz`` would depend on ``z``).
    """
    u, z = (ia.u_s_x, ia.u_d_x), (Z_PSI, Z_TH)
    du_dz = sp.Matrix(2, 2, lambda j, i: simplify(sp.diff(u[j], z[i])))
    if any(e.free_symbols & set(z) for e in du_dz):
        raise ValueError(f"the integral law is not affine in z: du/dz = {du_dz}")
    excess = (U_S - UA_S, U_D - UA_D)
    pushes = tuple(push(excess, tuple(du_dz[:, i]), ia.z_dot[i]) for i in range(2))
    return AntiWindup(du_dz, pushes, tuple(gated(p, zd) for p, zd in zip(pushes, ia.z_dot)))
