"""The identified model against a held-out part of the log: free runs with the logged voltages.

The held-out part is cut into windows of ``horizon`` s. Each window starts from the
smoothed state of the log and the lag's state there and integrates the identified
``quanser_full`` model (the simulator's rig model, RK4 at the log's tick, voltages held over each tick)
with the logged voltages; the simulated angles are compared with the logged ones. A model
flown open loop drifts (the travel integrates every error), so the windows bound how far
each run can drift; the numbers are per axis, in rad and in counts of that axis.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from identify.model import PARAMETERS
from sim.model.rig import rig_field


def field(x: np.ndarray, w: np.ndarray, p: dict) -> np.ndarray:
    """``x'`` of quanser_full (x: (n, 6), w: (n, 2) voltages after the lag): the simulator's
    rig model (:func:`sim.model.rig.rig_field`) with ``u_s = a (w_1 + w_2)``,
    ``u_d = b (w_1 - w_2)``."""
    u = np.stack([p["a"] * (w[:, 0] + w[:, 1]), p["b"] * (w[:, 0] - w[:, 1])], axis=1)
    return rig_field(x, u, p["epsilon"], p["Omega2"], p["J_ratio"], nu=p["nu"],
                     c_theta=p["c_theta"], c_psi=p["c_psi"], roll2=p["omega2"])


@dataclass(frozen=True)
class Validation:
    """Free-run errors over the held-out part (per axis psi, theta, phi)."""

    horizon: float
    windows: int
    rms: np.ndarray
    peak: np.ndarray
    counts_rms: np.ndarray
    t: np.ndarray
    logged: np.ndarray
    simulated: np.ndarray


def free_runs(t, q, x0s, w, volts, dt, params, tau, horizon, steps_per_count) -> Validation:
    """Windows of ``horizon`` s over ``t``; ``x0s`` the smoothed states, ``w`` the lagged
    voltages and ``volts`` the logged ones (all per tick); ``q`` the logged angles."""
    p = dict(zip(PARAMETERS, map(float, params)))
    n = max(1, int(round(horizon / dt)))
    starts = np.arange(0, len(t) - n + 1, n)
    if len(starts) == 0:
        raise ValueError(f"the held-out part ({len(t) * dt:.3g} s) is shorter than one "
                         f"window ({horizon:g} s)")
    x, lag = x0s[starts].copy(), w[starts].copy()
    a = np.exp(-dt / tau) if tau > 0 else 0.0
    sim = np.empty((len(starts), n, 3))
    for k in range(n):
        sim[:, k] = x[:, [0, 2, 4]]
        v = volts[starts + k]
        k1 = field(x, lag, p)
        # the lag over one tick, exactly; the mechanics sees w at the tick's start and end
        lag_end = a * lag + (1 - a) * v
        lag_mid = 0.5 * (lag + lag_end)
        k2 = field(x + dt / 2 * k1, lag_mid, p)
        k3 = field(x + dt / 2 * k2, lag_mid, p)
        k4 = field(x + dt * k3, lag_end, p)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        lag = lag_end
    idx = starts[:, None] + np.arange(n)[None, :]
    logged = q[idx]
    err = sim - logged
    rms = np.sqrt(np.mean(err**2, axis=(0, 1)))
    return Validation(horizon, len(starts), rms, np.max(np.abs(err), axis=(0, 1)),
                      rms / steps_per_count, t[idx].ravel(), logged.reshape(-1, 3),
                      sim.reshape(-1, 3))


def plot(v: Validation, path: str, title: str) -> None:
    """Logged and simulated angles over the held-out part, one panel per axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    n = len(v.t) // v.windows
    for ax, k, name in zip(axes, range(3), ("psi", "theta", "phi")):
        for i in range(v.windows):
            sl = slice(i * n, (i + 1) * n)
            ax.plot(v.t[sl], v.logged[sl, k], "k-", lw=1.0, label="logged" if i == 0 else None)
            ax.plot(v.t[sl], v.simulated[sl, k], "r--", lw=1.0,
                    label="identified model, free run" if i == 0 else None)
        ax.set_ylabel(f"{name} (rad)")
        ax.set_title(f"{name}: rms {v.rms[k]:.3g} rad ({v.counts_rms[k]:.3g} counts)", fontsize=9)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    from pathlib import Path

    tmp = Path(path).with_name(f".{Path(path).name}.tmp.png")    # no half-written figure
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(path)
