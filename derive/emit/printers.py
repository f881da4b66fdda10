"""Code printers: one CasADi SX algorithm, rendered statement by statement.

A backend is a small config (:class:`Printer`): how to name a work slot, an
input and an output entry, how to write a constant, and one format string
per CasADi operation. CasADi reuses work slots, so the statements are
register-like assignments in instruction order.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import struct

import casadi as ca

_BINARY = {ca.OP_ADD: "({0}+{1})", ca.OP_SUB: "({0}-{1})", ca.OP_MUL: "({0}*{1})",
           ca.OP_DIV: "({0}/{1})"}
_UNARY = {ca.OP_ASSIGN: "{0}", ca.OP_NEG: "(-{0})", ca.OP_SQ: "({0}*{0})",
          ca.OP_TWICE: "({0}+{0})", ca.OP_INV: "({one}/{0})"}
_FUNCS = {ca.OP_SIN: "sin", ca.OP_COS: "cos", ca.OP_TAN: "tan", ca.OP_ATAN: "atan",
          ca.OP_SQRT: "sqrt", ca.OP_FABS: "fabs", ca.OP_FMAX: "fmax", ca.OP_FMIN: "fmin",
          ca.OP_COPYSIGN: "copysign"}
_COMPARE = {ca.OP_LT: "<", ca.OP_LE: "<=", ca.OP_EQ: "==", ca.OP_NE: "!="}
_LOGIC = {ca.OP_OR: "or", ca.OP_AND: "and"}
_SELECT = {ca.OP_IF_ELSE_ZERO: ("{0}", "{1}", "{zero}"), ca.OP_NOT: ("{0}", "{zero}", "{one}")}


@dataclass(frozen=True)
class Printer:
    """Backend config for :func:`render`.

    Attributes:
        work: Name of work slot ``k``.
        input: Name of entry ``j`` of input argument ``i``.
        output: Assignment target for entry ``j`` of output ``i``.
        const: Literal for a constant.
        func: Name of a math function (``sin`` -> ``sinf``, ``np.sin``...).
        compare: Expression for a comparison giving 1 or 0.
        select: ``cond ? a : b`` where ``cond`` is a 0/1 value (``if_else``).
        logic: ``a or b`` / ``a and b`` of two 0/1 values, giving 1 or 0.
        statement: Full statement from target and expression.
    """

    work: Callable[[int], str]
    input: Callable[[int, int], str]
    output: Callable[[int, int], str]
    const: Callable[[float], str]
    func: Callable[[str], str]
    compare: Callable[[str, str, str], str]
    select: Callable[[str, str, str], str]
    logic: Callable[[str, str, str], str]
    statement: Callable[[str, str], str]


def render(f: ca.Function, pr: Printer) -> tuple[list[str], int]:
    """Statements of ``f``'s algorithm and the number of work slots used.

    Raises:
        NotImplementedError: For an operation the printers do not know (named).
    """
    lines, slots = [], 0
    one = pr.const(1.0)
    for k in range(f.n_instructions()):
        op, ins, outs = f.instruction_id(k), f.instruction_input(k), f.instruction_output(k)
        if op == ca.OP_OUTPUT:
            lines.append(pr.statement(pr.output(outs[0], outs[1]), pr.work(ins[0])))
            continue
        target = pr.work(outs[0])
        slots = max(slots, outs[0] + 1)
        args = [pr.work(i) for i in ins if i >= 0]
        if op == ca.OP_INPUT:
            expr = pr.input(ins[0], ins[1])
        elif op == ca.OP_CONST:
            expr = pr.const(float(f.instruction_constant(k)))
        elif op in _BINARY:
            expr = _BINARY[op].format(*args)
        elif op in _UNARY:
            expr = _UNARY[op].format(*args, one=one)
        elif op in _FUNCS:
            expr = f"{pr.func(_FUNCS[op])}({', '.join(args)})"
        elif op in _COMPARE:
            expr = pr.compare(args[0], _COMPARE[op], args[1])
        elif op in _LOGIC:
            expr = pr.logic(args[0], _LOGIC[op], args[1])
        elif op in _SELECT:
            parts = [p.format(*args, zero=pr.const(0.0), one=one) for p in _SELECT[op]]
            expr = pr.select(*parts)
        else:
            raise NotImplementedError(f"CasADi operation {op} in {f.name()} has no printer")
        lines.append(pr.statement(target, expr))
    return lines, slots


def c_float_literal(value: float) -> str:
    """Shortest C literal (``1.5f``) that parses to the float nearest ``value``.

    Pure Python (no NumPy: the text of generated files depends only on pinned packages).
    """
    f32 = struct.unpack("f", struct.pack("f", value))[0]
    for digits in range(1, 10):
        text = f"{f32:.{digits}g}"
        if struct.unpack("f", struct.pack("f", float(text)))[0] == f32:
            break
    if "e" not in text and "." not in text and "inf" not in text and "nan" not in text:
        text += ".0"
    return text + "f"


def c_float_printer(arg_names: list[str], out_name: str) -> Printer:
    """Single precision C: float slots, ``sinf``..., ``f`` literals, no double anywhere."""
    return Printer(
        work=lambda k: f"w{k}", input=lambda i, j: f"{arg_names[i]}[{j}]",
        output=lambda i, j: f"{out_name}[{j}]" if i == 0 else "flags",
        const=c_float_literal, func=lambda n: n + "f",
        compare=lambda a, op, b: f"(({a}{op}{b}) ? 1.0f : 0.0f)",
        select=lambda c, a, b: f"(({c} != 0.0f) ? {a} : {b})",
        logic=lambda a, op, b: f"((({a} != 0.0f) {'||' if op == 'or' else '&&'} ({b} != 0.0f)) ? 1.0f : 0.0f)",
        statement=lambda t, e: f"{t} = {e};")


def numpy_printer(arg_names: list[str]) -> Printer:
    """NumPy, batched over a leading dimension (inputs ``(N, k)``)."""
    np_funcs = {"fabs": "np.abs", "fmax": "np.maximum", "fmin": "np.minimum",
                "atan": "np.arctan"}
    return Printer(
        work=lambda k: f"w{k}", input=lambda i, j: f"{arg_names[i]}[:, {j}]",
        output=lambda i, j: f"out[:, {j}]" if i == 0 else "flags",
        const=lambda v: repr(float(v)), func=lambda n: np_funcs.get(n, "np." + n),
        compare=lambda a, op, b: f"np.where({a} {op} {b}, 1.0, 0.0)",
        select=lambda c, a, b: f"np.where({c} != 0.0, {a}, {b})",
        logic=lambda a, op, b: f"np.where(np.logical_{op}({a} != 0.0, {b} != 0.0), 1.0, 0.0)",
        statement=lambda t, e: f"{t} = {e}")
