"""The plant as data (Eqs. 1-3): states, inputs, vector field, parameters.

Every later step of the derivation receives a :class:`Plant` and computes its
results from the vector field alone, so a changed plant re-derives without
editing the derivation. Two plants are provided: the paper's model
(:func:`paper_plant`, the default) and the variant with the roll stiffness
``omega^2`` that the paper defines under Eq. 3 but drops
(:func:`roll_stiffness_plant`), a lab rig of the Quanser type whose gravity
moment and yaw gain depend on the pitch angle (:func:`quanser_rig_plant`), and
that rig with the pitch-dependent travel inertia, viscous friction and roll pendulum of
published models (:func:`quanser_full_plant`).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derive.symbols import (C_PSI, C_THETA, EPS, J_RATIO, NU, OMEGA2, OMEGA2_ROLL, PHI, PHI_D, PSI, PSI_D,
                            THETA, THETA_D, U_D, U_S)


@dataclass(frozen=True)
class Plant:
    """A second-order mechanical plant ``q'' = qdd(q, q', u)``.

    Attributes:
        name: Short identifier used in the report.
        q: Generalized coordinates ``(psi, theta, phi)``: yaw, pitch, roll.
        qd: Their rates, same order.
        u: Inputs ``(u_s, u_d)``: collective and differential thrust.
        qdd: Accelerations, same order as ``q`` (Eqs. 1-3 for the paper).
        params: Physical parameters appearing in ``qdd``.
        light: Simplify without ``trigsimp`` (rational simplification only) in every
            step: for a plant whose expressions are too large for it.
    """

    name: str
    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    u: tuple[sp.Symbol, ...]
    qdd: tuple[sp.Expr, ...]
    params: tuple[sp.Symbol, ...]
    light: bool = False

    @property
    def x(self) -> tuple[sp.Symbol, ...]:
        """State in the contract order ``(psi, psi', theta, theta', phi, phi')``."""
        return tuple(v for pair in zip(self.q, self.qd) for v in pair)

    @property
    def f(self) -> dict[sp.Symbol, sp.Expr]:
        """The vector field ``x' = f(x, u)`` as a map state -> derivative."""
        field = dict(zip(self.q, self.qd))
        field.update(zip(self.qd, self.qdd))
        return field

    def acc(self, coordinate: sp.Symbol) -> sp.Expr:
        """Acceleration of one generalized coordinate."""
        return self.qdd[self.q.index(coordinate)]

    def subs(self, values: dict[sp.Symbol, float | sp.Expr]) -> "Plant":
        """The same plant with some parameters given values."""
        return Plant(self.name, self.q, self.qd, self.u,
                     tuple(sp.sympify(a).subs(values) for a in self.qdd),
                     tuple(p for p in self.params if p not in values), self.light)

    @property
    def outputs(self) -> tuple[sp.Symbol, sp.Symbol]:
        """Tracked outputs ``(psi, theta)`` (control objectives 1 and 2)."""
        return (self.q[0], self.q[1])

    @property
    def roll(self) -> sp.Symbol:
        """The internal coordinate ``phi``."""
        return self.q[2]


def paper_plant() -> Plant:
    """Eqs. 1-3: the 3DOF helicopter with the planar-VTOL structure."""
    return Plant(
        name="paper",
        q=(PSI, THETA, PHI), qd=(PSI_D, THETA_D, PHI_D), u=(U_S, U_D),
        qdd=(-U_S * sp.sin(PHI) + EPS * U_D * sp.cos(PHI),            # Eq. 2
             U_S * sp.cos(PHI) + EPS * U_D * sp.sin(PHI) - OMEGA2,    # Eq. 1
             U_D),                                                    # Eq. 3
        params=(EPS, OMEGA2),
    )


def roll_stiffness_plant() -> Plant:
    """Eqs. 1-2 with Eq. 3 replaced by ``phi'' = u_d - omega^2 sin(phi)``.

    The paper defines ``omega^2 = 2 m_r g h / I_phiphi`` under Eq. 3 (the
    pendulum stiffness of a rotor bar whose centre of mass hangs ``h`` below
    the roll axis) and then drops it.
    """
    base = paper_plant()
    return Plant(name="roll_stiffness", q=base.q, qd=base.qd, u=base.u,
                 qdd=base.qdd[:2] + (U_D - OMEGA2_ROLL * sp.sin(PHI),),
                 params=base.params + (OMEGA2_ROLL,))


def quanser_rig_plant() -> Plant:
    """A lab 3DOF helicopter rig: Eqs. 1-3 with pitch-dependent gravity and yaw gain.

    The gravity moment of the arm falls with ``cos(theta)``; the horizontal thrust
    component that turns the yaw axis acts on the arm's projection, ``cos(theta)``,
    and on the yaw inertia, ``J_ratio = I_thetatheta / I_psipsi`` (the inputs are
    scaled by the pitch inertia, as under Eq. 3)::

        theta'' = u_s cos(phi) + epsilon u_d sin(phi) - Omega2 cos(theta)
        psi''   = J_ratio cos(theta) (-u_s sin(phi) + epsilon u_d cos(phi))
        phi''   = u_d
    """
    yaw_gain = J_RATIO * sp.cos(THETA)
    return Plant(
        name="quanser_rig",
        q=(PSI, THETA, PHI), qd=(PSI_D, THETA_D, PHI_D), u=(U_S, U_D),
        qdd=(yaw_gain * (-U_S * sp.sin(PHI) + EPS * U_D * sp.cos(PHI)),
             U_S * sp.cos(PHI) + EPS * U_D * sp.sin(PHI) - OMEGA2 * sp.cos(THETA),
             U_D),
        params=(EPS, OMEGA2, J_RATIO),
    )


def quanser_full_plant() -> Plant:
    """:func:`quanser_rig_plant` with a pitch-dependent travel inertia, viscous friction
    and the roll pendulum.

    The travel (yaw) inertia falls as the arm rises, ``I_psi(theta) = I_psi0 (1 - nu
    sin^2 theta)``: the centrifugal term of the travel rate acts on the elevation axis
    and the Coriolis term on the travel axis; ``c_theta, c_psi`` are viscous friction
    rates (1/s); the rotor assembly's centre of mass hangs ``h`` below the roll axis,
    ``omega2 = 2 m_r g h / I_phiphi`` (:mod:`derive.mechanics` derives all of it)::

        theta'' = u_s cos(phi) + epsilon u_d sin(phi) - Omega2 cos(theta)
                  - (nu / J_ratio) sin(theta) cos(theta) psi'^2 - c_theta theta'
        psi''   = [J_ratio cos(theta) (-u_s sin(phi) + epsilon u_d cos(phi))
                   + 2 nu sin(theta) cos(theta) theta' psi' - c_psi psi'] / (1 - nu sin^2 theta)
        phi''   = u_d - omega2 sin(phi)
    """
    s_th, c_th = sp.sin(THETA), sp.cos(THETA)
    inertia = 1 - NU * s_th**2
    return Plant(
        name="quanser_full",
        q=(PSI, THETA, PHI), qd=(PSI_D, THETA_D, PHI_D), u=(U_S, U_D),
        qdd=((J_RATIO * c_th * (-U_S * sp.sin(PHI) + EPS * U_D * sp.cos(PHI))
              + 2 * NU * s_th * c_th * THETA_D * PSI_D - C_PSI * PSI_D) / inertia,
             U_S * sp.cos(PHI) + EPS * U_D * sp.sin(PHI) - OMEGA2 * c_th
             - NU / J_RATIO * s_th * c_th * PSI_D**2 - C_THETA * THETA_D,
             U_D - OMEGA2_ROLL * sp.sin(PHI)),
        params=(EPS, OMEGA2, J_RATIO, NU, C_THETA, C_PSI, OMEGA2_ROLL),
        light=True,
    )
