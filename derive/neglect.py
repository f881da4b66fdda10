"""Terms a step neglects, each with its order in ``epsilon``.

The paper's steps are exact for its plant (Eqs. 1-3). For a plant where a step's
structure holds only to some order in the thrust-coupling parameter ``epsilon``
of Eqs. 1-2, the step drops the remainder and records it as :class:`Neglected`;
the report lists every record. A step drops a term only if it vanishes to the
required order at ``epsilon = 0``, so every law is exact for ``epsilon = 0``;
otherwise it stops with an error naming the step and the term.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import ddt, is_light, is_zero, simplify
from derive.symbols import EPS

#: Orders of epsilon checked; a term with all of them zero is "order >= MAX_ORDER".
MAX_ORDER = 4
#: ``min_order`` of a step that must be exact.
EXACT = MAX_ORDER + 1
#: The order in epsilon to which the flat-output correction and the slow model are kept by
#: default (``python -m derive --order N``).
DEFAULT_ORDER = 2


@dataclass(frozen=True)
class Neglected:
    """One term a step drops.

    Attributes:
        step: The step and its equations, e.g. ``"flat outputs (Eqs. 11-12)"``.
        what: Where the term sits, e.g. ``"u_d coefficient of psib''"``.
        term: The dropped term (exact, as the step computed it).
        order: Its order in ``epsilon``: the term is ``O(epsilon^order)``.
        leading: Its leading part, ``epsilon^order/order! d^order term/d epsilon^order`` at 0.
        size: Its largest value on the lab sine (filled in by the report, see
            :func:`derive.lab_sizes.sizes`).
        how: ``"dropped"``, or how the term is approximated instead (e.g. evaluated along
            the command's feed-forward).
    """

    step: str
    what: str
    term: sp.Expr
    order: int
    leading: sp.Expr
    size: float | None = None
    how: str = "dropped"


def epsilon_order(term: sp.Expr) -> int:
    """The lowest ``k`` with ``d^k term / d epsilon^k != 0`` at ``epsilon = 0`` (at most MAX_ORDER)."""
    d = sp.sympify(term)
    for k in range(MAX_ORDER):
        if not is_zero(d.subs(EPS, 0)):
            return k
        d = ddt(d, {EPS: 1})
    return MAX_ORDER


def neglect(step: str, what: str, term: sp.Expr, min_order: int) -> Neglected | None:
    """Record ``term`` as neglected by ``step``, or refuse.

    Args:
        step: Step name with its equation numbers (used in the error message).
        what: Where the term sits.
        term: The term the step would drop; ``None`` is returned when it is zero.
        min_order: The step's structure is kept to this order: the term must be
            ``O(epsilon^min_order)``.

    Raises:
        ValueError: The term is of lower order in ``epsilon`` than ``min_order``
            (in particular, it survives at ``epsilon = 0``).
    """
    if is_zero(term):
        return None
    k = epsilon_order(term)
    if k < min_order and min_order >= EXACT:
        raise ValueError(f"{step}: the {what} is {sp.simplify(term)}; the step needs it to vanish")
    if k < min_order:
        raise ValueError(f"{step}: the {what} is {sp.simplify(term)}, of order epsilon^{k}; "
                         f"the step holds only if it is O(epsilon^{min_order}) (it cannot be "
                         "neglected, and no exact form was found)")
    tidy = simplify if is_light() else sp.simplify         # sympy's simplify: for the report
    dk = term
    for _ in range(k):
        dk = ddt(dk, {EPS: 1})
    leading = tidy(dk.subs(EPS, 0) / sp.factorial(k) * EPS**k)
    return Neglected(step, what, term, k, leading)
