"""Feasibility before simulating: what the commanded trajectory needs from the rotors.

The flat-output model (Eqs. 11-16) gives the inputs that hold the plant exactly
on the command; through the thrust allocation they are rotor thrusts, which are
compared with the limits: ``--thrust-limits`` when given, else ``F_min, F_max`` of
the physical set (the lab set's, or the ``[physical]`` section of ``--rig FILE``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.run.options import RunOptions
from sim.model.thrust import apply_matrix, thrust_matrix


@dataclass(frozen=True)
class Feasibility:
    """What the commanded trajectory needs, from the flat-output model."""

    t: np.ndarray  # (N,) s
    u: np.ndarray  # (N, 2) nominal u_s, u_d along the command
    thrust: np.ndarray | None  # (N, 2) F1, F2 in N, when the set has a rig

    def needs(self) -> str:
        """One line: the range of rotor thrusts (or inputs) the command needs."""
        if self.thrust is None:
            return (f"the command needs u_s in [{self.u[:, 0].min():.4g}, "
                    f"{self.u[:, 0].max():.4g}] rad/s^2")
        return (f"the command needs rotor thrusts in [{self.thrust.min():.4g}, "
                f"{self.thrust.max():.4g}] N")

    def violation(self, f_min: float, f_max: float) -> str | None:
        """One line naming the rotors outside the limits, the range each needs, and
        the first time, or None."""
        if self.thrust is None:
            return None
        over = np.maximum(self.thrust - f_max, f_min - self.thrust)  # (N, 2)
        if not np.any(over > 0.0):
            return None
        k = int(np.argmax(over.max(axis=1) > 0.0))
        rotors = ", ".join(f"F{j + 1} in [{self.thrust[:, j].min():.4g}, "
                           f"{self.thrust[:, j].max():.4g}] N"
                           for j in range(2) if np.any(over[:, j] > 0.0))
        return (f"the command needs rotor thrusts {rotors}, outside the limits "
                f"[{f_min:g}, {f_max:g}] N from t = {self.t[k]:.4g} s")


def nominal_inputs(ref: np.ndarray, epsilon: float, Omega2: float) -> np.ndarray:
    """The inputs that hold the plant on the flat-output command ``ref`` (N, 10).

    With ``a = thb_c'' + Omega2`` and ``b = psib_c''`` the flat-output model
    (Eqs. 11-16) gives ``phi = atan2(-b, a)``, ``u_s - eps phi'^2 = sqrt(a^2 + b^2)``
    and ``u_d = phi''``; phi' and phi'' follow from the 3rd and 4th derivatives.
    """
    b, db, ddb = ref[:, 2], ref[:, 3], ref[:, 4]
    a, da, dda = ref[:, 7] + Omega2, ref[:, 8], ref[:, 9]
    den = a * a + b * b
    num = b * da - a * db  # d/dt atan2(-b, a) = (b a' - a b') / (a^2 + b^2)
    dphi = num / den
    ddphi = ((b * dda - a * ddb) * den - num * 2.0 * (a * da + b * db)) / den**2
    return np.stack([np.sqrt(den) + epsilon * dphi**2, ddphi], axis=1)


def check(opts: RunOptions, dt: float = 1e-3) -> Feasibility:
    """The nominal inputs and thrusts of the run's command on a ``dt`` grid.

    The plant's epsilon and Omega2 are used (what the real rig needs); the thrusts
    come from the run's physical set (:attr:`RunOptions.physical`), when it has one.

    Raises:
        ValueError: Thrust limits on a parameter set without a rig.
    """
    sc, pl = opts.scenario_obj, opts.plant
    t = np.linspace(0.0, sc.t_final, int(round(sc.t_final / dt)) + 1)
    u = nominal_inputs(sc.reference(t, opts.controller_params), pl.epsilon, pl.Omega2)
    thrust = None
    if opts.thrust_limits is not None or opts.physical is not None:
        thrust = apply_matrix(thrust_matrix(opts.physical), u)
    return Feasibility(t, u, thrust)


def infeasible_rows(opts: RunOptions, table: dict[str, np.ndarray], dt: float = 1e-2) -> np.ndarray:
    """Which runs of a sweep table have a command outside their thrust limits (bool (R,))."""
    r = len(next(iter(table.values())))
    if opts.thrust_limits is None and opts.voltage_limits is None and "thrust_max" not in table:
        return np.zeros(r, bool)
    f_min, f_max = opts.limits_range if opts.voltage_limits is not None else (
        opts.thrust_limits or (0.0, np.inf))
    f_max = table.get("thrust_max", np.full(r, f_max))
    pl = opts.plant
    scales = np.stack([table.get("epsilon_scale", np.ones(r)),
                       table.get("Omega2_scale", np.ones(r))], axis=1)
    out = np.zeros(r, bool)
    for eps_s, om_s in np.unique(scales, axis=0):
        rows = np.all(scales == (eps_s, om_s), axis=1)
        plant = {"epsilon": pl.epsilon * eps_s, "Omega2": pl.Omega2 * om_s}
        f = check(opts.replace(plant_params=plant, thrust_limits=(f_min, 1.0)), dt).thrust
        out[rows] = (f.min() < f_min) | (f.max() > f_max[rows])
    return out
