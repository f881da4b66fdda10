"""Figures of merit of one sampled closed-loop run, written out from the state alone.

Shared by the simulation page's study (:mod:`studies.sim_docs`) and tests/test_sim.py:
they read the sampled state, command and parameters of a :class:`sim.run.result.SimResult`
and never call the law's code, so they check what the law does, not how.
"""
from __future__ import annotations

import numpy as np


def slow_errors(run) -> np.ndarray:
    """(ebar3, ebar4, ebar5, ebar6) of Eqs. 32-35 from the sampled state, written out here
    (Eqs. 62-65 on the slow manifold, valid once the fast pitch errors have vanished)."""
    psi, psid, _, _, phi, phid = run.x.T
    eps, om2 = run.p[0], run.p[1]
    pb, tb = run.ref[:, :5].T, run.ref[:, 5:].T
    a, t, c = tb[2] + om2, np.tan(phi), np.cos(phi)
    return np.stack([psi - eps * np.sin(phi) - pb[0], psid - eps * c * phid - pb[1],
                     -a * t - pb[2], -tb[3] * t - a * phid / c**2 - pb[3]], axis=1)


def linear_chain_defect(run, t1: float = 6.0, t2: float = 10.0) -> float:
    """max |ebar3(t) - [exp(A (t - t1)) ebar(t1)]_1| over [t1, t2], A the companion matrix of
    s^4 + k6 s^3 + k5 s^2 + k4 s + k3 (Eqs. 36-39): how far the simulated yaw error departs
    from the linear error chain the law must produce. Independent of the law's code.

    Raises:
        ValueError: Fewer than two output samples in [t1, t2].
    """
    from scipy.linalg import expm
    k3, k4, k5, k6 = run.p[5:]
    a = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1], [-k3, -k4, -k5, -k6]], dtype=float)
    sel = np.flatnonzero((run.t >= t1 - 1e-9) & (run.t <= t2 + 1e-9))
    if sel.size < 2:
        raise ValueError(f"the window [{t1:g}, {t2:g}] s holds fewer than two output samples")
    e = slow_errors(run)[sel]
    step = expm(a * (run.t[sel[1]] - run.t[sel[0]]))     # uniform output grid
    pred, worst = e[0], 0.0
    for row in e[1:]:
        pred = step @ pred
        worst = max(worst, abs(pred[0] - row[0]))
    return worst


def settling_time(t: np.ndarray, e: np.ndarray, tol: float) -> float:
    """Last time |e| exceeds tol (0 when it never does)."""
    above = np.nonzero(np.abs(e) > tol)[0]
    return float(t[above[-1]]) if above.size else 0.0


def window_max(t: np.ndarray, e: np.ndarray, t1: float, t2: float) -> float:
    """max |e| over the samples with t1 <= t <= t2."""
    sel = (t >= t1 - 1e-9) & (t <= t2 + 1e-9)
    return float(np.max(np.abs(e[sel])))
