"""The paper's scenarios and the command generator that turns them into ``ref``.

``step``: raw steps ``thb_c = 40 deg``, ``psib_c = 90 deg`` (Figs. 2-3).
``smooth-step``: the same steps through the degree-9 smooth step prefilter.
``sine``: ``thb_c = 20 (1 + sin(pi t / 40)) deg``, ``psib_c = 90 sin(pi t / 20) deg``
(Figs. 4-6).
``excitation``: a flight for identification (docs/identification.md): three sines on
each flat output, periods 30, 11, 4.3 s on travel and 23, 8.7, 3.1 s on elevation about a
raised arm (0.3 rad), so that the elevation sweeps its gravity and centrifugal terms, the
travel its rate terms and the roll both directions, faded in over 10 s from rest; 90 s.

By default the signals are flat-output commands, as in the paper. With
``original=True`` they are commands on the original outputs (psi, theta) and
Remark 3 (:mod:`sim.model.remark3`) converts them into flat-output commands.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from sim.model.commands import (Signal, Sine, SineSum, SmoothStep, Step, stack_command,
                                stack_reference)
from heli3dof.models import PlantParams
from sim.model.remark3 import flat_commands

DEG = math.pi / 180.0


@dataclass(frozen=True)
class Scenario:
    """Commands for yaw and pitch over ``[0, t_final]``.

    Attributes:
        name: Scenario name (see ``SCENARIOS``).
        psi: Yaw command signal (rad).
        theta: Pitch command signal (rad).
        t_final: Simulated duration in s.
        original: The signals command (psi, theta) rather than (psib, thb).
        iterations: Remark 3 fixed-point iterations when ``original``.
    """

    name: str
    psi: Signal
    theta: Signal
    t_final: float
    original: bool = False
    iterations: int = 1

    def _flat(self, t: np.ndarray, plant: PlantParams) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if not self.original:
            psib, thb = self.psi.derivatives(t, 4), self.theta.derivatives(t, 4)
            phi = np.arctan2(-psib[2], thb[2] + plant.Omega2)
            return psib, thb, phi
        order = 6 + 2 * self.iterations
        return flat_commands(
            self.psi.derivatives(t, order), self.theta.derivatives(t, order),
            plant.epsilon, plant.Omega2, self.iterations,
        )

    def reference(self, t: np.ndarray | float, plant: PlantParams) -> np.ndarray:
        """Flat-output command ``ref`` (N, 10): psib_c, thb_c and derivatives 1..4."""
        psib, thb, _ = self._flat(t, plant)
        return stack_reference(psib, thb)

    def command(self, t: np.ndarray | float) -> np.ndarray:
        """Original-output command ``cmd`` (N, 6) for the baseline of Eq. 5.

        Without Remark 3 the baseline is given the flat signals themselves as
        (psi_c, theta_c): the same trajectories, applied to the original outputs.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return stack_command(self.psi.derivatives(t, 2), self.theta.derivatives(t, 2))

    def roll_ss(self, t: np.ndarray | float, plant: PlantParams) -> np.ndarray:
        """Steady-state roll angle ``phi_ss`` of Remark 3 along the command (rad)."""
        return self._flat(t, plant)[2]


SCENARIOS: dict[str, Scenario] = {
    "step": Scenario("step", Step(90 * DEG), Step(40 * DEG), t_final=20.0),
    "smooth-step": Scenario(
        "smooth-step", SmoothStep(90 * DEG, duration=8.0), SmoothStep(40 * DEG, duration=5.0),
        t_final=20.0,
    ),
    "sine": Scenario(
        "sine", Sine(0.0, 90 * DEG, math.pi / 20), Sine(20 * DEG, 20 * DEG, math.pi / 40),
        t_final=80.0,
    ),
    "excitation": Scenario(
        "excitation",
        SineSum(0.0, ((1.2, 2 * math.pi / 30), (0.3, 2 * math.pi / 11), (0.05, 2 * math.pi / 4.3))),
        SineSum(0.3, ((0.25, 2 * math.pi / 23), (0.08, 2 * math.pi / 8.7),
                      (0.02, 2 * math.pi / 3.1))),
        t_final=90.0,
    ),
}


def get_scenario(
    name: str, original: bool = False, t_final: float | None = None, iterations: int = 1
) -> Scenario:
    """Returns a named scenario, optionally as original-output commands (Remark 3).

    Args:
        name: One of ``SCENARIOS`` ("step", "smooth-step", "sine", "excitation").
        original: Treat the signals as (psi_c, theta_c) and convert them with Remark 3.
        t_final: Override of the duration in s.
        iterations: Remark 3 fixed-point iterations (0 = the paper's approximation).

    Raises:
        ValueError: Unknown name (the message lists the valid ones) or a
            nonpositive ``t_final`` or negative ``iterations``.
    """
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}; choose one of {sorted(SCENARIOS)}")
    scenario = SCENARIOS[name]
    if t_final is not None:
        if not (t_final > 0.0 and math.isfinite(t_final)):
            raise ValueError(f"t_final must be a positive duration in s, got {t_final!r}")
        scenario = dataclasses.replace(scenario, t_final=float(t_final))
    if not (isinstance(iterations, int) and iterations >= 0):
        raise ValueError(f"iterations must be a nonnegative integer, got {iterations!r}")
    if original:
        scenario = dataclasses.replace(scenario, original=True, iterations=iterations)
    return scenario
