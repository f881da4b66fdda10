"""Dynamic extension of the flat outputs (Remark 1): the 8-state comparison design.

Remark 1 says Eqs. 14-16 can be fully linearized by dynamic extension. Here
``ubar_s`` (Eq. 13) is put behind two integrators, controller state
``xi = (ubar_s, ubar_s')`` and new input ``w = ubar_s''``; ``psib`` and
``thb`` (Eqs. 11-12) are differentiated along the extended field until
``(w, u_d)`` appear (relative degree (4, 4)), the decoupling matrix is
inverted, and the fourth derivatives are set to linear laws in the
flat-output errors. The closed-loop error dynamics are derived by putting the
law back into the chain: what is left must not depend on the state.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import is_zero, lie, merge, require_nonzero, simplify
from derive.flat_outputs import UBAR_S, FlatOutputs
from derive.lie_chain import S_VAR
from derive.model import Plant
from derive.symbols import PSIB_C, THB_C, U_D, U_S, exosystem

XI1, XI2, W = sp.symbols("xi1 xi2 w", real=True)      # ubar_s, ubar_s', ubar_s''
A_GAINS = sp.symbols("a0:4", real=True)               # yaw error polynomial
B_GAINS = sp.symbols("b0:4", real=True)               # pitch error polynomial
#: psib - psib_c and its derivatives 1..3, then the same for thb (names are LaTeX).
E_PSI = tuple(sp.Symbol(rf"e_{{\bar\psi}}^{{({k})}}", real=True) for k in range(4))
E_TH = tuple(sp.Symbol(rf"e_{{\bar\theta}}^{{({k})}}", real=True) for k in range(4))
V_PSI, V_TH = sp.symbols("v_psi v_th", real=True)     # new inputs: psib'''' and thb''''


def companion_poly(gains: tuple[sp.Symbol, ...]) -> sp.Expr:
    """``det(sI - A)`` of the companion matrix with last row ``-gains``: ``s^n + g_{n-1} s^{n-1} + ...``."""
    n = len(gains)
    a = sp.zeros(n, n)
    for i in range(n - 1):
        a[i, i + 1] = 1
    for j, g in enumerate(gains):
        a[n - 1, j] = -g
    return (S_VAR * sp.eye(n) - a).det().expand()


@dataclass(frozen=True)
class DynExtLaw:
    """The dynamic-extension law and its closed loop.

    Attributes:
        chains: ``[y, y', y'', y''', y'''']`` of ``psib`` and of ``thb`` along the extended field.
        relative_degree: First order at which ``(w, u_d)`` appear, per output.
        decoupling: ``d(psib'''', thb'''')/d(w, u_d)``.
        determinant: Its determinant (``ubar_s`` for both provided plants).
        singular: Where the determinant vanishes, as ``xi1 = value`` (``ubar_s = 0``).
        errors: Flat-output errors and derivatives 0..3 (yaw, pitch) in state, ``xi`` and commands.
        v: The linear laws ``(v_psi, v_th)`` in the error symbols.
        inputs: ``(w, u_d)`` solving ``(psib'''', thb'''') = (v_psi, v_th)``.
        u_s: The plant input ``u_s`` of Eq. 13 with ``ubar_s = xi1``.
        xi_dot: ``(xi2, w)``.
        dynamics: d/dt of ``(E_PSI, E_TH)`` of the closed loop, in the error symbols only.
        char_polys: Yaw and pitch error polynomials.
        init: ``(xi1, xi2)`` matching the commanded flat-output derivatives 2 and 3 in least squares.
    """

    chains: tuple[list[sp.Expr], list[sp.Expr]]
    relative_degree: tuple[int, int]
    decoupling: sp.Matrix
    determinant: sp.Expr
    singular: sp.Expr
    errors: tuple[tuple[sp.Expr, ...], tuple[sp.Expr, ...]]
    v: tuple[sp.Expr, sp.Expr]
    inputs: tuple[sp.Expr, sp.Expr]
    u_s: sp.Expr
    xi_dot: tuple[sp.Expr, sp.Expr]
    dynamics: tuple[sp.Expr, ...]
    char_polys: tuple[sp.Expr, sp.Expr]
    init: tuple[sp.Expr, sp.Expr]


def _least_squares(targets: list[sp.Expr], exprs: list[sp.Expr], unknown: sp.Symbol) -> sp.Expr:
    """The ``unknown`` minimizing ``sum (expr - target)^2`` (each ``expr`` affine in it)."""
    grad = sp.expand(sp.diff(sum((e - t) ** 2 for e, t in zip(exprs, targets)), unknown))
    slope = simplify(sp.diff(grad, unknown))
    require_nonzero(slope, f"curvature of the least-squares cost in {unknown}")
    return simplify(-grad.subs(unknown, 0) / slope)


def _early_inputs(chains, rel, inputs, roll) -> str:
    """Why the extension stops: the first derivative of each output where ``(w, u_d)``
    enter, with each coefficient, and whether it vanishes at hover (``phi = 0``), where
    the relative degree is then higher than that derivative suggests."""
    early = []
    for name, chain, r in zip(("psib", "thb"), chains, rel):
        if r >= 4:
            continue
        for i in inputs:
            coeff = simplify(sp.diff(chain[r], i))
            if coeff != 0:
                hover = ", zero at hover (phi = 0)" if is_zero(coeff.subs(roll, 0)) else ""
                early.append(f"{i} in the derivative {r} of {name}, coefficient "
                             f"{sp.sstr(coeff)}{hover}")
    return (f"(w, u_d) enter before the fourth derivative of the flat outputs ({'; '.join(early)}): "
            "the extension needs relative degree (4, 4) everywhere")


def derive_dynext_law(plant: Plant, fo: FlatOutputs) -> DynExtLaw:
    """Extend ``ubar_s`` by two integrators, linearize ``(psib, thb)`` at relative degree (4, 4).

    Raises:
        ValueError: If the relative degree is not (4, 4) or the decoupling matrix is
            identically singular.
    """
    u_s, u_d = plant.u
    field = {k: v.subs(u_s, fo.u_s_of_ubar.subs(UBAR_S, XI1)) for k, v in plant.f.items()}
    field = merge(field, {XI1: XI2, XI2: W})
    inputs = (W, u_d)
    chains = ([fo.psib], [fo.thb])
    for chain in chains:
        while not any(sp.diff(chain[-1], i) != 0 for i in inputs) and len(chain) < 6:
            chain.append(simplify(lie(chain[-1], field)))
    rel = tuple(len(c) - 1 for c in chains)
    if rel != (4, 4):
        raise ValueError(_early_inputs(chains, rel, inputs, plant.roll))
    top = sp.Matrix([c[4] for c in chains])
    b = top.jacobian(sp.Matrix(inputs)).applyfunc(simplify)
    det = simplify(b.det())
    require_nonzero(det, f"det of the extended decoupling matrix ({det})")
    drift = (top - b * sp.Matrix(inputs)).applyfunc(simplify)
    v = (PSIB_C[4] - sum(a * e for a, e in zip(A_GAINS, E_PSI)),
         THB_C[4] - sum(g * e for g, e in zip(B_GAINS, E_TH)))
    sol = (b.adjugate() * (sp.Matrix([V_PSI, V_TH]) - drift) / det).applyfunc(simplify)
    errors = tuple(tuple(c[k] - cmd[k] for k in range(4)) for c, cmd in zip(chains, (PSIB_C, THB_C)))
    # Closed loop: lower derivatives chain by construction (e_k' = e_{k+1}); the fourth
    # derivatives with the law substituted must come out state-free.
    closed = (top.subs({W: sol[0], u_d: sol[1]}).applyfunc(simplify)
              - sp.Matrix([PSIB_C[4], THB_C[4]])).subs({V_PSI: v[0], V_TH: v[1]})
    for e, name in ((closed[0], "yaw"), (closed[1], "pitch")):
        if (e.free_symbols & (set(plant.x) | {XI1, XI2})):
            raise ValueError(f"{name} error dynamics still depend on the state: {e}")
    dynamics = E_PSI[1:] + (sp.expand(closed[0]),) + E_TH[1:] + (sp.expand(closed[1]),)
    (xi1_zero,) = sp.solve(sp.Eq(det, 0), XI1)
    xi1_0 = _least_squares([PSIB_C[2], THB_C[2]], [c[2] for c in chains], XI1)
    xi2_0 = _least_squares([PSIB_C[3], THB_C[3]], [c[3].subs(XI1, xi1_0) for c in chains], XI2)
    return DynExtLaw(chains, rel, b, det, sp.Eq(XI1, xi1_zero), errors, v, (sol[0], sol[1]),
                     fo.u_s_of_ubar.subs(UBAR_S, XI1), (XI2, sol[0]), dynamics,
                     (companion_poly(A_GAINS), companion_poly(B_GAINS)), (xi1_0, xi2_0))


__all__ = ["DynExtLaw", "derive_dynext_law", "XI1", "XI2", "W", "A_GAINS", "B_GAINS",
           "E_PSI", "E_TH", "V_PSI", "V_TH", "U_S", "U_D", "companion_poly"]
