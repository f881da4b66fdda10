"""Normal form (Eqs. 4-9): error coordinates, feedback transformation, internal dynamics.

Everything is computed from the plant's vector field: the decoupling matrix
of the outputs ``(psi, theta)``, the feedback transformation that makes the
output errors double integrators, and the internal coordinate ``eta2`` whose
derivative does not depend on the input (the left null space of the input
matrix, in cofactor normalization, which reproduces Eq. 4's ``eta2``).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import is_zero, lie, merge, require_nonzero, simplify
from derive.model import Plant
from derive.symbols import PSI_C, THETA_C, V1, V2, exosystem

E_SYMS = sp.symbols("e1:5", real=True)
ETA_SYMS = sp.symbols("eta1 eta2", real=True)


@dataclass(frozen=True)
class NormalForm:
    """Results of Eqs. 4-9 for one plant.

    Attributes:
        coords: Eq. 4, ``(e1, e2, e3, e4, eta1, eta2)`` as functions of state and commands.
        decoupling: The matrix ``d(psi'', theta'')/d(u_s, u_d)``.
        u_of_v: Eq. 5, the inputs as functions of the new inputs ``(v1, v2)``.
        v_of_u: Eq. 6, the inverse feedback transformation.
        inverse: State as a function of the normal-form coordinates.
        dynamics: Eqs. 7-9, d/dt of each normal-form coordinate symbol.
    """

    coords: tuple[sp.Expr, ...]
    decoupling: sp.Matrix
    u_of_v: tuple[sp.Expr, sp.Expr]
    v_of_u: tuple[sp.Expr, sp.Expr]
    inverse: dict[sp.Symbol, sp.Expr]
    dynamics: dict[sp.Symbol, sp.Expr]


def derive_normal_form(plant: Plant) -> NormalForm:
    """Derive Eqs. 4-9 for ``plant``.

    Raises:
        ValueError: If the decoupling matrix is singular (``epsilon = 0`` for
            the paper's plant), where Eq. 4 is not defined.
    """
    (psi, theta), phi = plant.outputs, plant.roll
    psi_d, theta_d, phi_d = (plant.f[v] for v in (psi, theta, phi))
    field = merge(plant.f, exosystem(PSI_C, THETA_C))
    ydd = sp.Matrix([lie(lie(y, field), field) for y in (psi, theta)])
    u = sp.Matrix(plant.u)
    b = ydd.jacobian(u).applyfunc(simplify)
    det_b = simplify(b.det())
    require_nonzero(det_b, f"det of the decoupling matrix ({det_b})")
    drift = (ydd - b * u).applyfunc(simplify)
    yc2 = sp.Matrix([PSI_C[2], THETA_C[2]])
    v = sp.Matrix([V1, V2])
    v_of_u = (ydd - yc2).applyfunc(simplify)                                # Eq. 6
    u_of_v = (b.adjugate() * (v + yc2 - drift) / det_b).applyfunc(simplify)  # Eq. 5
    e = (psi - PSI_C[0], psi_d - PSI_C[1], theta - THETA_C[0], theta_d - THETA_C[1])
    g_phi = sp.Matrix([[lie(phi_d, field)]]).jacobian(u)
    w = g_phi * b.adjugate()            # left null vector of the input matrix
    eta2 = simplify(-det_b * phi_d + w[0] * e[1] + w[1] * e[3])
    coords = e + (phi, eta2)
    closed = {k: val.subs(dict(zip(plant.u, u_of_v))) for k, val in field.items()}
    assert all(is_zero(sp.diff(lie(eta2, field), ui)) for ui in plant.u), "eta2' depends on u"
    phi_d_of_eta = sp.solve(sp.Eq(ETA_SYMS[1], eta2), phi_d)[0]
    inverse = {psi: E_SYMS[0] + PSI_C[0], psi_d: E_SYMS[1] + PSI_C[1],
               theta: E_SYMS[2] + THETA_C[0], theta_d: E_SYMS[3] + THETA_C[1],
               phi: ETA_SYMS[0], phi_d: phi_d_of_eta}
    inverse[phi_d] = simplify(phi_d_of_eta.subs(inverse))
    syms = E_SYMS + ETA_SYMS
    dynamics = {s: simplify(lie(c, closed).subs(inverse, simultaneous=True))
                for s, c in zip(syms, coords)}
    return NormalForm(coords, b, tuple(u_of_v), tuple(v_of_u), inverse, dynamics)
