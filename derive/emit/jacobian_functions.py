"""Emitted Jacobians: plant ``A = df/dx``, ``B = df/du`` and controller ``du/dx``.

Outputs are flattened row-major, ``J[i * n + j] = d out_i / d in_j``; the NumPy
functions return them as matrices, ``(rows, n)`` or ``(N, rows, n)``.
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

from derive.emit.spec import FunctionSpec
from derive.linearization import chain_jacobian


def _layout(out: str, arg: str) -> str:
    return f"d {out}_i / d {arg}_j (i in the order of {out}, j in the order of {arg})"


def _entries(name: str, rows: int, cols: int) -> tuple[str, ...]:
    return tuple(f"{name}[{i},{j}]" for i in range(rows) for j in range(cols))


def plant_jacobian_specs(base: FunctionSpec) -> list[FunctionSpec]:
    """``A = d xdot / d x`` (6x6) and ``B = d xdot / d u`` (6x2) of Eqs. 1-3, same arguments as
    the plant: its vector field ``base`` (derive.emit.functions.plant_spec) differentiated."""
    args = dict(base.inputs)
    f = sp.Matrix(base.result)
    a, b = f.jacobian(args["x"]), f.jacobian(args["u"])
    n, m = len(args["x"]), len(args["u"])
    return [
        replace(base, name="plant_jacobian_x", output=("A", _entries("A", n, n)),
                summary="State Jacobian A = d xdot / d x of the plant Eqs. 1-3 (linearization)",
                result=tuple(a), shape=(n, n), layout=_layout("xdot", "x")),
        replace(base, name="plant_jacobian_u", output=("B", _entries("B", n, m)),
                summary="Input Jacobian B = d xdot / d u of the plant Eqs. 1-3 (linearization)",
                result=tuple(b), shape=(n, m), layout=_layout("xdot", "u")),
    ]


def controller_jacobian_spec(base: FunctionSpec) -> FunctionSpec:
    """``du/dx`` (2x6) of the guarded law of Eqs. 55-65 (``base``, derive.emit.functions.
    controller_spec), by the chain rule through its steps.

    The guard's effect: where ``|cos phi| < COS_PHI_MIN`` the law uses the constant
    ``+-COS_PHI_MIN`` instead of ``cos phi`` in Eqs. 56, 58-65, so those terms contribute
    no ``phi`` derivative there (the result is the derivative of what the controller
    evaluates, flagged ``E_COS_PHI``; at ``|cos phi| = COS_PHI_MIN`` the law has a kink and
    this is its one-sided derivative from the unguarded side). ``thb_c'' + Omega2`` does
    not depend on ``x``: its clamp changes values, not which terms are differentiated.
    """
    steps, jac = chain_jacobian(base.steps, base.result, dict(base.inputs)["x"])
    rows, cols = jac.shape
    return replace(base, name="controller_jacobian_x", steps=steps, result=tuple(jac),
                   summary="State Jacobian du/dx of the tracking law of Eqs. 55-65 "
                           "(through its singular-state guard)",
                   output=("du_dx", _entries("du_dx", rows, cols)), shape=(rows, cols),
                   layout=_layout("u", "x"))
