"""The derivation run: every step in paper order, each timed."""
from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from derive.closed_loop import ClosedLoop, derive_closed_loop
from derive.controller import Controller, assemble_controller
from derive.dynamic_extension_law import DynExtLaw, derive_dynext_law
from derive.flat_outputs import FlatOutputs, derive_flat_outputs
from derive.integral_action import IntegralLaw, derive_integral_law
from derive.integral_antiwindup import AntiWindup, derive_antiwindup
from derive.integral_offset import Offsets, derive_offsets
from derive.lie_chain import LieChain, derive_lie_chain
from derive.calculus import simplification
from derive.model import Plant, paper_plant
from derive.neglect import DEFAULT_ORDER, Neglected
from derive.normal_form import NormalForm, derive_normal_form
from derive.regressor import Regressor, derive_regressor
from derive.two_timescale import TwoTimescale, derive_two_timescale
from derive.zero_dynamics import (DynamicExtension, ZeroDynamics, derive_dynamic_extension,
                                  derive_zero_dynamics)


@dataclass(frozen=True)
class Derivation:
    """All results for one plant, in paper order.

    Attributes:
        order: Order in epsilon kept by the flat outputs and the slow model.
        plant: The plant (Eqs. 1-3).
        normal_form: Normal form of the original outputs (Eqs. 4-9).
        zero_dynamics: Its zero dynamics (Eq. 10).
        eps0_extension: The dynamic extension at epsilon = 0 (relative degree, decoupling).
        flat_outputs: Flat outputs of the minimum-phase model (Eqs. 11-16).
        two_timescale: Two-timescale law, slow subsystem (Eqs. 17-26).
        lie_chain: Lie chain and u_d (Eqs. 27-31).
        closed_loop: Closed loop, Lemma 1, Remark 3 (Eqs. 32-49).
        controller: The main-result controller (Eqs. 55-65).
        dynext_law: Comparison law: dynamic extension of the flat outputs (Remark 1).
        integral_law: Comparison law: integral action on the flat-output errors.
        integral_offsets: Equilibria of the plain and integral laws under a model error.
        integral_antiwindup: Conditional integration of the integral law under saturation.
        regressor: The equations linear in parameter groups (identification).
    """

    order: int
    plant: Plant
    normal_form: NormalForm
    zero_dynamics: ZeroDynamics
    eps0_extension: DynamicExtension
    flat_outputs: FlatOutputs
    two_timescale: TwoTimescale
    lie_chain: LieChain
    closed_loop: ClosedLoop
    controller: Controller
    dynext_law: DynExtLaw | NotDerived
    integral_law: IntegralLaw | NotDerived
    integral_offsets: Offsets | NotDerived
    integral_antiwindup: AntiWindup | NotDerived
    regressor: Regressor | NotDerived

    @property
    def neglected(self) -> tuple[Neglected, ...]:
        """Every term a step dropped (empty where the derivation is exact, as for the paper)."""
        return self.flat_outputs.neglected + self.two_timescale.neglected


@dataclass(frozen=True)
class NotDerived:
    """A step that does not exist for this plant, and why (e.g. no exact dynamic extension)."""

    reason: str


def attempt(label: str, fn: Callable, log: Callable[[str], None] | None):
    """:func:`timed`, or :class:`NotDerived` when the step fails for this plant."""
    try:
        return timed(label, fn, log)
    except (ValueError, NotImplementedError) as exc:
        if log:
            log(f"  {label}: not derived for this plant ({exc})")
        return NotDerived(str(exc))


def timed(label: str, fn: Callable, log: Callable[[str], None] | None):
    """Run ``fn()``; report ``label`` and its wall time through ``log``."""
    t0 = time.perf_counter()
    out = fn()
    if log:
        log(f"  {label:<58s} {time.perf_counter() - t0:6.2f} s")
    return out


def run_derivation(plant: Plant | None = None,
                   log: Callable[[str], None] | None = None,
                   order: int = DEFAULT_ORDER) -> Derivation:
    """Derive Eqs. 4-65 for ``plant`` (default: the paper's Eqs. 1-3).

    ``order``: the flat-output correction and the slow model keep every term up to
    ``epsilon^order`` that does not lower the relative degree (nothing is dropped for
    the paper's plant, whatever the order).
    """
    pl = plant or paper_plant()
    with simplification(pl.light):
        return _run(pl, log, order)


def _run(pl: Plant, log, order: int) -> Derivation:
    nf = timed("normal form (Eqs. 4-9)", lambda: derive_normal_form(pl), log)
    zd = timed("zero dynamics (Eq. 10)", lambda: derive_zero_dynamics(nf), log)
    de = timed("epsilon = 0: dynamic extension", lambda: derive_dynamic_extension(pl), log)
    fo = timed("flat outputs, minimum-phase model (Eqs. 11-16)", lambda: derive_flat_outputs(pl, order), log)
    tt = timed("two-timescale law, slow subsystem (Eqs. 17-26)",
               lambda: derive_two_timescale(pl, fo, order), log)
    lc = timed("Lie chain and u_d (Eqs. 27-31)", lambda: derive_lie_chain(pl, fo, tt), log)
    cl = timed("closed loop, Lemma 1, Remark 3 (Eqs. 32-49)", lambda: derive_closed_loop(lc, fo), log)
    ctl = timed("main-result controller (Eqs. 55-65)",
                lambda: assemble_controller(pl, fo, tt, lc), log)
    dx = attempt("comparison: dynamic extension of the flat outputs (Remark 1)",
                 lambda: derive_dynext_law(pl, fo), log)
    ia = attempt("comparison: integral action on the flat-output errors",
                 lambda: derive_integral_law(pl, fo, tt, lc), log)
    off = attempt("constant model error: equilibria of the plain and integral laws",
                  lambda: derive_offsets(pl, fo, ctl.u(), ia), log) \
        if isinstance(ia, IntegralLaw) else ia
    aw = attempt("integral law: conditional integration (anti-windup)",
                 lambda: derive_antiwindup(ia), log) if isinstance(ia, IntegralLaw) else ia
    rg = attempt("identification regressor (parameter groups)", lambda: derive_regressor(pl), log)
    return Derivation(order=order, plant=pl, normal_form=nf, zero_dynamics=zd, eps0_extension=de,
                      flat_outputs=fo, two_timescale=tt, lie_chain=lc, closed_loop=cl,
                      controller=ctl, dynext_law=dx, integral_law=ia, integral_offsets=off,
                      integral_antiwindup=aw, regressor=rg)
