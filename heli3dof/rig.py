"""From a rig's masses, lengths and inertias to the model parameters (NumPy/stdlib only).

The definitions printed under Eq. 3 (``derive/physical.py``, ``generated/DERIVATION.md``)::

    Omega2  = g (M l0 - M_c l_c + 2 m_r l1) / I_thetatheta
    omega2  = 2 m_r g h / I_phiphi
    epsilon = l1 I_phiphi kappa / (I_thetatheta d)

and, for the lab-rig plants of ``python -m derive --plant quanser_rig`` and
``quanser_full``, the yaw gain ``J_ratio = I_thetatheta / I_psipsi``, the fall of the
travel inertia with elevation ``nu = (I_psipsi - A_x - I_phiphi) / I_psipsi``
(``I_psi(theta) = I_psipsi (1 - nu sin^2 theta)``: with the arm vertical only the
arm's own axial inertia ``A_x`` and the rotor assembly's ``I_phiphi`` are left about
the travel axis) and the viscous friction ``c_theta = b_theta / I_thetatheta``,
``c_psi = b_psi / I_psipsi`` (``derive/mechanics.py`` derives them from the rig's
Lagrangian). The physical set ``(l1, d, I_thetatheta,
I_phiphi, F_min, F_max, K_f, V_min, V_max)`` is what the emitted thrust and voltage functions take
(``generated.LAB_PHYSICAL`` for the lab helicopter).

The defaults are the lab table of ``derive/physical.py``; :func:`rig_parameters`
with no arguments gives ``generated.LAB_HELICOPTER`` and ``generated.LAB_PHYSICAL``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

#: The lab table of derive/physical.py (MIT OCW 16.30 Lab 1 rig, see there for sources).
LAB_MR = 0.575  # kg, one rotor assembly (half of 1.15 kg)
LAB_TABLE = {"l1": 0.66, "d": 0.177, "h": 0.004, "m_r": LAB_MR, "I_thetatheta": 0.93,
             "I_phiphi": 0.036, "M": 0.92, "l0": 0.0, "M_c": 1.5,
             "l_c": (2 * LAB_MR * 0.66 - 0.04998) / 1.5, "g": 9.81, "kappa": 0.05,
             "F_min": 0.0, "F_max": 0.1188 * 24.0, "K_f": 0.1188, "V_min": -24.0, "V_max": 24.0}

#: ``physical`` of the emitted thrust and voltage functions, in order.
PHYSICAL_NAMES = ("l1", "d", "I_thetatheta", "I_phiphi", "F_min", "F_max", "K_f", "V_min",
                  "V_max")
#: Entries a physical set may omit (the motor and its amplifier), with the lab's values.
MOTOR_DEFAULTS = {"K_f": LAB_TABLE["K_f"], "V_min": LAB_TABLE["V_min"], "V_max": LAB_TABLE["V_max"]}


@dataclass(frozen=True)
class RigParameters:
    """Model parameters and physical set of a rig.

    Attributes:
        epsilon: Coupling of the roll input into yaw and pitch (1).
        Omega2: Gravity term of Eq. 1, rad/s^2.
        omega2: Roll pendulum stiffness, rad/s^2 (the ``roll_stiffness`` plant).
        J_ratio: Yaw gain ``I_thetatheta / I_psipsi`` (1; the ``quanser_rig`` plant).
        nu: Fall of the travel inertia with elevation (1; ``quanser_full``).
        c_theta: Elevation friction, 1/s (``quanser_full``).
        c_psi: Travel friction, 1/s (``quanser_full``).
        physical: ``(l1, d, I_thetatheta, I_phiphi, F_min, F_max, K_f, V_min, V_max)``
            in m, m, kg m^2, kg m^2, N, N, N/V, V, V: the argument of the emitted thrust
            and voltage functions.
    """

    epsilon: float
    Omega2: float
    omega2: float
    J_ratio: float
    physical: tuple
    nu: float = 0.0
    c_theta: float = 0.0
    c_psi: float = 0.0

    def model(self) -> dict[str, float]:
        """``{"epsilon", "Omega2", "omega2", "J_ratio", "nu", "c_theta", "c_psi"}`` by name."""
        return {"epsilon": self.epsilon, "Omega2": self.Omega2, "omega2": self.omega2,
                "J_ratio": self.J_ratio, "nu": self.nu, "c_theta": self.c_theta,
                "c_psi": self.c_psi}


def rig_parameters(l1: float = LAB_TABLE["l1"], d: float = LAB_TABLE["d"],
                   h: float = LAB_TABLE["h"], m_r: float = LAB_TABLE["m_r"],
                   I_thetatheta: float = LAB_TABLE["I_thetatheta"],
                   I_phiphi: float = LAB_TABLE["I_phiphi"], M: float = LAB_TABLE["M"],
                   l0: float = LAB_TABLE["l0"], M_c: float = LAB_TABLE["M_c"],
                   l_c: float = LAB_TABLE["l_c"], g: float = LAB_TABLE["g"],
                   kappa: float = LAB_TABLE["kappa"], F_min: float = LAB_TABLE["F_min"],
                   F_max: float = LAB_TABLE["F_max"], K_f: float = LAB_TABLE["K_f"],
                   V_min: float = LAB_TABLE["V_min"], V_max: float = LAB_TABLE["V_max"],
                   I_psipsi: float | None = None, A_x: float = 0.0, b_theta: float = 0.0,
                   b_psi: float = 0.0) -> RigParameters:
    """The model parameters of a rig from its geometry, masses and inertias.

    Args:
        l1: Pitch axis to rotor, along the arm, m.
        d: Roll axis to rotor, m.
        h: Roll axis to the rotor bar's centre of mass (below the axis), m.
        m_r: Mass of one rotor assembly, kg.
        I_thetatheta: Pitch inertia, kg m^2.
        I_phiphi: Roll inertia, kg m^2.
        M: Mass of the rest of the rig (beam), kg, at ``l0`` from the pitch axis.
        l0: Pitch axis to the centre of mass of ``M``, m (rotor side positive).
        M_c: Counterweight mass, kg.
        l_c: Pitch axis to the counterweight, m (opposite side).
        g: Gravitational acceleration, m/s^2.
        kappa: Thrust misalignment, rad.
        F_min: Lowest thrust one rotor delivers, N.
        F_max: Highest thrust one rotor delivers, N.
        K_f: Motor constant, N/V (``F = K_f V``).
        V_min: Lowest motor voltage, V (negative: the rotor pushes both ways).
        V_max: Highest motor voltage, V.
        I_psipsi: Yaw inertia, kg m^2; None takes ``I_thetatheta`` (J_ratio = 1, the
            paper's unit yaw gain: the lab table gives no yaw inertia).
        A_x: The arm's inertia about its own long axis, kg m^2 (0: a slender arm).
        b_theta: Viscous friction of the elevation bearing, N m s/rad.
        b_psi: Viscous friction of the travel bearing, N m s/rad.

    Returns:
        The :class:`RigParameters`; with the defaults, ``generated.LAB_HELICOPTER``
        and ``generated.LAB_PHYSICAL``.

    Raises:
        ValueError: A non-finite value, a nonpositive length ``l1``, ``d``, inertia or
            ``g`` or ``K_f``, a negative ``A_x`` or friction, ``F_min >= F_max``,
            ``V_min >= V_max``, ``Omega2 <= 0``
            (the counterweight outweighs the rotors: the rig cannot hover), or
            ``A_x + I_phiphi > I_psipsi`` (``nu < 0``: no rigid rig has it).
    """
    values = dict(l1=l1, d=d, h=h, m_r=m_r, I_thetatheta=I_thetatheta, I_phiphi=I_phiphi, M=M,
                  l0=l0, M_c=M_c, l_c=l_c, g=g, kappa=kappa, F_min=F_min, F_max=F_max,
                  K_f=K_f, V_min=V_min, V_max=V_max,
                  A_x=A_x, b_theta=b_theta, b_psi=b_psi)
    if I_psipsi is not None:
        values["I_psipsi"] = I_psipsi
    for name, v in values.items():
        if not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"rig parameter {name} must be a finite number, got {v!r}")
    for name in ("l1", "d", "I_thetatheta", "I_phiphi", "g", "I_psipsi", "K_f"):
        if name in values and not values[name] > 0.0:
            raise ValueError(f"rig parameter {name} must be > 0, got {values[name]!r}")
    for name in ("A_x", "b_theta", "b_psi"):
        if values[name] < 0.0:
            raise ValueError(f"rig parameter {name} must be >= 0, got {values[name]!r}")
    if not F_min < F_max:
        raise ValueError(f"rig thrust limits: need F_min < F_max, got {F_min!r}, {F_max!r}")
    if not V_min < V_max:
        raise ValueError(f"rig voltage limits: need V_min < V_max, got {V_min!r}, {V_max!r}")
    Omega2 = g * (M * l0 - M_c * l_c + 2.0 * m_r * l1) / I_thetatheta
    if not Omega2 > 0.0:
        raise ValueError(f"Omega2 = {Omega2:.4g} <= 0: gravity does not pull the rotor side down")
    omega2 = 2.0 * m_r * g * h / I_phiphi
    epsilon = l1 * I_phiphi * kappa / (I_thetatheta * d)
    i_psi = I_thetatheta if I_psipsi is None else I_psipsi
    J_ratio = I_thetatheta / i_psi
    nu = (i_psi - A_x - I_phiphi) / i_psi
    if nu < 0.0:
        raise ValueError(f"A_x + I_phiphi = {A_x + I_phiphi:.4g} kg m^2 exceeds the travel "
                         f"inertia {i_psi:.4g} kg m^2 (nu = {nu:.4g} < 0)")
    physical = tuple(float(v) for v in (l1, d, I_thetatheta, I_phiphi, F_min, F_max, K_f,
                                        V_min, V_max))
    return RigParameters(float(epsilon), float(Omega2), float(omega2), float(J_ratio), physical,
                         float(nu), b_theta / I_thetatheta, b_psi / i_psi)
