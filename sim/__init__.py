"""Closed-loop simulation and figures of the heli3dof two-timescale law.

Driven only by the generated NumPy functions (``from generated import ...``).
Needs the ``[sim]`` extra (scipy, matplotlib).
"""
from heli3dof.extras import require_extra

require_extra("sim", "scipy", "matplotlib")

from heli3dof.models import (DEFAULT_GAINS, LAB_HELICOPTER_DEFAULTS, PLANAR_VTOL, Gains,
                             PlantParams, design_gains, get_params)
from sim.run.integrate import simulate
from sim.run.result import SimResult, SimulationError
from sim.model.scenarios import SCENARIOS, Scenario, get_scenario

__all__ = [
    "DEFAULT_GAINS", "Gains", "design_gains", "SimResult", "SimulationError", "simulate",
    "LAB_HELICOPTER_DEFAULTS", "PLANAR_VTOL", "PlantParams", "get_params",
    "SCENARIOS", "Scenario", "get_scenario",
]
