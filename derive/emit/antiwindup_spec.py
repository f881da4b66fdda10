"""The emitted anti-windup rule of the integral law (derive.integral_antiwindup).

``integral_antiwindup(x, z, ref, p, u_applied) -> z_dot`` evaluates the integral law
(the same guarded steps as ``integral_controller``), its sensitivities ``du/dz_i``
by the chain rule through those steps (so the singular-state guards act on them as
on ``u``), and returns ``z_dot`` with each integrator stopped where the rule's
condition holds.
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

from derive.emit.spec import FunctionSpec
from derive.integral_antiwindup import UA_D, UA_S, AntiWindup, gated, push

Steps = tuple[tuple[sp.Symbol, sp.Expr], ...]


def _chain(expr: sp.Expr, d: dict) -> sp.Expr:
    """``d expr / d var`` with ``d[s]`` the derivative of each symbol that depends on var."""
    out = sp.Add(*[sp.diff(expr, s) * d[s] for s in expr.free_symbols if s in d])
    if out.has(sp.Derivative):
        raise ValueError(f"the integral law's step {expr} has no closed-form derivative in z")
    return out


def forward(steps: Steps, outputs: tuple[sp.Expr, ...], var: sp.Symbol) -> tuple[Steps, tuple]:
    """Forward-mode derivative of ``outputs`` in ``var`` through ``steps``.

    Returns:
        The new steps (one ``d_<step>_d_<var>`` symbol per step that depends on ``var``)
        and the derivative of each output, in terms of step symbols.
    """
    d, new = {var: sp.Integer(1)}, []
    for sym, expr in steps:
        de = _chain(expr, d)
        if de != 0:
            d[sym] = sp.Symbol(f"d_{sym.name}_d_{var.name}", real=True)
            new.append((d[sym], de))
    return tuple(new), tuple(_chain(sp.sympify(o), d) for o in outputs)


def integral_antiwindup_spec(law: FunctionSpec, aw: AntiWindup) -> FunctionSpec:
    """``integral_controller``'s spec (``law``) turned into the anti-windup rule.

    Raises:
        ValueError: If the guarded law's ``du/dz`` differs from the derivation's where
            no guard acts.
    """
    z = dict(law.inputs)["z"]
    u, z_dot = law.result[:2], law.result[2:]
    steps, excess = list(law.steps), tuple(sp.Symbol(f"excess_{s}", real=True) for s in ("s", "d"))
    steps += [(excess[0], u[0] - UA_S), (excess[1], u[1] - UA_D)]
    result = []
    for i, zi in enumerate(z):
        new, du = forward(law.steps, u, zi)
        p_i = sp.Symbol(f"push_{zi.name}", real=True)
        steps += [*new, (p_i, push(excess, du, z_dot[i]))]
        result.append(gated(p_i, z_dot[i]))
        _check(law, new, du, aw.du_dz[:, i])
    notes = ("u_applied: the input the rotors deliver for u = integral_controller(x, z, ref, p); "
             "pass u itself where no limit acts (then z_dot is integral_controller's exactly).",
             "Integrator i stops (z_dot_i = 0) where (u - u_applied) . (du/dz_i) z_dot_i > 0.")
    return replace(law, name="integral_antiwindup",
                   summary="Anti-windup of the integral law (conditional integration): z_dot "
                           "with an integrator stopped where it drives u further past the limit",
                   inputs=law.inputs + (("u_applied", (UA_S, UA_D)),),
                   output=("z_dot", ("psib_err", "thb_err")), extra_outputs=(),
                   steps=tuple(steps), result=tuple(result), notes=law.notes[:2] + notes)


def _check(law: FunctionSpec, new: Steps, du: tuple, want) -> None:
    """The chain rule through the unguarded steps equals the derivation's ``du/dz_i`` (both
    with the steps' intermediate symbols, such as a plant's ``a_c``, written out)."""
    off = {c: sp.false for _, c in law.flags}
    env: dict = {}
    for sym, expr in law.steps + new:
        env[sym] = expr.xreplace(off).xreplace(env)
    for got, w in zip(du, want):
        if sp.simplify(sp.sympify(got).xreplace(env) - sp.sympify(w).xreplace(env)) != 0:
            raise ValueError(f"du/dz of the emitted integral law {got} is not the derivation's {w}")
