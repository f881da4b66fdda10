"""The emitted comparison controllers: dynamic extension (Remark 1) and integral action.

Both are stateful: they return the plant input ``u`` and the derivative of their
own controller state (``xi_dot``, ``z_dot``), which the caller integrates.
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

from derive.controller import REF
from derive.dynamic_extension_law import A_GAINS, B_GAINS, E_PSI, E_TH, V_PSI, V_TH, W, XI1, XI2, DynExtLaw
from derive.emit.contract import DEFAULT_FLOORS, GAIN_MAX, STATUS, Floors
from derive.emit.functions import range_rule
from derive.emit.spec import FunctionSpec, Symbols
from derive.emit.translate import CopySign
from derive.integral_action import EB0, KI_PSI, KI_TH, Z_PSI, Z_TH, IntegralLaw
from derive.lie_chain import S_VAR
from derive.symbols import U_D, U_S, V1, V2

#: The decoupling determinant with |det| raised to UBAR_MIN (the law divides by it;
#: ``Floors.ubar`` is its value).
D_SAFE = sp.Symbol("det_safe", real=True)


def _poly_note(p: tuple[sp.Symbol, ...], gains: tuple[sp.Symbol, ...], poly: sp.Expr, what: str) -> str:
    """``p[i..j] (names): what error polynomial``, positions read off ``p``."""
    where = ", ".join(f"p[{p.index(g)}] {g}" for g in gains)
    coeffs = sp.Poly(poly, S_VAR).all_coeffs()
    n = len(coeffs) - 1
    terms = [("" if c == 1 else f"{c} ") + (f"s^{n - k}" if n - k > 1 else "s" if n - k else "")
             for k, c in enumerate(coeffs)]
    return f"{where}: {what} {' + '.join(t.strip() for t in terms)} = 0"


def _guard_division(expr: sp.Expr, det: sp.Expr) -> sp.Expr:
    """``expr`` with its denominator (the decoupling determinant, if any) replaced by ``D_SAFE``."""
    num, den = sp.fraction(sp.cancel(expr))
    if den == 1:
        return expr
    if sp.simplify(den / det).free_symbols:
        raise ValueError(f"denominator {den} of the dynamic extension law is not its determinant {det}")
    return num / (D_SAFE * sp.simplify(den / det))


def _gain_flags(gains: tuple[sp.Symbol, ...]) -> tuple[tuple[int, sp.Basic], ...]:
    """``E_PARAM`` where a gain is outside (0, GAIN_MAX]: a positive coefficient of each
    power is necessary for a Hurwitz error polynomial."""
    return tuple((STATUS["E_PARAM"], c) for g in gains for c in (sp.Le(g, 0), sp.Lt(GAIN_MAX, g)))


def dynext_params(plant_params: Symbols) -> Symbols:
    """``p`` of the dynamic extension: the plant's parameters, then ``a0..a3, b0..b3``."""
    return plant_params + A_GAINS + B_GAINS


def dynext_controller_spec(x: Symbols, p: Symbols, dx: DynExtLaw,
                           floors: Floors = DEFAULT_FLOORS) -> FunctionSpec:
    """The dynamic-extension law: ``(u, xi_dot)`` from ``(x, xi, ref, p)``, ``p`` from
    :func:`dynext_params`; its guard floor is ``floors.ubar``."""
    det, floor = dx.determinant, floors.ubar
    steps = ((D_SAFE, sp.Piecewise((CopySign(floor, det), sp.Abs(det) < floor), (det, True))),
             *zip(E_PSI, dx.errors[0]), *zip(E_TH, dx.errors[1]),
             (V_PSI, dx.v[0]), (V_TH, dx.v[1]),
             (W, _guard_division(dx.inputs[0], det)), (U_D, _guard_division(dx.inputs[1], det)),
             (U_S, dx.u_s))
    notes = (_poly_note(p, A_GAINS, dx.char_polys[0], "yaw flat-output error e = psib - psib_c obeys"),
             _poly_note(p, B_GAINS, dx.char_polys[1], "pitch flat-output error e = thb - thb_c obeys"),
             "(s: d/dt). Integrate xi' = xi_dot; start from dynext_init.")
    return FunctionSpec(
        "dynext_controller",
        "Dynamic extension of the flat outputs (Remark 1): u and xi_dot, xi = (ubar_s, ubar_s')",
        (("x", x), ("xi", (XI1, XI2)), ("ref", REF), ("p", p)), ("u", ("u_s", "u_d")),
        steps, (U_S, U_D, XI2, W),
        ((STATUS["E_UBAR_S"], sp.Abs(det) < floor), *_gain_flags(A_GAINS + B_GAINS)),
        f"p[{p.index(A_GAINS[0])}..{p.index(B_GAINS[-1])}] (a0..a3, b0..b3) must be in "
        f"(0, {GAIN_MAX:g}]", extra_outputs=(("xi_dot", ("ubar_s_dot", "ubar_s_ddot")),),
        notes=notes)


def dynext_init_spec(x: Symbols, p: Symbols, dx: DynExtLaw,
                     floors: Floors = DEFAULT_FLOORS) -> FunctionSpec:
    """A consistent starting ``xi``: the least-squares match of the commanded psib'', thb'' (and ''')."""
    det0 = dx.determinant.subs(XI1, dx.init[0])
    return FunctionSpec(
        "dynext_init",
        "Starting controller state xi of dynext_controller (least-squares match of ref's 2nd, 3rd derivatives)",
        (("x", x), ("ref", REF), ("p", p)), ("xi", ("ubar_s", "ubar_s_dot")),
        (), dx.init, ((STATUS["E_UBAR_S"], sp.Abs(det0) < floors.ubar),))


def integral_controller_spec(base: FunctionSpec, ia: IntegralLaw) -> FunctionSpec:
    """Eqs. 55-65 (``base``, derive.emit.functions.controller_spec) with integrators on the
    flat-output errors: ``(u, z_dot)`` from ``(x, z, ref, p)``."""
    args = dict(base.inputs)
    p = args["p"] + (KI_PSI, KI_TH)
    swap = {V1: ia.v1, V2: ia.v2}
    steps = tuple(s for sym, e in base.steps
                  for s in (((EB0, ia.ebar0),) if sym == V1 else ()) + ((sym, swap.get(sym, e)),))
    notes = (_poly_note(p, (KI_PSI,), ia.char_polys[1], "yaw (slow) error polynomial"),
             _poly_note(p, (KI_TH,), ia.char_polys[0], "pitch (fast) error polynomial, s = eps1 d/dt:"),
             "Integrate z' = z_dot from z = 0.")
    return replace(base, name="integral_controller",
                   summary="Two-timescale law (Eqs. 55-65) with integral action: u and z_dot, "
                           "z = integrals of the flat-output errors",
                   inputs=(("x", args["x"]), ("z", (Z_PSI, Z_TH)), ("ref", args["ref"]), ("p", p)),
                   steps=steps, result=base.result + ia.z_dot,
                   flags=base.flags + _gain_flags((KI_PSI, KI_TH)),
                   param_rule=f"{range_rule(p)}, and ki_psi, ki_th in (0, {GAIN_MAX:g}]",
                   extra_outputs=(("z_dot", ("psib_err", "thb_err")),), notes=notes)
