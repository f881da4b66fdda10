"""``--out`` of ``simulate``: the sampled run as CSV or NPZ.

Columns: ``t``, the state ``psi, psi_dot, theta, theta_dot, phi, phi_dot``,
the applied ``u_s, u_d`` and ``err_psib, err_thb`` (flat output minus command, rad).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from sim.run.result import SimResult

COLUMNS = ("t", "psi", "psi_dot", "theta", "theta_dot", "phi", "phi_dot", "u_s", "u_d",
           "err_psib", "err_thb")


def table(r: SimResult) -> np.ndarray:
    """The run as an (N, 11) array in the order of ``COLUMNS``."""
    return np.column_stack([r.t, r.x, r.u, r.flat_error])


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


def write_run(r: SimResult, path: str | Path) -> Path:
    """Writes ``path`` (.csv or .npz, by its suffix).

    Raises:
        ValueError: Another suffix.
    """
    path = Path(path)
    if path.suffix not in (".csv", ".npz"):
        raise ValueError(f"--out {path}: the file name must end in .csv or .npz")
    path.parent.mkdir(parents=True, exist_ok=True)
    data = table(r)
    if path.suffix == ".csv":
        write_csv(path, COLUMNS, data)
    else:
        np.savez(path, **{name: data[:, i] for i, name in enumerate(COLUMNS)})
    return path
