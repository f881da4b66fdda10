"""The parameter model as objects: a plant's physical set and the controller's tuning.

One model for Python users and the simulator: :class:`PlantParams` holds the plant's
entries of ``p`` (``epsilon, Omega2``), :class:`Gains` the tuning (``eps1, k1..k6``),
and both check through :mod:`heli3dof.parameters` (one range rule, one pole rule), so a
value that would give the generated controller's E_PARAM never gets this far.
"""
from __future__ import annotations

import math
from dataclasses import asdict, astuple, dataclass
from typing import Sequence

import numpy as np

from heli3dof._home import own_package
from heli3dof.parameters import (DEFAULT_FAST_POLES, DEFAULT_SLOW_POLES, check_ranges,
                                 gains_from_poles)

_generated = own_package("generated")


@dataclass(frozen=True)
class PlantParams:
    """Physical parameters of the 3DOF helicopter model (Eqs. 1-3).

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
        if not (self.Omega2 > 0.0 and math.isfinite(self.Omega2)):
            raise ValueError(f"Omega2 must be > 0 and finite (got {self.Omega2!r})")
        if not math.isfinite(self.epsilon):
            raise ValueError(f"epsilon must be finite (got {self.epsilon!r})")

    def named(self) -> dict[str, float]:
        """``{"epsilon": ..., "Omega2": ...}``, for :func:`heli3dof.parameter_vector`."""
        return {"epsilon": self.epsilon, "Omega2": self.Omega2}


@dataclass(frozen=True)
class Gains:
    """Controller gains of Eqs. 57-59 (entries 3..9 of the parameter vector ``p``)."""

    eps1: float
    k1: float
    k2: float
    k3: float
    k4: float
    k5: float
    k6: float

    def __post_init__(self) -> None:
        """Raises ValueError outside the generated law's parameter range (its E_PARAM)."""
        check_ranges(asdict(self))

    def named(self) -> dict[str, float]:
        """``{"eps1": ..., "k1": ..., ...}``, for :func:`heli3dof.parameter_vector`."""
        return asdict(self)

    def vector(self, epsilon: float | PlantParams, Omega2: float | None = None) -> np.ndarray:
        """Returns ``p = (epsilon, Omega2, eps1, k1, ..., k6)`` for the generated functions.

        Args:
            epsilon: epsilon, or a :class:`PlantParams` (then ``Omega2`` is omitted).
            Omega2: Omega^2 in rad/s^2.
        """
        if isinstance(epsilon, PlantParams):
            epsilon, Omega2 = epsilon.epsilon, epsilon.Omega2
        if Omega2 is None:
            raise TypeError("Omega2 is required when epsilon is a number")
        return np.array([epsilon, Omega2, *astuple(self)], dtype=float)

    def poles(self) -> tuple[np.ndarray, np.ndarray]:
        """Returns the (fast, slow) closed-loop poles these gains place, rad/s."""
        fast = np.roots([1.0, self.k2 / self.eps1, self.k1 / self.eps1**2])
        return fast, np.roots([1.0, self.k6, self.k5, self.k4, self.k3])


def design_gains(fast_poles: Sequence[complex] = DEFAULT_FAST_POLES,
                 slow_poles: Sequence[complex] = DEFAULT_SLOW_POLES,
                 eps1: float | None = None) -> Gains:
    """:func:`heli3dof.gains_from_poles` as :class:`Gains` (its arguments, formulas and errors)."""
    return Gains(**gains_from_poles(fast_poles, slow_poles, eps1))


DEFAULT_GAINS: Gains = design_gains()
"""``eps1 = 0.2, k1 = 1, k2 = 2, k3 = 1, k4 = 4, k5 = 6, k6 = 4``."""

_LAB = _generated.LAB_HELICOPTER
#: The lab set of the derivation (derive/physical.py; generated/DERIVATION.md).
LAB_HELICOPTER_DEFAULTS = PlantParams(
    name="lab", epsilon=_LAB["epsilon"], Omega2=_LAB["Omega2"],
    description=f"lab 3DOF helicopter (epsilon = {_LAB['epsilon']:.4g}, "
                f"Omega^2 = {_LAB['Omega2']:.4g} rad/s^2)")
#: Planar VTOL aircraft: Omega^2 = g, epsilon of the order of the literature's 0.05.
PLANAR_VTOL = PlantParams(name="vtol", epsilon=0.05, Omega2=9.81,
                          description="planar VTOL numbers (epsilon = 0.05, Omega^2 = g = 9.81)")
PARAM_SETS: dict[str, PlantParams] = {s.name: s for s in (LAB_HELICOPTER_DEFAULTS, PLANAR_VTOL)}


def get_params(name: str) -> PlantParams:
    """Returns the named parameter set (one of :data:`PARAM_SETS`: "lab", "vtol").

    Raises:
        ValueError: If the name is unknown; the message lists the valid names.
    """
    try:
        return PARAM_SETS[name]
    except KeyError:
        raise ValueError(
            f"unknown parameter set {name!r}; choose one of {sorted(PARAM_SETS)}") from None
