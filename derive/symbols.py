"""SymPy symbols shared by every step, named after the paper's notation."""
from __future__ import annotations

import sympy as sp

# State (contract order: psi, psi', theta, theta', phi, phi').
PSI, PSI_D, THETA, THETA_D, PHI, PHI_D = sp.symbols(
    "psi psi_dot theta theta_dot phi phi_dot", real=True)
# Inputs u_s (collective) and u_d (differential), Eqs. 1-3.
U_S, U_D = sp.symbols("u_s u_d", real=True)
# Physical parameters: epsilon, Omega^2 (Eq. 1) and the roll stiffness omega^2.
EPS = sp.Symbol("epsilon", real=True)
OMEGA2 = sp.Symbol("Omega2", real=True)
OMEGA2_ROLL = sp.Symbol("omega2", real=True)
# Inertia ratio I_thetatheta / I_psipsi of the lab-rig model (yaw gain, derive.model).
J_RATIO = sp.Symbol("J_ratio", real=True)
# Published-type rig (derive.model.quanser_full_plant): the travel inertia falls with the pitch,
# I_psi(theta) = I_psi0 (1 - nu sin^2 theta), and viscous friction on pitch and travel (1/s).
NU = sp.Symbol("nu", real=True)
C_THETA = sp.Symbol("c_theta", real=True)
C_PSI = sp.Symbol("c_psi", real=True)
# Physical quantities under Eq. 3 (derive/physical.py): rotor thrusts F1, F2 (N), lengths
# (m), masses (kg), inertias (kg m^2), thrust misalignment kappa (rad), thrust limits (N).
F1, F2 = sp.symbols("F_1 F_2", real=True)
L0, L1, LC, D, H = sp.symbols("l_0 l_1 l_c d h", positive=True)
M, MC, MR, G = sp.symbols("M M_c m_r g", positive=True)
I_TT, I_PP = sp.symbols(r"I_{\theta\theta} I_{\phi\phi}", positive=True)
KAPPA = sp.Symbol("kappa", real=True)
F_MIN, F_MAX = sp.symbols("F_min F_max", real=True)
# Controller design constants: timescale eps1 (Eq. 18) and gains k1..k6.
EPS1 = sp.Symbol("varepsilon_1", real=True)
K = sp.symbols("k1:7", real=True)
# New inputs of the feedback transformations (Eqs. 5 and 18/30).
V1, V2 = sp.symbols("v1 v2", real=True)
# Error coordinates ebar1..ebar6 of the two-timescale law (Eqs. 19-20, 32-35).
EBAR = sp.symbols("ebar1:7", real=True)


def command(name: str, order: int = 5) -> tuple[sp.Symbol, ...]:
    """Symbols for a command signal and its time derivatives 0..order.

    Commands are carried as an exosystem: d/dt of entry k is entry k+1, the
    last entry is an exogenous signal.

    Args:
        name: LaTeX-friendly base name, e.g. ``"\\bar{\\psi}_c"``.
        order: Highest derivative that gets a symbol.
    """
    return tuple(sp.Symbol(f"{name}^{{({k})}}", real=True) for k in range(order + 1))


PSI_C = command(r"\psi_c")            # original-output commands (Eqs. 4-6)
THETA_C = command(r"\theta_c")
PSIB_C = command(r"\bar{\psi}_c")     # flat-output commands (Eqs. 18, 30)
THB_C = command(r"\bar{\theta}_c")


def exosystem(*signals: tuple[sp.Symbol, ...]) -> dict[sp.Symbol, sp.Symbol]:
    """The chain-of-integrators field d/dt s_k = s_{k+1} of command signals."""
    return {s[k]: s[k + 1] for s in signals for k in range(len(s) - 1)}


def _command_names(syms: tuple[sp.Symbol, ...], plain: str, tex: str) -> dict[sp.Symbol, tuple[str, str]]:
    dots = {1: r"\dot", 2: r"\ddot", 3: r"\dddot"}
    out = {}
    for k, s in enumerate(syms):
        latex = rf"{dots[k]}{{{tex}}}_c" if k in dots else (rf"{tex}_c" if k == 0 else rf"{tex}_c^{{({k})}}")
        out[s] = (plain + "_c" + "'" * k, latex)
    return out


#: Symbol -> (plain name for code comments, LaTeX for the report).
NAMES: dict[sp.Symbol, tuple[str, str]] = {
    PSI_D: ("psi_dot", r"\dot\psi"), THETA_D: ("theta_dot", r"\dot\theta"),
    PHI_D: ("phi_dot", r"\dot\phi"), OMEGA2: ("Omega2", r"\Omega^2"),
    sp.Symbol("xi1", real=True): ("ubar_s", r"\xi_1"),        # dynamic extension state
    sp.Symbol("xi2", real=True): ("ubar_s_dot", r"\xi_2"),
    OMEGA2_ROLL: ("omega2", r"\omega^2"), J_RATIO: ("J_ratio", r"J"),
    NU: ("nu", r"\nu"), C_THETA: ("c_theta", r"c_\theta"), C_PSI: ("c_psi", r"c_\psi"), EPS1: ("eps1", r"\varepsilon_1"),
    F1: ("F1", "F_{1}"), F2: ("F2", "F_{2}"),
    F_MIN: ("F_min", r"F_{\min}"), F_MAX: ("F_max", r"F_{\max}"),
    **_command_names(PSI_C, "psi", r"\psi"), **_command_names(THETA_C, "theta", r"\theta"),
    **_command_names(PSIB_C, "psib", r"\bar\psi"), **_command_names(THB_C, "thb", r"\bar\theta"),
}


def plain_name(sym: sp.Symbol) -> str:
    """Name of ``sym`` for generated code and its documentation."""
    return NAMES.get(sym, (str(sym), ""))[0]


def latex(expr: sp.Basic) -> str:
    """LaTeX of ``expr`` in the paper's notation."""
    extra = {sp.Symbol(n, real=True): t for n, t in
             (("psibar", r"\bar\psi"), ("psibar_dot", r"\dot{\bar\psi}"), ("thetabar", r"\bar\theta"),
              ("thetabar_dot", r"\dot{\bar\theta}"), ("ubar_s", r"\bar u_s"))}
    names = {s: t for s, (_, t) in NAMES.items()} | extra
    names |= {sp.Symbol(f"ebar{k}", real=True): rf"\bar e_{k}" for k in range(1, 7)}
    names |= {sp.Symbol(f"eta{k}", real=True): rf"\eta_{k}" for k in (1, 2)}
    return sp.latex(expr, symbol_names=names)
