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
        np.savetxt(path, data, delimiter=",", header=",".join(COLUMNS), comments="", fmt="%.17g")
    else:
        np.savez(path, **{name: data[:, i] for i, name in enumerate(COLUMNS)})
    return path
