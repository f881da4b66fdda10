"""Motor voltage limits through the generated ``voltages`` / ``inputs_from_voltages``.

The amplifier clamps each motor voltage to ``[V_min, V_max]``; the rotor pushes
``F = K_f V`` (``V_min < 0``: both ways). ``voltages(u, physical)`` gives the
clamped voltages of an input (status bit ``E_THRUST_LIMIT`` when it clamped) and
``inputs_from_voltages`` the input they deliver, with ``physical = (l1, d, I_thth,
I_phph, F_min, F_max, K_f, V_min, V_max)``. :class:`VoltageLimits` has the interface
of :class:`sim.model.thrust.ThrustLimits` (it is one, with the amplifier's clamp), so
the engine applies either.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.model.thrust import ThrustLimits, physical_rig


@dataclass(frozen=True)
class VoltageLimits(ThrustLimits):
    """Per-motor voltage limits, one ``physical`` row (R, 9) per run."""

    CLAMP, DELIVERED = "voltages", "inputs_from_voltages"

    @classmethod
    def of(cls, rig: str | tuple | np.ndarray | None, v_min: float, v_max: float,
           r: int) -> "VoltageLimits":
        """Limits ``[v_min, v_max]`` V on the geometry and ``K_f`` of ``rig`` for r runs.

        Raises:
            ValueError: ``v_min >= v_max``, a rig without a physical set, or ``K_f <= 0``.
        """
        if not v_min < v_max:
            raise ValueError(f"--voltage-limits: need VMIN < VMAX, got {v_min:g}, {v_max:g} V")
        row = physical_rig(rig)
        if not row[6] > 0.0:
            raise ValueError(f"--voltage-limits: the physical set's K_f must be > 0 N/V, "
                             f"got {row[6]:g}")
        row[7], row[8] = v_min, v_max
        return cls(np.tile(row, (r, 1)))

    @property
    def thrust_range(self) -> tuple[float, float]:
        """``(K_f V_min, K_f V_max)`` in N, the rotor thrusts the limits allow."""
        k_f, v_min, v_max = self.rig[0, 6:9]
        return float(k_f * v_min), float(k_f * v_max)
