"""Flat outputs and the minimum-phase model (Eqs. 11-16).

The flat outputs are found, not assumed: ``psib = psi + a(phi)`` and
``thb = theta + b(phi)`` with ``a, b`` chosen so that ``u_d`` cancels from
their second derivatives, ``a' = -(d psi''/d u_d) / (d phi''/d u_d)``.
The new input ``ubar_s`` (Eq. 13) and the effective gravity ``G`` are then
read off: ``(psib'', thb'' + G)`` must be parallel to the ``u_s`` direction.

Generalization (a rig whose gravity and yaw gain depend on the pitch): where
the ratio depends on other coordinates as well, ``a`` is integrated in ``phi``
with them held; the ``u_d`` it leaves in ``(y + a)''`` is one order of ``epsilon``
higher and is integrated away the same way, pass after pass, up to the order set
(``--order``); what is left is neglected and recorded (:mod:`derive.neglect`). Where no constant ``G`` exists, ``G(q)`` is the
gravity of ``thb''`` at rest and ``ubar_s`` absorbs the velocity terms.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import is_zero, lie, require_nonzero, simplification, simplify
from derive.model import Plant
from derive.neglect import DEFAULT_ORDER, EXACT, MAX_ORDER, Neglected, epsilon_order, neglect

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
        neglected: Terms dropped from ``psib''``, ``thb''`` (empty for the paper's plant).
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
    neglected: tuple[Neglected, ...] = ()


STEP = "flat outputs (Eqs. 11-12)"


def _flat_correction(plant: Plant, y: sp.Symbol, order: int) -> tuple[sp.Expr, int]:
    """``a(q)`` such that ``(y + a)''`` does not depend on ``u_d`` (to the order returned).

    The first correction integrates the ``u_d`` ratio in ``phi``. Where the ratio depends
    on other coordinates as well, ``u_d`` is left in ``(y + a)''`` at a higher order of
    ``epsilon``; each further pass integrates that remainder in ``phi`` (the other
    coordinates held) and raises its order by one, until it is above ``order`` (at least
    the first correction is kept: it is the paper's structure).

    Returns:
        ``a`` and the order of ``epsilon`` to which ``u_d`` must cancel: exact
        (``0``) when the ratio depends on ``phi`` alone.
    """
    phi, u_d = plant.roll, plant.u[1]
    gain = sp.diff(plant.acc(phi), u_d)
    ratio = simplify(sp.diff(plant.acc(y), u_d) / gain)
    others = ratio.free_symbols & (set(plant.x) - {phi})
    if others & set(plant.qd):
        raise ValueError(f"{STEP}: no flat output of the form {y} + a(q): the u_d ratio "
                         f"{ratio} depends on the rates {sorted(map(str, others))}")
    a = -sp.integrate(ratio, phi)
    if not others:
        return a, 0
    keep = max(order, epsilon_order(ratio))
    f = plant.f
    for _ in range(MAX_ORDER):
        rest = simplify(sp.diff(lie(lie(y + a, f), f), u_d))
        if is_zero(rest) or epsilon_order(rest) > keep:
            break
        if rest.free_symbols & set(plant.qd):
            break                                   # not a correction a(q): stop here
        a = a - sp.integrate(simplify(rest / gain), phi)
    return a, keep + 1


def derive_flat_outputs(plant: Plant, order: int = DEFAULT_ORDER) -> FlatOutputs:
    """Derive Eqs. 11-16 for ``plant``; corrections are kept up to ``epsilon^order``."""
    with simplification(plant.light):
        return _derive_flat_outputs(plant, order)


def _derive_flat_outputs(plant: Plant, order: int) -> FlatOutputs:
    (psi, theta), phi = plant.outputs, plant.roll
    u_s = plant.u[0]
    f = plant.f
    (a_psi, order_psi), (a_theta, order_theta) = (_flat_correction(plant, y, order) for y in (psi, theta))
    psib, thb = psi + a_psi, theta + a_theta
    psib_d, thb_d = simplify(lie(psib, f)), simplify(lie(thb, f))
    psib_dd, thb_dd = simplify(lie(psib_d, f)), simplify(lie(thb_d, f))
    u_d, dropped = plant.u[1], []
    if order_psi or order_theta:                    # u_d cancels to an order of epsilon only
        accs = []
        for name, acc, order in (("psib''", psib_dd, order_psi), ("thb''", thb_dd, order_theta)):
            rest = simplify(sp.diff(acc, u_d))
            dropped.append(neglect(STEP, f"u_d coefficient of {name}", rest, order or EXACT))
            accs.append(simplify(acc - rest * u_d))
        psib_dd, thb_dd = accs
    assert all(is_zero(sp.diff(e, u_d)) for e in (psib_dd, thb_dd))
    n1, n2 = sp.diff(psib_dd, u_s), sp.diff(thb_dd, u_s)     # u_s direction
    gravity = simplify((psib_dd * n2 - thb_dd * n1) / n1)
    if gravity.free_symbols & set(plant.x):
        # No constant G: the gravity of thb'' at rest, ubar_s absorbs the rate terms.
        require_nonzero(n2, f"{STEP}, Eq. 13: the u_s coefficient of thb''")
        rest = thb_dd.subs(u_s, 0)
        gravity = simplify(-rest.subs({v: 0 for v in plant.qd}))
        ubar = simplify(u_s + (rest + gravity) / n2)
    else:
        ubar = simplify((n1 * psib_dd + n2 * (thb_dd + gravity)) / (n1**2 + n2**2))
    u_s_of_ubar = sp.solve(sp.Eq(UBAR_S, ubar), u_s)[0]
    sub = {u_s: u_s_of_ubar}
    return FlatOutputs(psib, thb, psib_d, thb_d, ubar, u_s_of_ubar, gravity,
                       simplify(psib_dd.subs(sub)), simplify(thb_dd.subs(sub)),
                       simplify(plant.acc(phi).subs(sub)),
                       tuple(n for n in dropped if n is not None))
