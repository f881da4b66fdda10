"""Rotor thrusts through the generated allocation (the definitions under Eq. 3).

``u_s = l1 (F1 + F2) / I_thth`` and ``u_d = d (F1 - F2) / I_phph``. The generated
``thrusts(u, physical)`` gives the thrusts of an input, clamped to the limits in
``physical = (l1, d, I_thth, I_phph, F_min, F_max, K_f, V_min, V_max)``, and ``inputs_from_thrusts``
the input that clamped thrusts deliver. The map is linear, so without limits
it is a 2x2 matrix ``A`` (``F = A u``), read off at the unit inputs, which the
peak and feasibility figures use.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from heli3dof import generated

_UNLIMITED = 1e300  # N: thrust bounds that never clamp (the generated code wants finite ones)


def physical_rig(rig: str | tuple | np.ndarray | None) -> np.ndarray:
    """``(l1, d, I_thth, I_phph, F_min, F_max, K_f, V_min, V_max)``: the given physical set,
    or that of a named set.

    Args:
        rig: A physical set (9 numbers), or the name of a parameter set ("lab": the
            lab helicopter's ``generated.LAB_PHYSICAL``), or None (no physical set).

    Raises:
        ValueError: The set has no physical rig.
    """
    if rig is None or isinstance(rig, str):
        if rig != "lab":
            what = "this parameter set" if rig is None else f"parameter set {rig!r}"
            raise ValueError(f"thrust limits are in N and need a physical rig; {what} has none "
                             f"(use --params lab) or give a [physical] section in --rig FILE")
        rig = generated.LAB_PHYSICAL
    return np.array(rig, dtype=float)


def thrust_matrix(rig: str | tuple | np.ndarray | None) -> np.ndarray:
    """``A`` with ``(F1, F2) = A (u_s, u_d)``, in N per rad/s^2 (no limits), of a
    physical set or a named set (see :func:`physical_rig`)."""
    rig = physical_rig(rig)
    rig[4:6] = -_UNLIMITED, _UNLIMITED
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
        rig: ``physical`` rows (R, 9) of the generated thrust functions, with each
            run's ``F_min, F_max`` in the last two entries.
    """

    rig: np.ndarray

    @classmethod
    def of(cls, rig: str | tuple | np.ndarray | None, f_min: np.ndarray,
           f_max: np.ndarray) -> "ThrustLimits":
        """Limits ``f_min, f_max`` (R,) on the geometry of ``rig`` (see :func:`physical_rig`)."""
        if np.any(f_max <= f_min):
            raise ValueError(f"thrust limits: need FMIN < FMAX, got FMIN {np.max(f_min):g} and "
                             f"FMAX down to {np.min(f_max):g} N")
        rig = np.tile(physical_rig(rig), (len(f_max), 1))
        rig[:, 4], rig[:, 5] = f_min, np.minimum(f_max, _UNLIMITED)
        return cls(rig)

    #: The generated pair that clamps and maps back (the amplifier's: sim.model.voltage).
    CLAMP, DELIVERED = "thrusts", "inputs_from_thrusts"

    def saturated(self, u: np.ndarray) -> np.ndarray:
        """Rows (R,) of u (R, 2) where the clamp acts (status bit E_THRUST_LIMIT of
        :attr:`CLAMP`): there :meth:`apply` changes the input."""
        bits = np.atleast_1d(getattr(generated, self.CLAMP + "_status")(u, self.rig))
        return (bits & generated.E_THRUST_LIMIT) != 0

    def apply(self, u: np.ndarray) -> np.ndarray:
        """The inputs the rotors deliver when u (R, 2) is commanded (clamped)."""
        from sim.model.laws import guarded  # rows that blew up come back as NaN, as in the laws

        clamped = guarded(getattr(generated, self.CLAMP),
                          getattr(generated, self.CLAMP + "_status"), u, self.rig)
        return guarded(getattr(generated, self.DELIVERED),
                       getattr(generated, self.DELIVERED + "_status"), clamped, self.rig)
