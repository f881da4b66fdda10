"""CSV files of numbers (stdlib and NumPy only): the simulator's runs and sweeps, and logs."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def write_csv(path: Path, columns: list[str] | tuple[str, ...], data: np.ndarray,
              integers: frozenset[str] | set[str] = frozenset()) -> Path:
    """``data`` under a header of ``columns``, each value in its shortest form that reads
    back to the same double (``0.1``, not ``0.10000000000000001``); ``integers`` as ints."""
    ints = [c in integers for c in columns]
    lines = [",".join(columns)]
    for row in np.asarray(data, dtype=float).tolist():
        lines.append(",".join(str(int(v)) if i and v == v else repr(v) for v, i in zip(row, ints)))
    path.write_text("\n".join(lines) + "\n")
    return path
