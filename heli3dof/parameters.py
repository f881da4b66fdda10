"""The parameter vector ``p`` by name, and the gains from pole locations (NumPy only).

``p`` is the plant's parameters, then ``eps1, k1..k6`` (the contract's order
``epsilon, Omega2, eps1, k1, ..., k6`` for the paper's plant; ``P_NAMES`` of a
generated package gives its order). Gains, real time:

- fast (pitch) loop, Eqs. 21-22: ``s^2 + (k2/eps1) s + k1/eps1^2``;
- slow (yaw-roll) loop, Eq. 31: ``s^4 + k6 s^3 + k5 s^2 + k4 s + k3``.

Units (:data:`UNITS`): with ``eps1`` in s, ``k1`` and ``k2`` are dimensionless and
``k3..k6`` are s^-4..s^-1.
"""
from __future__ import annotations

import math
import warnings
from typing import Mapping, Sequence

import numpy as np

from heli3dof._home import own_package

_generated = own_package("generated")

#: Entries of ``p`` of the installed generated package, in order.
P_NAMES: tuple[str, ...] = tuple(_generated.P_NAMES)
#: Unit of each entry of ``p`` ("1": dimensionless).
UNITS: dict[str, str] = dict(_generated.P_UNITS)
DEFAULT_FAST_POLES: tuple[complex, ...] = (-5.0, -5.0)
"""Critically damped pitch pair, time constant 0.2 s (rad/s)."""
DEFAULT_SLOW_POLES: tuple[complex, ...] = (-1.0, -1.0, -1.0, -1.0)
"""Yaw-roll quadruple at -1 rad/s: five times slower than the fast pair."""


GAIN_NAMES: tuple[str, ...] = ("k1", "k2", "k3", "k4", "k5", "k6")


def check_ranges(named: Mapping[str, float]) -> None:
    """The generated law's parameter rule (its E_PARAM), the one place it is written in Python.

    ``eps1`` in ``[EPS1_MIN, EPS1_MAX]`` s, each of ``k1..k6`` in ``(0, GAIN_MAX]``; entries
    that ``named`` does not hold are not checked.

    Raises:
        ValueError: One line naming every entry out of its range.
    """
    bad = []
    eps1 = named.get("eps1")
    if eps1 is not None and not _generated.EPS1_MIN <= eps1 <= _generated.EPS1_MAX:
        bad.append(f"eps1 = {float(eps1)!r} s is outside [{_generated.EPS1_MIN:g}, "
                   f"{_generated.EPS1_MAX:g}]")
    ks = [f"{k} = {float(named[k])!r}" for k in GAIN_NAMES
          if k in named and not 0.0 < named[k] <= _generated.GAIN_MAX]
    if ks:
        bad.append(f"{', '.join(ks)}: gains must be in (0, {_generated.GAIN_MAX:g}] "
                   "(positive for Hurwitz polynomials)")
    if bad:
        raise ValueError("; ".join(bad) + " (the range the generated controller accepts)")


def default_eps1(fast: Sequence[complex]) -> float:
    """``eps1 = 1/sqrt(p1 p2)`` for the fast poles ``p1, p2``: then ``k1 = 1``, ``k2 = 2 zeta``."""
    return 1.0 / math.sqrt(hurwitz_poly(fast, 2, "fast")[2])


def parameter_vector(values: Mapping[str, float] | None = None, /, *,
                     names: Sequence[str] = P_NAMES, **named: float) -> np.ndarray:
    """``p`` from named values: ``parameter_vector(LAB, eps1=0.3)``.

    Args:
        values: A named set (e.g. :data:`LAB`); entries that ``names`` does not list
            are ignored, so one set serves several plants.
        names: The order of ``p`` (default: the installed package's ``P_NAMES``;
            pass ``module.P_NAMES`` for a package emitted for another plant).
        **named: Values that override ``values``; each must be an entry of ``p``.

    Returns:
        ``p``, shape ``(len(names),)``.

    Raises:
        ValueError: A keyword that is not an entry of ``p``, a missing entry, a
            non-finite value, or a tuning outside the generated law's range
            (:func:`check_ranges`); the message names it.
    """
    unknown = sorted(set(named) - set(names))
    if unknown:
        raise ValueError(f"not entries of p: {', '.join(unknown)} (p is {', '.join(names)})")
    merged = {**(values or {}), **named}
    missing = [n for n in names if n not in merged]
    if missing:
        raise ValueError(f"p needs values for: {', '.join(missing)}")
    p = np.array([float(merged[n]) for n in names])
    bad = [n for n, v in zip(names, p) if not math.isfinite(v)]
    if bad:
        raise ValueError(f"non-finite parameter value: {', '.join(bad)}")
    check_ranges(dict(zip(names, p)))
    return p


def hurwitz_poly(poles: Sequence[complex], n: int, which: str) -> np.ndarray:
    """Monic real polynomial with the given roots, checked to be Hurwitz."""
    roots = np.asarray(poles, dtype=complex)
    if roots.shape != (n,):
        raise ValueError(f"{which} poles: expected {n} poles, got {roots.size}")
    if not np.all(np.isfinite(roots)):
        raise ValueError(f"{which} poles must be finite, got {list(poles)}")
    if np.any(roots.real >= 0.0):
        bad = [complex(r) for r in roots if r.real >= 0.0]
        raise ValueError(
            f"{which} poles {bad} are not in the open left half-plane: the closed loop "
            "would not be Hurwitz (every pole needs a negative real part)")
    coeffs = np.poly(roots)
    if np.max(np.abs(coeffs.imag)) > 1e-9 * np.max(np.abs(coeffs)):
        raise ValueError(f"{which} poles: complex poles must come in conjugate pairs")
    return coeffs.real


def gains_from_poles(fast: Sequence[complex] = DEFAULT_FAST_POLES,
                     slow: Sequence[complex] = DEFAULT_SLOW_POLES,
                     eps1: float | None = None) -> dict[str, float]:
    """``eps1, k1..k6`` that place the fast (pitch) and slow (yaw-roll) poles.

    Args:
        fast: The two poles of Eqs. 21-22, rad/s (real time).
        slow: The four roots of Eq. 31, rad/s.
        eps1: Timescale constant of Eq. 18, s. ``None`` picks ``1/sqrt(p1 p2)``
            so that ``k1 = 1`` (then ``k2 = 2 zeta``).

    Returns:
        ``{"eps1": ..., "k1": ..., ..., "k6": ...}``: ``k1 = eps1^2 p1 p2``,
        ``k2 = -eps1 (p1 + p2)``, ``(1, k6, k5, k4, k3)`` the coefficients of
        prod(s - slow pole).

    Raises:
        ValueError: A pole with a nonnegative real part (non-Hurwitz), the wrong
            number of poles, unpaired complex poles, or ``eps1 <= 0``.
    """
    fpoly = hurwitz_poly(fast, 2, "fast")
    spoly = hurwitz_poly(slow, 4, "slow")
    if eps1 is None:
        eps1 = default_eps1(fast)
    if not (eps1 > 0.0 and math.isfinite(eps1)):
        raise ValueError(f"eps1 must be a finite positive timescale constant, got {eps1!r}")
    fastest_slow = max(abs(complex(r).real) for r in slow)
    slowest_fast = min(abs(complex(r).real) for r in fast)
    if slowest_fast <= fastest_slow:
        warnings.warn(
            f"no timescale separation: fast poles (|Re| >= {slowest_fast:g}) are not faster "
            f"than the slow poles (|Re| <= {fastest_slow:g}); Lemma 2 assumes they are",
            stacklevel=2)
    gains = {"eps1": eps1, "k1": eps1**2 * fpoly[2], "k2": eps1 * fpoly[1]}
    gains.update({f"k{i}": c for i, c in zip(range(3, 7), spoly[:0:-1])})
    return {k: float(v) for k, v in gains.items()}


#: The lab helicopter, named: plant parameters (DERIVATION.md) and the default gains.
LAB: dict[str, float] = {**_generated.LAB_HELICOPTER, **gains_from_poles()}
#: ``p`` of the lab helicopter with the default gains, ready to pass (read-only).
LAB_P: np.ndarray = parameter_vector(LAB)
LAB_P.setflags(write=False)
