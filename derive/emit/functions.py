"""The contract's functions built from the derivation's results: the controller (and
Eq. 58 as printed), the plant, flat outputs, normal form and the baseline of Eq. 5.

Each builder gets exactly the results it emits (derive.emit.emitter.specs_for reads
the derivation once); the status bits and floors are derive/emit/contract.py's.
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

from derive.controller import A_SAFE, C_SAFE, Controller
from derive.emit.contract import DEFAULT_FLOORS, EPS1_MAX, EPS1_MIN, GAIN_MAX, STATUS, Floors
from derive.emit.spec import FunctionSpec, Symbols
from derive.emit.translate import CopySign
from derive.flat_outputs import FlatOutputs
from derive.model import Plant
from derive.normal_form import NormalForm
from derive.printed import PRINTED_U_D
from derive.symbols import EPS, EPS1, K, PSI_C, THETA_C, U_D, V1, V2, plain_name

CMD = PSI_C[:3] + THETA_C[:3]       # original-output command (psi_c, psi_c', psi_c'', theta_c, ...)


def _entry(p: tuple[sp.Symbol, ...], sym: sp.Symbol) -> str:
    """``p[i] (name)``: where ``sym`` sits in this plant's ``p`` (messages, docs)."""
    return f"p[{p.index(sym)}] ({plain_name(sym)})"


def parameter_range_flags(gains: tuple[sp.Symbol, ...]) -> tuple[tuple[int, sp.Basic], ...]:
    """``E_PARAM`` conditions: ``eps1`` outside [EPS1_MIN, EPS1_MAX], a gain outside (0, GAIN_MAX]."""
    bad = [sp.Lt(EPS1, EPS1_MIN), sp.Lt(EPS1_MAX, EPS1)]
    bad += [c for k in gains for c in (sp.Le(k, 0), sp.Lt(GAIN_MAX, k))]
    return tuple((STATUS["E_PARAM"], c) for c in bad)


def range_rule(p: tuple[sp.Symbol, ...], gains: tuple[sp.Symbol, ...] = K) -> str:
    """What E_PARAM means for a law with parameter vector ``p`` (error messages, docstrings)."""
    names = f"the gains {gains[0]}..{gains[-1]}" if len(gains) > 2 else ", ".join(map(str, gains))
    return (f"p[{p.index(EPS1)}] (eps1) must be in [{EPS1_MIN:g}, {EPS1_MAX:g}] and "
            f"{names} in (0, {GAIN_MAX:g}]")


def controller_spec(ctl: Controller, floors: Floors = DEFAULT_FLOORS) -> FunctionSpec:
    """Eqs. 55-65 with the singular-state guard (``COS_PHI_MIN``, ``A_MIN`` of
    derive.emit.contract; ``floors`` gives their values, the contract's by default)."""
    c, a = sp.cos(ctl.x[4]), ctl.slow_gain
    c_min, a_min = floors.cos_phi, floors.a
    guard = ((C_SAFE, sp.Piecewise((CopySign(c_min, c), sp.Abs(c) < c_min), (c, True))),
             (A_SAFE, sp.Piecewise((a_min, a < a_min), (a, True))))
    return FunctionSpec(
        "controller", "Two-timescale tracking law u = (u_s, u_d) of Eqs. 55-65",
        (("x", ctl.x), ("ref", ctl.ref), ("p", ctl.p)), ("u", ("u_s", "u_d")),
        guard + ctl.guarded_steps(), ctl.outputs,
        ((STATUS["E_COS_PHI"], sp.Abs(c) < c_min), (STATUS["E_THRUST"], a < a_min),
         *parameter_range_flags(K)), range_rule(ctl.p))


def printed_controller_spec(ctl: Controller, floors: Floors = DEFAULT_FLOORS) -> FunctionSpec:
    """The controller with Eq. 58 exactly as printed (``+2 phi'^2 tan(phi)``): a reference
    that shows the printed law's residual, with the same guard and statuses."""
    steps = tuple((sym, PRINTED_U_D if sym == U_D else expr) for sym, expr in ctl.steps)
    return replace(controller_spec(replace(ctl, steps=steps), floors), name="printed_controller",
                   summary="Eq. 58 exactly as printed (wrong sign of 2 phi'^2 tan phi; "
                           "reference only, does not linearize)")


def plant_spec(plant: Plant, p: Symbols) -> FunctionSpec:
    """Eqs. 1-3 as ``x' = f(x, u)``; ``p`` is the controller's parameter vector."""
    f = plant.f
    return FunctionSpec("plant", "Plant vector field x' = f(x, u) of Eqs. 1-3",
                        (("x", plant.x), ("u", plant.u), ("p", p)),
                        ("xdot", tuple(f"d_{s}" for s in plant.x)), (), tuple(f[s] for s in plant.x))


def flat_outputs_spec(x: Symbols, p: Symbols, fo: FlatOutputs) -> FunctionSpec:
    """Eqs. 11-12 and their time derivatives, of the state ``x`` and parameters ``p``."""
    return FunctionSpec("flat_outputs", "Flat outputs (psib, psib', thb, thb') of Eqs. 11-12",
                        (("x", x), ("p", p)), ("y", ("psib", "psib_dot", "thb", "thb_dot")),
                        (), (fo.psib, fo.psib_d, fo.thb, fo.thb_d))


def normal_form_spec(x: Symbols, p: Symbols, nf: NormalForm) -> FunctionSpec:
    """Eq. 4, defined for epsilon != 0."""
    return FunctionSpec("normal_form", "Normal-form coordinates (e1..e4, eta1, eta2) of Eq. 4",
                        (("x", x), ("cmd", CMD), ("p", p)),
                        ("z", ("e1", "e2", "e3", "e4", "eta1", "eta2")), (), nf.coords,
                        ((STATUS["E_PARAM"], sp.Eq(EPS, 0)),), f"{_entry(p, EPS)} must be nonzero")


def baseline_spec(x: Symbols, p: Symbols, nf: NormalForm) -> FunctionSpec:
    """Eq. 5 with PD outer loops (the nonminimum-phase baseline, unstable roll for eps > 0)."""
    k1, k2 = K[0], K[1]
    e = nf.coords
    pd = ((V1, -k1 / EPS1**2 * e[0] - k2 / EPS1 * e[1]), (V2, -k1 / EPS1**2 * e[2] - k2 / EPS1 * e[3]))
    return FunctionSpec("baseline", "Exact input-output linearization of (psi, theta), Eq. 5",
                        (("x", x), ("cmd", CMD), ("p", p)), ("u", ("u_s", "u_d")), pd, nf.u_of_v,
                        ((STATUS["E_PARAM"], sp.Eq(EPS, 0)), *parameter_range_flags(K[:2])),
                        f"{_entry(p, EPS)} must be nonzero, " + range_rule(p, K[:2]))
