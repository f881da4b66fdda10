"""Jacobians for linearization-based design (LQR, EKF): ``A = df/dx``, ``B = df/du``, ``du/dx``.

Differentiated in SymPy from the derivation's own results: the plant's vector
field (Eqs. 1-3) directly (``Matrix.jacobian``, derive/emit/jacobian_functions.py),
the controller (Eqs. 55-65) through its ordered steps by the chain rule (forward
mode, here), so the named intermediate quantities and their shared
subexpressions carry over into the emitted derivative code.

Layout: matrices are flattened row-major, ``J[i * n + j] = d out_i / d in_j``
(``n`` = size of the differentiated argument).
"""
from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

from derive import graph
from derive.calculus import is_light

Steps = tuple[tuple[sp.Symbol, sp.Expr], ...]


def chain_jacobian(steps: Steps, outputs: Sequence[sp.Symbol],
                   wrt: Sequence[sp.Symbol]) -> tuple[Steps, sp.Matrix]:
    """Forward-mode chain rule over ordered assignments.

    For each step ``s_k = e_k(inputs, s_1..s_{k-1})`` and each ``w`` in ``wrt``,
    ``D s_k / D w = de_k/dw + sum_m de_k/ds_m * D s_m / D w``. Each nonzero total
    derivative becomes a new step symbol ``d_<s_k>_d_<w>`` assigned after ``s_k``.
    A ``Piecewise`` (the singular-state guard) is differentiated branch by branch:
    in a branch that holds a quantity at a constant, its derivative is 0.

    Args:
        steps: ``(symbol, expression)`` pairs, each using only inputs and earlier symbols.
        outputs: Step symbols to differentiate.
        wrt: Input symbols to differentiate by.

    Returns:
        The steps followed by the derivative steps (interleaved in order), and the
        ``len(outputs) x len(wrt)`` matrix of total derivatives (derivative symbols or 0).
    """
    total: dict[sp.Symbol, list[sp.Expr]] = {}
    out_steps: list[tuple[sp.Symbol, sp.Expr]] = []
    # A light plant's steps are large trees over few distinct subexpressions: differentiated
    # on the graph (derive.graph.ddt along the unit field of one symbol) instead of as trees.
    diff = (lambda e, v: graph.ddt(e, {v: 1})) if is_light() else sp.diff  # noqa: E731
    for sym, expr in steps:
        out_steps.append((sym, expr))
        symbols = graph.free_symbols(expr) if is_light() else None
        used = [s for s in total if (s in symbols if is_light() else expr.has(s))]
        row: list[sp.Expr] = []
        for j, w in enumerate(wrt):
            d = diff(expr, w) + sum((diff(expr, s) * total[s][j] for s in used), sp.S.Zero)
            if d == 0:
                row.append(sp.S.Zero)
                continue
            dsym = sp.Symbol(f"d_{sym.name}_d_{w.name}", real=True)
            out_steps.append((dsym, d))
            row.append(dsym)
        total[sym] = row
    return tuple(out_steps), sp.Matrix([total[o] for o in outputs])
