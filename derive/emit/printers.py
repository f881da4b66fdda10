"""Code printers: one walked algorithm (derive/emit/algorithm.py), statement by statement.

A backend is a small config (:class:`Printer`): how to read an input entry, how
to write a constant, one format string per operation, and the statements that
store a result entry or set a status bit. Every backend prints the same
statements in the same order, so C and Python do the same IEEE operations.
"""
from __future__ import annotations

import struct
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from derive.emit.algorithm import Algorithm

_KIND_OP = {"recip": "recip", "not": "not", "select": "select", "select_zero": "select_zero"}
# logic on the boolean slots (bool: MISRA C:2012 rules 10.1, 10.3 and 14.4 want essentially
# Boolean operands; every operand is a comparison or a slot, without side effects, so a
# compiler need not branch); a == b as a <= b and b <= a: the same for every value (false
# with a NaN, true for -0 == +0) without the floating-point equality that -Wfloat-equal
# (and MISRA C:2012 rule 13.x reviews) flag
_C_OPS = {"+": "({0}+{1})", "-": "({0}-{1})", "*": "({0}*{1})", "/": "({0}/{1})",
          "assign": "{0}", "neg": "(-{0})", "sq": "({0}*{0})", "twice": "({0}+{0})",
          "<": "({0}<{1})", "<=": "({0}<={1})", "==": "(({0}<={1}) && ({1}<={0}))", "!=": "(!(({0}<={1}) && ({1}<={0})))",
          "not": "(!{0})", "or": "({0} || {1})", "and": "({0} && {1})",
          "select": "({0} ? {1} : {2})"}
_C_CALLS = ("sin", "cos", "tan", "atan", "sqrt", "fabs", "fmax", "fmin", "copysign")


@dataclass(frozen=True)
class Printer:
    """Backend config for :func:`render`.

    Attributes:
        input: Entry ``j`` of input argument ``i``.
        const: Literal for a constant.
        ops: Format string per operation; ``{0}``.. are operands, ``{t}`` the target's buffer.
        output: Statement storing result entry ``j`` (given the value's name).
        flag: Statement setting status bit ``bit`` where a condition holds (None: the
            template sets the bits itself, from :func:`flags`).
        statement: Full statement from target name and expression.
        buffer: Where a target lives (``{t}`` in ``ops``); the name itself by default.
    """

    input: Callable[[int, int], str]
    const: Callable[[float], str]
    ops: Mapping[str, str]
    output: Callable[[int, str], str]
    flag: Callable[[int, str], str] | None
    statement: Callable[[str, str], str]
    buffer: Callable[[tuple[str, int]], str] = lambda ref: name(ref)


def name(ref: tuple[str, int]) -> str:
    """``w3`` (real slot), ``b3`` (boolean slot), ``r0`` (shared reciprocal)."""
    return f"{ref[0]}{ref[1]}"


def flags(alg: Algorithm) -> list[tuple[int, str]]:
    """``(status bit, name of its condition)`` in bit order."""
    return [(s.target[1], name(s.args[0])) for s in alg.stmts if s.kind == "flag"]


def render(alg: Algorithm, pr: Printer, inline: bool = False) -> list[str]:
    """The statements of ``alg`` in ``pr``'s language.

    Args:
        alg: The walked algorithm.
        pr: The backend.
        inline: Write each value used once into the expression that uses it (for a
            single-assignment ``alg`` only: no slot is overwritten, so any order is valid).
    """
    uses = Counter(a for s in alg.stmts for a in s.args) if inline else Counter()
    # A value written twice by its consumer's template (fmax, fmin as conditionals) is
    # named, not inlined: nested inlining would double the text at every level.
    named = {a for s in alg.stmts if s.kind not in ("output", "flag", "input", "const")
             for k, a in enumerate(s.args)
             if pr.ops[_KIND_OP.get(s.kind, s.op)].count("{%d}" % k) > 1}
    held: dict[tuple[str, int], str] = {}
    lines = []
    for s in alg.stmts:
        args = [held.pop(a) if a in held else name(a) for a in s.args]
        if s.kind == "output":
            lines.append(pr.output(s.target[1], args[0]))
            continue
        if s.kind == "flag":
            if pr.flag is not None:
                lines.append(pr.flag(s.target[1], args[0]))
            continue
        if s.kind == "input":
            expr = pr.input(*s.op)
        elif s.kind == "const":
            expr = pr.const(s.op)
        else:
            expr = pr.ops[_KIND_OP.get(s.kind, s.op)].format(*args, t=pr.buffer(s.target))
        if uses[s.target] == 1 and s.target not in named:
            held[s.target] = expr
        else:
            lines.append(pr.statement(name(s.target), expr))
    return lines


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


def c_printer(arg_names: list[str], literal: Callable[[float], str], suffix: str) -> Printer:
    """C in one precision: ``suffix`` "" (double) or "f" (``sinf``..., float literals)."""
    ops = {**_C_OPS, **{c: f"{c}{suffix}({{0}}{', {1}' if c in ('fmax', 'fmin', 'copysign') else ''})"
                        for c in _C_CALLS},
           # selects, not libm calls (one minsd/maxsd); equal to fmin/fmax for non-NaN values
           "fmin": "({0} < {1} ? {0} : {1})", "fmax": "({0} > {1} ? {0} : {1})",
           "recip": f"({literal(1.0)}/{{0}})", "select_zero": f"({{0}} ? {{1}} : {literal(0.0)})"}
    return Printer(input=lambda i, j: f"{arg_names[i]}[{j}]", const=literal, ops=ops,
                   output=lambda j, v: f"res_[{j}] = {v};",
                   flag=None,
                   statement=lambda t, e: f"{t} = {e};")


def python_scalar_printer(arg_names: list[str]) -> Printer:
    """Plain Python floats (``math``): one state, no NumPy call (``1/0`` raises: the caller
    then takes the NumPy path)."""
    ops = {**{k: v.replace("(!", "(not ").replace(" && ", " & ") for k, v in _C_OPS.items()},
           "or": "({0} or {1})", "and": "({0} and {1})",
           **{c: f"_m.{c}({{0}})" for c in ("sin", "cos", "tan", "atan", "sqrt")},
           "fabs": "abs({0})", "copysign": "_m.copysign({0}, {1})",
           "fmax": "({0} if {0} > {1} else {1})", "fmin": "({0} if {0} < {1} else {1})",
           "select": "({1} if {0} else {2})", "select_zero": "({1} if {0} else 0.0)",
           "recip": "(1.0/{0})"}
    return Printer(input=lambda i, j: f"{arg_names[i]}[{j}]", const=lambda v: repr(float(v)),
                   ops=ops, output=lambda j, v: f"o{j} = {v}",
                   flag=lambda bit, c: f"if {c}: flags |= {bit}",
                   statement=lambda t, e: f"{t} = {e}")


_NP_UFUNCS = {"+": "add", "-": "subtract", "*": "multiply", "/": "divide", "assign": "positive",
              "neg": "negative", "sin": "sin", "cos": "cos", "tan": "tan", "atan": "arctan",
              "sqrt": "sqrt", "fabs": "absolute", "fmax": "fmax", "fmin": "fmin",
              "copysign": "copysign", "<": "less", "<=": "less_equal", "==": "equal",
              "!=": "not_equal", "not": "logical_not", "or": "logical_or", "and": "logical_and"}
_NP_BINARY = {"+", "-", "*", "/", "fmax", "fmin", "copysign", "<", "<=", "==", "!=", "or", "and"}


def numpy_printer(arg_names: list[str]) -> Printer:
    """NumPy over one chunk of rows, inputs transposed to ``(k, n)``: every operation
    writes into its slot's preallocated row buffer (``W``, ``B``, ``R``), so nothing is
    allocated per step and the work stays in cache."""
    ops = {k: f"np.{u}({{0}}{', {1}' if k in _NP_BINARY else ''}, out={{t}})"
           for k, u in _NP_UFUNCS.items()}
    ops |= {"sq": "np.multiply({0}, {0}, out={t})", "twice": "np.add({0}, {0}, out={t})",
            "recip": "np.divide(1.0, {0}, out={t})", "select": "np.where({0}, {1}, {2})",
            "select_zero": "np.where({0}, {1}, 0.0)"}
    return Printer(input=lambda i, j: f"{arg_names[i]}[{j}]", const=lambda v: repr(float(v)),
                   ops=ops, output=lambda j, v: f"out[:, {j}] = {v}",
                   flag=lambda bit, c: f"np.bitwise_or(flags, {bit}, out=flags, where={c})",
                   statement=lambda t, e: f"{t} = {e}",
                   buffer=lambda ref: f"{ref[0].upper()}[{ref[1]}]")
