"""Lie derivatives and the symbolic checks every step relies on."""
from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator, Mapping

import mpmath
import sympy as sp
from sympy.polys.polyerrors import ExactQuotientFailed

from derive import graph
from derive.graph import ddt  # noqa: F401  (re-exported: the steps import it from here)
from sympy.polys.rings import sring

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


_LIGHT = contextvars.ContextVar("light_simplification", default=False)
#: Under light simplification, larger expressions are left as they are.
LIGHT_OPS = 400
#: ... and simplified (rationally) up to this size.
LIGHT_SIMPLIFY_OPS = 3000


def is_zero_numerically(expr: sp.Expr, points: int = 4, digits: int = 40) -> bool:
    """``expr`` vanishes at ``points`` pseudo-random real points (fixed seed), to ``digits``.

    A nonzero analytic expression vanishes on a set of measure zero, so a zero at
    several random points is an identity with probability one (used for large
    expressions under light simplification, where the symbolic test is too slow).
    """
    import random
    rng = random.Random(1)
    expr = sp.sympify(expr)
    syms = sorted(graph.free_symbols(expr), key=str)
    with mpmath.workdps(digits):
        for _ in range(points):
            v = graph.evaluate(expr, {s: mpmath.mpf(rng.randint(150, 650)) / 1000 for s in syms})
            if not mpmath.isfinite(v) or abs(v) > mpmath.mpf(10) ** (-(digits // 2)):
                return False
    return True


@contextlib.contextmanager
def simplification(light: bool) -> Iterator[None]:
    """Within the block, :func:`simplify` skips ``trigsimp`` if ``light`` (a plant whose
    expressions are too large for it, see :attr:`derive.model.Plant.light`)."""
    token = _LIGHT.set(light)
    try:
        yield
    finally:
        _LIGHT.reset(token)


def is_light() -> bool:
    """Whether the caller runs under light simplification (:func:`simplification`)."""
    return _LIGHT.get()


def simplify(expr: sp.Expr) -> sp.Expr:
    """Deterministic trigonometric simplification used throughout (rational only, without
    ``trigsimp``, inside :func:`simplification` with ``light``)."""
    if _LIGHT.get():
        if graph.tree_size(sp.sympify(expr)) > LIGHT_SIMPLIFY_OPS:
            return expr
        return sp.factor_terms(sp.cancel(sp.expand_trig(expr)))
    return sp.factor_terms(sp.trigsimp(sp.cancel(sp.expand_trig(expr))))


def is_zero(expr: sp.Expr) -> bool:
    """True when ``expr`` is identically zero.

    Fast path: with ``sin a -> S``, ``cos a -> C`` the numerator is a polynomial
    that must vanish modulo ``S^2 + C^2 - 1``; otherwise fall back to ``simplify``.
    """
    if _LIGHT.get() and graph.tree_size(sp.sympify(expr)) > LIGHT_OPS:
        return sp.sympify(expr) == 0 or is_zero_numerically(expr)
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
    The algebra runs on sparse polynomials (numerator and denominator apart,
    ``T = P/Q`` substituted by homogenizing, common factors removed by exact
    division through the factors of the denominator); the result is the same
    rational function, so its ``factor`` form is the one of a plain ``cancel``.
    """
    t, r = sp.Dummy("T", real=True), sp.Dummy("R", positive=True)
    e = sp.expand_trig(expr).subs({sp.tan(angle): t, sp.sin(angle): t / r, sp.cos(angle): 1 / r})
    num, den = sp.fraction(sp.together(e))
    p, q = sp.fraction(sp.together(tan_value))
    ring, (num, den, p, q, one_t2) = sring([num, den, p, q, 1 + t**2])
    gens = list(ring.symbols)
    ir, it = (gens.index(s) if s in gens else None for s in (r, t))
    num, den = (_reduce_square(f, ir, one_t2) for f in (num, den))
    if (ir is not None and (num.degree(ir) > 0 or den.degree(ir) > 0)) or any(
            g.has(r, t) for g in gens if g not in (r, t)):
        # odd powers of R left (a common factor may hold them), or T, R inside a function:
        # the plain route, cancel first
        num, den = sp.fraction(sp.cancel(e))
        rel = r**2 - 1 - t**2
        num, den = (sp.rem(sp.Poly(f, r), sp.Poly(rel, r)).as_expr() for f in (num, den))
        if (num / den).has(r):
            raise ValueError(f"{expr} has odd powers of cos({angle}): not a function of tan({angle})")
        return sp.factor(sp.cancel((num / den).subs(t, tan_value)))
    if not num:
        return sp.S.Zero
    (num, n), (den, m) = (_homogenize(f, it, p, q) for f in (num, den))
    num, den = num * q**max(m - n, 0), den * q**max(n - m, 0)
    with _fixed_random():
        for f, k in den.factor_list()[1]:
            for _ in range(k):
                try:
                    quotient = num.exquo(f)
                except ExactQuotientFailed:
                    break
                num, den = quotient, den.exquo(f)
        return sp.factor(num.as_expr() / den.as_expr())


@contextlib.contextmanager
def _fixed_random() -> Iterator[None]:
    """SymPy's random generator seeded for the block, its state restored after: the
    multivariate factorization (Wang's algorithm) draws evaluation points from it, and
    an unlucky draw, which depends on what ran before in the process, can take minutes
    where the usual one takes a second. The factors themselves do not depend on it."""
    from sympy.core import random as sympy_random

    state = sympy_random.rng.getstate()
    sympy_random.rng.seed(0)
    try:
        yield
    finally:
        sympy_random.rng.setstate(state)


def _reduce_square(f, ir, one_t2):
    """``f`` with every ``R^2`` replaced by ``1 + T^2`` (``ir``: the index of ``R``)."""
    if ir is None:
        return f
    out = f.ring.zero
    for monom, c in f.terms():
        m = list(monom)
        k, m[ir] = m[ir], m[ir] % 2
        out += f.ring({tuple(m): c}) * one_t2**(k // 2)
    return out


def _homogenize(f, it, p, q):
    """``(Q^n f(P/Q), n)``, ``n`` the degree of ``f`` in ``T`` (``it``: the index of ``T``)."""
    if it is None:
        return f, 0
    n, parts = f.degree(it), {}
    for monom, c in f.terms():
        m = list(monom)
        k, m[it] = m[it], 0
        parts[k] = parts.get(k, f.ring.zero) + f.ring({tuple(m): c})
    return sum((c * p**k * q**(n - k) for k, c in parts.items()), f.ring.zero), n

