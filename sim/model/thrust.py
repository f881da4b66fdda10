"""Rotor thrusts through the generated allocation (the definitions under Eq. 3).

``u_s = l1 (F1 + F2) / I_thth`` and ``u_d = d (F1 - F2) / I_phph``. The generated
``thrusts(u, physical)`` gives the thrusts of an input, clamped to the limits in
``physical = (l1, d, I_thth, I_phph, F_min, F_max)``, and ``inputs_from_thrusts``
the input that clamped thrusts deliver. The map is linear, so without limits
it is a 2x2 matrix ``A`` (``F = A u``), read off at the unit inputs, which the
peak and feasibility figures use.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from heli3dof import generated

_UNLIMITED = 1e300  # N: thrust bounds that never clamp (the generated code wants finite ones)


def physical_rig(params_name: str) -> np.ndarray:
    """``(l1, d, I_thth, I_phph, F_min, F_max)`` of a parameter set with a physical rig.

    Raises:
        ValueError: The set has no rig (only the lab helicopter has one).
    """
    if params_name != "lab":
        raise ValueError(f"thrust limits are in N and need a physical rig; parameter set "
                         f"{params_name!r} has none (use --params lab)")
    return np.asarray(generated.LAB_PHYSICAL, dtype=float)


def thrust_matrix(params_name: str) -> np.ndarray:
    """``A`` with ``(F1, F2) = A (u_s, u_d)``, in N per rad/s^2 (no limits)."""
    rig = physical_rig(params_name)
    rig[4:] = -_UNLIMITED, _UNLIMITED
    return np.asarray(generated.thrusts(np.eye(2), rig)).T


def apply_matrix(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """``v @ a.T`` for v (R, 2), written out so that each row's arithmetic does not
    depend on R (BLAS kernels do): a run gives the same bits alone and in a batch."""
    return np.stack([a[0, 0] * v[:, 0] + a[0, 1] * v[:, 1],
                     a[1, 0] * v[:, 0] + a[1, 1] * v[:, 1]], axis=1)


@dataclass(frozen=True)
class ThrustLimits:
    """Per-rotor thrust limits, one row per run.

    Attributes:
        rig: ``physical`` rows (R, 6) of the generated thrust functions, with each
            run's ``F_min, F_max`` in the last two entries.
    """

    rig: np.ndarray

    @classmethod
    def of(cls, params_name: str, f_min: np.ndarray, f_max: np.ndarray) -> "ThrustLimits":
        if np.any(f_max <= f_min):
            raise ValueError(f"thrust limits: need FMIN < FMAX, got FMIN {np.max(f_min):g} and "
                             f"FMAX down to {np.min(f_max):g} N")
        rig = np.tile(physical_rig(params_name), (len(f_max), 1))
        rig[:, 4], rig[:, 5] = f_min, np.minimum(f_max, _UNLIMITED)
        return cls(rig)

    def apply(self, u: np.ndarray) -> np.ndarray:
        """The inputs the rotors deliver when u (R, 2) is commanded (thrusts clamped)."""
        from sim.model.laws import guarded  # rows that blew up come back as NaN, as in the laws

        f = guarded(generated.thrusts, generated.thrusts_status, u, self.rig)
        return guarded(generated.inputs_from_thrusts, generated.inputs_from_thrusts_status,
                       f, self.rig)
