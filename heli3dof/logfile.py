"""The log format of a rig, one row per control tick (NumPy and stdlib only).

Header ``t,psi_counts,theta_counts,phi_counts,V1,V2``: time (s), the three encoder counts
(integers, zero at the start, when travel and roll are taken as 0 and the elevation as the
rest angle) and the voltages applied from that tick on. ``heli3dof-sim simulate --log-out``
writes it, ``heli3dof-identify`` reads it; the firmware's line protocol and a real rig give
the same columns.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from heli3dof.csvfile import write_csv

HEADER = ("t", "psi_counts", "theta_counts", "phi_counts", "V1", "V2")


def counts_of(angles: np.ndarray, counts_per_rev) -> np.ndarray:
    """Encoder counts (N, 3) of angles (N, 3) in rad, zero at the first row."""
    steps = 2.0 * math.pi / np.asarray(counts_per_rev, float)
    c = np.round(np.asarray(angles, float) / steps).astype(np.int64)
    return c - c[0]


def write_log(path: str | Path, t, counts, volts) -> None:
    """Writes a log (values in their shortest round-trip form) through a temporary file."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    data = np.column_stack([np.asarray(t, float), np.asarray(counts), np.asarray(volts, float)])
    write_csv(tmp, HEADER, data, set(HEADER[1:4]))
    tmp.replace(path)
