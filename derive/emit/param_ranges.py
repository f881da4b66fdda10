"""The E_PARAM range rules of a function: its two-sided parameter bounds, split out.

A spec's ``E_PARAM`` flags of the form ``k < lo`` or ``k <= lo`` together with
``hi < k`` (one parameter entry, constants ``lo >= 0`` and ``hi``) are one entry's
range. They leave the per-call kernel: each family's ``params_check`` applies them,
once per parameter vector (derive/emit/param_check.py), and the laws keep only the
per-call tests the contract asks for. One-sided flags (a length > 0) stay in the kernel.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

from derive.emit.contract import STATUS
from derive.emit.spec import FunctionSpec


@dataclass(frozen=True)
class ParamRange:
    """Entries ``entries`` of input ``arg``, each valid in ``lo < k`` (``lo_open``) or
    ``lo <= k``, and ``k <= hi``."""

    arg: int
    entries: tuple[int, ...]
    lo: float
    lo_open: bool
    hi: float


def split_ranges(spec: FunctionSpec) -> tuple[FunctionSpec, tuple[ParamRange, ...]]:
    """``spec`` without its one-entry E_PARAM range flags, and those ranges grouped by bounds."""
    where = {s: (i, j) for i, (_, syms) in enumerate(spec.inputs) for j, s in enumerate(syms)}
    sides: dict[tuple[int, int], dict[str, tuple]] = {}
    rest = []
    for bit, cond in spec.flags:
        side = _bound(cond, where) if bit == STATUS["E_PARAM"] else None
        if side is None:
            rest.append((bit, cond))
        else:
            sides.setdefault(side[1], {})["hi" if side[0] == "hi" else "lo"] = (side, (bit, cond))
    groups: dict[tuple, list[int]] = {}
    for (i, j), both in sorted(sides.items()):
        if len(both) < 2:                 # one-sided (a length > 0): stays in the kernel
            rest += [flag for _, flag in both.values()]
            continue
        (kind, _, lo), (_, _, hi) = both["lo"][0], both["hi"][0]
        groups.setdefault((i, lo, kind == "lo_open", hi), []).append(j)
    ranges = tuple(ParamRange(i, tuple(js), lo, op, hi) for (i, lo, op, hi), js in groups.items())
    return replace(spec, flags=tuple(rest)), ranges


def _bound(cond: sp.Basic, where: dict) -> tuple[str, tuple[int, int], float] | None:
    """``("lo" | "lo_open" | "hi", entry, value)`` for ``k < lo``, ``k <= lo``, ``hi < k``."""
    if not isinstance(cond, sp.core.relational.Relational) or isinstance(cond, (sp.Eq, sp.Ne)):
        return None
    small, big = cond.lts, cond.gts
    strict = isinstance(cond, (sp.StrictLessThan, sp.StrictGreaterThan))
    if small in where and big.is_number and float(big) >= 0:
        return ("lo" if strict else "lo_open"), where[small], float(big)
    if big in where and small.is_number and strict and float(small) >= 0:
        return "hi", where[big], float(small)
    return None
