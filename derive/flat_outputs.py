"""Flat outputs and the minimum-phase model (Eqs. 11-16).

The flat outputs are found, not assumed: ``psib = psi + a(phi)`` and
``thb = theta + b(phi)`` with ``a, b`` chosen so that ``u_d`` cancels from
their second derivatives, ``a' = -(d psi''/d u_d) / (d phi''/d u_d)``.
The new input ``ubar_s`` (Eq. 13) and the effective gravity ``G`` are then
read off: ``(psib'', thb'' + G)`` must be parallel to the ``u_s`` direction.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import is_zero, lie, simplify
from derive.model import Plant

PSIB, PSIB_D, THB, THB_D, UBAR_S = sp.symbols("psibar psibar_dot thetabar thetabar_dot ubar_s",
                                              real=True)


@dataclass(frozen=True)
class FlatOutputs:
    """Results of Eqs. 11-16.

    Attributes:
        psib: Eq. 11 as a function of the state.
        thb: Eq. 12.
        psib_d: d/dt of Eq. 11 (input-free).
        thb_d: d/dt of Eq. 12.
        ubar_s: Eq. 13, ``ubar_s`` as a function of state and ``u_s``.
        u_s_of_ubar: Eq. 13 solved for ``u_s`` (used by Eq. 55).
        gravity: ``G`` in ``thb'' = ubar_s cos(phi) - G`` (``Omega^2`` for the paper).
        psib_dd: Eq. 15, ``psib''`` in terms of ``ubar_s``.
        thb_dd: Eq. 14, ``thb''`` in terms of ``ubar_s``.
        phi_dd: Eq. 16, the roll dynamics.
    """

    psib: sp.Expr
    thb: sp.Expr
    psib_d: sp.Expr
    thb_d: sp.Expr
    ubar_s: sp.Expr
    u_s_of_ubar: sp.Expr
    gravity: sp.Expr
    psib_dd: sp.Expr
    thb_dd: sp.Expr
    phi_dd: sp.Expr


def _flat_correction(plant: Plant, y: sp.Symbol) -> sp.Expr:
    """``a(phi)`` such that ``(y + a(phi))''`` does not depend on ``u_d``."""
    phi, u_d = plant.roll, plant.u[1]
    ratio = simplify(sp.diff(plant.acc(y), u_d) / sp.diff(plant.acc(phi), u_d))
    if ratio.free_symbols & (set(plant.x) - {phi}):
        raise ValueError(f"no flat output of the form {y} + a(phi): ratio {ratio}")
    return -sp.integrate(ratio, phi)


def derive_flat_outputs(plant: Plant) -> FlatOutputs:
    """Derive Eqs. 11-16 for ``plant``."""
    (psi, theta), phi = plant.outputs, plant.roll
    u_s = plant.u[0]
    f = plant.f
    psib = psi + _flat_correction(plant, psi)
    thb = theta + _flat_correction(plant, theta)
    psib_d, thb_d = simplify(lie(psib, f)), simplify(lie(thb, f))
    psib_dd, thb_dd = simplify(lie(psib_d, f)), simplify(lie(thb_d, f))
    assert all(is_zero(sp.diff(e, plant.u[1])) for e in (psib_dd, thb_dd))
    n1, n2 = sp.diff(psib_dd, u_s), sp.diff(thb_dd, u_s)     # u_s direction
    gravity = simplify((psib_dd * n2 - thb_dd * n1) / n1)
    if gravity.free_symbols & set(plant.x):
        raise ValueError(f"flat-output accelerations have no constant gravity term: {gravity}")
    ubar = simplify((n1 * psib_dd + n2 * (thb_dd + gravity)) / (n1**2 + n2**2))
    u_s_of_ubar = sp.solve(sp.Eq(UBAR_S, ubar), u_s)[0]
    sub = {u_s: u_s_of_ubar}
    return FlatOutputs(psib, thb, psib_d, thb_d, ubar, u_s_of_ubar, gravity,
                       simplify(psib_dd.subs(sub)), simplify(thb_dd.subs(sub)),
                       simplify(plant.acc(phi).subs(sub)))
