"""The C wrappers' two paths, cut from one single-assignment algorithm.

The fast path is the general algorithm with every status condition known false: each
select on a condition becomes the branch it takes, dead statements go, and every other
statement stays as it is. Where no condition holds, both paths do the same IEEE
operations on the same values (bit-identical results, whatever a compiler would have
simplified in a separately derived graph: ``cos(phi) * (1/cos(phi))`` stays a product).

Statements are reordered, never changed: the closure of the status conditions comes
first (the fast path tests them before any division by a guarded value: a handled
singular case raises no divide-by-zero or invalid flag), and the general path receives
the fast path's libm calls of inputs as arguments (a guard that fires costs no second
``sin``/``cos``).
"""
from __future__ import annotations

from dataclasses import replace

from derive.emit.algorithm import _LIBM, Algorithm, Stmt

Ref = tuple[str, int]


def _known_false(alg: Algorithm) -> dict[Ref, bool]:
    """Boolean values whose truth follows from every status condition being false."""
    known: dict[Ref, bool] = {s.args[0]: False for s in alg.stmts if s.kind == "flag"}
    for s in reversed(alg.stmts):             # a false OR has false operands; NOT flips
        if s.target in known and s.kind == "logic" and s.op == "or" and not known[s.target]:
            known.update({a: False for a in s.args})
        elif s.target in known and s.kind == "not":
            known[s.args[0]] = not known[s.target]
    for s in alg.stmts:                       # and forwards
        vals = [known.get(a) for a in s.args]
        if s.kind == "not" and vals[0] is not None:
            known[s.target] = not vals[0]
        elif s.kind == "logic" and s.op == "or" and (True in vals or vals == [False, False]):
            known[s.target] = True in vals
        elif s.kind == "logic" and s.op == "and" and (False in vals or vals == [True, True]):
            known[s.target] = False not in vals
    return known


def _live(stmts: list[Stmt]) -> tuple[Stmt, ...]:
    """``stmts`` without those no result entry or status condition needs."""
    need = {a for s in stmts if s.kind in ("output", "flag") for a in s.args}
    keep = []
    for s in reversed(stmts):
        if s.kind in ("output", "flag") or s.target in need:
            need.update(s.args)
            keep.append(s)
    return tuple(reversed(keep))


def _rebuilt(alg: Algorithm, stmts: tuple[Stmt, ...]) -> Algorithm:
    names = sorted({s.target for s in stmts if s.kind not in ("output", "flag")})
    return Algorithm(stmts, tuple(names), alg.absorbed)


def fast(alg: Algorithm) -> Algorithm | None:
    """The fast path of single-assignment ``alg`` (None where no condition selects a value)."""
    known, alias, out, changed = _known_false(alg), {}, [], False
    for s in alg.stmts:
        s = replace(s, args=tuple(alias.get(a, a) for a in s.args))
        cond = known.get(s.args[0]) if s.args else None
        if s.kind == "select" and cond is not None:
            alias[s.target] = s.args[1] if cond else s.args[2]
        elif s.kind == "select_zero" and cond is True:
            alias[s.target] = s.args[1]
        elif s.kind == "select_zero" and cond is False:
            out.append(Stmt("const", s.target, 0.0))
        else:
            out.append(s)
            continue
        changed = True
    if not changed:
        return None
    return _rebuilt(alg, _live(out))


def shared_calls(fast_alg: Algorithm) -> tuple[Ref, ...]:
    """The fast path's libm calls of input entries: the general path gets their values."""
    reads = {s.target for s in fast_alg.stmts if s.kind == "input"}
    return tuple(s.target for s in fast_alg.stmts if s.kind == "call" and s.op in _LIBM
                 and all(a in reads for a in s.args))


def without(alg: Algorithm, passed: tuple[Ref, ...]) -> Algorithm:
    """``alg`` where the values ``passed`` are arguments, not statements (their reads go
    where nothing else uses them)."""
    return _rebuilt(alg, _live([s for s in alg.stmts if s.target not in passed]))


def conditions_first(alg: Algorithm, bits: tuple[int, ...] | None = None,
                     also: tuple[Ref, ...] = ()) -> tuple[Algorithm, int]:
    """``alg`` with the statements the status conditions (of ``bits``; all by default)
    and the values ``also`` need moved to the front, and how many statements that front
    holds."""
    need: set[Ref] = set(also)
    for s in alg.stmts:
        if s.kind == "flag" and (bits is None or s.target[1] in bits):
            need.update(s.args)
    front: list[Stmt] = []
    for s in reversed(alg.stmts):
        if s.kind not in ("output", "flag") and s.target in need:
            need.update(s.args)
            front.append(s)
    front.reverse()   # (the order of alg: libm calls of inputs stay first)
    rest = [s for s in alg.stmts if s not in front]
    return replace(alg, stmts=tuple(front + rest)), len(front)
