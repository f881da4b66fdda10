"""The one translator from SymPy expressions to CasADi SX.

Every emitted function passes through :func:`to_casadi`; no expression is
typed twice. Quotients stay quotients (``a/b`` is one division) and small
integer powers become products, so CasADi's ``pow`` is never called.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping

import casadi as ca
import sympy as sp

from derive.graph import free_symbols


class CopySign(sp.Function):
    """``copysign(magnitude, sign_source)``, as in C99 (used by the guards)."""

    nargs = 2

    def fdiff(self, argindex: int = 1) -> sp.Expr:
        """d/d magnitude = sign(magnitude) sign(source); d/d source = 0 (where it is defined)."""
        if argindex == 1:
            return CopySign(1, self.args[0]) * CopySign(1, self.args[1])
        return sp.S.Zero


_UNARY = {sp.sin: ca.sin, sp.cos: ca.cos, sp.tan: ca.tan, sp.atan: ca.atan,
          sp.Abs: ca.fabs}
_RELATIONAL = {sp.StrictLessThan: lambda a, b: a < b, sp.LessThan: lambda a, b: a <= b,
               sp.StrictGreaterThan: lambda a, b: a > b,
               sp.Equality: lambda a, b: a == b}
_LOGIC = {sp.Or: ca.logic_or, sp.And: ca.logic_and}


def _power(base: ca.SX, n: int) -> ca.SX:
    """``base**n`` for a positive integer ``n`` by repeated squaring."""
    if n == 1:
        return base
    half = _power(base, n // 2)
    sq = half * half
    return sq * base if n % 2 else sq


def to_casadi(expr: sp.Basic, env: Mapping[sp.Symbol, ca.SX],
              memo: dict[sp.Basic, ca.SX] | None = None,
              bounded: frozenset = frozenset()) -> ca.SX:
    """Translate ``expr`` with symbols bound by ``env``.

    In a product, the factors in ``bounded`` symbols only (gains, ``eps1``: parameters
    with a range) and the reciprocals of such factors of its denominator are multiplied
    together first: ``k1/eps1^2 * e`` is ``(k1 * (1/eps1)^2) * e``, a bounded scale times
    the state, so an intermediate overflows only where the textbook product does.

    Raises:
        KeyError: A free symbol has no binding (names it).
        NotImplementedError: The expression uses a function with no CasADi mapping.
    """
    memo = {} if memo is None else memo
    if expr in memo:
        return memo[expr]
    tr = lambda e: to_casadi(e, env, memo, bounded)  # noqa: E731
    if isinstance(expr, sp.Symbol):
        if expr not in env:
            raise KeyError(f"symbol {expr} has no binding in the emitted function")
        out = env[expr]
    elif expr.is_Number:
        out = ca.SX(float(expr))
    elif isinstance(expr, sp.Add):
        # Terms over one denominator are summed first and multiplied by its reciprocal
        # once (the expanded Eq. 58 has three terms over a_safe).
        groups: dict[sp.Expr, list[sp.Expr]] = {}
        for a in expr.args:
            num, den = sp.fraction(a)
            groups.setdefault(den, []).append(num)
        terms = []
        for den, nums in groups.items():
            if den == 1 or len(nums) == 1:
                terms += [tr(n / den) for n in nums]
            else:
                terms.append(_product([tr(sp.Add(*nums)), _over(den, tr, memo)]))
        out = terms[0]
        for t in terms[1:]:
            out = out + t
    elif isinstance(expr, sp.Mul):
        # The function factors and reciprocals first (sin(phi)/c_safe, shared by Eqs. 58,
        # 64, 65 through CSE), then the rest in SymPy's order.
        num, den = sp.fraction(expr)
        factors = sp.Mul.make_args(num)
        scale = []
        if bounded:
            def is_gain(a: sp.Basic) -> bool:   # a product of bounded parameters only
                syms = free_symbols(a)         # on the graph: a large law shares its terms
                return bool(syms) and syms <= bounded
            gains = [a for a in factors if is_gain(a)]
            below = [a for a in sp.Mul.make_args(den) if is_gain(a)]
            if gains and below:
                scale = [_product([tr(a) for a in gains] + [_over(sp.Mul(*below), tr, memo)])]
                factors = [a for a in factors if not is_gain(a)]
                den = sp.Mul(*[a for a in sp.Mul.make_args(den) if not is_gain(a)])
        core = [tr(a) for a in factors if isinstance(a, sp.Function)]
        if den != 1:
            core.append(_over(den, tr, memo))
        negate = bool(scale) and sp.S.NegativeOne in factors   # -k1 e/eps1^2: a - (k e) stays one sub
        rest = [tr(a) for a in factors if not isinstance(a, sp.Function)
                and not (negate and a == sp.S.NegativeOne)]
        out = _product(scale + rest + ([_product(core)] if core else []))
        out = -out if negate else out
    elif isinstance(expr, sp.Pow):
        base, ex = expr.args
        if ex == sp.Rational(1, 2):
            out = ca.sqrt(tr(base))
        elif ex.is_Integer and ex > 0:
            out = _power(tr(base), int(ex))
        elif ex.is_Integer:
            out = _power(_reciprocal(base, tr, memo), int(-ex))
        else:
            raise NotImplementedError(f"non-integer power in emitted code: {expr}")
    elif expr.func in _UNARY:
        out = _UNARY[expr.func](tr(expr.args[0]))
    elif type(expr) in _LOGIC:
        args = _bound_tests(expr, tr) if isinstance(expr, sp.Or) else [tr(a) for a in expr.args]
        out = args[0]
        for a in args[1:]:
            out = _LOGIC[type(expr)](out, a)
    elif isinstance(expr, sp.Piecewise):
        (then, cond), (other, default) = expr.args
        if default is not sp.true:
            raise NotImplementedError(f"only two-piece Piecewise with a default: {expr}")
        out = ca.if_else(tr(cond), tr(then), tr(other))
    elif isinstance(expr, CopySign):
        out = ca.copysign(tr(expr.args[0]), tr(expr.args[1]))
    elif type(expr) in _RELATIONAL:
        out = _RELATIONAL[type(expr)](tr(expr.lhs), tr(expr.rhs))
    else:
        raise NotImplementedError(f"no CasADi translation for {expr.func}: {expr}")
    memo[expr] = out
    return out


def _bound_tests(expr: sp.Or, tr: Callable[[sp.Basic], ca.SX]) -> list[ca.SX]:
    """The terms of an OR, with the tests of several values against one constant bound
    merged: ``k1 <= 0 or k2 <= 0`` is ``min(k1, k2) <= 0`` and ``c < k1 or c < k2`` is
    ``c < max(k1, k2)`` (one comparison; equal for finite values, and a NaN entry is
    reported as non-finite before any other status)."""
    groups: dict[tuple, list[sp.Expr]] = {}
    rest = []
    for a in expr.args:
        if type(a) in (sp.StrictLessThan, sp.LessThan) and a.rhs.is_Number and not a.lhs.is_Number:
            groups.setdefault((type(a), "upper", a.rhs), []).append(a.lhs)
        elif type(a) in (sp.StrictLessThan, sp.LessThan) and a.lhs.is_Number and not a.rhs.is_Number:
            groups.setdefault((type(a), "lower", a.lhs), []).append(a.rhs)
        else:
            rest.append(tr(a))
    out = []
    for (rel, side, bound), values in groups.items():
        combine = ca.fmin if side == "upper" else ca.fmax
        v = tr(values[0])
        for w in values[1:]:
            v = combine(v, tr(w))
        c = ca.SX(float(bound))
        test = _RELATIONAL[rel]
        out.append(test(v, c) if side == "upper" else test(c, v))
    return out + rest


def _over(den: sp.Expr, tr: Callable[[sp.Basic], ca.SX], memo: dict) -> ca.SX:
    """``1/den`` as a product of the shared reciprocals of its factors."""
    factors = []
    for factor in sp.Mul.make_args(den):
        base, ex = factor.as_base_exp()
        factors.append(_power(_reciprocal(base, tr, memo), int(ex)))
    return _product(factors)


def _reciprocal(base: sp.Expr, tr: Callable[[sp.Basic], ca.SX], memo: dict) -> ca.SX:
    """``1/base``, computed once per function and shared (one division per denominator)."""
    key = ("reciprocal", base)
    if key not in memo:
        memo[key] = 1 / tr(base)
    return memo[key]


def _product(factors: list[ca.SX]) -> ca.SX:
    """Left-to-right product of translated factors."""
    out = factors[0]
    for f in factors[1:]:
        out = out * f
    return out

