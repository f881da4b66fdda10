"""The emitted command generator ``reference_update(ref, setpoint, q) -> ref_next``.

Per channel (``psib``, then ``thb``) the command ``r`` and its four derivatives are the
state of a fifth-order chain (docs/reference.md)::

    r^(5) = 5w (-r'''' + 2w (-r''' + w (-r'' + w/2 (-r' + v_d)))),
    v_d   = clamp(w/5 (clamp(sp, lo, hi) - r), -rate/GAMMA, rate/GAMMA)
          = w/5 clamp(clamp(sp, lo, hi) - r, -e, e),  e = 5 rate / (GAMMA w),

``w = 2 pi f``. Unclamped it is ``(s + w)^5 r = w^5 sp``: five equal real poles, so a
set-point step gives a monotone command. The rate limit acts on ``v_d``, the input of the
inner chain ``r' = 5 w^4 / (s^4 + 5 w s^3 + 10 w^2 s^2 + 10 w^3 s + 5 w^4) v_d``, whose
impulse response has the L1 norm GAMMA (rounded up): ``|r'| <= rate`` whatever ``v_d``
does. The range (``thb`` only; travel is unlimited) clamps the set-point. The error is
clamped before it is scaled (the second form of ``v_d``, the same value): a set-point
near the largest float overflows nothing. The clamps are
continuous functions of the state, so ``r^(5)`` is bounded and ``r''''`` continuous. One
RK4 step over ``dt`` with the set-point held gives ``ref_next``.
"""
from __future__ import annotations

import math

import sympy as sp

from derive.controller import REF
from derive.emit.contract import STATUS
from derive.emit.spec import FunctionSpec
from derive.symbols import plain_name

#: 2 pi as the double nearest to it (bandwidths are given in Hz).
TWO_PI = sp.Float(2 * math.pi, 20)

#: The settings ``q``, in order.
Q = sp.symbols("dt f_psib f_thb rate_psib rate_thb thb_min thb_max", real=True)
Q_NAMES = tuple(str(s) for s in Q)
SETPOINT = sp.symbols("psib_sp thb_sp", real=True)
#: L1 norm of the inner chain's impulse response, 1.14801995 (tests/test_reference.py
#: recomputes it), rounded up.
GAMMA = 1.1481
#: Largest ``f dt``: the chain's poles ``-w`` stay well inside RK4's stability region.
FDT_MAX = 0.05
Q_RULE = (f"q[0] (dt) must be > 0, q[1..2] (f_psib, f_thb) in (0, {FDT_MAX:g}/dt], "
          "q[3..4] (rate_psib, rate_thb) > 0 and q[5] (thb_min) <= q[6] (thb_max)")


def _clamp(v: sp.Expr, lo: sp.Expr, hi: sp.Expr) -> sp.Expr:
    return sp.Piecewise((lo, sp.Lt(v, lo)), (sp.Piecewise((hi, sp.Lt(hi, v)), (v, True)), True))


def _field(r: tuple, target: sp.Expr, w: sp.Symbol, vmax: sp.Symbol, emax: sp.Symbol) -> tuple:
    """``(r', r'', r''', r'''', r^(5))`` of the chain at ``r`` for the clamped ``target``."""
    vd = w / 5 * _clamp(target - r[0], -emax, emax)     # emax = 5 vmax / w
    r5 = 5 * w * (-r[4] + 2 * w * (-r[3] + w * (-r[2] + w / 2 * (-r[1] + vd))))
    return (r[1], r[2], r[3], r[4], r5)


def _rk4(name: str, r: tuple, target: sp.Expr, w: sp.Symbol, vmax: sp.Symbol, emax: sp.Symbol,
         dt: sp.Symbol):
    """Steps of one RK4 step of a channel; returns them and the new state."""
    steps, stages, base = [], [], r
    for j, frac in enumerate((sp.S.Half, sp.S.Half, sp.S.One, None)):
        k = sp.symbols(f"k{j + 1}_{name}_0:5", real=True)
        steps += list(zip(k, _field(base, target, w, vmax, emax)))
        stages.append(k)
        if frac is not None:
            base = sp.symbols(f"y{j + 2}_{name}_0:5", real=True)
            steps += [(b, ri + frac * dt * ki) for b, ri, ki in zip(base, r, k)]
    k1, k2, k3, k4 = stages
    new = tuple(ri + dt / 6 * (a + 2 * b + 2 * c + d) for ri, a, b, c, d in zip(r, k1, k2, k3, k4))
    return steps, new


def reference_update_spec() -> FunctionSpec:
    """One sample of the command generator, both channels."""
    dt, f_psi, f_th, v_psi, v_th, lo, hi = Q
    steps, result = [], []
    for name, r, sp_, f, v, target in (("psib", REF[:5], SETPOINT[0], f_psi, v_psi, None),
                                       ("thb", REF[5:], SETPOINT[1], f_th, v_th, (lo, hi))):
        w, vmax, emax, tgt = (sp.Symbol(f"{k}_{name}", real=True)
                              for k in ("w", "vmax", "emax", "target"))
        steps += [(w, TWO_PI * f), (vmax, v / GAMMA), (emax, 5 * vmax / w),
                  (tgt, sp_ if target is None else _clamp(sp_, *target))]
        ch_steps, new = _rk4(name, r, tgt, w, vmax, emax, dt)
        steps += ch_steps
        result += new
    bad = [sp.Le(dt, 0), sp.Le(v_psi, 0), sp.Le(v_th, 0), sp.Lt(hi, lo)]
    bad += [c for f in (f_psi, f_th) for c in (sp.Le(f, 0), sp.Lt(FDT_MAX, f * dt))]
    return FunctionSpec(
        "reference_update", "Command generator: ref one sample towards the set-point through a "
                            "fifth-order chain per channel (continuous 4th derivative) with "
                            "bandwidth, rate and range limits (docs/reference.md)",
        (("ref", REF), ("setpoint", SETPOINT), ("q", Q)),
        ("ref_next", tuple(plain_name(s) for s in REF)), tuple(steps), tuple(result),
        tuple((STATUS["E_PARAM"], c) for c in bad), Q_RULE,
        notes=("Unlimited, each channel is (s + w)^5 r = w^5 sp, w = 2 pi f; |r'| <= rate; "
               "thb_sp is clamped to [thb_min, thb_max].",))
