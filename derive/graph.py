"""Operations on an expression as a graph: each distinct subexpression visited once.

SymPy's own traversals (``count_ops``, ``free_symbols``, ``evalf``) walk an expression
as a tree, so a subexpression shared by many terms is visited once per path to it. The
total derivatives of the lab-rig plants' slow models (:func:`ddt`) share their
subexpressions heavily; the functions here keep the cost linear in the number of
distinct subexpressions.
"""
from __future__ import annotations

from collections.abc import Mapping

import mpmath
import sympy as sp

_MPMATH = {sp.sin: mpmath.sin, sp.cos: mpmath.cos, sp.tan: mpmath.tan, sp.atan: mpmath.atan,
           sp.exp: mpmath.exp, sp.log: mpmath.log, sp.sqrt: mpmath.sqrt}


def tree_size(expr: sp.Basic) -> int:
    """Number of nodes of ``expr`` as a tree (what a tree traversal visits), computed on
    the graph: a shared subexpression counts once per path to it, but is sized once."""
    memo: dict[sp.Basic, int] = {}
    stack: list[tuple[sp.Basic, bool]] = [(expr, False)]
    while stack:                                   # post-order without recursion
        e, children_done = stack.pop()
        if e in memo:
            continue
        if children_done:
            memo[e] = 1 + sum(memo[a] for a in e.args)
        else:
            stack.append((e, True))
            stack.extend((a, False) for a in e.args if a not in memo)
    return memo[expr]


def free_symbols(expr: sp.Basic) -> set[sp.Symbol]:
    """The symbols of ``expr`` (as ``expr.free_symbols`` for the expressions derived here)."""
    seen: set[sp.Basic] = set()
    out: set[sp.Symbol] = set()
    stack = [expr]
    while stack:
        e = stack.pop()
        if e in seen:
            continue
        seen.add(e)
        if e.is_Symbol:
            out.add(e)
        stack.extend(e.args)
    return out


def evaluate(expr: sp.Basic, values: Mapping[sp.Symbol, mpmath.mpf]) -> mpmath.mpf:
    """``expr`` at ``values`` in mpmath (the working precision of ``mpmath.mp``)."""
    memo: dict[sp.Basic, object] = {}

    def ev(e: sp.Basic):
        hit = memo.get(e)
        if hit is not None:
            return hit
        if e.is_Symbol:
            out = values[e]
        elif e.is_Number or e in (sp.pi, sp.E):
            out = mpmath.mpf(sp.Float(e, mpmath.mp.dps + 5))
        elif e.is_Add:
            out = mpmath.fsum(ev(a) for a in e.args)
        elif e.is_Mul:
            out = mpmath.fprod(ev(a) for a in e.args)
        elif e.is_Pow:
            out = mpmath.power(ev(e.args[0]), ev(e.args[1]))
        elif e.func in _MPMATH:
            out = _MPMATH[e.func](*(ev(a) for a in e.args))
        else:
            out = mpmath.mpf(sp.Float(e.subs({s: sp.Float(values[s], mpmath.mp.dps)
                                              for s in e.free_symbols}), mpmath.mp.dps))
        memo[e] = out
        return out

    return ev(expr)


def ddt(expr: sp.Expr, field: Mapping[sp.Symbol, sp.Expr]) -> sp.Expr:
    """Total time derivative of ``expr`` along ``field`` (``{symbol: its derivative}``).

    Forward differentiation over the expression's graph: each distinct subexpression is
    differentiated once, so a subexpression shared by many terms costs one derivative,
    and nothing is expanded (the large slow models of the lab-rig plants, where one
    ``diff`` per state is the cost of the derivation).
    """
    memo: dict[sp.Basic, sp.Expr] = {}

    def d(e: sp.Basic) -> sp.Expr:
        hit = memo.get(e)
        if hit is not None:
            return hit
        if e in field:
            out = sp.sympify(field[e])
        elif not e.args:
            out = sp.S.Zero
        elif e.is_Add:
            out = sp.Add(*(d(a) for a in e.args))
        elif e.is_Mul:
            args = e.args
            out = sp.Add(*(sp.Mul(*args[:i], da, *args[i + 1:])
                           for i, da in ((i, d(a)) for i, a in enumerate(args)) if da != 0))
        elif e.is_Pow:
            base, power = e.args
            db, dp = d(base), d(power)
            out = power * base ** (power - 1) * db if dp == 0 else \
                e * (dp * sp.log(base) + power * db / base)
        elif isinstance(e, sp.Function) and len(e.args) == 1:
            da = d(e.args[0])
            out = sp.S.Zero if da == 0 else e.fdiff(1) * da
        else:
            out = sp.Add(*(sp.diff(e, v) * fv for v, fv in field.items() if e.has(v)))
        memo[e] = out
        return out

    return d(sp.sympify(expr))


def substitute(expr: sp.Basic, mapping: Mapping[sp.Basic, sp.Basic]) -> sp.Basic:
    """``expr`` with each key of ``mapping`` (symbols, or subexpressions matched exactly)
    replaced, each distinct subexpression rebuilt once (``xreplace`` on the graph)."""
    memo: dict[sp.Basic, sp.Basic] = {k: sp.sympify(v) for k, v in mapping.items()}
    stack: list[tuple[sp.Basic, bool]] = [(sp.sympify(expr), False)]
    while stack:
        e, children_done = stack.pop()
        if e in memo:
            continue
        if not e.args:
            memo[e] = e
        elif children_done:
            args = tuple(memo[a] for a in e.args)
            memo[e] = e if args == e.args else e.func(*args)
        else:
            stack.append((e, True))
            stack.extend((a, False) for a in e.args if a not in memo)
    return memo[sp.sympify(expr)]
