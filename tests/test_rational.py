"""derive.rational.trig_rational: the same function as one quotient, smaller where the
Pythagorean identity and common denominators apply, and a refusal of what is not a
trigonometric rational function."""
from __future__ import annotations

import random

import pytest
import sympy as sp

from derive.rational import trig_rational

a, b, nu, x = sp.symbols("a b nu x", real=True)


def _same(e1: sp.Expr, e2: sp.Expr, draws: int = 25) -> bool:
    """``e1 == e2`` at random points (relative 1e-10)."""
    rng = random.Random(7)
    f1, f2 = (sp.lambdify((a, b, nu, x), e) for e in (e1, e2))
    for _ in range(draws):
        v = (rng.uniform(-1.4, 1.4), rng.uniform(-3, 3), rng.uniform(0, 0.9), rng.uniform(-2, 2))
        p, q = f1(*v), f2(*v)
        if abs(p - q) > 1e-10 * max(1.0, abs(p)):
            return False
    return True


CASES = [
    sp.sin(a)**2 + sp.cos(a)**2 + x,
    sp.tan(a) / sp.cos(a) + sp.sin(2 * a) * x,
    nu * sp.cos(b) / (1 - nu * sp.sin(b)**2)**2 - sp.sin(a) / (sp.cos(a) * (1 - nu * sp.sin(b)**2)),
    sp.expand((1 - nu * sp.sin(b)**2)**3) / (nu * sp.sin(b)**2 - 1)**2 + x * sp.tan(a)**2,
]


@pytest.mark.parametrize("expr", CASES)
def test_same_function(expr):
    out = trig_rational(expr, reduce_sine=(a,), first=(x,), last=(nu,))
    assert _same(expr, out)
    num, den = sp.fraction(sp.together(out))
    assert not den.has(sp.tan) and not num.has(sp.tan)


def test_identity_and_common_factor_cancel():
    assert trig_rational(sp.sin(a)**2 + sp.cos(a)**2) == 1
    out = trig_rational(sp.expand((1 - nu * sp.sin(b)**2)**3) / (nu * sp.sin(b)**2 - 1)**2)
    assert _same(out, 1 - nu * sp.sin(b)**2) and sp.fraction(out)[1] == 1


def test_refuses_what_is_not_a_trigonometric_rational_function():
    for bad in (sp.exp(a), sp.sin(a)**sp.Rational(1, 2), sp.sin(a * b), 1 / (sp.sin(a)**2 + sp.cos(a)**2 - 1)):
        with pytest.raises(ValueError, match="trig_rational"):
            trig_rational(bad)
