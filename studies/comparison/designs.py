"""The designs the comparison measures, on an equal footing, and its ablations.

**The equal-footing rule.** What the designs share gets the same closed-loop
poles: the pitch error pair at ``-5, -5`` rad/s and the yaw error quadruple at
``-1`` (the two-timescale law's defaults, eps1 = 0.2). Each extra state adds a
pole, placed by one of two stated rules:

- ``own``: on the pole of its own loop (integral law: pitch ``(s+5)^3``, yaw
  ``(s+1)^5``; dynamic extension: pitch ``(s+5)^4``, yaw ``(s+1)^4``);
- ``slowest``: on the slowest closed-loop pole, ``-1`` (integral law: pitch
  ``(s+5)^2 (s+1)``; dynamic extension: pitch ``(s+5)^2 (s+1)^2``, the product's
  default of :mod:`sim.model.law_gains`).

The ablations give each law the other's pitch gains (the integral law with the
two-timescale law's ``k1, k2``, and the other way round), so that what the
design does can be told from what its gains do. The LQR baseline places no
poles: its closed-loop poles are what its weights give (the page lists them).
"""
from __future__ import annotations

import numpy as np

from heli3dof.parameters import hurwitz_poly
from studies.jobs import Design

EPS1 = 0.2
FAST, SLOW = -5.0, -1.0
RULES = ("own", "slowest")


def _fast_time(poles) -> np.ndarray:
    """Monic coefficients, highest first, of the pitch polynomial in fast time ``eps1 d/dt``."""
    return hurwitz_poly([EPS1 * p for p in poles], len(poles), "fast")


def integral(rule: str, label: str | None = None) -> Design:
    """The integral law under a rule: ``gains`` k1..k6 and ``ki = (ki_psi, ki_th)``."""
    pitch = _fast_time([FAST, FAST, FAST if rule == "own" else SLOW])
    yaw = hurwitz_poly([SLOW] * 5, 5, "slow")
    k2, k1, ki_th = pitch[1:]
    k6, k5, k4, k3, ki_psi = yaw[1:]
    return Design(label or f"integral ({rule})", "integral",
                  {"gains": (k1, k2, k3, k4, k5, k6), "ki": (ki_psi, ki_th), "eps1": EPS1})


def dynext(rule: str) -> Design:
    """The dynamic extension under a rule: ``a0..a3, b0..b3`` set in its ``p``."""
    a = hurwitz_poly([SLOW] * 4, 4, "slow")[:0:-1]
    b = hurwitz_poly([FAST, FAST] + [FAST if rule == "own" else SLOW] * 2, 4, "fast")[:0:-1]
    return Design(f"dynext ({rule})", "dynext", p_law=tuple(enumerate(np.r_[a, b], start=2)))


def two_timescale() -> Design:
    return Design("two-timescale", "two-timescale")


def ablations() -> tuple[Design, Design]:
    """(integral law with the two-timescale law's k1, k2; two-timescale law with the
    integral law's (own) k1, k2): the other gains kept."""
    own = integral("own")
    k1, k2 = own.changes["gains"][:2]
    mixed = dict(own.changes, gains=(1.0, 2.0, *own.changes["gains"][2:]))
    return (Design("integral, two-timescale k1 k2", "integral", mixed),
            Design("two-timescale, integral k1 k2", "two-timescale",
                   {"gains": (k1, k2, 1.0, 4.0, 6.0, 4.0), "eps1": EPS1}))


def rule_designs(rule: str) -> tuple[Design, ...]:
    """The two-timescale law and the two 8-state designs under one rule."""
    return (two_timescale(), integral(rule), dynext(rule))


LQR = Design("LQR + integral", "lqr-integral")
PRINTED = Design("printed Eq. 58", "printed")
