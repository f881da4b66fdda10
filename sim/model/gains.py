"""Gain design: desired closed-loop poles -> ``eps1, k1 ... k6``.

Fast (pitch) loop, Eqs. 21-22 in real time: ``s^2 + (k2/eps1) s + k1/eps1^2``.
Slow (yaw-roll) loop, Eq. 31: ``s^4 + k6 s^3 + k5 s^2 + k4 s + k3``.
"""
from __future__ import annotations

from dataclasses import astuple, dataclass
from typing import Sequence

import numpy as np

from heli3dof.generated import EPS1_MAX, EPS1_MIN, GAIN_MAX
from heli3dof.parameters import DEFAULT_FAST_POLES, DEFAULT_SLOW_POLES, gains_from_poles

from sim.model.params import PlantParams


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
        if not EPS1_MIN <= self.eps1 <= EPS1_MAX:
            raise ValueError(f"eps1 = {self.eps1!r} s is outside [{EPS1_MIN:g}, {EPS1_MAX:g}], "
                             "the range the generated controller accepts")
        bad = [f"k{i} = {k!r}" for i, k in enumerate(astuple(self)[1:], start=1)
               if not 0.0 < k <= GAIN_MAX]
        if bad:
            raise ValueError(f"{', '.join(bad)}: gains must be in (0, {GAIN_MAX:g}] "
                             "(positive for Hurwitz polynomials; the generated controller's range)")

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


def design_gains(
    fast_poles: Sequence[complex] = DEFAULT_FAST_POLES,
    slow_poles: Sequence[complex] = DEFAULT_SLOW_POLES,
    eps1: float | None = None,
) -> Gains:
    """Places the poles of the fast (pitch) and slow (yaw-roll) closed loops.

    :func:`heli3dof.parameters.gains_from_poles` as :class:`Gains` (arguments,
    formulas and errors are its own; :class:`Gains` also refuses gains outside the
    generated controller's range, eps1 in [EPS1_MIN, EPS1_MAX], k in (0, GAIN_MAX]).
    """
    return Gains(**gains_from_poles(fast_poles, slow_poles, eps1))


DEFAULT_GAINS: Gains = design_gains()
"""``eps1 = 0.2, k1 = 1, k2 = 2, k3 = 1, k4 = 4, k5 = 6, k6 = 4``."""
