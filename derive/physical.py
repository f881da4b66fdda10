"""Physical definitions under Eq. 3 and the default lab-helicopter parameter set.

``u_s, u_d`` come from the rotor thrusts ``F1, F2``; ``Omega^2``, ``omega^2``
and ``epsilon`` from lengths, masses, inertias and the thrust misalignment
``kappa``. :func:`thrusts` solves the input map for ``F1, F2`` (what a
firmware engineer commands).
"""
from __future__ import annotations

import sympy as sp

from derive.symbols import EPS, OMEGA2, OMEGA2_ROLL, U_D, U_S

F1, F2 = sp.symbols("F_1 F_2", real=True)
L0, L1, LC, D, H = sp.symbols("l_0 l_1 l_c d h", positive=True)
M, MC, MR, G = sp.symbols("M M_c m_r g", positive=True)
I_TT, I_PP = sp.symbols(r"I_{\theta\theta} I_{\phi\phi}", positive=True)
KAPPA = sp.Symbol("kappa", real=True)

#: The definitions printed under Eq. 3.
INPUTS = {U_S: L1 / I_TT * (F1 + F2), U_D: D / I_PP * (F1 - F2)}
DEFINITIONS = {OMEGA2: G / I_TT * (M * L0 - MC * LC + 2 * MR * L1),
               OMEGA2_ROLL: 2 * MR * G * H / I_PP,
               EPS: L1 * I_PP / (D * I_TT) * KAPPA}

#: A lab 3DOF helicopter (Quanser type). Geometry, rotor mass and inertias are the
#: published table of MIT OCW 16.30 Lab 1 for that rig: arm l1 = 0.66 m, roll axis to
#: rotor d = 0.177 m, roll pendulum h = 0.004 m, rotor assembly 1.15 kg (m_r = half),
#: I_thetatheta = 0.93 kg m^2, I_phiphi = 0.036 kg m^2. The same table gives a pitch
#: pendulum of 0.014 m on the 3.57 kg rig, a net mass moment of 0.04998 kg m: with the
#: beam centred on the pivot (l0 = 0) that fixes the counterweight moment M_c l_c =
#: 2 m_r l1 - 0.04998 (M_c = 1.5 kg assumed; M = 3.57 - 1.15 - 1.5 kg is the rest of the rig,
#: irrelevant with l0 = 0). kappa = 0.05 rad (2.9 deg) is an assumed
#: small thrust misalignment.
LAB_HELICOPTER = {L1: 0.66, D: 0.177, H: 0.004, MR: 0.575, I_TT: 0.93, I_PP: 0.036,
                  M: 0.92, L0: 0.0, MC: 1.5, LC: (2 * 0.575 * 0.66 - 0.04998) / 1.5,
                  G: 9.81, KAPPA: 0.05}


def thrusts() -> dict[sp.Symbol, sp.Expr]:
    """``F1, F2`` as functions of ``u_s, u_d`` (the input map of Eq. 3 inverted)."""
    sol = sp.solve([sp.Eq(U_S, INPUTS[U_S]), sp.Eq(U_D, INPUTS[U_D])], [F1, F2], dict=True)
    return sol[0]


def plant_parameters(values: dict[sp.Symbol, float] = LAB_HELICOPTER) -> dict[str, float]:
    """``epsilon``, ``Omega2`` and ``omega2`` of a physical parameter set.

    Raises:
        ValueError: If a physical quantity is missing or the rig cannot hover
            (``Omega^2 <= 0``: the counterweight outweighs the rotors).
    """
    missing = sorted(str(s) for d in DEFINITIONS.values() for s in d.free_symbols - set(values))
    if missing:
        raise ValueError(f"physical parameters missing: {', '.join(missing)}")
    out = {str(k): float(v.subs(values)) for k, v in DEFINITIONS.items()}
    if out["Omega2"] <= 0:
        raise ValueError(f"Omega2 = {out['Omega2']:.4g} <= 0: gravity does not pull the rotor side down")
    return out
