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

HEADER = ("t", "psi_counts", "theta_counts", "phi_counts", "V1", "V2")


def counts_of(angles: np.ndarray, counts_per_rev) -> np.ndarray:
    """Encoder counts (N, 3) of angles (N, 3) in rad, zero at the first row."""
    steps = 2.0 * math.pi / np.asarray(counts_per_rev, float)
    c = np.round(np.asarray(angles, float) / steps).astype(np.int64)
    return c - c[0]


def write_log(path: str | Path, t, counts, volts) -> None:
    """Writes a log (values in their shortest round-trip form) through a temporary file."""
    counts, volts = np.asarray(counts), np.asarray(volts, float)
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "w", newline="") as f:
        f.write(",".join(HEADER) + "\n")
        for k, tk in enumerate(np.asarray(t, float)):
            c, v = counts[k], volts[k]
            f.write(f"{float(tk)!r},{int(c[0])},{int(c[1])},{int(c[2])},{float(v[0])!r},"
                    f"{float(v[1])!r}\n")
    tmp.replace(path)
