"""The Lie-derivative chain of the slow subsystem and the law for ``u_d`` (Eqs. 27-31).

Slow state ``z = (psib, psib', phi, phi')`` with the pitch commands carried as
an exosystem (``thb_c'' -> thb_c''' -> thb_c''''``). With ``h = psib`` the
chain ``L_f^k h`` gives Eqs. 25, 27 and 28; ``L_g L_f^k h = 0`` for ``k < 3``
and ``L_g L_f^3 h != 0`` is relative degree 4 (Remark 2), and solving
``psib'''' = v2`` for ``u_d`` gives Eq. 29.

The slow subsystem is ``psib'' = -a tan(phi)`` (Eq. 25). For the paper's plant
``a = thb_c'' + G`` and the chain is written in the pitch commands. Where ``a``
is another function of the commands (a rig whose yaw gain and gravity follow
the pitch, ``a = J cos(thb_c) (thb_c'' + Omega2 cos(thb_c))``), the chain is
written in the slow gain ``a_c`` and its derivatives ``a_c', a_c''``, carried
as an exosystem, and :attr:`LieChain.gain` gives them in the commands.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import ddt, is_zero, lie, merge, simplification, simplify
from derive.graph import substitute
from derive.flat_outputs import PSIB, PSIB_D, FlatOutputs
from derive.model import Plant
from derive.symbols import EBAR, K, PSIB_C, THB_C, V2, exosystem
from derive.two_timescale import _EXO, PHI_FF, TwoTimescale

S_VAR = sp.Symbol("s")
#: The slow gain a_c, a_c', a_c'' where it is not thb_c'' + G (see the module docstring).
GAIN = tuple(sp.Symbol(f"a_c^{{({k})}}", real=True) for k in range(3))


@dataclass(frozen=True)
class LieChain:
    """Results of Eqs. 25-31.

    Attributes:
        z: Slow state symbols ``(psib, psib', phi, phi')``.
        drift: Slow drift field ``f`` (with the exosystem).
        input_field: Slow input field ``g`` (``u_d`` direction).
        lf: ``[h, L_f h, ..., L_f^4 h]``: Eqs. 25 (k=2) and 27 (k=3).
        lglf: ``[L_g L_f^k h for k = 0..3]``.
        relative_degree: First ``k + 1`` with ``L_g L_f^k h != 0``.
        psib_4: Eq. 28, ``psib''''`` as a function of ``z`` and ``u_d``.
        u_d: Eq. 29, ``u_d`` in terms of ``v2``.
        errors: Eqs. 32-35, ``ebar3..ebar6`` as functions of ``z`` and commands.
        v2: Eq. 30 (= Eq. 59), the linear law in terms of ``ebar3..ebar6``.
        v2_z: Eq. 30 in terms of ``z`` and commands.
        char_poly: Eq. 31.
        gain: ``((a_c, expr), (a_c', expr), (a_c'', expr))`` in the commands where the
            chain is written in the slow gain; empty for the paper's form. For a general
            slow model, ``(a_c, expr)`` with ``a_c = -cos^2(phi) L_g L_f^3 h`` in the state
            and commands, then the feed-forward signals it uses.
        general: The chain is taken on a slow model outside ``-a(commands) tan(phi)``.
    """

    z: tuple[sp.Symbol, ...]
    drift: dict[sp.Symbol, sp.Expr]
    input_field: dict[sp.Symbol, sp.Expr]
    lf: list[sp.Expr]
    lglf: list[sp.Expr]
    relative_degree: int
    psib_4: sp.Expr
    u_d: sp.Expr
    errors: tuple[sp.Expr, ...]
    v2: sp.Expr
    v2_z: sp.Expr
    char_poly: sp.Expr
    gain: tuple[tuple[sp.Symbol, sp.Expr], ...] = ()
    general: bool = False


def slow_gain(slow_psib_dd: sp.Expr, phi: sp.Symbol) -> tuple[sp.Expr, dict, tuple]:
    """``psib''`` of Eq. 25 for the chain, its exosystem, and the slow-gain definitions.

    The paper's form ``a = thb_c'' + G`` is kept as it is; any other ``a(commands)``
    becomes the signal ``a_c`` with ``a_c' = L a_c``, ``a_c'' = L a_c'`` along the
    pitch-command exosystem.
    """
    exo = exosystem(THB_C)
    a = simplify(-slow_psib_dd / sp.tan(phi))
    if is_zero(sp.diff(a, THB_C[2]) - 1) and not a.has(THB_C[0], THB_C[1]):
        return slow_psib_dd, exo, ()
    defs = [a]
    for _ in range(2):
        defs.append(simplify(lie(defs[-1], exo)))
    return -GAIN[0] * sp.tan(phi), exosystem(GAIN), tuple(zip(GAIN, defs))


def derive_lie_chain(plant: Plant, fo: FlatOutputs, tt: TwoTimescale) -> LieChain:
    """Differentiate the slow output until ``u_d`` appears and solve for it."""
    with simplification(plant.light):
        if tt.general:
            return _general_chain(plant, fo, tt)
        return _derive_lie_chain(plant, fo, tt)


def _error_law(lf: list[sp.Expr]) -> tuple[tuple[sp.Expr, ...], sp.Expr, sp.Expr]:
    """The slow errors (Eqs. 32-35), the law ``v2`` in them (Eq. 30) and its characteristic
    polynomial (Eq. 31), from the chain ``lf`` of either form of the slow model."""
    k3, k4, k5, k6 = K[2:]
    e3, e4, e5, e6 = EBAR[2:]
    errors = tuple(lf[k] - PSIB_C[k] for k in range(4))                          # Eqs. 32-35
    v2_law = PSIB_C[4] - k6 * e6 - k5 * e5 - k4 * e4 - k3 * e3                   # Eq. 30
    companion = sp.Matrix([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-k3, -k4, -k5, -k6]])
    char_poly = (S_VAR * sp.eye(4) - companion).det().expand()                    # Eq. 31
    return errors, v2_law, char_poly


def _general_chain(plant: Plant, fo: FlatOutputs, tt: TwoTimescale) -> LieChain:
    """The chain on ``psib'' = F(psib', phi, commands[, phi_ff'])`` as it is (not expanded).

    ``L_g L_f^3 h = dF/dphi``; the slow gain ``a_c = -cos^2(phi) dF/dphi`` (``a`` of
    ``-a tan(phi)`` where ``F`` has that form) is the guarded divisor of Eq. 29.
    """
    phi, phi_d, u_d = plant.roll, plant.f[plant.roll], plant.u[1]
    slow = {PSIB: PSIB_D, PSIB_D: tt.slow_psib_dd, phi: phi_d, phi_d: tt.phi_dd}
    exo = merge(_EXO, {PHI_FF[0]: PHI_FF[1], PHI_FF[1]: PHI_FF[2]} if tt.feedforward else {})
    drift = merge({k: substitute(v, {u_d: 0}) for k, v in slow.items()}, exo)
    g = {k: sp.diff(v, u_d) for k, v in slow.items()}
    lf = [PSIB]
    for _ in range(4):
        lf.append(ddt(lf[-1], drift))
    lglf = [sp.sympify(ddt(h, g)) for h in lf[:4]]
    if any(v != 0 for v in lglf[:3]) or is_zero(lglf[3]):
        raise ValueError("Lie chain (Eqs. 27-29): the slow subsystem does not have relative "
                         f"degree 4 (L_g L_f^k h = {lglf})")
    a_c = simplify(-sp.cos(phi)**2 * lglf[3])
    in_x = substitute(substitute(a_c, dict(tt.feedforward)), {PSIB_D: fo.psib_d})
    lglf3 = -GAIN[0] / sp.cos(phi)**2
    psib_4 = lf[4] + lglf3 * u_d                                                  # Eq. 28
    u_d_law = (V2 - lf[4]) / lglf3                                                # Eq. 29
    errors, v2_law, char_poly = _error_law(lf)
    return LieChain((PSIB, PSIB_D, phi, phi_d), drift, g, lf, lglf[:3] + [lglf3], 4,
                    psib_4, u_d_law, errors, v2_law, substitute(v2_law, dict(zip(EBAR[2:], errors))),
                    char_poly, ((GAIN[0], in_x),) + tt.feedforward, True)


def _derive_lie_chain(plant: Plant, fo: FlatOutputs, tt: TwoTimescale) -> LieChain:
    phi, phi_d, u_d = plant.roll, plant.f[plant.roll], plant.u[1]
    psib_dd, exo, gain = slow_gain(tt.slow_psib_dd, phi)
    slow = {PSIB: PSIB_D, PSIB_D: psib_dd, phi: phi_d, phi_d: tt.phi_dd}
    drift = merge({k: v.subs(u_d, 0) for k, v in slow.items()}, exo)
    g = {k: sp.diff(v, u_d) for k, v in slow.items()}
    lf = [PSIB]
    for _ in range(4):
        lf.append(simplify(lie(lf[-1], drift)))
    lglf = [simplify(lie(h, g)) for h in lf[:4]]
    rel = next((k + 1 for k, v in enumerate(lglf) if v != 0), None)
    if rel != 4:
        term = f"L_g L_f^{rel - 1} h = {lglf[rel - 1]}" if rel else "L_g L_f^k h = 0 for k <= 3"
        raise ValueError(f"Lie chain (Eqs. 27-29): the slow subsystem has relative degree "
                         f"{rel or '> 4'} ({term}); Eq. 29 needs 4")
    psib_4 = lf[4] + lglf[3] * u_d                                               # Eq. 28
    u_d_law = simplify((V2 - lf[4]) / lglf[3])                                   # Eq. 29
    errors, v2_law, char_poly = _error_law(lf)
    return LieChain((PSIB, PSIB_D, phi, phi_d), drift, g, lf, lglf, rel,
                    psib_4, u_d_law, errors, v2_law, v2_law.subs(dict(zip(EBAR[2:], errors))),
                    char_poly, gain)
