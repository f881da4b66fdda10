"""Emitted state estimators: the model-based observer and the filtered differentiator.

Both estimate ``x`` from the measured angles ``y = (psi, theta, phi)`` at each sample
and have the same interface (docs/estimator.md)::

    s = init(y, p, q)                         # s: ESTIMATOR_NS entries, in the order of x
    s_next, xhat = update(s, y, u, p, q)      # u: the input applied since the last sample

``q = (dt, f_psi, f_theta, f_phi, zeta)``: the sample time (s), a bandwidth per axis
(Hz) and one damping ratio. Per axis, the error polynomial ``s^2 + 2 zeta w s + w^2``
(``w = 2 pi f``) is mapped to the z-plane by Tustin's rule, which needs no exp or cos
at run time: with ``a = w dt / 2`` and ``D = 1 + 2 zeta a + a^2`` the poles are the
roots of ``z^2 + c1 z + c0``, ``c1 = (2 a^2 - 2) / D``, ``c0 = (1 - 2 zeta a + a^2) / D``.

Observer (``estimator_*``): one step of the plant with the applied ``u`` and its
acceleration held over the step, corrected by the angle error with the gains
``L1 = 4 zeta a / D`` (angle) and ``L2 / dt = w^2 dt / D`` (rate); the estimation error
of the held-acceleration model then obeys ``z^2 + c1 z + c0`` exactly.

Differentiator (``differentiator_*``): per angle the filter ``yf'' = w^2 (y - yf) -
2 zeta w yf'``, Tustin-discretized with ``y`` the latest sample; ``xhat`` is the measured
angle and the filtered rate. It does not use the model (``p`` and ``u`` are ignored).
"""
from __future__ import annotations

import math

import sympy as sp

from derive.emit.contract import STATUS
from derive.emit.spec import FunctionSpec, Symbols
from derive.model import Plant
from derive.symbols import plain_name

#: 2 pi as the double nearest to it (bandwidths are given in Hz).
TWO_PI = sp.Float(2 * math.pi, 20)

#: The settings ``q``, in order.
Q = sp.symbols("dt f_psi f_theta f_phi zeta", real=True)
Q_NAMES = tuple(str(s) for s in Q)
#: The measured angles ``y``.
Y = sp.symbols("psi_meas theta_meas phi_meas", real=True)
#: Size of the estimator state ``s`` (the same for both estimators).
NS = 6
#: Largest ``f dt`` (Nyquist) and largest damping ratio accepted.
FDT_MAX, ZETA_MAX = 0.5, 10.0
Q_RULE = (f"q[0] (dt) must be > 0, q[1..3] (f_psi, f_theta, f_phi) in (0, {FDT_MAX:g}/dt] "
          f"and q[4] (zeta) in (0, {ZETA_MAX:g}]")


def _q_flags() -> tuple[tuple[int, sp.Basic], ...]:
    dt, zeta = Q[0], Q[4]
    bad = [sp.Le(dt, 0), sp.Le(zeta, 0), sp.Lt(ZETA_MAX, zeta)]
    bad += [c for f in Q[1:4] for c in (sp.Le(f, 0), sp.Lt(FDT_MAX, f * dt))]
    return tuple((STATUS["E_PARAM"], c) for c in bad)


def _axes(plant: Plant) -> list[tuple[sp.Symbol, sp.Symbol, sp.Expr, sp.Symbol, sp.Symbol]]:
    """Per axis: angle, rate, acceleration of the plant, measured angle, bandwidth."""
    if len(plant.q) != 3:
        raise ValueError(f"the estimators need three angles (psi, theta, phi), plant "
                         f"{plant.name} has {len(plant.q)}")
    return list(zip(plant.q, plant.qd, plant.qdd, Y, Q[1:4]))


def _gain_steps(name: str, f: sp.Symbol) -> tuple[list, sp.Symbol, sp.Symbol]:
    """Steps of ``w = 2 pi f``, ``a = w dt / 2``, ``D``; returns them with ``w`` and ``1/D``."""
    dt, zeta = Q[0], Q[4]
    w, a, inv = (sp.Symbol(f"{k}_{name}", real=True) for k in ("w", "a", "invD"))
    return [(w, TWO_PI * f), (a, w * dt / 2), (inv, 1 / (1 + 2 * zeta * a + a**2))], w, inv


def _spec(name: str, summary: str, inputs, steps, result, notes=()) -> FunctionSpec:
    outs = [plain_name(v) for v in result[0]]
    extra = (("xhat", tuple(outs)),) if len(result) > 1 else ()
    return FunctionSpec(name, summary, inputs, ("s_next" if extra else "s", tuple(outs)),
                        tuple(steps), tuple(e for part in result for e in part.values()),
                        _q_flags(), Q_RULE, extra_outputs=extra, notes=notes)


def init_spec(plant: Plant, p: Symbols, kind: str) -> FunctionSpec:
    """``s`` of either estimator from the first measurement: the angles, zero rates."""
    x = plant.x
    s = {v: (Y[i // 2] if i % 2 == 0 else sp.S.Zero) for i, v in enumerate(x)}
    return _spec(f"{kind}_init", f"Starting state s of {kind}_update: the measured angles, "
                 "zero rates", (("y", Y), ("p", p), ("q", Q)), (), (s,))


def observer_update_spec(plant: Plant, p: Symbols) -> FunctionSpec:
    """The model-based observer: predict with the plant and ``u``, correct with ``y``."""
    dt, zeta = Q[0], Q[4]
    steps, s_next = [], {}
    for ang, rate, acc, y, f in _axes(plant):
        n = plain_name(ang)
        gain, w, inv = _gain_steps(n, f)
        acc_s, ap, wp, e = (sp.Symbol(f"{k}_{n}", real=True) for k in ("acc", "pred", "ratepred", "innov"))
        steps += gain + [(acc_s, acc), (ap, ang + dt * rate + dt**2 / 2 * acc_s),
                         (wp, rate + dt * acc_s), (e, y - ap)]
        s_next[ang] = ap + 4 * zeta * gain[1][0] * inv * e
        s_next[rate] = wp + w**2 * dt * inv * e
    ordered = {v: s_next[v] for v in plant.x}
    return _spec("estimator_update", "Model-based observer of x from the measured angles and "
                 "the applied u (plant step with u, Tustin-placed correction; docs/estimator.md)",
                 (("s", plant.x), ("y", Y), ("u", plant.u), ("p", p), ("q", Q)), steps,
                 (ordered, ordered),
                 ("s is the estimate of x at the last sample; u the input applied since then.",
                  "Estimation error per axis: z^2 + c1 z + c0 = 0, the Tustin image of "
                  "s^2 + 2 zeta w s + w^2, w = 2 pi f."))


def differentiator_update_spec(plant: Plant, p: Symbols) -> FunctionSpec:
    """The filtered differentiator (baseline): rates from the angles alone."""
    dt, zeta = Q[0], Q[4]
    steps, s_next, xhat = [], {}, {}
    for ang, rate, _, y, f in _axes(plant):
        n = plain_name(ang)
        gain, w, _ = _gain_steps(n, f)
        inv, e = sp.Symbol(f"invE_{n}", real=True), sp.Symbol(f"err_{n}", real=True)
        steps += gain + [(inv, dt / (1 + zeta * w * dt + w**2 * dt**2 / 4)), (e, y - ang)]
        s_next[ang] = ang + inv * (rate + dt / 2 * w**2 * e)
        s_next[rate] = rate + inv * (w**2 * e - (w**2 * dt / 2 + 2 * zeta * w) * rate)
        xhat[ang], xhat[rate] = y, s_next[rate]
    order = plant.x
    return _spec("differentiator_update", "Filtered differentiator (baseline estimator): the "
                 "measured angles and their rates through s^2 + 2 zeta w s + w^2 (Tustin)",
                 (("s", plant.x), ("y", Y), ("u", plant.u), ("p", p), ("q", Q)), steps,
                 ({v: s_next[v] for v in order}, {v: xhat[v] for v in order}),
                 ("s holds the filtered angles and rates; p and u are not used (the same "
                  "signature as estimator_update).",))


def estimator_specs(plant: Plant, p: Symbols) -> list[FunctionSpec]:
    """The observer and the differentiator, each with its init."""
    return [init_spec(plant, p, "estimator"), observer_update_spec(plant, p),
            init_spec(plant, p, "differentiator"), differentiator_update_spec(plant, p)]
