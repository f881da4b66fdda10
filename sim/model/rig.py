"""Closed-loop runs on the lab-rig model: the paper's law against the laws derived for the rig.

The rig model is ``quanser_full`` (docs/DESIGN.md: pitch-dependent gravity and yaw
gain, travel inertia ``I_psi0 (1 - nu sin^2 theta)``, viscous friction)::

    theta'' = u_s cos(phi) + epsilon u_d sin(phi) - Omega2 cos(theta)
              - (nu / J_ratio) sin(theta) cos(theta) psi'^2 - c_theta theta'
    psi''   = [J_ratio cos(theta) (-u_s sin(phi) + epsilon u_d cos(phi))
               + 2 nu sin(theta) cos(theta) theta' psi' - c_psi psi'] / (1 - nu sin^2 theta)
    phi''   = u_d - omega2 sin(phi)

which is ``quanser_rig`` (``python -m derive --plant quanser_rig``) at
``nu = c_theta = c_psi = omega2 = 0``. :func:`rig_field` is that vector field typed from the
equations above (not taken from the derivation), so a run checks an emitted law
against an independent model. The rig laws are imported from folders emitted by
``python -m derive --plant quanser_rig --out DIR`` or ``--plant quanser_full``
(:func:`load_law`); the paper's law is ``generated.controller``.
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
              j_ratio: float, nu: float = 0.0, c_theta: float = 0.0,
              c_psi: float = 0.0, roll2: float = 0.0) -> np.ndarray:
    """``x' = f(x, u)`` of the rig, ``x = (psi, psi', theta, theta', phi, phi')``: one state
    (6,) or a batch (..., 6) with inputs (..., 2).

    ``omega2`` is the gravity term ``Omega2``; ``nu, c_theta, c_psi`` and ``roll2`` (the
    roll pendulum's ``omega2``) are ``quanser_full``'s; all zero (the default) is
    ``quanser_rig``.
    """
    x, u = np.asarray(x, float), np.asarray(u, float)
    psi_d, theta, theta_d, phi, phi_d = (x[..., k] for k in range(1, 6))
    u_s, u_d = u[..., 0], u[..., 1]
    c, s = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    theta_dd = (u_s * c + epsilon * u_d * s - omega2 * ct
                - (nu / j_ratio) * st * ct * psi_d**2 - c_theta * theta_d)
    psi_dd = ((j_ratio * ct * (-u_s * s + epsilon * u_d * c) + 2.0 * nu * st * ct * theta_d * psi_d
               - c_psi * psi_d) / (1.0 - nu * st * st))
    return np.stack([psi_d, psi_dd, theta_d, theta_dd, phi_d, u_d - roll2 * s], axis=-1)


def rig_flat_outputs(x: np.ndarray, epsilon: float, j_ratio: float,
                     nu: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The rig's flat outputs ``psib = psi - J eps cos(theta) sin(phi) / (1 - nu sin^2 theta)``,
    ``thb = theta + eps cos(phi)`` (the ``u_d`` ratio of yaw to roll integrated over roll)."""
    psi, theta, phi = x[..., 0], x[..., 2], x[..., 4]
    yaw = j_ratio * epsilon * np.cos(theta) * np.sin(phi) / (1.0 - nu * np.sin(theta) ** 2)
    return psi - yaw, theta + epsilon * np.cos(phi)


def load_law(folder: Path) -> ModuleType:
    """The NumPy package emitted into ``folder`` by ``python -m derive --out folder``.

    Raises:
        FileNotFoundError: If ``folder/__init__.py`` does not exist.
    """
    path = Path(folder) / "__init__.py"
    if not path.is_file():
        raise FileNotFoundError(f"{path} not found: run python -m derive --plant quanser_rig "
                                f"(or quanser_full) --out {folder} first")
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


LAWS = ("paper", "rig", "full")


def run(law: str, scenario: Scenario, epsilon: float, omega2: float, j_ratio: float,
        rig_law: ModuleType | None = None, gains: Gains = DEFAULT_GAINS, window: float = 10.0,
        *, nu: float = 0.0, c_theta: float = 0.0, c_psi: float = 0.0, roll2: float = 0.0,
        full_law: ModuleType | None = None) -> RigRun:
    """Simulate the rig in closed loop from rest at the origin.

    Args:
        law: ``"paper"`` (the generated law, which assumes constant gravity and
            unit yaw gain), ``"rig"`` (the law derived for ``quanser_rig``) or
            ``"full"`` (the law derived for ``quanser_full``).
        scenario: Flat-output commands and duration.
        epsilon, omega2, j_ratio: The rig's parameters (the laws get the same values).
        rig_law: The emitted quanser_rig package (:func:`load_law`), for ``law="rig"``.
        gains: ``eps1, k1..k6``.
        window: The errors are the maxima over the last ``window`` seconds.
        nu, c_theta, c_psi, roll2: The rig's travel-inertia fall, friction and roll pendulum
            (``quanser_full``'s ``omega2``); the ``"full"`` law gets the same values, the
            others know nothing of them.
        full_law: The emitted quanser_full package, for ``law="full"``.

    Raises:
        ValueError: An unknown law, or the package it needs not given.
        RuntimeError: The integration failed.
    """
    values = {"epsilon": epsilon, "Omega2": omega2, "J_ratio": j_ratio, "nu": nu,
              "c_theta": c_theta, "c_psi": c_psi, "omega2": roll2, **gains.named()}
    params = PlantParams("rig", epsilon, omega2)
    module = {"paper": generated, "rig": rig_law, "full": full_law}.get(law)
    if module is not None:
        ctl, p = module.controller, np.array([values[n] for n in module.P_NAMES])
    elif law in LAWS:
        raise ValueError(f"law {law!r} needs its emitted package ({law}_law=...)")
    else:
        raise ValueError(f"unknown law {law!r}; choose one of {', '.join(LAWS)}")

    def f(t: float, x: np.ndarray) -> np.ndarray:
        return rig_field(x, ctl(x, scenario.reference(t, params)[0], p), epsilon, omega2, j_ratio,
                         nu, c_theta, c_psi, roll2)

    t = np.linspace(0.0, scenario.t_final, int(round(scenario.t_final * 100)) + 1)
    sol = solve_ivp(f, (0.0, t[-1]), np.zeros(6), method="DOP853", t_eval=t, rtol=1e-9, atol=1e-11)
    if sol.status != 0 or not np.all(np.isfinite(sol.y)):
        raise RuntimeError(f"{law} law on the rig: integration failed ({sol.message})")
    x = sol.y.T
    ref = scenario.reference(t, params)
    psib, thb = rig_flat_outputs(x, epsilon, j_ratio, nu)
    late = t >= t[-1] - window
    return RigRun(float(np.max(np.abs(psib - ref[:, 0])[late]) * DEG),
                  float(np.max(np.abs(thb - ref[:, 5])[late]) * DEG),
                  float(np.max(np.abs(x[:, 4])) * DEG))
