"""Two-timescale feedback linearization: fast pitch loop and slow subsystem (Eqs. 17-26).

The fast loop linearizes ``thb'' = v1`` through ``ubar_s`` (Eq. 17) with the
high-gain ``v1`` of Eq. 18; in the scaled errors of Eqs. 19-20 the closed
loop is the boundary-layer system of Eqs. 21-22, and setting
``varepsilon_1 = 0`` leaves the slow subsystem of Eqs. 25-26.

The slow subsystem is taken on the fast manifold ``ebar = 0``, where the pitch
follows its command (``theta`` and ``theta'`` from Eqs. 19-20, in terms of the
exosystem). The slow law (Eqs. 27-31) needs ``psib'' = -a tan(phi)`` with ``a``
a function of the commands only; where the exact reduced model has another
form (a rig with pitch-dependent gravity and yaw gain, ``epsilon != 0``), its
``epsilon = 0`` limit is used and the difference is recorded as neglected
(:mod:`derive.neglect`).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import sympy as sp

from derive.calculus import ddt, is_light, is_zero, lie, merge, simplification, simplify
from derive.flat_outputs import PSIB_D, UBAR_S, FlatOutputs
from derive.model import Plant
from derive.neglect import DEFAULT_ORDER, Neglected, neglect
from derive.rational import trig_rational
from derive.symbols import EBAR, EPS, EPS1, K, PSIB_C, THB_C, V1, exosystem

EB1, EB2 = EBAR[:2]


@dataclass(frozen=True)
class TwoTimescale:
    """Results of Eqs. 17-26.

    Attributes:
        ubar_s: Eq. 17, ``ubar_s`` in terms of ``v1`` and the state.
        v1: Eq. 18, the fast-loop law in terms of the state and commands.
        ebar: Eqs. 19-20, the scaled pitch errors.
        v1_ebar: Eq. 57, ``v1`` in terms of ``ebar1, ebar2``.
        u_s: Eq. 55, the plant input ``u_s`` of the closed fast loop.
        fast: Eqs. 21-22, ``varepsilon_1 * ebar_k'`` in terms of ``ebar``.
        psib_dd: Eq. 23, ``psib''`` of the closed fast loop in terms of ``ebar``.
        phi_dd: Eq. 24, the roll dynamics of the closed fast loop.
        slow_psib_dd: Eq. 25, ``psib''`` with ``ebar = 0``.
        neglected: What the slow model drops (empty for the paper's plant).
        feedforward: ``(symbol, expression)`` of the roll feed-forward rate and its
            derivatives in the commands, where the slow model uses them (see
            :func:`slow_series`); empty otherwise.
        general: The slow model is not ``-a(commands) tan(phi)``: it depends on ``psib'``
            or on ``phi`` otherwise (the Lie chain is then taken on it as it is).
    """

    ubar_s: sp.Expr
    v1: sp.Expr
    ebar: tuple[sp.Expr, sp.Expr]
    v1_ebar: sp.Expr
    u_s: sp.Expr
    fast: tuple[sp.Expr, sp.Expr]
    psib_dd: sp.Expr
    phi_dd: sp.Expr
    slow_psib_dd: sp.Expr
    neglected: tuple[Neglected, ...] = ()
    feedforward: tuple[tuple[sp.Symbol, sp.Expr], ...] = ()
    general: bool = False


STEP = "slow subsystem (Eq. 25)"


def _slow_form_error(slow: sp.Expr, plant: Plant) -> str:
    """Why ``slow`` is not ``-a(commands) tan(phi)`` (empty string when it is)."""
    phi = plant.roll
    states = slow.free_symbols & (set(plant.x) - {phi})
    if states:
        return f"psib'' on the fast manifold depends on {sorted(map(str, states))}"
    if not is_zero(sp.diff(sp.expand_trig(slow / sp.tan(phi)), phi)):
        return f"psib'' = {slow} is not a command-dependent factor times tan({phi})"
    return ""


#: The roll feed-forward rate phi_ff' and its derivatives (signals of the commands).
PHI_FF = tuple(sp.Symbol(f"phi_ff^{{({k})}}", real=True) for k in (1, 2, 3))
#: Command derivatives the contract carries (``ref``: 0..4); higher ones are taken as zero.
_EXO = merge(exosystem(THB_C[:5], PSIB_C[:5]), {THB_C[4]: 0, PSIB_C[4]: 0})


def slow_model(psib_dd: sp.Expr, plant: Plant, to_ebar: dict[sp.Symbol, sp.Expr],
               fo: FlatOutputs | None = None, order: int = 0):
    """Eq. 25: ``psib''`` on the fast manifold, exact if it has the slow law's form.

    Returns:
        The slow model, the terms it neglects, the feed-forward signals it uses, and
        whether it is outside the form ``-a(commands) tan(phi)``.

    Raises:
        ValueError: If the slow model at ``epsilon = 0`` depends on ``phi'`` (relative
            degree 3) or on a state other than ``psib', phi``.
    """
    slow = psib_dd.subs(to_ebar).subs({EB1: 0, EB2: 0})
    if not slow.free_symbols & (set(plant.x) - {plant.roll}):
        slow = simplify(slow)
        if not _slow_form_error(slow, plant):
            return slow, (), (), False
    if order == 0 or fo is None:
        limit = simplify(slow.subs(EPS, 0))
        if not _slow_form_error(limit, plant):
            return limit, (neglect(STEP, "part of psib'' on the fast manifold beyond its "
                                         "epsilon = 0 limit", slow - limit, 1),), (), False
        if fo is None:
            raise ValueError(f"{STEP}: {_slow_form_error(limit, plant)} (also at epsilon = 0)")
    return slow_series(slow, plant, to_ebar, fo, order)


def slow_series(slow: sp.Expr, plant: Plant, to_ebar: dict[sp.Symbol, sp.Expr],
                fo: FlatOutputs, order: int):
    """The slow model as a series in ``epsilon`` to ``order``, in ``psib', phi`` and the commands.

    ``psi'`` is written through ``psib'`` (Eq. 11 on the fast manifold), and the model
    is expanded ``F = F_0 + epsilon F_1 + ...``. ``F_0`` must not depend on ``phi'``
    (relative degree 4). Each ``F_k`` (``k <= order``) is kept: its ``phi'``-free part
    as it is, its ``phi'``-dependent part (which would lower the relative degree)
    evaluated at the roll rate of the command's feed-forward, ``phi_ff'``, from
    ``F_0(psib_c', phi_ff) = psib_c''``; ``F_{order+1}`` and above are dropped.
    """
    (psi, theta), phi = plant.outputs, plant.roll
    psi_d, phi_d = plant.f[psi], plant.f[phi]
    manifold = {k: v.subs({EB1: 0, EB2: 0}) for k, v in to_ebar.items()}
    if slow.has(psi):
        raise ValueError(f"{STEP}: psib'' on the fast manifold depends on {psi}")
    if slow.has(psi_d):
        rate = fo.psib_d.subs(manifold)                  # affine in psi' (Eq. 11, d/dt)
        gain = sp.diff(rate, psi_d)
        if gain.has(psi_d):
            raise ValueError(f"{STEP}: psib' is not affine in {psi_d}")
        slow = slow.subs(psi_d, (PSIB_D - rate.subs(psi_d, 0)) / gain)
    states = slow.free_symbols & (set(plant.x) - {phi, phi_d})
    if states:
        raise ValueError(f"{STEP}: psib'' on the fast manifold depends on {sorted(map(str, states))}")
    coeff, d = [], slow
    for k in range(order + 2):
        coeff.append(simplify(d.subs(EPS, 0) / sp.factorial(k)))
        if k <= order:
            d = ddt(d, {EPS: 1})
    f0 = coeff[0]
    if f0.has(phi_d):
        raise ValueError(f"{STEP}: psib'' at epsilon = 0 depends on {phi_d} "
                         "(relative degree 3): Eqs. 27-31 need relative degree 4")
    # Feed-forward: F_0 = alpha + beta tan(phi) (psib' = psib_c') solved for phi at psib'' = psib_c''.
    # (beta from phi = pi/4, where tan = 1: free of phi without trigsimp, then checked)
    alpha = simplify(f0.subs(phi, 0))
    beta = simplify(f0.subs(phi, sp.pi / 4) - alpha)
    affine = is_zero(f0 - alpha - beta * sp.tan(phi))
    u_d = plant.u[1]
    ff, dropped = (), []
    if affine and any(c.has(phi_d) or c.has(u_d) for c in coeff[1:order + 1]):
        tan_ff = compact((PSIB_C[2] - alpha) / beta, plant, roll=False).subs(PSIB_D, PSIB_C[1])
        w1 = ddt(tan_ff, _EXO) / (1 + tan_ff**2)
        w2 = ddt(w1, _EXO)
        ff = ((PHI_FF[0], w1), (PHI_FF[1], w2), (PHI_FF[2], ddt(w2, _EXO)))
    kept = compact(f0, plant)
    for k in range(1, order + 1):
        # The part in phi' and u_d (which would lower the relative degree): often zero
        # though not simplified to 0 (u_d, cancelled by the flat-output correction).
        rate_free = simplify(coeff[k].subs({phi_d: 0, u_d: 0}))
        rates = simplify(coeff[k] - rate_free)
        kept = kept + EPS**k * compact(rate_free, plant)
        if is_zero(rates):
            continue
        if ff:
            kept = kept + EPS**k * compact(rates.subs({phi_d: PHI_FF[0], u_d: PHI_FF[1]}), plant)
            how = "evaluated at the command's feed-forward roll rate phi_ff'"
        else:
            how = "dropped (lowers the relative degree to 3)"
        dropped.append(dataclasses.replace(
            neglect(STEP, f"phi'- and u_d-dependent part of the order-epsilon^{k} term of psib''",
                    EPS**k * rates, k), how=how))
    rest = slow - sum((EPS**k * c for k, c in enumerate(coeff[:order + 1])), sp.S.Zero)
    leading = EPS**(order + 1) * coeff[order + 1]
    if not is_zero(coeff[order + 1]):
        dropped.append(Neglected(STEP, f"order-epsilon^{order + 1} and higher terms of psib''",
                                 rest, order + 1, leading))
    return kept, tuple(dropped), ff, True


def compact(expr: sp.Expr, plant: Plant, roll: bool = True) -> sp.Expr:
    """Under light simplification, ``expr`` as one quotient of trigonometric polynomials
    (:func:`derive.rational.trig_rational`), its numerator in Horner form in the slow state
    first and the plant's parameters last (and, with ``roll``, reduced to first powers of
    ``sin(phi)``); as it is otherwise (the plants whose steps simplify fully)."""
    if not is_light():
        return expr
    first = (PSIB_D, plant.roll, plant.f[plant.roll], PHI_FF[0], PHI_FF[1]) + THB_C[:5][::-1]
    return trig_rational(expr, (plant.roll,) if roll else (), first, plant.params)


def derive_two_timescale(plant: Plant, fo: FlatOutputs, order: int = DEFAULT_ORDER) -> TwoTimescale:
    """Close the fast pitch loop on ``plant`` and extract the slow subsystem (to ``epsilon^order``)."""
    with simplification(plant.light):
        return _derive_two_timescale(plant, fo, order)


def _derive_two_timescale(plant: Plant, fo: FlatOutputs, order: int) -> TwoTimescale:
    k1, k2 = K[0], K[1]
    ubar_of_v1 = sp.solve(sp.Eq(fo.thb_dd, V1), UBAR_S)[0]                       # Eq. 17
    v1_law = THB_C[2] - k2 / EPS1 * (fo.thb_d - THB_C[1]) - k1 / EPS1**2 * (fo.thb - THB_C[0])
    ebar = ((fo.thb - THB_C[0]) / EPS1**2, (fo.thb_d - THB_C[1]) / EPS1)       # Eqs. 19-20
    u_s = fo.u_s_of_ubar.subs(UBAR_S, ubar_of_v1.subs(V1, v1_law))             # Eq. 55
    field = merge({k: v.subs(plant.u[0], u_s) for k, v in plant.f.items()}, exosystem(THB_C))
    # Express the state through ebar: theta and theta' from Eqs. 19-20.
    theta, theta_d = plant.outputs[1], plant.f[plant.outputs[1]]
    to_ebar = {theta: sp.solve(sp.Eq(ebar[0], EB1), theta)[0]}
    to_ebar[theta_d] = sp.solve(sp.Eq(ebar[1], EB2).subs(to_ebar), theta_d)[0]
    fast = tuple(simplify((EPS1 * lie(e, field)).subs(to_ebar)) for e in ebar)  # Eqs. 21-22
    v1_ebar = THB_C[2] - k2 * EB2 - k1 * EB1                                    # Eq. 57
    psib_dd = simplify(fo.psib_dd.subs(UBAR_S, ubar_of_v1.subs(V1, v1_ebar)))  # Eq. 23
    phi_dd = simplify(plant.acc(plant.roll).subs(plant.u[0], u_s))             # Eq. 24
    slow, dropped, ff, general = slow_model(psib_dd, plant, to_ebar, fo, order)  # Eq. 25
    return TwoTimescale(ubar_of_v1, v1_law, ebar, v1_ebar, u_s, fast, psib_dd, phi_dd, slow,
                        dropped, ff, general)
