"""Reading the log format of :mod:`heli3dof.logfile` (one row per control tick).

:func:`read_log` refuses a log it cannot use with one line (ValueError).
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from heli3dof.logfile import HEADER
from sim.run.rig_io import ENCODER_COUNTS as LAB_COUNTS  # the lab encoders' counts per rev


@dataclass(frozen=True)
class Log:
    """One log: ``t`` (N,), ``counts`` (N, 3) integers, ``volts`` (N, 2), and its name."""

    name: str
    t: np.ndarray
    counts: np.ndarray
    volts: np.ndarray

    @property
    def dt(self) -> float:
        """The tick (s): the median time step."""
        return float(np.median(np.diff(self.t)))

    def angles(self, counts_per_rev=LAB_COUNTS, theta_rest: float = 0.0) -> np.ndarray:
        """``(psi, theta, phi)`` (N, 3) in rad."""
        q = 2.0 * math.pi * self.counts / np.asarray(counts_per_rev, float)
        q[:, 1] += theta_rest
        return q

    def part(self, start: int, stop: int) -> "Log":
        """Rows ``start:stop``."""
        return Log(self.name, self.t[start:stop], self.counts[start:stop], self.volts[start:stop])


def read_log(path: str | Path, min_rows: int = 100) -> Log:
    """Reads and checks one log file.

    Raises:
        ValueError: One line naming the file and what is wrong: missing, not the header,
            a value that is not a number (counts: not an integer), too few rows, time not
            increasing, or a gap in ``t`` (a step over 1.5 ticks).
    """
    where = str(path)
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except FileNotFoundError:
        raise ValueError(f"{where}: no such file") from None
    except IsADirectoryError:
        raise ValueError(f"{where}: is a folder, not a log") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{where}: cannot read it ({exc})") from None
    if not rows or tuple(c.strip() for c in rows[0]) != HEADER:
        raise ValueError(f"{where}: the header must be {','.join(HEADER)}")
    body = rows[1:]
    if len(body) < min_rows:
        raise ValueError(f"{where}: too short ({len(body)} rows; at least {min_rows})")
    data = np.empty((len(body), 6))
    for i, row in enumerate(body, start=2):
        if len(row) != 6:
            raise ValueError(f"{where}: line {i} has {len(row)} values, expected 6")
        for j, cell in enumerate(row):
            try:
                v = float(cell)
            except ValueError:
                raise ValueError(f"{where}: line {i}: {HEADER[j]} {cell!r} is not a number") from None
            if not math.isfinite(v) or (1 <= j <= 3 and v != round(v)):
                kind = "an integer count" if 1 <= j <= 3 else "a finite number"
                raise ValueError(f"{where}: line {i}: {HEADER[j]} {cell!r} is not {kind}")
            data[i - 2, j] = v
    steps = np.diff(data[:, 0])
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0)) + 3
        raise ValueError(f"{where}: line {i}: time does not increase")
    tick = float(np.median(steps))
    if np.any(steps > 1.5 * tick):
        i = int(np.argmax(steps > 1.5 * tick))
        raise ValueError(f"{where}: a gap in t after t = {data[i, 0]:g} s "
                         f"({steps[i]:g} s, the tick is {tick:g} s)")
    return Log(Path(path).name, data[:, 0], data[:, 1:4].astype(np.int64), data[:, 4:6])
