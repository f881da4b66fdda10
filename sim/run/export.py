"""``--out`` of ``simulate``: the sampled run as CSV or NPZ; ``--log-out``: the log format.

Columns: ``t``, the state ``psi, psi_dot, theta, theta_dot, phi, phi_dot``,
the applied ``u_s, u_d`` and ``err_psib, err_thb`` (flat output minus command, rad).
The log (:mod:`heli3dof.logfile`, what ``heli3dof-identify`` reads) has one row per
control tick: the encoder counts of the plant's angles, zero at the start, and the
voltages of the inputs as the law wrote them (before any rotor lag).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from heli3dof.csvfile import write_csv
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
        write_csv(path, COLUMNS, data)
    else:
        np.savez(path, **{name: data[:, i] for i, name in enumerate(COLUMNS)})
    return path


def write_log(r: SimResult, path: str | Path, physical, counts_per_rev) -> Path:
    """Writes the run in the log format (see the module docstring).

    Raises:
        ValueError: The run has non-finite inputs (it lost control): no log is written.
    """
    from heli3dof import generated
    from heli3dof.logfile import counts_of, write_log as write

    u = r.u_written if r.u_written is not None else r.u
    bad = ~np.all(np.isfinite(u), axis=1) | ~np.all(np.isfinite(r.x), axis=1)
    if bad.any():
        raise ValueError(f"--log-out {path}: the run has no finite state or input after "
                         f"t = {r.t[int(np.argmax(bad))]:g} s: no log written")
    volts = generated.voltages(u, np.asarray(physical, float))
    write(path, r.t, counts_of(r.x[:, [0, 2, 4]], counts_per_rev), volts)
    return Path(path)
