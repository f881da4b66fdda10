"""The sampled result of a closed-loop run."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from heli3dof.generated import UBAR_MIN, flat_outputs

from heli3dof.models import PlantParams
from sim.model.scenarios import Scenario


class SimulationError(RuntimeError):
    """The closed loop left the domain where the generated functions are finite."""


@dataclass
class SimResult:
    """Sampled closed-loop trajectory; angles in rad, time in s.

    ``u`` is the input as applied to the plant (after the zero-order hold, the
    delay and the thrust limits). ``summary`` holds the run's figures of merit
    (:meth:`sim.run.metrics.Metrics.summary`, one value each); ``lost_at`` is the
    first time ``|phi| >= 90 deg`` or ``|theta| >= 90 deg`` or the state became
    non-finite, else None (``summary["lost_why"]`` says which).
    """

    t: np.ndarray  # (N,)
    x: np.ndarray  # (N, 6) psi, psi', theta, theta', phi, phi'
    u: np.ndarray  # (N, 2) u_s, u_d as applied
    ref: np.ndarray  # (N, 10) flat-output command
    cmd: np.ndarray  # (N, 6) original-output command
    p: np.ndarray  # (9,) controller parameters (an emitted law's own p with --law-dir)
    scenario: Scenario
    plant: PlantParams  # the controller's parameter set
    law: str
    integrator: str
    status: np.ndarray = field(repr=False)  # (N,) controller status bits
    wall_time: float = 0.0
    p_plant: np.ndarray | None = None  # (9,) the plant's parameters (default p)
    summary: dict = field(default_factory=dict, repr=False)
    xc: np.ndarray | None = field(default=None, repr=False)  # (N, n) controller state, if any
    flat: Callable = field(default=flat_outputs, repr=False)  # flat outputs of the law's plant
    law_dir: str | None = None  # the folder of an emitted law (--law-dir), else None
    ubar_min: float = UBAR_MIN  # the law's UBAR_MIN (the dynamic extension's singular rule)
    u_written: np.ndarray | None = field(default=None, repr=False)  # (N, 2) before the lag

    @property
    def law_label(self) -> str:
        """The law's name, and its folder when it was emitted into one."""
        return self.law if self.law_dir is None else f"{self.law} law of {self.law_dir}"

    @property
    def lost_at(self) -> float | None:
        t = self.summary.get("t_lost", np.nan)
        return None if np.isnan(t) else float(t)

    @property
    def flat_error(self) -> np.ndarray:
        """(psib - psib_c, thb - thb_c) with the controller's epsilon, shape (N, 2)."""
        y = self.flat(self.x, self.p)
        return np.stack([y[:, 0] - self.ref[:, 0], y[:, 2] - self.ref[:, 5]], axis=1)

    @property
    def output_error(self) -> np.ndarray:
        """(psi - psi_c, theta - theta_c) on the original outputs, shape (N, 2)."""
        return np.stack([self.x[:, 0] - self.cmd[:, 0], self.x[:, 2] - self.cmd[:, 3]], axis=1)
