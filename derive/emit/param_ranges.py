"""E_PARAM range rules in C: a cheap integer filter on the fast path, the exact rule after.

A spec's ``E_PARAM`` flags of the form ``k <= lo``, ``k < lo`` or ``hi < k`` (one
parameter entry, one constant, ``lo >= 0``) are taken out of the C kernel. For a
non-negative IEEE value, the bit pattern read as an unsigned integer is monotonic, so

- one entry passes when ``bits(k) - L < W`` for a window ``[L, L + W)`` inside its
  range (unsigned: a negative k, NaN or Inf lands above), one subtraction and one
  comparison;
- several entries with the same range share one test: each ``bits(k) - L`` lies
  below ``2^m`` for a window ``[L, L + 2^m)`` inside the range, so the OR of the
  differences has no bit at or above ``m``.

Windows span whole binades ([2^-13, 2^13) for eps1 in [1e-4, 1e4]; [2^-985, 2^39)
in double and [2^-89, 2^39) in float for the gains in (0, 1e12]), so their
constants have zero mantissa bits (short immediates on Thumb-2). A valid entry
outside its window (eps1 = 1e-4 or 9e3, a gain of 6e11 or below about 1e-296 in
double) fails the filter and is then judged by the exact rule.

The exact comparisons run only where the filter fires: on the ``check:`` path, which
is the out-of-line ``..._general_`` function where the C file has a fast path.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass, replace

import sympy as sp

from derive.emit.contract import STATUS
from derive.emit.spec import FunctionSpec

_FORMATS = {"double": ("<d", "<Q", 64, "UINT64_C"), "float": ("<f", "<I", 32, "UINT32_C")}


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


def c_range_checks(ranges: tuple[ParamRange, ...], names: list[str], real: str,
                   literal) -> dict[str, str]:
    """C text: ``bits_type``; ``filter`` (true wherever a range is violated, and for a few
    valid values); ``exact`` (true exactly where one is violated, as the SX flags were)."""
    fmt, ufmt, nbits, umacro = _FORMATS[real]

    def bits(v: float) -> int:
        return struct.unpack(ufmt, struct.pack(fmt, v))[0]

    def const(v: int) -> str:
        return f"{umacro}({v:#x})"

    def binade_floor(b: int) -> int:     # the pattern of the largest power of two <= value
        return b & ~((1 << mant) - 1)

    mant = 52 if real == "double" else 23
    tests, exact = [], []
    for r in ranges:
        lo_bits = bits(r.lo) + (1 if r.lo_open else 0)
        hi_bits = bits(r.hi)
        ref = [f"{names[r.arg]}[{j}]" for j in r.entries]
        for v in ref:
            exact += [f"({v} {'<=' if r.lo_open else '<'} {literal(r.lo)})",
                      f"({literal(r.hi)} < {v})"]
        # windows of whole binades [2^a, 2^b): constants with mantissa bits zero (short
        # immediates on Thumb-2), where the range holds one
        top = binade_floor(hi_bits)
        if len(ref) == 1:
            low = -(-lo_bits >> mant) << mant            # smallest power of two >= lo
            if low >= top:
                low, top = lo_bits, hi_bits + 1
            tests.append(f"bits_(&{ref[0]}) - {const(low)} >= {const(top - low)}")
            continue
        m = (top - lo_bits).bit_length() - 1
        low = top - (1 << m)
        diffs = " | ".join(f"(bits_(&{v}) - {const(low)})" for v in ref)
        tests.append(f"(({diffs}) & {const(((1 << nbits) - 1) ^ ((1 << m) - 1))}) != 0")
    return {"bits_type": f"uint{nbits}_t", "filter": " || ".join(tests),
            "exact": " || ".join(exact)}
