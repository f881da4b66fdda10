"""Closed-loop runs on the lab-rig model: the paper's law against the law derived for the rig.

The rig (``python -m derive --plant quanser_rig``) has pitch-dependent gravity and
yaw gain::

    theta'' = u_s cos(phi) + epsilon u_d sin(phi) - Omega2 cos(theta)
    psi''   = J_ratio cos(theta) (-u_s sin(phi) + epsilon u_d cos(phi))
    phi''   = u_d

:func:`rig_field` is that vector field typed from the equations above (not taken
from the derivation), so a run checks the emitted law against an independent model.
The rig law is imported from a folder emitted by
``python -m derive --plant quanser_rig --out DIR`` (:func:`load_law`); the paper's
law is ``generated.controller``.
"""
from __future__ import annotations

import importlib.util
import math
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np
from scipy.integrate import solve_ivp

from heli3dof import generated

from heli3dof.models import DEFAULT_GAINS, Gains, PlantParams
from sim.model.scenarios import Scenario

DEG = 180.0 / math.pi


def rig_field(x: np.ndarray, u: np.ndarray, epsilon: float, omega2: float,
              j_ratio: float) -> np.ndarray:
    """``x' = f(x, u)`` of the rig, ``x = (psi, psi', theta, theta', phi, phi')``."""
    _, psi_d, theta, theta_d, phi, phi_d = x
    u_s, u_d = u
    c, s = math.cos(phi), math.sin(phi)
    return np.array([psi_d, j_ratio * math.cos(theta) * (-u_s * s + epsilon * u_d * c),
                     theta_d, u_s * c + epsilon * u_d * s - omega2 * math.cos(theta),
                     phi_d, u_d])


def rig_flat_outputs(x: np.ndarray, epsilon: float, j_ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """The rig's flat outputs ``psib = psi - J eps cos(theta) sin(phi)``, ``thb = theta + eps cos(phi)``."""
    psi, theta, phi = x[..., 0], x[..., 2], x[..., 4]
    return psi - j_ratio * epsilon * np.cos(theta) * np.sin(phi), theta + epsilon * np.cos(phi)


def load_law(folder: Path) -> ModuleType:
    """The NumPy package emitted into ``folder`` by ``python -m derive --out folder``.

    Raises:
        FileNotFoundError: If ``folder/__init__.py`` does not exist.
    """
    path = Path(folder) / "__init__.py"
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found: run python -m derive --plant quanser_rig "
                                f"--out {folder} first")
    spec = importlib.util.spec_from_file_location(f"emitted_{abs(hash(str(path)))}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@dataclass(frozen=True)
class RigRun:
    """Errors of one run over the evaluation window (degrees).

    Attributes:
        err_psib: max |psib - psib_c| (rig flat output) over the window.
        err_thb: max |thb - thb_c| over the window.
        max_phi: peak |phi| over the whole run.
    """

    err_psib: float
    err_thb: float
    max_phi: float


def run(law: str, scenario: Scenario, epsilon: float, omega2: float, j_ratio: float,
        rig_law: ModuleType, gains: Gains = DEFAULT_GAINS, window: float = 10.0) -> RigRun:
    """Simulate the rig in closed loop from rest at the origin.

    Args:
        law: ``"paper"`` (the generated law, which assumes constant gravity and
            unit yaw gain) or ``"rig"`` (the law derived for the rig).
        scenario: Flat-output commands and duration.
        epsilon, omega2, j_ratio: The rig's parameters (the laws get the same values).
        rig_law: The emitted rig package (:func:`load_law`).
        gains: ``eps1, k1..k6``.
        window: The errors are the maxima over the last ``window`` seconds.
    """
    tail = list(gains.vector(epsilon, omega2)[2:])
    params = PlantParams("rig", epsilon, omega2)
    if law == "paper":
        ctl, p = generated.controller, np.array([epsilon, omega2] + tail)
    elif law == "rig":
        ctl, p = rig_law.controller, np.array([epsilon, omega2, j_ratio] + tail)
    else:
        raise ValueError(f"unknown law {law!r}; choose 'paper' or 'rig'")

    def f(t: float, x: np.ndarray) -> np.ndarray:
        return rig_field(x, ctl(x, scenario.reference(t, params)[0], p), epsilon, omega2, j_ratio)

    t = np.linspace(0.0, scenario.t_final, int(round(scenario.t_final * 100)) + 1)
    sol = solve_ivp(f, (0.0, t[-1]), np.zeros(6), method="DOP853", t_eval=t, rtol=1e-9, atol=1e-11)
    if sol.status != 0 or not np.all(np.isfinite(sol.y)):
        raise RuntimeError(f"{law} law on the rig: integration failed ({sol.message})")
    x = sol.y.T
    ref = scenario.reference(t, params)
    psib, thb = rig_flat_outputs(x, epsilon, j_ratio)
    late = t >= t[-1] - window
    return RigRun(float(np.max(np.abs(psib - ref[:, 0])[late]) * DEG),
                  float(np.max(np.abs(thb - ref[:, 5])[late]) * DEG),
                  float(np.max(np.abs(x[:, 4])) * DEG))
