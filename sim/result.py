"""The sampled result of a closed-loop run."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from generated import flat_outputs

from .params import PlantParams
from .scenarios import Scenario


class SimulationError(RuntimeError):
    """The closed loop left the domain where the generated functions are finite."""


@dataclass
class SimResult:
    """Sampled closed-loop trajectory; angles in rad, time in s."""

    t: np.ndarray  # (N,)
    x: np.ndarray  # (N, 6) psi, psi', theta, theta', phi, phi'
    u: np.ndarray  # (N, 2) u_s, u_d
    ref: np.ndarray  # (N, 10) flat-output command
    cmd: np.ndarray  # (N, 6) original-output command
    p: np.ndarray  # (9,)
    scenario: Scenario
    plant: PlantParams
    law: str
    integrator: str
    status: np.ndarray = field(repr=False)  # (N,) controller status bits (0 for the baseline)
    wall_time: float = 0.0

    @property
    def flat_error(self) -> np.ndarray:
        """(psib - psib_c, thb - thb_c), shape (N, 2)."""
        y = flat_outputs(self.x, self.p)
        return np.stack([y[:, 0] - self.ref[:, 0], y[:, 2] - self.ref[:, 5]], axis=1)

    @property
    def output_error(self) -> np.ndarray:
        """(psi - psi_c, theta - theta_c) on the original outputs, shape (N, 2)."""
        return np.stack([self.x[:, 0] - self.cmd[:, 0], self.x[:, 2] - self.cmd[:, 3]], axis=1)
