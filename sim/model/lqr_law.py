"""The LQR law with integral action as a batched stateful law (its design: :mod:`sim.model.lqr`).

``u, z_dot = lqr_controller(x, z, ref, p)`` with the law's ``p = (epsilon, Omega2,
K)`` (18 entries, ``K`` (2, 8) row-major, from :func:`sim.model.lqr.law_rows`):
``u = (Omega2, 0) - K (x - x_c, z)`` and ``z_dot = (psi - psib_c, theta - thb_c)``,
where ``x_c = (psib_c, psib_c', thb_c, thb_c', 0, 0)`` is taken from the 10-entry
flat-output command ``ref`` (entries 0, 1, 5, 6). Like the generated functions,
every argument is one vector or a batch of rows, a non-finite entry or result
raises ValueError, and :func:`lqr_controller_status` gives the C status bits per row.
"""
from __future__ import annotations

import numpy as np

from heli3dof.generated import E_NONFINITE, E_OVERFLOW, E_PARAM

P_NAMES = ("epsilon", "Omega2", *(f"K_{u}_{e}" for u in ("s", "d") for e in
                                  ("psi", "psi_dot", "theta", "theta_dot", "phi", "phi_dot",
                                   "z_psi", "z_theta")))
_SIZES = (("x", 6), ("z", 2), ("ref", 10), ("p", len(P_NAMES)))


def _rows(*args) -> tuple[list[np.ndarray], bool]:
    """The arguments as (N, k) arrays of one N, and whether any was a batch."""
    arrays = [np.asarray(a, dtype=float) for a in args]
    for a, (name, size) in zip(arrays, _SIZES):
        if a.ndim not in (1, 2) or a.shape[-1] != size:
            raise ValueError(f"lqr_controller: {name} must be ({size},) or (N, {size}), "
                             f"got shape {a.shape}")
    n = {len(a) for a in arrays if a.ndim == 2}
    if len(n) > 1:
        raise ValueError(f"lqr_controller: the batches have different row counts {sorted(n)}")
    rows = n.pop() if n else 1
    return [np.broadcast_to(np.atleast_2d(a), (rows, a.shape[-1])) for a in arrays], \
        any(a.ndim == 2 for a in arrays)


def _law(x, z, ref, p) -> tuple[np.ndarray, np.ndarray]:
    xc = np.zeros_like(x)
    xc[:, [0, 1, 2, 3]] = ref[:, [0, 1, 5, 6]]
    e = np.concatenate([x - xc, z], axis=1)
    k = p[:, 2:].reshape(-1, 2, 8)
    with np.errstate(all="ignore"):
        u = np.column_stack([p[:, 1], np.zeros(len(p))]) - np.einsum("rij,rj->ri", k, e)
    return u, np.column_stack([x[:, 0] - ref[:, 0], x[:, 2] - ref[:, 5]])


def lqr_controller(x, z, ref, p) -> tuple[np.ndarray, np.ndarray]:
    """``(u, z_dot)``, each (2,) or (N, 2).

    Raises:
        ValueError: A wrong shape, a non-finite entry, Omega2 <= 0 or an overflowed result.
    """
    (x, z, ref, p), batched = _rows(x, z, ref, p)
    bits = _bits(x, z, ref, p)
    if np.any(bits):
        what = {E_NONFINITE: "a non-finite entry", E_PARAM: "Omega2 <= 0",
                E_OVERFLOW: "an overflowed result"}[int(bits[np.flatnonzero(bits)[0]])]
        raise ValueError(f"lqr_controller: {what} (status {int(np.bitwise_or.reduce(bits))})")
    u, z_dot = _law(x, z, ref, p)
    return (u, z_dot) if batched else (u[0], z_dot[0])


def _bits(x, z, ref, p) -> np.ndarray:
    finite = np.all(np.isfinite(np.concatenate([x, z, ref, p], axis=1)), axis=1)
    safe = [np.where(finite[:, None], a, 0.0) for a in (x, z, ref, p)]
    u, _ = _law(*safe)
    bits = np.where(safe[3][:, 1] > 0.0, 0, E_PARAM)
    bits = np.where((bits == 0) & ~np.all(np.isfinite(u), axis=1), E_OVERFLOW, bits)
    return np.where(finite, bits, E_NONFINITE)


def lqr_controller_status(x, z, ref, p):
    """C-style status bits of :func:`lqr_controller` per row (int array, or int for one
    vector): ``E_NONFINITE`` for a non-finite input, ``E_PARAM`` for Omega2 <= 0,
    ``E_OVERFLOW`` for a non-finite result."""
    (x, z, ref, p), batched = _rows(x, z, ref, p)
    bits = _bits(x, z, ref, p)
    return bits if batched else int(bits[0])
