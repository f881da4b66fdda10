"""Parameters checked once: the range rule of each parameter family, out of the per-call code.

A family is every emitted function that takes the same parameter vector ``p`` and has a
range rule (derive/emit/param_ranges.py finds the two-sided ``E_PARAM`` flags). Each
family gets one ``<family>params_check(p)`` (C double and float, NumPy) with the full
rule, and its functions keep per call only what protects the call: of the rule, a
positivity test of each entry whose range excludes zero from above (``eps1 > 0``, one
comparison; the law divides by it). A parameter vector that passes that test but not
the rule gives finite outputs at whatever status the per-call checks give.

The NumPy functions still apply the whole rule on every call (they raise): their
plain-float kernel (one state) sets :data:`RANGE_BIT`, a bit no C function returns,
where the rule fails; their chunked kernels (batches) are the C kernels, and the rule
is tested on each chunk's block of ``p`` with one min and one max per range
(derive/emit/python_backend.py).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

from derive.emit.contract import STATUS
from derive.emit.param_ranges import ParamRange, split_ranges
from derive.emit.spec import FunctionSpec

#: NumPy kernels only: "the full range rule fails" (above every contract status bit).
RANGE_BIT = 256


@dataclass(frozen=True)
class Family:
    """The functions sharing one parameter vector and its range rule.

    Attributes:
        name: Name of its check without the C prefix (``params_check``, ``dynext_params_check``).
        size: Entries of ``p``.
        ranges: The rule, ``arg`` 0 standing for ``p``.
        members: Names of the functions of the family.
    """

    name: str
    size: int
    ranges: tuple[ParamRange, ...]
    members: tuple[str, ...]


def _per_call(spec: FunctionSpec, ranges: tuple[ParamRange, ...]) -> tuple:
    """``E_PARAM`` where an entry whose range starts above zero is ``<= 0``."""
    return tuple((STATUS["E_PARAM"], sp.Le(spec.inputs[r.arg][1][j], 0))
                 for r in ranges if r.lo > 0 for j in r.entries)


def _kept(spec: FunctionSpec, ranges: tuple[ParamRange, ...]) -> tuple[sp.Symbol, ...]:
    """The entries of the rule (the translator forms their products first)."""
    return spec.bounded + tuple(spec.inputs[r.arg][1][j] for r in ranges for j in r.entries)


def split_p(spec: FunctionSpec) -> tuple[FunctionSpec, tuple[ParamRange, ...]]:
    """:func:`split_ranges` for the parameter vector ``p`` only: the ranges of other inputs
    (the settings ``q`` of the estimator and the command generator) stay per call."""
    rest, ranges = split_ranges(spec)
    p_at = spec.arg_names.index("p") if "p" in spec.arg_names else None
    kept = tuple(r for r in ranges if r.arg == p_at)
    if len(kept) == len(ranges):
        return rest, kept
    others = {spec.inputs[r.arg][1][j] for r in ranges if r.arg != p_at for j in r.entries}
    back = tuple((b, c) for b, c in spec.flags if b == STATUS["E_PARAM"]
                 and (b, c) not in rest.flags and c.free_symbols & others)
    return replace(rest, flags=rest.flags + back), kept


def c_kernel_spec(spec: FunctionSpec) -> tuple[FunctionSpec, tuple[ParamRange, ...]]:
    """What the C functions evaluate: ``spec`` with the per-call tests instead of its rule."""
    rest, ranges = split_p(spec)
    if not ranges:
        return spec, ranges
    return replace(rest, flags=rest.flags + _per_call(spec, ranges),
                   bounded=_kept(spec, ranges)), ranges


def python_kernel_spec(spec: FunctionSpec) -> FunctionSpec:
    """What the plain-float NumPy-module kernels evaluate: the C flags, and :data:`RANGE_BIT`
    where the rule fails."""
    rest, ranges = split_p(spec)
    if not ranges:
        return spec
    rule = tuple((RANGE_BIT, c) for b, c in spec.flags if b == STATUS["E_PARAM"]
                 and (b, c) not in rest.flags)
    return replace(rest, flags=rest.flags + _per_call(spec, ranges) + rule,
                   bounded=_kept(spec, ranges))


def families(specs: list[FunctionSpec]) -> list[Family]:
    """One family per parameter vector with a range rule, named after its first function
    (``controller`` -> ``params_check``, ``dynext_controller`` -> ``dynext_params_check``).

    Raises:
        ValueError: Two functions of one family disagree on an entry's range.
    """
    found: dict[tuple, dict] = {}
    for spec in specs:
        args = dict(spec.inputs)
        _, ranges = split_p(spec)
        if "p" not in args or not ranges:
            continue
        p_at = spec.arg_names.index("p")
        fam = found.setdefault(args["p"], {"name": spec.name.removesuffix("controller")
                                           + "params_check", "rule": {}, "members": []})
        fam["members"].append(spec.name)
        for r in ranges:
            if r.arg != p_at:
                continue
            for j in r.entries:
                bound = (r.lo, r.lo_open, r.hi)
                if fam["rule"].setdefault(j, bound) != bound:
                    raise ValueError(f"{spec.name}: p[{j}] has range {bound}, another "
                                     f"function of its family {fam['rule'][j]}")
    out = []
    for p, fam in found.items():
        groups: dict[tuple, list[int]] = {}
        for j, bound in sorted(fam["rule"].items()):
            groups.setdefault(bound, []).append(j)
        ranges = tuple(ParamRange(0, tuple(js), lo, op, hi) for (lo, op, hi), js in groups.items())
        out.append(Family(fam["name"], len(p), ranges, tuple(fam["members"])))
    return out


def c_rule(family: Family, literal) -> list[str]:
    """C conditions, one per entry of ``p``, each true where that entry breaks the rule:
    outside its range (NaN included) or, for an entry with no range, not finite."""
    ranged = {j: r for r in family.ranges for j in r.entries}
    out = []
    for j in range(family.size):
        v = f"p[{j}]"
        if j in ranged:
            r = ranged[j]
            low = f"{literal(r.lo)} {'<' if r.lo_open else '<='} {v}"
            out.append(f"!({low} && {v} <= {literal(r.hi)})")
        else:
            # v * 0 is +-0 for a finite v and NaN otherwise; <= keeps clear of
            # floating-point equality (-Wfloat-equal)
            out.append(f"!({v} * {literal(0.0)} <= {literal(0.0)})")
    return out
