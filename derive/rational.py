"""Trigonometric rational functions brought to one small quotient of polynomials.

The slow models of the lab-rig plants are sums of Taylor coefficients in ``epsilon``,
each a large tree of sines, cosines and powers of ``1 - nu sin^2(theta)``. With
``sin a -> S_a``, ``cos a -> C_a`` (and ``tan a = S_a / C_a``) every such term is a rational
function; :func:`trig_rational` computes it on the expression's graph (each distinct
subexpression once) as a numerator polynomial over a product of irreducible
denominator factors, without a polynomial gcd: numerators are reduced modulo
``S_a^2 + C_a^2 - 1`` at every step, and the denominator factors are divided out of the
numerator exactly at the end (where they divide it).
"""
from __future__ import annotations

import sympy as sp
from sympy.polys.polyerrors import ExactQuotientFailed
from sympy.polys.rings import ring as poly_ring

from derive.graph import free_symbols


def _angles(expr: sp.Expr) -> list[sp.Basic]:
    """The arguments ``a`` of ``sin(n a), cos(n a), tan(n a)`` in ``expr`` (``n`` an integer)."""
    out, seen, stack = set(), set(), [expr]
    while stack:
        e = stack.pop()
        if e in seen:
            continue
        seen.add(e)
        if isinstance(e, (sp.sin, sp.cos, sp.tan)):
            coeff, angle = e.args[0].as_coeff_Mul()
            if not (coeff.is_Integer and angle.is_Symbol):
                raise ValueError(f"trig_rational: {e} is not a function of an integer multiple "
                                 "of a symbol")
            out.add(angle)
        else:
            stack.extend(e.args)
    return sorted(out, key=str)


class _Quotient:
    """``num / prod(factors[i]^k_i)``: ``den`` maps a factor's index to its exponent."""

    __slots__ = ("num", "den")

    def __init__(self, num, den=None):
        self.num, self.den = num, dict(den or {})


def trig_rational(expr: sp.Expr, reduce_sine: tuple[sp.Symbol, ...] = (),
                  first: tuple[sp.Symbol, ...] = (), last: tuple[sp.Symbol, ...] = ()) -> sp.Expr:
    """``expr`` as one quotient of polynomials in its symbols and the sines and cosines of
    its angles (the same function; an error if it is not a trigonometric rational function).

    The numerator is written in Horner form: in the symbols of ``first`` (an angle there
    stands for its sine and cosine) outermost, then the others, then those of ``last``.

    Args:
        expr: A rational function of symbols and of ``sin, cos, tan`` of integer multiples of
            symbols.
        reduce_sine: Angles whose numerator is reduced to ``a(cos) + b(cos) sin`` (where the
            denominator carries ``cos``); the other angles' to ``a(sin) + b(sin) cos``.
        first, last: The Horner order (see above).
    """
    expr = sp.sympify(expr)
    angles = _angles(expr)
    trig = [(sp.Dummy(f"S{k}"), sp.Dummy(f"C{k}")) for k in range(len(angles))]
    plain = sorted(free_symbols(expr), key=str)
    gens = plain + [g for pair in trig for g in pair]
    R, *G = poly_ring(gens, sp.QQ)
    gen = dict(zip(gens, G))
    rules = []                         # (index of the generator to reduce, its square's value)
    for angle, (s, c) in zip(angles, trig):
        drop, keep = (s, c) if angle in reduce_sine else (c, s)
        rules.append((gens.index(drop), 1 - gen[keep]**2))
    factors: list = []

    def reduce(f):
        for i, square in rules:
            if f.degree(i) < 2:
                continue
            out = R.zero
            for monom, coeff in f.terms():
                m = list(monom)
                k, m[i] = m[i], m[i] % 2
                out += R({tuple(m): coeff}) * square**(k // 2)
            f = out
        return f

    def invert(q: _Quotient) -> _Quotient:
        if not q.num:
            raise ValueError("trig_rational: division by zero")
        coeff, parts = q.num.factor_list()
        num, den = R(1 / coeff), {}
        for f, k in parts:
            f, sign = (f, 1) if f.LC > 0 else (-f, -1)
            num *= sign**k
            idx = next((i for i, g in enumerate(factors) if g == f), None)
            if idx is None:
                factors.append(f)
                idx = len(factors) - 1
            den[idx] = den.get(idx, 0) + k
        for i, k in q.den.items():
            num *= factors[i]**k
        return _Quotient(reduce(num), den)

    def mul(a: _Quotient, b: _Quotient) -> _Quotient:
        den = dict(a.den)
        for i, k in b.den.items():
            den[i] = den.get(i, 0) + k
        return _Quotient(reduce(a.num * b.num), den)

    def add(a: _Quotient, b: _Quotient) -> _Quotient:
        den = {i: max(a.den.get(i, 0), b.den.get(i, 0)) for i in set(a.den) | set(b.den)}
        lift = lambda q: q.num * R.mul(*(factors[i]**(k - q.den.get(i, 0))  # noqa: E731
                                         for i, k in den.items()), R.one)
        return _Quotient(lift(a) + lift(b), den)

    memo: dict[sp.Basic, _Quotient] = {}

    def conv(e: sp.Basic) -> _Quotient:
        hit = memo.get(e)
        if hit is not None:
            return hit
        if isinstance(e, (sp.sin, sp.cos, sp.tan)):
            n, angle = e.args[0].as_coeff_Mul()
            s, c = trig[angles.index(angle)]
            x = sp.expand_trig(e.func(n * sp.Dummy("a")))  # a polynomial of sin a, cos a
            a = x.free_symbols.pop() if x.free_symbols else None
            out = conv(x.subs({sp.sin(a): s, sp.cos(a): c, sp.tan(a): s / c}) if a else x)
        elif e.is_Symbol:
            out = _Quotient(gen[e])
        elif e.is_Rational:
            out = _Quotient(R(sp.QQ(int(e.p), int(e.q))))
        elif e.is_Add or e.is_Mul:
            parts = [conv(a) for a in e.args]
            out = parts[0]
            for p in parts[1:]:
                out = add(out, p) if e.is_Add else mul(out, p)
        elif e.is_Pow and e.exp.is_Integer:
            base = conv(e.base) if e.exp > 0 else invert(conv(e.base))
            out = _Quotient(R.one)
            for _ in range(abs(int(e.exp))):
                out = mul(out, base)
        else:
            raise ValueError(f"trig_rational: {e} is not a rational function of sin, cos, tan")
        memo[e] = out
        return out

    q = conv(expr)
    num = reduce(q.num)
    den = dict(q.den)
    for i in list(den):
        while den[i] and num:
            try:
                num = num.exquo(factors[i])
            except ExactQuotientFailed:
                break
            den[i] -= 1
    back = {g: v for g, v in zip(gens, plain)}
    for angle, (s, c) in zip(angles, trig):
        back.update({s: sp.sin(angle), c: sp.cos(angle)})
    as_expr = lambda f: f.as_expr().xreplace(back)  # noqa: E731
    denom = sp.Mul(*(as_expr(factors[i])**k for i, k in den.items() if k))
    rank = {}
    for angle, pair in zip(angles, trig):
        rank.update({g: angle for g in pair})
    key = lambda g: (0 if rank.get(g, g) in first else 2 if rank.get(g, g) in last else 1,  # noqa: E731
                     first.index(rank.get(g, g)) if rank.get(g, g) in first else 0,
                     str(rank.get(g, g)), g in (c for _, c in trig))
    order = sorted((g for g in gens if num.degree(gens.index(g)) > 0), key=key)
    if not order:
        return as_expr(num) / denom
    horner = sp.horner(sp.Poly(num.as_expr(), *order))
    return horner.xreplace(back) / denom
