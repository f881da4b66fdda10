"""The rig as its firmware sees it: encoder angles, an emitted estimator, a rotor lag.

:class:`RigLoop` holds, per run of a batch, what stands between the plant and the
law under sampled control (``--hold``):

- **sensors**: ``ideal`` (the law sees the state, plus ``--noise``) or ``encoders``:
  each angle is read as an integer count ``round(angle / step)`` times the step
  ``2 pi / counts`` (counts per revolution of travel, elevation, pitch/roll). The
  counts are rounded, not floored: an encoder zeroed half a count from the reference
  position, so that the angle error is within half a step either side (a floored
  count reads up to one step low, half a step low on average);
- **estimator**: ``none`` (the law sees the measured state, rates included: only
  with ideal sensors), ``observer`` (``estimator_update``) or ``differentiator``
  (``differentiator_update``) of the law's emitted module (its plant's), fed with the measured
  angles and the input written over the previous sample (after delay and limits);
  its ``motor_lag`` setting is the lag it predicts through, and :meth:`RigLoop.command`
  then writes ``generated.lag_command``'s compensated input for the law's;
- **motor lag**: a first-order lag ``tau`` on what the rotors deliver (``tau = 0``:
  none), integrated with the plant (:meth:`RigLoop.lag_rate`).

At the first sample the estimator starts (``*_init``) on the angles read there and
the law sees its starting state (those angles, zero rates); from the second sample
on it sees ``update``'s ``xhat``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from types import ModuleType

import numpy as np

from heli3dof import generated

SENSORS = ("ideal", "encoders")
ESTIMATORS = ("none", "differentiator", "observer")
#: Counts per revolution of psi (travel), theta (elevation), phi (pitch/roll).
ENCODER_COUNTS = (8192, 4096, 4096)
#: The emitted functions of each estimator, by name prefix.
PREFIX = {"observer": "estimator", "differentiator": "differentiator"}


def encoder_steps(counts: np.ndarray) -> np.ndarray:
    """Angle steps ``2 pi / counts`` (rad) of counts per revolution (..., 3)."""
    return 2.0 * math.pi / np.asarray(counts, dtype=float)


def quantize(angles: np.ndarray, steps: np.ndarray) -> np.ndarray:
    """The angles an encoder reports: ``round(angle / step) * step``, per entry."""
    return np.round(angles / steps) * steps


def _finite(a: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(a), a, 0.0)  # rows of lost runs: kept out of the estimator


@dataclass
class RigLoop:
    """The sensor, estimator and rotor lag of R runs.

    Attributes:
        steps: (R, 3) encoder steps in rad, or None for ideal sensors.
        estimator: One of ``ESTIMATORS``.
        q: (R, ESTIMATOR_NQ) the estimator's settings (unused for ``none``).
        p: (R, NP) the estimator's model parameters (the controller's ``p`` of the
            module's plant).
        tau: (R,) rotor lag in s (0: none).
        module: The emitted module whose estimator and ``lag_command`` run.
        gain: (2,) what the rotors deliver over what the law wrote, per input (a plant
            rig whose motors or inertias differ from the controller's physical set).
    """

    steps: np.ndarray | None
    estimator: str
    q: np.ndarray
    p: np.ndarray
    tau: np.ndarray
    module: ModuleType = generated
    gain: tuple = (1.0, 1.0)
    s: np.ndarray | None = None

    @property
    def lagged(self) -> bool:
        return bool(np.any(self.tau > 0.0))

    def delivers(self, written: np.ndarray) -> np.ndarray:
        """What the rotors settle to for the written input: ``gain`` times it."""
        return written if self.gain == (1.0, 1.0) else written * np.asarray(self.gain)

    def sees(self, xm: np.ndarray, u_prev: np.ndarray | None) -> np.ndarray:
        """What the law sees at a sample: ``xm`` (the state plus noise) through the
        sensors and estimator; ``u_prev`` is the input written over the previous
        sample (None at the first sample, which starts the estimator)."""
        if self.estimator == "none":
            if self.steps is None:
                return xm
            raise ValueError("encoder angles need an estimator for the rates")
        y = _finite(xm[:, 0::2])
        if self.steps is not None:
            y = quantize(y, self.steps)
        init, update = (getattr(self.module, f"{PREFIX[self.estimator]}_{f}")
                        for f in ("init", "update"))
        if u_prev is None or self.s is None:
            self.s = init(y, self.p, self.q)
            xhat = self.s[:, :6].copy()
            xhat[:, 0::2] = y
            return xhat
        self.s, xhat = update(self.s, y, _finite(u_prev), self.p, self.q)
        return xhat

    def command(self, u: np.ndarray) -> np.ndarray:
        """The input to write for the law's ``u``: the estimator's rotor-lag compensation
        (``generated.lag_command``), ``u`` itself where its ``motor_lag`` is 0."""
        if self.estimator == "none" or self.s is None or not np.any(self.q[:, 5] > 0.0):
            return u
        return np.where(np.isfinite(u), self.module.lag_command(_finite(u), self.s, self.q), u)

    def lag_rate(self, delivered: np.ndarray, written: np.ndarray) -> np.ndarray:
        """``d/dt`` of the delivered input: ``(written - delivered) / tau``; 0 without lag."""
        tau = self.tau[:, None]
        return np.where(tau > 0.0, (written - delivered) / np.where(tau > 0.0, tau, 1.0), 0.0)
