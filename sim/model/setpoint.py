"""The set-point scenario: the command generated on board by ``reference_update``.

From rest (the command starts at the flat outputs of ``x0`` with zero
derivatives) the emitted command generator ``generated.reference_update`` moves
``ref`` one control period ``dt`` at a time towards the set-point ``(psib_sp,
thb_sp)``, as a firmware loop calls it; the law sees ``ref`` held over each
period (:class:`HeldSignal`). Default set-point ``(1.0, 0.3)`` rad, 20 s.
"""
from __future__ import annotations

import functools
import math

import numpy as np

import heli3dof
from heli3dof import generated

NAME = "setpoint"
SETPOINT = (1.0, 0.3)  # rad: (psib_sp, thb_sp)
T_FINAL = 20.0  # s


class HeldSignal:
    """One channel of a sampled command: ``table[k]`` (value and 4 derivatives)
    held over ``[k dt, (k + 1) dt)``; derivatives above the 4th are zero."""

    def __init__(self, table: np.ndarray, dt: float):
        self.table, self.dt = table, dt

    def derivatives(self, t: np.ndarray | float, order: int) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        k = np.clip(np.floor(t / self.dt + 1e-6).astype(int), 0, len(self.table) - 1)
        out = np.zeros((order + 1,) + t.shape)
        m = min(order, 4) + 1
        out[:m] = np.moveaxis(self.table[k][..., :m], -1, 0)
        return out


@functools.lru_cache(maxsize=8)
def generated_command(setpoint: tuple, settings: tuple, dt: float, t_final: float,
                      start: tuple) -> np.ndarray:
    """``ref`` (n + 1, 10) at the samples ``k dt`` up to ``t_final``, from ``ref`` at rest
    at ``start = (psib, thb)``.

    Args:
        setpoint: ``(psib_sp, thb_sp)`` rad.
        settings: ``(NAME, VALUE)`` pairs of ``reference_settings`` (dt excluded).
        dt: The control period, s.
        t_final: Duration, s.
        start: The flat outputs at t = 0, rad.

    Raises:
        ValueError: A bad setting (one line, from ``heli3dof.reference_settings``).
    """
    q = heli3dof.reference_settings(dt=dt, **dict(settings))
    n = int(math.ceil(t_final / dt - 1e-9))
    ref = np.zeros((n + 1, 10))
    ref[0, 0], ref[0, 5] = start
    sp = np.asarray(setpoint, dtype=float)
    for k in range(n):
        ref[k + 1] = generated.reference_update(ref[k], sp, q)
    return ref


def flat_start(x0: tuple, p: np.ndarray) -> tuple[float, float]:
    """``(psib, thb)`` of the state ``x0`` (Eqs. 11-12, the controller's epsilon)."""
    fo = generated.flat_outputs(np.asarray(x0, dtype=float), p)
    return float(fo[0]), float(fo[2])


def check_settings(settings: dict) -> None:
    """Refuses (one line) a name that is not a command generator setting, or ``dt``."""
    names = [n for n in generated.REFERENCE_Q_NAMES if n != "dt"]
    for name in settings:
        if name == "dt":
            raise ValueError("--reference-settings: dt is the control period 1 / --rate; "
                             "leave it out")
        if name not in names:
            raise ValueError(f"--reference-settings: unknown name {name!r}; it has {names}")
