"""Physical definitions under Eq. 3 and the default lab-helicopter parameter set.

``u_s, u_d`` come from the rotor thrusts ``F1, F2``; ``Omega^2``, ``omega^2``
and ``epsilon`` from lengths, masses, inertias and the thrust misalignment
``kappa``. :func:`thrusts` solves the input map for ``F1, F2`` (what a
firmware engineer commands); :data:`PHYSICAL` is the vector the emitted
thrust functions take.
"""
from __future__ import annotations

import sympy as sp

from derive.symbols import (D, EPS, F1, F2, F_MAX, F_MIN, G, H, I_PP, I_TT, KAPPA, L0, L1, LC,
                            M, MC, MR, OMEGA2, OMEGA2_ROLL, U_D, U_S)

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
                  G: 9.81, KAPPA: 0.05,
                  # Per-rotor thrust limits (N): push-only rotors (F_min = 0) and F_max = 2.85 N,
                  # the force-thrust constant 0.1188 N/V that Quanser publishes for its Graupner
                  # 20/15 cm motor/propeller times the 24 V motor input limit (assumed for this rig;
                  # hover needs 0.37 N per rotor).
                  F_MIN: 0.0, F_MAX: 0.1188 * 24.0}

#: ``physical`` of the emitted thrust functions, in this order: arm l1 (m), roll axis to
#: rotor d (m), I_thetatheta, I_phiphi (kg m^2), thrust limits F_min, F_max (N).
PHYSICAL = (L1, D, I_TT, I_PP, F_MIN, F_MAX)
#: Their names in generated code.
PHYSICAL_NAMES = ("l1", "d", "I_thetatheta", "I_phiphi", "F_min", "F_max")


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


def lab_physical() -> tuple[float, ...]:
    """:data:`PHYSICAL` of the lab helicopter (the emitted ``LAB_PHYSICAL`` constant)."""
    return tuple(float(LAB_HELICOPTER[s]) for s in PHYSICAL)
