"""One emitted function (:class:`FunctionSpec`): contract name, argument order, ordered
steps, result and status flags, and its CasADi form.

Each spec is built from derivation results only (derive/emit/functions.py and its
neighbours) and turned into a CasADi function ``name(inputs...) -> (result, flags)`` by
the one translator. ``flags`` carries the law-specific status bits; the backends add
the non-finite checks around it.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import casadi as ca
import sympy as sp

from derive.calculus import is_light
from derive.emit.translate import Memo, to_casadi
from derive.graph import substitute
from derive.symbols import plain_name
from derive.units import labelled

#: An argument's entries, in order.
Symbols = tuple[sp.Symbol, ...]


@dataclass(frozen=True)
class FunctionSpec:
    """One emitted function.

    Attributes:
        name: Contract name without prefix (``controller`` -> ``heli3dof_controller``).
        summary: One line for docstrings and the header, citing the paper.
        inputs: ``(argument name, symbols)`` in call order.
        output: ``(argument name, entry names)``.
        extra_outputs: Further outputs, same form (a controller's state derivative);
            ``result`` lists the entries of all outputs in order.
        steps: Ordered ``(symbol, expression)`` assignments.
        result: Output expressions in terms of inputs and step symbols.
        flags: ``(status bit, condition)`` pairs: the bit is set where the condition holds.
        param_rule: What ``E_PARAM`` means for this function (error messages, docs).
        shape: Matrix shape of a flattened (row-major) output; NumPy returns it reshaped.
        layout: Entry ``(i, j)`` of a matrix output, for the docs (``d u_i / d x_j``).
        notes: Extra documentation lines (e.g. which error polynomial a gain belongs to).
    """

    name: str
    summary: str
    inputs: tuple[tuple[str, tuple[sp.Symbol, ...]], ...]
    output: tuple[str, tuple[str, ...]]
    steps: tuple[tuple[sp.Symbol, sp.Expr], ...]
    result: tuple[sp.Expr, ...]
    flags: tuple[tuple[int, sp.Basic], ...] = ()
    param_rule: str = ""
    shape: tuple[int, ...] = ()
    layout: str = ""
    extra_outputs: tuple[tuple[str, tuple[str, ...]], ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def arg_names(self) -> list[str]:
        """Argument names in call order."""
        return [n for n, _ in self.inputs]

    def describe(self) -> dict:
        """Names, sizes and entry names of the arguments: what every backend's template needs."""
        outs, offset = [], 0
        for name, entries in (self.output,) + self.extra_outputs:
            outs.append({"name": name, "size": len(entries), "entries": list(entries),
                         "labels": labelled(list(entries)), "offset": offset})
            offset += len(entries)
        return {"name": self.name, "summary": self.summary, "param_rule": self.param_rule,
                "inputs": [{"name": n, "size": len(s), "entries": [plain_name(v) for v in s],
                            "labels": labelled([plain_name(v) for v in s])}
                           for n, s in self.inputs],
                "output": {"name": self.output[0], "size": len(self.output[1]),
                           "entries": list(self.output[1]), "labels": labelled(list(self.output[1])),
                           "shape": list(self.shape), "layout": self.layout},
                "outputs": outs, "n_result": len(self.result), "notes": list(self.notes)}

    @property
    def status_bits(self) -> tuple[int, ...]:
        """The law-specific status bits this function can set, ascending."""
        return tuple(sorted({b for b, _ in self.flags}))

    def flags_false(self) -> FunctionSpec:
        """The same function where every status condition is false: each guard's
        ``Piecewise`` reduces to its unguarded branch (the C wrappers' fast path)."""
        off = {c: sp.false for _, c in self.flags}
        return replace(self, steps=tuple((s, substitute(e, off)) for s, e in self.steps),
                       result=tuple(substitute(e, off) for e in self.result))

    def _symbolic(self) -> tuple[list[ca.SX], ca.SX, list[ca.SX]]:
        """Input symbols, result and one 0/1 condition per status bit (its conditions OR-ed)."""
        args = [ca.SX.sym(n, len(s)) for n, s in self.inputs]
        env = {sym: a[i] for (_, syms), a in zip(self.inputs, args) for i, sym in enumerate(syms)}
        memo = Memo(by_value=not is_light())
        for sym, expr in self.steps:
            env[sym] = to_casadi(expr, env, memo)
        res = ca.vertcat(*[to_casadi(e, env, memo) for e in self.result])
        conds = [to_casadi(sp.Or(*[c for b, c in self.flags if b == bit]), env, memo)
                 for bit in self.status_bits]
        return args, res, conds

    def to_casadi(self) -> ca.Function:
        """``name(inputs...) -> (result, flags)`` as a CasADi SX function with CSE."""
        args, res, conds = self._symbolic()
        flags = ca.SX(0)
        for bit, cond in zip(self.status_bits, conds):
            flags = flags + bit * cond
        return ca.Function(self.name, args, [res, flags],
                           [n for n, _ in self.inputs],
                           ["_".join(n for n, _ in (self.output,) + self.extra_outputs), "flags"],
                           {"cse": True})

    def kernel(self) -> ca.Function:
        """``name(inputs...) -> (result, condition of each status bit)``: what the emitted
        code evaluates (the wrappers turn the conditions into integer status bits)."""
        args, res, conds = self._symbolic()
        return ca.Function(self.name, args, [res, *conds], [n for n, _ in self.inputs],
                           [self.output[0], *(f"bit{b}" for b in self.status_bits)], {"cse": True})
