"""The plant's equations as linear in parameter groups: the regressor of identification.

A rig is driven by voltages, not by ``u_s, u_d``: with the rotor thrusts ``F_i = K_f w_i``
(``w_i`` the voltage each rotor acts on, after its lag) Eq. 3 gives ``u_s = a (w_1 + w_2)``
and ``u_d = b (w_1 - w_2)``, ``a = l1 K_f / I_thetatheta`` and ``b = d K_f / I_phiphi``
(rad/s^2 per volt). Each equation ``q_k'' = qdd_k`` of the plant is multiplied by the
factors of the denominator of ``qdd_k`` that depend on the state and expanded; every product of parameters that multiplies a
function of the state, accelerations and voltages is a group, and the parameter-free terms
are the measured side::

    sum_j R[k, j] g_j = R[k, G]        (k: psi'', theta'', phi''; j: the G groups)

Groups whose columns are equal up to a constant factor in every equation are merged (one
group ``g_i + c g_j``), and the regressor's rank over random states is checked, so that no
two groups are left that data cannot tell apart: the groups are the base parameters. The
groups for ``quanser_full`` are ``a, b, epsilon b, Omega2, nu/J_ratio, c_theta, nu,
J_ratio a, J_ratio epsilon b, c_psi, omega2``; from their values :mod:`heli3dof.identify`
recovers ``a, b`` and the plant's parameters.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from derive.model import Plant

#: Input gains per volt, ``u_s = a (w_1 + w_2)``, ``u_d = b (w_1 - w_2)``.
GAIN_A, GAIN_B = sp.symbols("a b", positive=True)
#: The voltages the rotors act on (after the rotor lag), V.
W = sp.symbols("w_1 w_2", real=True)
#: Measured accelerations, in the order of the plant's coordinates.
QDD = sp.symbols("psi_ddot theta_ddot phi_ddot", real=True)


@dataclass(frozen=True)
class Regressor:
    """The equations as ``R[:, :G] g = R[:, G]``.

    Attributes:
        groups: The base parameters ``g_j`` as expressions in :attr:`parameters`.
        names: Their names (``"epsilon*b"``).
        matrix: ``3 x (G + 1)``: the groups' columns, then the measured side.
        parameters: The plant's parameters and ``a, b``: what the groups are made of.
        arguments: ``(x, qdd, w)`` symbols, the regressor's inputs.
    """

    groups: tuple[sp.Expr, ...]
    names: tuple[str, ...]
    matrix: sp.Matrix
    parameters: tuple[sp.Symbol, ...]
    arguments: tuple[tuple[str, tuple[sp.Symbol, ...]], ...]


def _split(expr: sp.Expr, params: tuple[sp.Symbol, ...]) -> dict[sp.Expr, sp.Expr]:
    """``{parameter monomial: its coefficient}`` of an expanded expression (1: none)."""
    out: dict[sp.Expr, sp.Expr] = {}
    for term in sp.Add.make_args(sp.expand(expr)):
        coeff, monomial = term.as_independent(*params, as_Add=False)
        c, monomial = monomial.as_coeff_Mul()                   # a constant factor goes left
        out[monomial] = out.get(monomial, 0) + c * coeff
    return out


def derive_regressor(plant: Plant, samples: int = 40, seed: int = 7) -> Regressor:
    """The regressor of ``plant`` with its inputs through the voltages (module docstring).

    Raises:
        ValueError: A group the data cannot tell apart from the others (rank deficient).
    """
    params = tuple(plant.params) + (GAIN_A, GAIN_B)
    inputs = {plant.u[0]: GAIN_A * (W[0] + W[1]), plant.u[1]: GAIN_B * (W[0] - W[1])}
    rows = []
    for qdd, acc in zip(QDD, plant.qdd):
        num, den = sp.fraction(sp.together(sp.sympify(acc).subs(inputs)))
        _, factors = sp.factor_list(den)
        keep = sp.Mul(*(f**k for f, k in factors if f.free_symbols - set(params)))
        rows.append(_split(keep * qdd - num / sp.cancel(den / keep), params))
    monomials = sorted({m for r in rows for m in r if m != 1}, key=sp.default_sort_key)
    cols = [[-r.get(m, 0) for r in rows] for m in monomials]
    groups = list(monomials)
    args = (("x", plant.x), ("qdd", QDD), ("w", W))
    flat = [s for _, syms in args for s in syms]
    rng = np.random.default_rng(seed)
    points = rng.uniform(-1.2, 1.2, (samples, len(flat)))
    num = lambda col: np.array([[float(sp.sympify(e).subs(dict(zip(flat, pt)))) for e in col]
                                for pt in points]).ravel()
    values = [num(c) for c in cols]
    merged = True
    while merged:                                   # columns equal up to a constant: one group
        merged = False
        for i in range(len(groups)):
            for j in range(i + 1, len(groups)):
                ratio = np.linalg.lstsq(values[i][:, None], values[j], rcond=None)[0][0]
                if ratio != 0 and np.allclose(values[j], ratio * values[i], rtol=1e-9, atol=1e-12):
                    c = sp.nsimplify(ratio, rational=True)
                    groups[i] = groups[i] + c * groups[j]
                    del groups[j], cols[j], values[j]
                    merged = True
                    break
            if merged:
                break
    stack = np.array(values).T
    if np.linalg.matrix_rank(stack, tol=1e-9 * np.abs(stack).max()) < len(groups):
        raise ValueError(f"regressor of {plant.name}: the groups {[str(g) for g in groups]} are "
                         f"not all independent functions of the state")
    measured = [r.get(sp.Integer(1), 0) for r in rows]
    signs = [-1 if sp.expand(m).coeff(q).could_extract_minus_sign() else 1
             for m, q in zip(measured, QDD)]          # the measured side carries +q''
    matrix = sp.Matrix([[s * c[k] for c in cols] + [s * measured[k]]
                        for k, s in enumerate(signs)])
    return Regressor(tuple(groups), tuple(sp.sstr(g) for g in groups), matrix, params, args)
