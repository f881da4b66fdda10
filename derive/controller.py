"""The main-result controller (Eqs. 55-65) assembled from the derived steps.

The law is kept as the paper writes it, a short sequence of named
intermediate quantities (flat outputs, ``ebar1..ebar6``, ``v1``, ``v2``), so
that the emitted code evaluates one sin and one cos and shares every
subexpression. :func:`assemble_controller` returns that sequence in the
contract orders of docs/interface.md; :meth:`Controller.u` gives the closed-form
SymPy expressions for checks.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp

from derive.graph import substitute
from derive.flat_outputs import PSIB, PSIB_D, UBAR_S, FlatOutputs
from derive.lie_chain import GAIN, LieChain
from derive.model import Plant
from derive.symbols import EBAR, EPS1, K, PSIB_C, THB_C, U_D, U_S, V1, V2, plain_name
from derive.two_timescale import EB1, EB2, TwoTimescale

REF = PSIB_C[:5] + THB_C[:5]          # contract order of ``ref``


def parameters(plant: Plant) -> tuple[sp.Symbol, ...]:
    """The parameter vector ``p``: the plant's parameters, then ``eps1, k1..k6``.

    For the paper's plant this is the contract order ``(epsilon, Omega2, eps1, k1..k6)``.
    """
    return plant.params + (EPS1,) + K

# Placeholders of the singular-state guard: every division by cos(phi) and by
# thb_c'' + G in the law goes through them (see derive.emit.functions).
C_SAFE = sp.Symbol("c_safe", real=True)
A_SAFE = sp.Symbol("a_safe", real=True)


@dataclass(frozen=True)
class Controller:
    """Eqs. 55-65 as ordered assignments.

    Attributes:
        x, ref, p: Input symbols in contract order.
        steps: ``(symbol, expression)`` pairs, each using earlier symbols.
        outputs: ``(u_s, u_d)`` symbols, the last two assigned.
        gravity: ``G`` of the flat-output model (``Omega^2`` for the paper).
        gain: The slow gain ``a_c, a_c', a_c''`` in the commands, where the Lie chain is
            written in it (a rig with pitch-dependent yaw gain); empty for the paper.
    """

    x: tuple[sp.Symbol, ...]
    ref: tuple[sp.Symbol, ...]
    p: tuple[sp.Symbol, ...]
    steps: tuple[tuple[sp.Symbol, sp.Expr], ...]
    outputs: tuple[sp.Symbol, sp.Symbol]
    gravity: sp.Expr
    gain: tuple[tuple[sp.Symbol, sp.Expr], ...] = ()
    general: bool = False

    @property
    def slow_gain(self) -> sp.Expr:
        """The divisor of Eq. 58 in the commands: ``thb_c'' + G``, or the slow gain ``a_c``."""
        return self.gain[0][1] if self.gain else THB_C[2] + self.gravity

    @property
    def divisor_name(self) -> str:
        """The guarded divisor of Eq. 58 in plain names (status documentation)."""
        plain = lambda e: sp.sstr(e.subs({s: sp.Symbol(plain_name(s)) for s in e.free_symbols}))
        if self.general:
            return "a_c = -cos(phi)^2 d(psib'')/d(phi) of the slow model"
        return f"a_c = {plain(self.gain[0][1])}" if self.gain else f"thb_c'' + {plain(self.gravity)}"

    def u(self) -> tuple[sp.Expr, sp.Expr]:
        """Closed-form ``(u_s, u_d)`` in terms of ``x, ref, p`` (no guard)."""
        env: dict[sp.Symbol, sp.Expr] = {}
        for sym, expr in self.steps:
            env[sym] = expr.subs(env)
        return tuple(env[o] for o in self.outputs)

    def at_parameters(self, values: Sequence[float]) -> tuple[sp.Expr, sp.Expr]:
        """Closed-form ``(u_s, u_d)`` with the parameter vector ``p`` substituted.

        Raises:
            ValueError: If ``values`` is not 9 finite numbers or ``eps1 <= 0``
                (Eqs. 18-20 divide by ``eps1``; the fast loop needs ``eps1 > 0``).
        """
        vals = [float(v) for v in values]
        if len(vals) != len(self.p) or not all(math.isfinite(v) for v in vals):
            raise ValueError(f"p must be {len(self.p)} finite numbers "
                             f"({', '.join(map(str, self.p))}), got {values!r}")
        i = self.p.index(EPS1)
        if vals[i] <= 0:
            raise ValueError(f"eps1 = p[{i}] = {vals[i]} must be > 0: Eqs. 18-20 divide by eps1")
        sub = dict(zip(self.p, vals))
        return tuple(e.subs(sub) for e in self.u())

    def guarded_steps(self) -> tuple[tuple[sp.Symbol, sp.Expr], ...]:
        """The steps with the law's ``cos(phi)`` -> ``C_SAFE`` and ``thb_c'' + G`` (or ``a_c``) -> ``A_SAFE``.

        The flat outputs (Eqs. 53-54, inside ``ebar1, ebar2``) keep the true
        ``cos(phi)``: only the divisions of Eqs. 56 and 58-65 are protected.
        """
        phi = self.x[4]
        law = {sp.tan(phi): sp.sin(phi) / C_SAFE, sp.cos(phi): C_SAFE}
        slow = {GAIN[0]: A_SAFE} if self.gain else {THB_C[2]: A_SAFE - self.gravity}
        out = []
        for sym, expr in self.steps:
            if self.general:              # large expressions: substitute, do not expand
                if sym not in (PSIB, PSIB_D, EB1, EB2, GAIN[0]):
                    expr = substitute(expr, law)
                if sym == U_D:
                    expr = substitute(expr, slow)
                out.append((sym, expr))
                continue
            if sym not in (PSIB, PSIB_D, EB1, EB2):
                expr = sp.expand_trig(expr).subs(law)
            if sym in EBAR[4:] + (U_D,):
                # thb_c'' = a_safe - G, then expand so the G terms cancel (Eqs. 58, 64-65
                # come out in a_safe, as the paper writes them).
                expr = sp.expand(expr.subs(slow))
            out.append((sym, expr))
        return tuple(out)


def assemble_controller(plant: Plant, fo: FlatOutputs, tt: TwoTimescale,
                        lc: LieChain) -> Controller:
    """Assemble Eqs. 55-65 from the derived flat outputs, fast loop and Lie chain."""
    steps = [
        (PSIB, fo.psib), (PSIB_D, fo.psib_d),           # Eq. 53 and its derivative
        (EB1, tt.ebar[0]), (EB2, tt.ebar[1]),           # Eqs. 60-61 (with Eq. 54)
        (V1, tt.v1_ebar),                               # Eq. 57
        (UBAR_S, tt.ubar_s),                            # Eq. 56
        (U_S, fo.u_s_of_ubar),                          # Eq. 55
        *lc.gain,                                       # slow gain (rig plants only)
        *zip(EBAR[2:], lc.errors),                      # Eqs. 62-65
        (V2, lc.v2),                                    # Eq. 59
        (U_D, lc.u_d),                                  # Eq. 58
    ]
    return Controller(plant.x, REF, parameters(plant), tuple(steps), (U_S, U_D), fo.gravity,
                      lc.gain, lc.general)
