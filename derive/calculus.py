"""Lie derivatives and the symbolic checks every step relies on."""
from __future__ import annotations

from collections.abc import Mapping

import sympy as sp

Field = Mapping[sp.Symbol, sp.Expr]


def lie(h: sp.Expr, field: Field) -> sp.Expr:
    """Lie derivative ``L_f h = sum_i dh/dx_i f_i`` along ``field``.

    With the command exosystem merged into ``field`` this is the total time
    derivative of ``h`` along trajectories.
    """
    return sp.expand(sum(sp.diff(h, v) * fv for v, fv in field.items()))


def lie_chain(h: sp.Expr, field: Field, n: int) -> list[sp.Expr]:
    """``[h, L_f h, ..., L_f^n h]``, each simplified."""
    out = [h]
    for _ in range(n):
        out.append(simplify(lie(out[-1], field)))
    return out


def simplify(expr: sp.Expr) -> sp.Expr:
    """Deterministic trigonometric simplification used throughout."""
    return sp.factor_terms(sp.trigsimp(sp.cancel(sp.expand_trig(expr))))


def is_zero(expr: sp.Expr) -> bool:
    """True when ``expr`` is identically zero.

    Fast path: with ``sin a -> S``, ``cos a -> C`` the numerator is a polynomial
    that must vanish modulo ``S^2 + C^2 - 1``; otherwise fall back to ``simplify``.
    """
    e = sp.expand_trig(sp.sympify(expr))
    if e == 0:
        return True
    subs, relations = {}, []
    for k, angle in enumerate(sorted({f.args[0] for f in e.atoms(sp.sin, sp.cos, sp.tan)}, key=str)):
        s_k, c_k = sp.Dummy(f"s{k}"), sp.Dummy(f"c{k}")
        subs.update({sp.sin(angle): s_k, sp.cos(angle): c_k, sp.tan(angle): s_k / c_k})
        relations.append((s_k, s_k**2 + c_k**2 - 1))
    num = sp.numer(sp.cancel(sp.together(e.subs(subs))))
    for s_k, rel in relations:
        num = sp.rem(sp.Poly(num, s_k), sp.Poly(rel, s_k)).as_expr()
    if e.has(sp.atan, sp.asin, sp.acos) or any(isinstance(a, sp.Pow) and not a.exp.is_Integer
                                               for a in e.atoms(sp.Pow)):
        return sp.simplify(e) == 0
    # a(C) + b(C) S is canonical on the circle: zero iff both polynomials vanish.
    return sp.expand(num) == 0


def merge(*fields: Field) -> dict[sp.Symbol, sp.Expr]:
    """One field from several (plant, exosystem, ...)."""
    out: dict[sp.Symbol, sp.Expr] = {}
    for f in fields:
        out.update(f)
    return out


def require_nonzero(value: sp.Expr, what: str) -> None:
    """Raise ``ValueError`` when ``value`` is identically zero.

    Args:
        value: An expression that must not vanish (e.g. a determinant).
        what: Human-readable name used in the error message.
    """
    if sp.simplify(value) == 0:
        raise ValueError(f"{what} is zero: the step is undefined for this plant/parameters")


def at_angle(expr: sp.Expr, angle: sp.Symbol, tan_value: sp.Expr) -> sp.Expr:
    """``expr`` at ``angle = atan(tan_value)`` (the branch with cos > 0), simplified.

    Trigonometric functions of ``angle`` become rational functions of
    ``T = tan_value`` and ``R = sqrt(1 + T^2)``; ``R^2 = 1 + T^2`` is then
    reduced away, which is far cheaper than ``trigsimp`` on nested ``atan``.
    """
    t, r = sp.Dummy("T", real=True), sp.Dummy("R", positive=True)
    e = sp.expand_trig(expr).subs({sp.tan(angle): t, sp.sin(angle): t / r, sp.cos(angle): 1 / r})
    num, den = sp.fraction(sp.cancel(e))
    rel = r**2 - 1 - t**2
    num, den = (sp.rem(sp.Poly(p, r), sp.Poly(rel, r)).as_expr() for p in (num, den))
    if (num / den).has(r):
        raise ValueError(f"{expr} has odd powers of cos({angle}): not a function of tan({angle})")
    return sp.factor(sp.cancel((num / den).subs(t, tan_value)))
