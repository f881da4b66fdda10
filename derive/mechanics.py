"""The rig's equations of motion from its Lagrangian (``sympy.physics.mechanics``).

Frames: ``N`` inertial (``n_z`` up), ``A`` travel (about ``n_z`` by ``psi``), ``B``
elevation (about ``a_y`` by ``-theta``, so ``b_x`` is the arm and rises with
``theta``), ``C`` rotor assembly (about ``b_x`` by the roll ``phi``). Bodies, with
the lab table's masses and lengths (:mod:`derive.physical`):

- the arm: a rigid body of mass ``M``, centre of mass ``l_0`` along ``b_x``, central
  inertias ``A_x, A_y, A_z`` about ``b_x, b_y, b_z``;
- the counterweight: a particle ``M_c`` at ``-l_c`` along ``b_x``;
- the rotor assembly: a rigid body of mass ``2 m_r`` whose centre of mass is ``h``
  below the roll axis (``-h c_z``), roll axis at ``l_1`` along the arm, central
  inertias ``I_phiphi, I_cy, I_cz`` about ``c_x, c_y, c_z``; the rotors sit at
  ``+-d c_y``.

Forces: gravity; each rotor's thrust ``F_i`` canted outward by ``kappa`` in the roll
plane (``F_1 (cos kappa c_z + sin kappa c_y)`` at ``+d c_y``,
``F_2 (cos kappa c_z - sin kappa c_y)`` at ``-d c_y``), whose difference is the roll
coupling ``epsilon``; viscous friction torques ``b_theta theta'`` in the elevation
bearing and ``b_psi psi'`` in the travel bearing.

:func:`rigid_body_model` is that system as it stands (``LagrangesMethod``). Under
the assumptions of :data:`ASSUMPTIONS` (:func:`reduced_model`) it is exactly the
contract's ``quanser_full`` (:func:`quanser_full_field`, typed from the contract), with
the parameters of :data:`PARAMETERS`; with ``nu = 0``, no friction and ``h = 0`` it is
:func:`derive.model.quanser_rig_plant`. :mod:`derive.pendulum` sizes the ``h``-terms the
reduction drops. :func:`full_rig_parameters` gives their values
(lab defaults :data:`LAB_FULL_RIG`), :func:`mechanics_report` the Markdown section.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sp
from sympy.physics import mechanics as me

from derive.physical import LAB_HELICOPTER
from derive.symbols import (D, EPS, F1, F2, G, H, I_PP, I_TT, J_RATIO, KAPPA, L0, L1, LC, M, MC,
                            MR, OMEGA2, OMEGA2_ROLL, PHI, PHI_D, PSI, PSI_D, THETA, THETA_D, U_D,
                            U_S)

# Parameters of quanser_full beyond quanser_rig's.
NU = sp.Symbol("nu", real=True)
C_THETA, C_PSI = sp.symbols("c_theta c_psi", real=True)
# Body-level quantities of the rig (kg m^2, N m s).
A_X, A_Y, A_Z = sp.symbols("A_x A_y A_z", nonnegative=True)       # arm, central, in B
I_CY, I_CZ, I_C = sp.symbols("I_cy I_cz I_c", nonnegative=True)   # rotor assembly, transverse
B_THETA, B_PSI = sp.symbols("b_theta b_psi", nonnegative=True)    # bearing friction
#: Total inertias of the rig about the elevation axis and about the travel axis at theta = 0.
I_THETA = A_Y + I_C + M * L0**2 + MC * LC**2 + 2 * MR * L1**2
I_PSI0 = A_Z + I_C + M * L0**2 + MC * LC**2 + 2 * MR * L1**2

#: The two inertias as symbols, for printing the parameters.
I_THETA_S, I_PSI0_S = sp.symbols("I_theta I_psi0", positive=True)
#: quanser_full's parameters in the total inertias (:data:`I_THETA`, :data:`I_PSI0`) and the
#: rig's masses, lengths, arm and rotor inertias and friction coefficients.
PARAMETERS_IN_INERTIAS: dict[sp.Symbol, sp.Expr] = {
    EPS: L1 * I_PP * KAPPA / (D * I_THETA_S),
    OMEGA2: G * (M * L0 - MC * LC + 2 * MR * L1) / I_THETA_S,
    J_RATIO: I_THETA_S / I_PSI0_S,
    NU: (I_PSI0_S - A_X - I_PP) / I_PSI0_S,
    C_THETA: B_THETA / I_THETA_S,
    C_PSI: B_PSI / I_PSI0_S,
    OMEGA2_ROLL: 2 * MR * G * H / I_PP,
}
#: The same, fully in the rig's quantities.
PARAMETERS: dict[sp.Symbol, sp.Expr] = {
    k: v.subs({I_THETA_S: I_THETA, I_PSI0_S: I_PSI0}) for k, v in PARAMETERS_IN_INERTIAS.items()}

#: The lab table (derive.physical.LAB_HELICOPTER) completed for this model. The table gives
#: the total pitch inertia I_thetatheta = 0.93 kg m^2; the arm is taken as a slender rod
#: (A_x = 0, A_y = A_z) carrying the rest of it, A_y = 0.93 - (M l0^2 + M_c l_c^2 + 2 m_r l1^2)
#: = 0.094 kg m^2 (a 0.92 kg rod of 1.1 m, the arm's length l1 + l_c); so the travel inertia at
#: theta = 0 equals the pitch inertia (J_ratio = 1, as in Quanser's own model of the rig). The
#: rotor assembly's transverse inertias are taken as I_c = 0 (they enter I_theta and I_psi0
#: alike, so no parameter depends on this value once I_thetatheta is fixed). The table has no
#: friction: b_theta = b_psi = 0.
_A = LAB_HELICOPTER[I_TT] - (LAB_HELICOPTER[M] * LAB_HELICOPTER[L0]**2
                             + LAB_HELICOPTER[MC] * LAB_HELICOPTER[LC]**2
                             + 2 * LAB_HELICOPTER[MR] * LAB_HELICOPTER[L1]**2)
LAB_FULL_RIG: dict[sp.Symbol, float] = {**LAB_HELICOPTER, A_X: 0.0, A_Y: _A, A_Z: _A, I_C: 0.0,
                                        B_THETA: 0.0, B_PSI: 0.0}

#: The assumptions under which the rigid-body model is quanser_full (name, statement).
ASSUMPTIONS: tuple[tuple[str, str], ...] = (
    ("roll pendulum to first order in h, at a level arm",
     "the rotor assembly's centre of mass hangs h below the roll axis: its weight's moment about "
     "the roll axis with the arm level, -omega2 sin(phi) (omega2 = 2 m_r g h / I_phiphi), is kept; "
     "every other h-term (its cos(theta) factor, the inertial couplings of elevation, travel and "
     "roll, and all of order h^2) is dropped, with the sizes listed below"),
    ("rotor assembly symmetric about its roll axis",
     "I_cy = I_cz = I_c: its kinetic energy does not depend on the roll angle (the limiting case "
     "of small rotor-assembly inertia about its own transverse axes, I_c = 0, included)"),
    ("roll-travel coupling dropped",
     "the roll kinetic energy is 1/2 I_phiphi phi'^2 (the cross term I_phiphi sin(theta) phi' psi' "
     "of the rigid body is left out) and the rotors' roll moment d (F1 - F2) acts between arm "
     "and rotor assembly only (its travel component d (F1 - F2) sin(theta), paired with that "
     "cross term, is left out)"),
    ("small thrust cant",
     "first order in kappa: cos(kappa) = 1, sin(kappa) = kappa"),
    ("bodies on the arm line",
     "the centres of mass of arm, counterweight and rotor assembly lie on the arm line through "
     "the elevation axis (no rest-angle offset: the lab table puts the net centre of mass on that "
     "line) and the arm's principal axes are b_x, b_y, b_z"),
    ("no rotor spin",
     "propeller angular momentum (gyroscopic moments) is not modelled; thrusts are the inputs "
     "(the rotor lag F' = (K_f V - F) / motor_lag sits between voltages and thrusts, outside "
     "this model)"),
    ("viscous bearing friction",
     "elevation and travel bearings: torques -b_theta theta', -b_psi psi'; no roll friction"),
    ("inputs scaled by the inertias",
     "u_s = l1 (F1 + F2) / I_theta, u_d = d (F1 - F2) / I_phiphi (Eq. 3) with I_theta the rig's "
     "total inertia about the elevation axis (the lab table's I_thetatheta)"),
)


def _frames():
    q = me.dynamicsymbols("psi theta phi")
    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (q[0], N.z))
    B = A.orientnew("B", "Axis", (-q[1], A.y))
    C = B.orientnew("C", "Axis", (q[2], B.x))
    return q, N, A, B, C


@lru_cache(maxsize=None)
def rigid_body_model(coupling: bool = True) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """``(psi'', theta'', phi'')`` of the rig's Lagrangian system, in the rig's quantities.

    Args:
        coupling: Keep the rigid-body roll-travel coupling (the cross term of the rotor
            assembly's kinetic energy, thrusts applied at the rotor points). ``False``:
            roll kinetic energy ``1/2 I_phiphi phi'^2`` relative to the arm, thrust resultant at
            the roll axis and the roll moment between arm and rotor assembly.

    Returns:
        Accelerations in the state symbols of :mod:`derive.symbols` and the rotor thrusts
        ``F1, F2``, exact (``h``, ``I_cy``, ``I_cz``, ``kappa`` as they are).
    """
    q, N, A, B, C = _frames()
    qd = [sp.diff(v, me.dynamicsymbols._t) for v in q]
    O = me.Point("O")
    O.set_vel(N, 0)
    hub = O.locatenew("hub", L1 * B.x)
    arm_cm, cw = O.locatenew("arm_cm", L0 * B.x), O.locatenew("cw", -LC * B.x)
    rot_cm = hub.locatenew("rot_cm", -H * C.z)
    p1, p2 = hub.locatenew("p1", D * C.y), hub.locatenew("p2", -D * C.y)
    for p in (hub, arm_cm, cw, rot_cm, p1, p2):
        p.v2pt_theory(O, N, B if p in (hub, arm_cm, cw) else C)
    arm = me.RigidBody("arm", arm_cm, B, M, (me.inertia(B, A_X, A_Y, A_Z), arm_cm))
    counter = me.Particle("counterweight", cw, MC)
    rotor = me.RigidBody("rotor", rot_cm, C, 2 * MR, (me.inertia(C, I_PP, I_CY, I_CZ), rot_cm))
    bodies = (arm, counter, rotor)
    for b in bodies:
        point = b.masscenter if isinstance(b, me.RigidBody) else b.point
        b.potential_energy = b.mass * G * point.pos_from(O).dot(N.z)
    lagrangian = me.Lagrangian(N, *bodies)
    thrust1 = F1 * (sp.cos(KAPPA) * C.z + sp.sin(KAPPA) * C.y)
    thrust2 = F2 * (sp.cos(KAPPA) * C.z - sp.sin(KAPPA) * C.y)
    friction = [(B, B_THETA * qd[1] * A.y), (A, -B_THETA * qd[1] * A.y - B_PSI * qd[0] * A.z)]
    if coupling:
        forces = [(p1, thrust1), (p2, thrust2)] + friction
    else:
        # The rotor assembly's I_phiphi (phi' + psi' sin(theta))^2 / 2 less its cross term (the
        # other psi' phi' terms of the Lagrangian carry h and go with assumption 1).
        cross = I_PP * sp.sin(q[1]) * qd[0] * qd[2]
        assert sp.expand(lagrangian.subs(H, 0)).coeff(qd[0] * qd[2]) == I_PP * sp.sin(q[1])
        lagrangian = lagrangian - cross
        roll = D * (F1 - F2) * sp.cos(KAPPA) * C.x
        forces = [(hub, thrust1 + thrust2), (C, roll), (B, -roll)] + friction
    lm = me.LagrangesMethod(lagrangian, q, forcelist=forces, frame=N)
    lm.form_lagranges_equations()
    acc = lm.mass_matrix.LUsolve(lm.forcing)
    back = {qd[0]: PSI_D, qd[1]: THETA_D, qd[2]: PHI_D}
    back2 = {q[0]: PSI, q[1]: THETA, q[2]: PHI}
    return tuple(sp.sympify(a).subs(back).subs(back2) for a in acc)


#: The reductions applied to the rigid-body model: I_cy = I_cz = I_c, small cant.
REDUCTION = {I_CY: I_C, I_CZ: I_C}
_CANT = {sp.cos(KAPPA): 1, sp.sin(KAPPA): KAPPA}


def symmetric_model() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The rigid-body model without roll-travel coupling, symmetric rotor assembly and small
    cant (assumptions 2-4), ``h`` as it is; in the thrusts ``F1, F2``."""
    return tuple(sp.sympify(a).subs(REDUCTION).subs(_CANT)
                 for a in rigid_body_model(coupling=False))


def pendulum_term() -> sp.Expr:
    """The roll pendulum kept (assumption 1): the moment of the rotor assembly's weight about
    the roll axis with the arm level, over ``I_phiphi``: ``-2 m_r g h sin(phi) / I_phiphi``."""
    q, N, _, B, C = _frames()
    height = (L1 * B.x - H * C.z).dot(N.z)
    moment = -sp.diff(2 * MR * G * height, q[2]).subs(q[1], 0)
    return sp.simplify(moment.subs(q[2], PHI) / I_PP)


def reduced_model() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """``(psi'', theta'', phi'')`` under :data:`ASSUMPTIONS`, in the thrusts ``F1, F2``."""
    psi_dd, theta_dd, phi_dd = (a.subs(H, 0) for a in symmetric_model())
    return psi_dd, theta_dd, phi_dd + pendulum_term()


def trig_zero(expr: sp.Expr) -> sp.Expr:
    """A canonical form of ``expr`` that is 0 exactly when ``expr`` is identically zero.

    The numerator of ``expr`` as a polynomial in ``sin, cos`` of ``theta, phi`` (angle sums
    expanded), reduced modulo ``sin^2 + cos^2 - 1`` of each angle.
    """
    num, _ = sp.fraction(sp.cancel(sp.together(sp.expand_trig(sp.sympify(expr)))))
    sc = {ang: sp.symbols(f"s_{ang} c_{ang}") for ang in (THETA, PHI)}
    num = sp.expand(num.subs({sp.sin(a): v[0] for a, v in sc.items()})
                    .subs({sp.cos(a): v[1] for a, v in sc.items()}))
    for s, c in sc.values():
        num = sp.rem(num, s**2 + c**2 - 1, s)
    return sp.expand(num)


def thrust_of_inputs() -> dict[sp.Symbol, sp.Expr]:
    """``F1, F2`` from ``u_s, u_d`` with the rig's total elevation inertia (assumption 8)."""
    sol = sp.solve([sp.Eq(U_S, L1 * (F1 + F2) / I_THETA), sp.Eq(U_D, D * (F1 - F2) / I_PP)],
                   [F1, F2], dict=True)
    return sol[0]


def quanser_full_field(nu: sp.Expr = NU, c_theta: sp.Expr = C_THETA, c_psi: sp.Expr = C_PSI,
                       omega2: sp.Expr = OMEGA2_ROLL) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """``(psi'', theta'', phi'')`` of the contract's ``quanser_full``, typed from its text."""
    s, c = sp.sin(PHI), sp.cos(PHI)
    st, ct = sp.sin(THETA), sp.cos(THETA)
    theta_dd = (U_S * c + EPS * U_D * s - OMEGA2 * ct - (nu / J_RATIO) * st * ct * PSI_D**2
                - c_theta * THETA_D)
    psi_dd = ((J_RATIO * ct * (-U_S * s + EPS * U_D * c) + 2 * nu * st * ct * THETA_D * PSI_D
               - c_psi * PSI_D) / (1 - nu * st**2))
    return psi_dd, theta_dd, U_D - omega2 * s


def reduction_residual() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Reduced rigid-body model minus ``quanser_full`` (parameters by :data:`PARAMETERS`),
    both in ``u_s, u_d``, in the canonical form of :func:`trig_zero` (zero: they are equal)."""
    reduced = [a.subs(thrust_of_inputs()) for a in reduced_model()]
    full = [sp.sympify(a).subs(PARAMETERS) for a in quanser_full_field()]
    return tuple(trig_zero(r - f) for r, f in zip(reduced, full))


#: The rig's quantities with nu = 0 (A_x = I_psi0 - I_phiphi: the travel inertia does not
#: change with elevation), no friction and no pendulum.
NO_NU_NO_FRICTION = {A_X: I_PSI0 - I_PP, B_THETA: 0, B_PSI: 0, H: 0}


def rig_residual() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Reduced rigid-body model at ``nu = 0`` without friction and pendulum minus ``quanser_rig``
    (:func:`derive.model.quanser_rig_plant`, parameters by :data:`PARAMETERS`), canonical form."""
    from derive.model import quanser_rig_plant

    rig = quanser_rig_plant()
    reduced = [a.subs(NO_NU_NO_FRICTION).subs(thrust_of_inputs()) for a in reduced_model()]
    target = [sp.sympify(rig.acc(q)).subs(PARAMETERS) for q in (PSI, THETA, PHI)]
    return tuple(trig_zero(r - f) for r, f in zip(reduced, target))


def full_rig_parameters(values: dict | None = None) -> dict[str, float]:
    """``epsilon, Omega2, J_ratio, nu, c_theta, c_psi, omega2`` of a physical set (default the
    lab).

    Args:
        values: Rig quantities by symbol or by name (``"l_1"``, ``"A_y"``, ...); missing ones
            are taken from :data:`LAB_FULL_RIG`.

    Raises:
        ValueError: Unknown names, or a set whose travel inertia does not stay positive
            (``nu >= 1``) or whose rig cannot hover (``Omega2 <= 0``).
    """
    by_name = {str(k): k for k in LAB_FULL_RIG}
    merged = dict(LAB_FULL_RIG)
    for k, v in (values or {}).items():
        key = by_name.get(str(k))
        if key is None:
            raise ValueError(f"unknown rig quantity {k!r}; known: {', '.join(sorted(by_name))}")
        merged[key] = v
    out = {str(k): float(e.subs(merged)) for k, e in PARAMETERS.items()}
    if out["Omega2"] <= 0:
        raise ValueError(f"Omega2 = {out['Omega2']:.4g} <= 0: gravity does not pull the rotor side down")
    if not out["nu"] < 1:
        raise ValueError(f"nu = {out['nu']:.4g} >= 1: the travel inertia vanishes at theta = 90 deg")
    return out


def mechanics_report() -> str:
    """Markdown: the model's bodies, the assumptions, the reduction, the parameters and the
    sizes of the dropped pendulum terms."""
    lab = full_rig_parameters()
    lines = [
        "## quanser_full from the rig's Lagrangian",
        "",
        "`derive/mechanics.py` builds the rig with `sympy.physics.mechanics`: frames for travel "
        "(`psi`), elevation (`theta`) and roll (`phi`) of the rotor assembly; the arm as a rigid "
        "body (mass `M` at `l_0`, central inertias `A_x, A_y, A_z`), the counterweight as a "
        "particle (`M_c` at `-l_c`), the rotor assembly as a rigid body (`2 m_r` at `l_1`, centre "
        "of mass `h` below the roll axis, inertias `I_phiphi, I_cy, I_cz`); gravity; the rotor "
        "thrusts `F_1, F_2` at `+-d` on the rotor bar, each canted outward by `kappa` (their "
        "difference is the roll coupling `epsilon`); viscous friction `b_theta, b_psi` in the "
        "elevation and travel bearings. `LagrangesMethod` gives its equations of motion. Under "
        "these assumptions they are exactly `quanser_full` (tests/test_mechanics.py: the "
        "difference, numerators as polynomials in the sines and cosines of `theta, phi` reduced "
        "modulo `sin^2 + cos^2 = 1`, is zero), and `quanser_rig` at `nu = 0` without friction "
        "and pendulum:",
        "",
    ]
    lines += [f"{k}. **{name}**: {text}." for k, (name, text) in enumerate(ASSUMPTIONS, 1)]
    lines += ["", "The kinetic energy is then `1/2 I_theta theta'^2 + 1/2 I_psi0 (1 - nu sin^2 theta) "
              "psi'^2 + 1/2 I_phiphi phi'^2`, with", "",
              "    I_theta = A_y + I_c + M l_0^2 + M_c l_c^2 + 2 m_r l_1^2",
              "    I_psi0  = A_z + I_c + M l_0^2 + M_c l_c^2 + 2 m_r l_1^2", ""]
    lines += [f"    {str(k):8s}= {sp.sstr(v).replace(str(I_PP), 'I_phiphi')}"
              for k, v in PARAMETERS_IN_INERTIAS.items()]
    lines += ["", "The lab table (`derive/physical.py`) with a slender-rod arm (`A_x = 0`, "
              f"`A_y = A_z = {LAB_FULL_RIG[A_Y]:.4g} kg m^2`, the table's `I_thetatheta` less the point "
              "masses), `I_c = 0` and no friction gives "
              + ", ".join(f"`{k} = {v:.4g}`" for k, v in lab.items())
              + " (`derive.mechanics.full_rig_parameters`)."]
    from derive.pendulum import dropped_report  # it builds on this module

    lines += [""] + dropped_report()
    return "\n".join(lines) + "\n"
