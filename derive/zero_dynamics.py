"""Zero dynamics (Eq. 10) and the epsilon = 0 case.

The outputs are held at their commands (``e = 0``, hence ``v = 0``) with
constant-velocity commands (``psi_c'' = theta_c'' = 0``); what remains of
Eq. 9 is the zero dynamics, linearized at the origin and classified by sign
of ``epsilon``. For ``epsilon = 0`` the decoupling matrix is singular and the
dynamic extension ``u_s'' = w`` gives relative degree 4 + 4 = 8, the full
extended state dimension: no zero dynamics remain.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.calculus import lie, merge, simplify
from derive.model import Plant
from derive.normal_form import E_SYMS, ETA_SYMS, NormalForm
from derive.symbols import EPS, PSI_C, THETA_C, V1, V2


@dataclass(frozen=True)
class ZeroDynamics:
    """Eq. 10 and its linearization.

    Attributes:
        field: ``(eta1', eta2')`` with the outputs constrained.
        eta1_dd: Eq. 10, ``eta1''`` (equivalently ``phi''``).
        jacobian: Linearization at ``eta = 0``.
        eigenvalues: Eigenvalues of the linearization.
        classification: Equilibrium type for ``epsilon > 0`` and ``epsilon < 0``.
    """

    field: dict[sp.Symbol, sp.Expr]
    eta1_dd: sp.Expr
    jacobian: sp.Matrix
    eigenvalues: tuple[sp.Expr, ...]
    classification: dict[str, str]


SADDLE = "saddle (real eigenvalues of opposite sign): unstable"
CENTER = "center (eigenvalues on the j-omega axis): not asymptotically stable"


def _classify(jac: sp.Matrix) -> str:
    """Planar equilibrium type of a linearization with zero trace (a conservative field).

    ``det < 0``: saddle; ``det > 0``: centre. Where the sign of ``det`` depends on the
    parameters, the condition is stated.
    """
    det = sp.simplify(jac.det())
    trace = sp.simplify(jac.trace())
    if trace != 0:
        return _classify_with_trace(det, trace)
    if det.is_negative:
        return SADDLE
    if det.is_positive:
        return CENTER
    return f"{SADDLE} where {sp.simplify(-det)} > 0, {CENTER} where it is < 0"


def _classify_with_trace(det: sp.Expr, trace: sp.Expr) -> str:
    """Planar type from the eigenvalue product ``det`` where the trace is not zero: real
    eigenvalues of opposite sign where ``det < 0``; where ``det > 0`` they share the sign of
    the trace. A sign that needs the commanded pitch is given for ``cos(theta_c) > 0`` (the
    arm below the vertical)."""
    if det.is_negative:
        return f"{SADDLE} (eigenvalue product {sp.sstr(det)} < 0)"
    working = det.replace(sp.cos, lambda _: sp.Symbol("c", positive=True))
    where = "" if working == det else " for cos(theta_c) > 0"
    if working.is_negative:
        return f"{SADDLE}{where} (eigenvalue product {sp.sstr(det)} < 0)"
    if working.is_positive:
        return (f"node or focus{where} (eigenvalue product {sp.sstr(det)} > 0): stable where "
                f"the trace {sp.sstr(trace)} < 0, unstable where it is > 0")
    return f"eigenvalue product {sp.sstr(det)}: {SADDLE} where it is < 0"


def derive_zero_dynamics(nf: NormalForm) -> ZeroDynamics:
    """Constrain the outputs of the normal form and analyse what remains."""
    hold = {**{e: 0 for e in E_SYMS}, V1: 0, V2: 0, PSI_C[2]: 0, THETA_C[2]: 0}
    field = {s: simplify(nf.dynamics[s].subs(hold)) for s in ETA_SYMS}
    eta1_dd = simplify(lie(field[ETA_SYMS[0]], field))
    jac = sp.Matrix([[sp.diff(field[a], b) for b in ETA_SYMS] for a in ETA_SYMS])
    jac = jac.subs({s: 0 for s in ETA_SYMS})
    eigs = tuple(jac.eigenvals(multiple=True))
    others = {p: sp.Symbol(str(p), positive=True) for p in nf_parameters(jac) - {EPS}}
    cases = {}
    for label, sign in ((r"\epsilon > 0", 1), (r"\epsilon < 0", -1)):
        eps = sp.Symbol("epsilon", positive=True)            # Omega^2 > 0: gravity pulls down
        cases[label] = _classify(jac.subs({**others, EPS: sign * eps}))
    return ZeroDynamics(field, eta1_dd, jac, eigs, cases)


def nf_parameters(expr: sp.Basic) -> set[sp.Symbol]:
    """Free symbols of ``expr`` other than the normal-form coordinates."""
    return set(expr.free_symbols) - set(ETA_SYMS) - set(E_SYMS)


@dataclass(frozen=True)
class DynamicExtension:
    """The ``epsilon = 0`` plant with ``u_s`` behind two integrators.

    Attributes:
        decoupling_eps0: Decoupling matrix of ``(psi, theta)`` at ``epsilon = 0``.
        decoupling_extended: Decoupling matrix of ``(psi'''', theta'''')`` w.r.t. ``(w, u_d)``.
        determinant: Its determinant (``u_s`` for the paper's plant).
        relative_degree: Total relative degree of the extended system.
        dimension: Dimension of the extended state.
    """

    decoupling_eps0: sp.Matrix
    decoupling_extended: sp.Matrix
    determinant: sp.Expr
    relative_degree: int
    dimension: int


def derive_dynamic_extension(plant: Plant) -> DynamicExtension:
    """Show that ``epsilon = 0`` leaves no zero dynamics (dynamic extension)."""
    p0 = plant.subs({EPS: 0})
    us, ud = p0.u
    xi1, xi2, w = sp.symbols("xi1 xi2 w", real=True)   # u_s, u_s', u_s''
    field = merge({k: v.subs(us, xi1) for k, v in p0.f.items()}, {xi1: xi2, xi2: w})
    ys = p0.outputs
    b0 = sp.Matrix([[sp.diff(p0.acc(y), ui) for ui in p0.u] for y in ys])
    chains = [[y] for y in ys]
    for c in chains:
        while not any(sp.diff(c[-1], i) != 0 for i in (w, ud)) and len(c) < 9:
            c.append(simplify(lie(c[-1], field)))
    bext = sp.Matrix([[sp.diff(c[-1], i) for i in (w, ud)] for c in chains])
    det = simplify(bext.det()).subs(xi1, us)
    return DynamicExtension(b0, bext.applyfunc(simplify), det,
                            sum(len(c) - 1 for c in chains), len(field))
