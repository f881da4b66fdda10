"""Size of each neglected term on the lab sine (the report's table of dropped terms).

Every term a step drops (:class:`derive.neglect.Neglected`) is evaluated along the
lab sine of Figs. 4-6 (``thb_c = 20 (1 + sin(pi t / 40)) deg``, ``psib_c = 90 sin(pi t
/ 20) deg``, 0..40 s) with the lab parameters (``derive.physical``): on the command's
trajectory, i.e. the flat outputs on their commands (``psib' = psib_c'``, the pitch on
the fast manifold ``theta = thb_c - epsilon cos(phi)``) and the roll on its
feed-forward ``phi_ff`` from the ``epsilon = 0`` slow model (``phi = phi_ff``,
``phi' = phi_ff'``, ``u_d = phi_ff''``, by finite differences). A ``u_d`` coefficient
is multiplied by ``u_d``. The value given is the largest ``|term|`` over the run
(rad/s^2: every term is part of ``psib''``).
"""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from derive.flat_outputs import PSIB_D
from derive.neglect import Neglected
from derive.mechanics import full_rig_parameters
from derive.symbols import EPS, PSIB_C, THB_C
from derive.two_timescale import PHI_FF

_T = sp.Symbol("t", real=True)
_DEG = sp.pi / 180
#: The lab sine (Figs. 4-6) as functions of time.
SINE = {"psib_c": 90 * _DEG * sp.sin(sp.pi * _T / 20),
        "thb_c": 20 * _DEG * (1 + sp.sin(sp.pi * _T / 40))}


def lab_values(params: tuple[sp.Symbol, ...]) -> dict[sp.Symbol, float]:
    """Lab values of a plant's parameters (the rig's Lagrangian, :func:`full_rig_parameters`)."""
    lab = full_rig_parameters()
    return {p: float(lab[str(p)]) for p in params}


def sizes(neglected: tuple[Neglected, ...], plant, slow_psib_dd: sp.Expr,
          n: int = 4001) -> tuple[Neglected, ...]:
    """``neglected`` with :attr:`Neglected.size` set (largest value on the lab sine)."""
    if not neglected:
        return neglected
    t = np.linspace(0.0, 40.0, n)
    lab = lab_values(plant.params)
    cmd = {}
    for name, syms in (("psib_c", PSIB_C), ("thb_c", THB_C)):
        for k, s in enumerate(syms):
            cmd[s] = sp.lambdify(_T, sp.diff(SINE[name], _T, k), "numpy")(t) * np.ones_like(t)
    phi, phi_d = plant.roll, plant.f[plant.roll]
    # phi_ff from the epsilon = 0 slow model F_0 = alpha + beta tan(phi) at psib'' = psib_c''.
    f0 = slow_psib_dd.subs(EPS, 0).subs({s: 0 for s in PHI_FF}).subs(lab)
    alpha, beta = f0.subs(phi, 0), sp.diff(f0, phi).subs(phi, 0)
    args = (PSIB_D,) + PSIB_C + THB_C
    vals = (cmd[PSIB_C[1]],) + tuple(cmd[s] for s in PSIB_C + THB_C)
    ab = [sp.lambdify(args, e, "numpy")(*vals) * np.ones_like(t) for e in (alpha, beta)]
    phi_ff = np.arctan((cmd[PSIB_C[2]] - ab[0]) / ab[1])
    dphi = np.gradient(phi_ff, t)
    ddphi = np.gradient(dphi, t)
    eps = lab.get(EPS, 0.0)
    theta, theta_d = plant.outputs[1], plant.f[plant.outputs[1]]
    psi_d = plant.f[plant.outputs[0]]
    state = {phi: phi_ff, phi_d: dphi, PHI_FF[0]: dphi, PHI_FF[1]: ddphi, PHI_FF[2]: np.gradient(ddphi, t),
             theta: cmd[THB_C[0]] - eps * np.cos(phi_ff),
             theta_d: cmd[THB_C[1]] + eps * np.sin(phi_ff) * dphi,
             psi_d: cmd[PSIB_C[1]], PSIB_D: cmd[PSIB_C[1]], **cmd}
    syms = tuple(state)
    out = []
    for rec in neglected:
        term = rec.term * (plant.u[1] if rec.what.startswith("u_d coefficient") else 1)
        term = term.subs(lab).subs(plant.u[1], sp.Symbol("_ud"))
        f = sp.lambdify(syms + (sp.Symbol("_ud"),), term, "numpy")
        v = np.abs(f(*(state[s] for s in syms), ddphi) * np.ones_like(t))
        size = float(np.max(v)) if np.all(np.isfinite(v)) else math.nan
        out.append(Neglected(rec.step, rec.what, rec.term, rec.order, rec.leading, size, rec.how))
    return tuple(out)
