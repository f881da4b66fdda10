"""Physical parameter sets of the plant (Eqs. 1-3): epsilon and Omega^2.

The parameter vector of the generated functions is
``p = (epsilon, Omega2, eps1, k1, k2, k3, k4, k5, k6)``; this module holds the
first two entries, :mod:`sim.model.gains` the other seven.
"""
from __future__ import annotations

from dataclasses import dataclass

from heli3dof.generated import LAB_HELICOPTER


@dataclass(frozen=True)
class PlantParams:
    """Physical parameters of the 3DOF helicopter model.

    Attributes:
        name: Short name used on the command line and in figure titles.
        epsilon: Coupling of the roll input into yaw/pitch (Eqs. 1-2), the
            nonminimum-phase parameter; epsilon > 0 gives the saddle zero
            dynamics of Eq. 10.
        Omega2: Omega^2 in rad/s^2, the gravity-like term of Eq. 1.
        description: One line for legends and docs.
    """

    name: str
    epsilon: float
    Omega2: float
    description: str = ""

    def __post_init__(self) -> None:
        if not (self.Omega2 > 0.0):
            raise ValueError(f"Omega2 must be > 0 (got {self.Omega2!r})")
        if self.epsilon != self.epsilon or abs(self.epsilon) == float("inf"):
            raise ValueError(f"epsilon must be finite (got {self.epsilon!r})")


# Lab-helicopter defaults of the derivation step (derive/physical.py, emitted
# into the generated package and documented in generated/DERIVATION.md).
LAB_HELICOPTER_DEFAULTS = PlantParams(
    name="lab",
    epsilon=LAB_HELICOPTER["epsilon"],
    Omega2=LAB_HELICOPTER["Omega2"],
    description=f"lab 3DOF helicopter (epsilon = {LAB_HELICOPTER['epsilon']:.4g}, "
                f"Omega^2 = {LAB_HELICOPTER['Omega2']:.4g} rad/s^2)",
)

# Planar VTOL aircraft: Omega^2 = g, epsilon of the order of the literature's 0.05.
PLANAR_VTOL = PlantParams(
    name="vtol",
    epsilon=0.05,
    Omega2=9.81,
    description="planar VTOL numbers (epsilon = 0.05, Omega^2 = g = 9.81)",
)

PARAM_SETS: dict[str, PlantParams] = {
    LAB_HELICOPTER_DEFAULTS.name: LAB_HELICOPTER_DEFAULTS,
    PLANAR_VTOL.name: PLANAR_VTOL,
}


def get_params(name: str) -> PlantParams:
    """Returns the named parameter set.

    Args:
        name: One of ``PARAM_SETS`` ("lab", "vtol").

    Raises:
        ValueError: If the name is unknown; the message lists the valid names.
    """
    try:
        return PARAM_SETS[name]
    except KeyError:
        raise ValueError(
            f"unknown parameter set {name!r}; choose one of {sorted(PARAM_SETS)}"
        ) from None
