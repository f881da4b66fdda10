"""A rig's log written by an independent simulation (the identification tests and page).

The rig is ``quanser_full`` with the rotor lag, typed here (sim.model.rig.rig_field, which
tests/test_rig_model.py checks against the rig's Lagrangian), with inputs through the
voltages: ``u_s = a (w_1 + w_2)``, ``u_d = b (w_1 - w_2)``, ``w' = (V - w) / tau``. The
paper's law (generated.controller, lab model, true state, eps1 = 0.5) flies the
simulator's ``excitation`` commands; its inputs become voltages through
generated.voltages with the lab physical set.
RK4 at the 1 kHz tick, voltages held over each tick, from rest with the rotors off; the
angles are rounded to encoder counts.
"""
from __future__ import annotations

import math

import numpy as np

import generated
from heli3dof.models import PlantParams
from sim.model.rig import rig_field
from sim.model.scenarios import get_scenario

EXCITATION = get_scenario("excitation")

#: A rig that differs from the lab model the law knows (the identification issue's rig).
TRUE = {"epsilon": 0.0072170585 * 1.3, "Omega2": 0.5272083871 * 1.15, "J_ratio": 1.0,
        "nu": 0.9, "c_theta": 0.2, "c_psi": 0.1, "omega2": 1.25,
        "a": 0.66 * 0.1188 * 0.9 / 0.93, "b": 0.177 * 0.1188 * 0.9 / 0.036, "motor_lag": 1 / 6}
COUNTS = (8192, 4096, 4096)


def commands(t: float) -> np.ndarray:
    """Flat-output commands and 4 derivatives: the simulator's ``excitation`` scenario."""
    return EXCITATION.reference(t, PlantParams("lab", 0.0, 1.0))[0]


def rig_step(rig: dict = TRUE):
    """``step(z, volts, dt) -> z``: one RK4 tick of the rig under held voltages, ``z`` the
    angles and rates (6) and the two rotors' states ``w`` (V); at rest, rotors off, z = 0."""
    a, b, tau = rig["a"], rig["b"], rig["motor_lag"]
    model = (rig["epsilon"], rig["Omega2"], rig["J_ratio"], rig["nu"], rig["c_theta"],
             rig["c_psi"], rig["omega2"])

    def f(z, volts):
        w = z[6:]
        u = np.array([a * (w[0] + w[1]), b * (w[0] - w[1])])
        return np.concatenate([rig_field(z[:6], u, *model[:3], nu=model[3], c_theta=model[4],
                                         c_psi=model[5], roll2=model[6]), (volts - w) / tau])

    def step(z, v, dt):
        k1 = f(z, v); k2 = f(z + dt / 2 * k1, v); k3 = f(z + dt / 2 * k2, v); k4 = f(z + dt * k3, v)
        return z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return step


def fly(t_final: float, rig: dict = TRUE, dt: float = 1e-3, eps1: float = 0.5):
    """``(t, counts (N, 3), volts (N, 2), x (N, 6))`` of one flight from rest at the origin."""
    p_law = np.array([generated.LAB_HELICOPTER["epsilon"], generated.LAB_HELICOPTER["Omega2"],
                      eps1, 1.0, 2.0, 1.0, 4.0, 6.0, 4.0])
    physical = np.asarray(generated.LAB_PHYSICAL, float)
    steps = np.array([2 * math.pi / c for c in COUNTS])
    step = rig_step(rig)
    n = int(round(t_final / dt))
    z = np.zeros(8)                                       # at rest, rotors off
    t = np.arange(n) * dt
    counts, volts, xs = np.zeros((n, 3), np.int64), np.zeros((n, 2)), np.zeros((n, 6))
    for k in range(n):
        x = z[:6]
        counts[k] = np.round(x[[0, 2, 4]] / steps).astype(np.int64)
        u = generated.controller(x, commands(t[k]), p_law)
        v = generated.voltages(u, physical)
        volts[k], xs[k] = v, x
        z = step(z, v, dt)
    return t, counts, volts, xs
