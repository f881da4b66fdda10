"""One CasADi SX algorithm as typed, register-like statements, shared by every printer.

CasADi reuses work slots, so the statements stay register-like assignments in
instruction order. The walk rewrites three things every backend wants:

- one reciprocal per denominator: ``a/b`` becomes ``a*r`` with ``r = 1/b``
  computed once (CasADi's SX folds ``a*(1/b)`` back into ``a/b``);
- ``if_else(c, x, y)`` (in SX ``(c?x:0) + (!c?y:0)``) becomes one select;
- comparisons and logic are boolean, and each status bit is one condition, so
  the wrappers build the status from integer bits.

It also finds the input entries whose NaN or Inf is *absorbed* before it reaches
a result entry (a denominator: ``1/Inf = 0``; a compared or ``copysign`` sign
value; an unused entry) when no status condition holds. Every other entry
reaches a result through operations that keep NaN/Inf non-finite (``+ - *``,
numerator, ``sin``...), so a finite result with no status bit proves it finite:
the wrappers check only the absorbed entries up front and the rest only when a
result is not finite or a status bit is set.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import casadi as ca

_BINARY = {ca.OP_ADD: "+", ca.OP_SUB: "-", ca.OP_MUL: "*", ca.OP_DIV: "/"}
_UNARY = {ca.OP_ASSIGN: "assign", ca.OP_NEG: "neg", ca.OP_SQ: "sq", ca.OP_TWICE: "twice"}
_CALLS = {ca.OP_SIN: "sin", ca.OP_COS: "cos", ca.OP_TAN: "tan", ca.OP_ATAN: "atan",
          ca.OP_SQRT: "sqrt", ca.OP_FABS: "fabs", ca.OP_FMAX: "fmax", ca.OP_FMIN: "fmin",
          ca.OP_COPYSIGN: "copysign"}
_LIBM = {"sin", "cos", "tan", "atan"}   # calls (not inlined): nothing should live across them
_COMPARE = {ca.OP_LT: "<", ca.OP_LE: "<=", ca.OP_EQ: "==", ca.OP_NE: "!="}
_LOGIC = {ca.OP_OR: "or", ca.OP_AND: "and"}
_BOOL = set(_COMPARE) | set(_LOGIC) | {ca.OP_NOT}
# Operand positions through which a NaN or +-Inf always gives a non-finite result.
_KEEPS_NONFINITE = {ca.OP_ADD: (0, 1), ca.OP_SUB: (0, 1), ca.OP_MUL: (0, 1), ca.OP_DIV: (0,),
                    ca.OP_ASSIGN: (0,), ca.OP_NEG: (0,), ca.OP_SQ: (0,), ca.OP_TWICE: (0,),
                    ca.OP_SIN: (0,), ca.OP_COS: (0,), ca.OP_TAN: (0,), ca.OP_SQRT: (0,),
                    ca.OP_FABS: (0,), ca.OP_COPYSIGN: (0,)}


@dataclass(frozen=True)
class Stmt:
    """``target = kind(op, args)``.

    Attributes:
        kind: ``input const binary unary call recip compare not logic select
            select_zero output flag``.
        target: ``(space, index)``: ``w`` real slot, ``b`` boolean slot, ``r``
            reciprocal, ``out`` result entry, ``flag`` status condition (index = bit).
        op: Operator, function name, ``(argument, entry)`` of an input, or a constant.
        args: Operands, each ``(space, index)`` with space ``w``, ``b`` or ``r``.
    """

    kind: str
    target: tuple[str, int]
    op: object
    args: tuple[tuple[str, int], ...] = ()
    value: tuple[tuple[str, int], ...] = ()   # the same target and args, one name per value


@dataclass(frozen=True)
class Algorithm:
    """Statements and what the wrappers need to check around them.

    Attributes:
        stmts: In evaluation order.
        names: Every assigned ``(space, index)`` except outputs and flags, sorted.
        absorbed: ``(argument, entry)`` pairs a NaN/Inf can vanish from (check first).
    """

    stmts: tuple[Stmt, ...]
    names: tuple[tuple[str, int], ...]
    absorbed: tuple[tuple[int, int], ...]

    def single_assignment(self) -> Algorithm:
        """The same statements with one name per value, math calls first: each call whose
        operands are inputs moves to the front with their reads, any other right after its
        operands, the other reads just before their first use (fewer values live across a
        call for a compiler to save and restore)."""
        stmts = [replace(s, target=s.value[0], args=s.value[1:]) for s in self.stmts]
        order = [s for s in stmts if s.kind not in ("input", "const")]
        reads = {s.target: s for s in stmts if s.kind in ("input", "const")}
        front = []
        calls = [s for s in order if s.kind == "call" and s.op in _LIBM]
        for s in [s for s in calls if all(a in reads for a in s.args)]:
            front += [reads.pop(a) for a in dict.fromkeys(s.args) if a in reads] + [s]
            order.remove(s)
        out: list[Stmt] = []
        for s in order:
            out += [reads.pop(a) for a in dict.fromkeys(s.args) if a in reads]
            if s in calls:
                defined = [i for i, t in enumerate(out) if t.target in s.args]
                out.insert(max(defined, default=-1) + 1, s)
            else:
                out.append(s)
        out = front + out
        names = sorted({s.target for s in out if s.kind not in ("output", "flag")})
        return Algorithm(tuple(out), tuple(names), self.absorbed)


def walk(f: ca.Function, bits: tuple[int, ...]) -> Algorithm:
    """The statements of ``f: inputs -> (result, condition of bits[0], ...)``.

    Raises:
        NotImplementedError: For an operation the printers do not know (named).
    """
    n = f.n_instructions()
    ops = [f.instruction_id(k) for k in range(n)]
    slot_of, src, last = {}, {}, {}   # per instruction: slot written, operand instructions
    for k in range(n):
        if ops[k] not in (ca.OP_INPUT, ca.OP_CONST, ca.OP_OUTPUT):
            src[k] = tuple(last[s] for s in f.instruction_input(k) if s >= 0)
        elif ops[k] == ca.OP_OUTPUT:
            src[k] = (last[f.instruction_input(k)[0]],)
        if ops[k] != ca.OP_OUTPUT:
            s = f.instruction_output(k)[0]
            slot_of[k], last[s] = s, k
    uses = {k: 0 for k in range(n)}
    for args in src.values():
        for a in args:
            uses[a] += 1
    skip, fused = _fusions(ops, src, uses, slot_of)
    stmts, recip, names = [], {}, set()

    def ref(v, ssa=False):
        if ops[v] == ca.OP_INV:
            return ("r", recip[src[v][0]])
        return ("b" if ops[v] in _BOOL else "w", v if ssa else slot_of[v])

    def reciprocal(v):
        if v not in recip:
            recip[v] = len(recip)
            stmts.append(Stmt("recip", ("r", recip[v]), None, (ref(v),),
                              (("r", recip[v]), ref(v, True))))
        return ("r", recip[v])

    for k in range(n):
        op = ops[k]
        if k in skip:
            continue
        if op == ca.OP_OUTPUT:
            i, j = f.instruction_output(k)
            target = ("out", j) if i == 0 else ("flag", bits[i - 1])
            stmts.append(Stmt("output" if i == 0 else "flag", target, None, (ref(src[k][0]),),
                              (target, ref(src[k][0], True))))
            continue
        if op == ca.OP_INV:
            reciprocal(src[k][0])
            continue
        operands = fused.get(k, src.get(k, ()))
        args = tuple(ref(a) for a in operands)
        vargs = tuple(ref(a, True) for a in operands)
        target = ("b" if op in _BOOL else "w", slot_of[k])
        if k in fused:
            stmt = Stmt("select", target, None, args)
        elif op == ca.OP_INPUT:
            stmt = Stmt("input", target, tuple(f.instruction_input(k)))
        elif op == ca.OP_CONST:
            stmt = Stmt("const", target, float(f.instruction_constant(k)))
        elif op == ca.OP_DIV:
            r = reciprocal(src[k][1])
            args, vargs = (args[0], r), (vargs[0], r)
            stmt = Stmt("binary", target, "*", args)
        else:
            stmt = _plain(op, target, args, f.name())
        stmts.append(replace(stmt, value=((target[0], k),) + vargs))
        names.add(target)
    names |= {s.target for s in stmts if s.kind == "recip"}
    return Algorithm(tuple(stmts), tuple(sorted(names)), _absorbed(f, ops, src, bits))


def _plain(op: int, target: tuple[str, int], args: tuple, fname: str) -> Stmt:
    """A statement that maps one instruction to one operation."""
    for kind, table in (("binary", _BINARY), ("unary", _UNARY), ("call", _CALLS),
                        ("compare", _COMPARE), ("logic", _LOGIC)):
        if op in table:
            return Stmt(kind, target, table[op], args)
    if op == ca.OP_NOT:
        return Stmt("not", target, None, args)
    if op == ca.OP_IF_ELSE_ZERO:
        return Stmt("select_zero", target, None, args)
    raise NotImplementedError(f"CasADi operation {op} in {fname} has no printer")


def _fusions(ops, src, uses, slot_of):
    """``(c?x:0) + (!c?y:0)`` sums that become one select where c, x, y are still in their
    slots at the sum (the writes of the skipped parts do not count)."""
    skip, fused, negs = set(), {}, {}
    for k, op in enumerate(ops):
        if op != ca.OP_ADD or len(set(src[k])) != 2:
            continue
        p, q = src[k]
        if not all(ops[v] == ca.OP_IF_ELSE_ZERO and uses[v] == 1 for v in (p, q)):
            continue
        if ops[src[q][0]] != ca.OP_NOT:
            p, q = q, p
        cond, neg = src[p][0], src[q][0]
        if ops[neg] != ca.OP_NOT or src[neg][0] != cond:
            continue
        x, y = src[p][1], src[q][1]
        parts = {p, q} | ({neg} if uses[neg] == 1 else set())
        if all(slot_of.get(w) != slot_of[v] or w in skip | parts
               for v in (cond, x, y) for w in range(v + 1, k)):
            fused[k] = (cond, x, y)
            skip |= parts
            negs[neg] = negs.get(neg, 0) + 1
    # a negation that only fused selects read (one condition of several selects) goes too:
    # skipping a write never breaks the slot check above
    skip |= {neg for neg, n in negs.items() if n == uses[neg]}
    return skip, fused


def _absorbed(f, ops, src, bits) -> tuple[tuple[int, int], ...]:
    """Input entries with no NaN/Inf-keeping path to a result entry when every condition is false."""
    known: dict[int, bool] = {}
    for k, op in enumerate(ops):          # each condition output observed false
        if op == ca.OP_OUTPUT and f.instruction_output(k)[0] > 0:
            known[src[k][0]] = False
    for k in reversed(range(len(ops))):   # false OR -> false operands; NOT flips
        if k in known and ops[k] == ca.OP_OR and not known[k]:
            known.update({a: False for a in src[k]})
        elif k in known and ops[k] == ca.OP_NOT:
            known[src[k][0]] = not known[k]
    for k, op in enumerate(ops):          # and forwards: NOT of a known value
        if op == ca.OP_NOT and src[k][0] in known:
            known[k] = not known[src[k][0]]
    reach: dict[int, frozenset] = {}
    for k, op in enumerate(ops):
        if op == ca.OP_INPUT:
            reach[k] = frozenset([tuple(f.instruction_input(k))])
        elif op == ca.OP_IF_ELSE_ZERO:
            reach[k] = reach[src[k][1]] if known.get(src[k][0]) is True else frozenset()
        elif op in _KEEPS_NONFINITE:
            reach[k] = frozenset().union(*(reach[src[k][i]] for i in _KEEPS_NONFINITE[op]))
        elif op == ca.OP_OUTPUT:
            reach[k] = reach[src[k][0]] if f.instruction_output(k)[0] == 0 else frozenset()
        else:
            reach[k] = frozenset()
    covered = frozenset().union(*(reach[k] for k, op in enumerate(ops) if op == ca.OP_OUTPUT))
    entries = [(i, j) for i in range(f.n_in()) for j in range(f.size1_in(i))]
    return tuple(e for e in entries if e not in covered)
