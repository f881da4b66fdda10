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
angle and the filtered rate. It does not use the model (``p`` is ignored).

Rotor lag (both estimators): with ``motor_lag = tau > 0`` each rotor's thrust follows its
command through ``F' = (K_f V - F) / tau``, and so do the inputs ``u``, which are linear
in the two thrusts. ``s`` carries the delivered inputs after the six of ``x``; over a
sample they move towards the written ``u`` by ``beta = (2c - 1) / (2c + 1)``, ``c = tau /
dt`` (Tustin's image of ``exp(-dt / tau)``; 0 for ``c <= 1/2``), and the observer's
plant step takes their mean over the sample, ``u + (d - u) c (1 - beta)``. At ``tau = 0``
both are ``u``: the estimators are those without the lag. ``lag_command`` is the voltage
path's compensation: it writes ``d + (tau / lag_follow) (u - d)``, so that the delivered
inputs follow the law's ``u`` within the time constant ``lag_follow`` instead of ``tau``
(the lead ``(tau s + 1) / (lag_follow s + 1)``), and ``u`` itself when ``tau <=
lag_follow``. Until the first update the delivered inputs are unknown (``s``'s last
entry is 0): they are taken as the first ``u`` written, as a run that starts in flight has.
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
Q = sp.symbols("dt f_psi f_theta f_phi zeta motor_lag lag_follow", real=True)
Q_NAMES = tuple(str(s) for s in Q)
#: The measured angles ``y``.
Y = sp.symbols("psi_meas theta_meas phi_meas", real=True)
#: The delivered inputs (after the rotor lag) and whether they are known yet, in ``s``.
LAG = sp.symbols("u_s_rotor u_d_rotor lag_known", real=True)
#: Size of the estimator state ``s`` (the same for both estimators): ``x``, then ``LAG``.
NS = 6 + len(LAG)
#: Largest ``f dt`` (Nyquist) and largest damping ratio accepted.
FDT_MAX, ZETA_MAX = 0.5, 10.0
#: Shortest ``lag_follow`` in samples (the compensation with one sample of delay is then
#: well damped).
FOLLOW_MIN = 2
Q_RULE = (f"q[0] (dt) must be > 0, q[1..3] (f_psi, f_theta, f_phi) in (0, {FDT_MAX:g}/dt], "
          f"q[4] (zeta) in (0, {ZETA_MAX:g}], q[5] (motor_lag) >= 0 and q[6] (lag_follow) "
          f">= {FOLLOW_MIN} dt")


def _q_flags() -> tuple[tuple[int, sp.Basic], ...]:
    dt, zeta, tau, follow = Q[0], Q[4], Q[5], Q[6]
    bad = [sp.Le(dt, 0), sp.Le(zeta, 0), sp.Lt(ZETA_MAX, zeta), sp.Lt(tau, 0),
           sp.Lt(follow, FOLLOW_MIN * dt)]
    bad += [c for f in Q[1:4] for c in (sp.Le(f, 0), sp.Lt(FDT_MAX, f * dt))]
    return tuple((STATUS["E_PARAM"], c) for c in bad)


def _delivered(plant: Plant) -> tuple[list, list[sp.Symbol]]:
    """Steps of the delivered inputs at the last sample: ``s``'s, or the written ``u``
    before the first update."""
    steps, d = [], []
    for u, held in zip(plant.u, LAG[:2]):
        sym = sp.Symbol(f"{plain_name(u)}_last", real=True)
        steps.append((sym, sp.Piecewise((held, sp.Lt(0, LAG[2])), (u, True))))
        d.append(sym)
    return steps, d


def _lag_steps(plant: Plant) -> tuple[list, dict, dict]:
    """Steps of the rotor lag over a sample; returns them, the mean delivered inputs over
    the sample (by input symbol) and the lag entries of ``s_next``."""
    dt, tau = Q[0], Q[5]
    c, beta, g = (sp.Symbol(n, real=True) for n in ("lag_c", "lag_beta", "lag_mean"))
    steps, d = _delivered(plant)
    steps += [(c, tau / dt), (beta, sp.Piecewise((0, sp.Le(c, sp.Rational(1, 2))),
                                                 ((2 * c - 1) / (2 * c + 1), True))),
              (g, c * (1 - beta))]
    mean, s_next = {}, {}
    for u, last, held in zip(plant.u, d, LAG[:2]):
        mean[u] = u + (last - u) * g
        s_next[held] = u + (last - u) * beta
    s_next[LAG[2]] = sp.S.One
    return steps, mean, s_next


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
    extra = (("xhat", tuple(plain_name(v) for v in result[1])),) if len(result) > 1 else ()
    return FunctionSpec(name, summary, inputs, ("s_next" if extra else "s", tuple(outs)),
                        tuple(steps), tuple(e for part in result for e in part.values()),
                        _q_flags(), Q_RULE, extra_outputs=extra, notes=notes)


def init_spec(plant: Plant, p: Symbols, kind: str) -> FunctionSpec:
    """``s`` of either estimator from the first measurement: the angles, zero rates."""
    x = plant.x
    s = {v: (Y[i // 2] if i % 2 == 0 else sp.S.Zero) for i, v in enumerate(x)}
    s.update({v: sp.S.Zero for v in LAG})
    return _spec(f"{kind}_init", f"Starting state s of {kind}_update: the measured angles, "
                 "zero rates, the delivered inputs not yet known", (("y", Y), ("p", p), ("q", Q)),
                 (), (s,))


def observer_update_spec(plant: Plant, p: Symbols) -> FunctionSpec:
    """The model-based observer: predict with the plant and ``u``, correct with ``y``."""
    dt, zeta = Q[0], Q[4]
    steps, mean, lag_next = _lag_steps(plant)
    s_next = {}
    for ang, rate, acc, y, f in _axes(plant):
        n = plain_name(ang)
        gain, w, inv = _gain_steps(n, f)
        acc_s, ap, wp, e = (sp.Symbol(f"{k}_{n}", real=True) for k in ("acc", "pred", "ratepred", "innov"))
        steps += gain + [(acc_s, acc.xreplace(mean)), (ap, ang + dt * rate + dt**2 / 2 * acc_s),
                         (wp, rate + dt * acc_s), (e, y - ap)]
        s_next[ang] = ap + 4 * zeta * gain[1][0] * inv * e
        s_next[rate] = wp + w**2 * dt * inv * e
    ordered = {v: s_next[v] for v in plant.x}
    return _spec("estimator_update", "Model-based observer of x from the measured angles and "
                 "the applied u (plant step with u through the rotor lag, Tustin-placed "
                 "correction; docs/estimator.md)",
                 (("s", plant.x + LAG), ("y", Y), ("u", plant.u), ("p", p), ("q", Q)), steps,
                 ({**ordered, **lag_next}, ordered),
                 ("s is the estimate of x at the last sample and the delivered inputs; u the "
                  "input written since then.",
                  "Estimation error per axis: z^2 + c1 z + c0 = 0, the Tustin image of "
                  "s^2 + 2 zeta w s + w^2, w = 2 pi f."))


def differentiator_update_spec(plant: Plant, p: Symbols) -> FunctionSpec:
    """The filtered differentiator (baseline): rates from the angles alone."""
    dt, zeta = Q[0], Q[4]
    steps, _, lag_next = _lag_steps(plant)
    s_next, xhat = {}, {}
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
                 (("s", plant.x + LAG), ("y", Y), ("u", plant.u), ("p", p), ("q", Q)), steps,
                 ({**{v: s_next[v] for v in order}, **lag_next}, {v: xhat[v] for v in order}),
                 ("s holds the filtered angles and rates and the delivered inputs; p is not "
                  "used and u drives the rotor lag only (the same signature as "
                  "estimator_update).",))


def lag_command_spec(plant: Plant) -> FunctionSpec:
    """The voltage path's rotor-lag compensation: the input to write for the law's ``u``."""
    tau, follow = Q[5], Q[6]
    steps, d = _delivered(plant)
    gain = sp.Symbol("lag_gain", real=True)
    steps.append((gain, tau / follow))
    out = {sp.Symbol(f"{plain_name(u)}_cmd", real=True):
           sp.Piecewise((last + gain * (u - last), sp.Lt(follow, tau)), (u, True))
           for u, last in zip(plant.u, d)}
    return FunctionSpec(
        "lag_command", "The input to write so that the delivered inputs follow the law's u "
        "within lag_follow through the rotor lag (u itself when motor_lag <= lag_follow)",
        (("u", plant.u), ("s", plant.x + LAG), ("q", Q)),
        ("u_cmd", tuple(plain_name(v) for v in out)), tuple(steps), tuple(out.values()),
        _q_flags(), Q_RULE,
        notes=("s is either estimator's state (its delivered inputs); the result goes to "
               "voltages(), and the input the voltages give back to the next update.",
               "With the lag modelled exactly the delivered inputs obey "
               "lag_follow d' = u - d."))


def estimator_specs(plant: Plant, p: Symbols) -> list[FunctionSpec]:
    """The observer and the differentiator, each with its init, and the lag compensation."""
    return [init_spec(plant, p, "estimator"), observer_update_spec(plant, p),
            init_spec(plant, p, "differentiator"), differentiator_update_spec(plant, p),
            lag_command_spec(plant)]
