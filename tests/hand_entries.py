"""Hand entries of the derived results, written from the mathematics (not from the scan).

Each is worked out on paper from Eqs. 1-3 and the definitions; where the
printed paper differs (Eqs. 10, 28, 29) these follow the mathematics:
d/dt(phi'/cos^2 phi) = u_d/cos^2 phi + 2 phi'^2 tan(phi)/cos^2 phi.
"""
from __future__ import annotations

import sympy as sp

from derive.symbols import (EPS, EPS1, K, OMEGA2, OMEGA2_ROLL, PHI, PHI_D, PSI, PSI_C, PSI_D,
                            PSIB_C, THB_C, THETA, THETA_C, THETA_D, U_D, U_S, V1, V2)

s, c, t = sp.sin(PHI), sp.cos(PHI), sp.tan(PHI)
E1, E2, E3, E4 = sp.symbols("e1:5", real=True)
ETA1, ETA2 = sp.symbols("eta1 eta2", real=True)
EB1, EB2, EB3, EB4, EB5, EB6 = sp.symbols("ebar1:7", real=True)
UBAR = sp.Symbol("ubar_s", real=True)
PSIB, PSIB_D = sp.symbols("psibar psibar_dot", real=True)


def gravity(variant: bool) -> sp.Expr:
    """G of thb'' = ubar_s cos(phi) - G: Omega^2, less eps*omega^2 with roll stiffness."""
    return OMEGA2 - EPS * OMEGA2_ROLL if variant else OMEGA2


# Eqs. 4-6 (same for both plants: the input matrix is the same).
ETA2_OF_X = EPS * PHI_D - (PSI_D - PSI_C[1]) * c - (THETA_D - THETA_C[1]) * s
U_S_OF_V = (V2 + THETA_C[2] + OMEGA2) * c - (V1 + PSI_C[2]) * s
U_D_OF_V = ((V2 + THETA_C[2] + OMEGA2) * s + (V1 + PSI_C[2]) * c) / EPS
V_OF_U = (EPS * U_D * c - U_S * s - PSI_C[2], EPS * U_D * s + U_S * c - THETA_C[2] - OMEGA2)


def eta_dynamics(variant: bool) -> tuple[sp.Expr, sp.Expr]:
    """Eq. 9; the roll stiffness adds -eps*omega^2 sin(eta1) to eta2'."""
    se, ce = sp.sin(ETA1), sp.cos(ETA1)
    phid = (ETA2 + E2 * ce + E4 * se) / EPS
    eta2d = phid * (E2 * se - E4 * ce) + PSI_C[2] * ce + (OMEGA2 + THETA_C[2]) * se
    return phid, eta2d - (EPS * OMEGA2_ROLL * se if variant else 0)


def zero_dynamics(variant: bool) -> sp.Expr:
    """Eq. 10 as derived: eta1'' = (G/eps) sin(eta1) (the scan omits Omega^2)."""
    return gravity(variant) * sp.sin(ETA1) / EPS


# Eqs. 11-13 (same for both plants) and Eqs. 14-16.
PSIB_OF_X, THB_OF_X = PSI - EPS * s, THETA + EPS * c
PSIB_D_OF_X, THB_D_OF_X = PSI_D - EPS * c * PHI_D, THETA_D - EPS * s * PHI_D


def ubar_of_u(variant: bool) -> sp.Expr:
    return U_S - EPS * PHI_D**2 - (EPS * OMEGA2_ROLL * c if variant else 0)


def phi_dd(variant: bool) -> sp.Expr:
    return U_D - (OMEGA2_ROLL * s if variant else 0)


# Eqs. 17-26.
def ubar_of_v1(variant: bool) -> sp.Expr:
    return (V1 + gravity(variant)) / c


FAST = (EB2, -K[1] * EB2 - K[0] * EB1)


def psib_dd_closed(variant: bool) -> sp.Expr:
    return -(THB_C[2] + gravity(variant) - K[1] * EB2 - K[0] * EB1) * t


# Eqs. 25, 27-29 with a = thb_c'' + G.
def lie_chain(variant: bool) -> tuple[list[sp.Expr], sp.Expr, sp.Expr]:
    """(L_f^k h for k = 0..4, L_g L_f^3 h, u_d)."""
    a, a1, a2 = THB_C[2] + gravity(variant), THB_C[3], THB_C[4]
    w2 = OMEGA2_ROLL if variant else 0
    lf2 = -a * t
    lf3 = -a1 * t - a * PHI_D / c**2
    # d/dt lf3 along the drift (u_d = 0, phi'' = -w2 sin(phi)):
    lf4 = -a2 * t - 2 * a1 * PHI_D / c**2 - a * (2 * PHI_D**2 * t / c**2 - w2 * s / c**2)
    lglf3 = -a / c**2
    u_d = (V2 - lf4) / lglf3
    return [PSIB, PSIB_D, lf2, lf3, lf4], lglf3, u_d


def u_d_paper_form() -> sp.Expr:
    """Eq. 29 for the paper's plant in the paper's layout, with the derived sign."""
    a = THB_C[2] + OMEGA2
    return -2 * PHI_D**2 * t - c**2 / a * (V2 + THB_C[4] * t + 2 * THB_C[3] * PHI_D / c**2)


def inverse(variant: bool) -> tuple[sp.Expr, sp.Expr]:
    """Eqs. 48-49: phi and phi' from ebar5, ebar6 (cos^2 phi eliminated)."""
    a, a1 = THB_C[2] + gravity(variant), THB_C[3]
    x = EB5 + PSIB_C[2]
    return -sp.atan(x / a), (a1 * x - a * (EB6 + PSIB_C[3])) / (a**2 + x**2)


def controller_closed_form() -> tuple[sp.Expr, sp.Expr]:
    """Eqs. 55-65 for the paper's plant, in terms of x, ref, p."""
    k1, k2, k3, k4, k5, k6 = K
    psib, psibd, thb, thbd = PSIB_OF_X, PSIB_D_OF_X, THB_OF_X, THB_D_OF_X
    eb1, eb2 = (thb - THB_C[0]) / EPS1**2, (thbd - THB_C[1]) / EPS1
    v1 = THB_C[2] - k2 * eb2 - k1 * eb1
    u_s = (v1 + OMEGA2) / c + EPS * PHI_D**2
    a = THB_C[2] + OMEGA2
    e3, e4 = psib - PSIB_C[0], psibd - PSIB_C[1]
    e5 = -a * t - PSIB_C[2]
    e6 = -THB_C[3] * t - a * PHI_D / c**2 - PSIB_C[3]
    v2 = PSIB_C[4] - k6 * e6 - k5 * e5 - k4 * e4 - k3 * e3
    return u_s, u_d_paper_form().subs(V2, v2)
