"""Weighted least squares of the parameter groups, the rotor-lag search, the parameters.

The rows of each log are :mod:`identify.rows`'. Each equation is weighted by its
residual variance (two passes), and the groups' covariance is inflated by the residuals'
remaining correlation (``1 + 2 sum rho_k`` over the lags where it is positive). The lag minimises the
weighted residual over ``[0, TAU_MAX]``; its variance comes from the curvature of that
cost. The parameters follow from the groups by generalized least squares in their
covariance, and their covariance from the Jacobian.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares, minimize_scalar

from identify.model import PARAMETERS, fit_model
from identify.rows import Rows, Signals, rows_of, stack, weighted

TAU_MAX = 1.0           # s, the longest rotor lag searched
#: A fit whose column-scaled regressor has a larger condition number is refused.
CONDITION_MAX = 1e4
Z95 = 1.959963984540054  # two-sided 95 % of the normal distribution


@dataclass(frozen=True)
class Fit:
    """The result.

    Attributes:
        groups: Group values (G,), ``group_cov`` their covariance, ``names`` their names.
        params: ``PARAMETERS`` values, ``param_cov`` their covariance.
        tau: The rotor lag (s), ``tau_sd`` its standard deviation.
        sigma: Residual standard deviation per equation (rad/s^2).
        condition: Condition number of the column-scaled weighted regressor.
        rows: Regressor rows used.
    """

    names: tuple[str, ...]
    groups: np.ndarray
    group_cov: np.ndarray
    params: np.ndarray
    param_cov: np.ndarray
    tau: float
    tau_sd: float
    sigma: np.ndarray
    condition: float
    rows: int

    def interval(self, name: str) -> tuple[float, float, float]:
        """``(value, low, high)`` of a parameter (or ``motor_lag``), 95 %."""
        if name == "motor_lag":
            v, sd = self.tau, self.tau_sd
        else:
            i = PARAMETERS.index(name)
            v, sd = float(self.params[i]), float(np.sqrt(self.param_cov[i, i]))
        return v, v - Z95 * sd, v + Z95 * sd


def _solve(rows: Rows, sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Weighted LS: groups, (unscaled) inverse normal matrix, weighted residual sum."""
    A, y = weighted(rows, sigma)
    scale = np.sqrt(np.sum(A * A, axis=0))
    scale[scale == 0] = 1.0
    As = A / scale
    g_s, *_ = np.linalg.lstsq(As, y, rcond=None)
    r = y - As @ g_s
    inv = np.linalg.pinv(As.T @ As) / np.outer(scale, scale)
    return g_s / scale, inv, float(r @ r)


def _residuals(rows: Rows, g: np.ndarray) -> np.ndarray:
    return rows.y - np.einsum("nkg,g->nk", rows.A, g)


def _inflation(res: np.ndarray) -> float:
    """``1 + 2 sum rho_k`` of each equation's residual (positive lags), the largest."""
    worst = 1.0
    for e in res.T:
        e = e - e.mean()
        den = float(e @ e)
        if den == 0.0:
            continue
        total = 1.0
        for k in range(1, min(50, len(e) // 4)):
            rho = float(e[:-k] @ e[k:]) / den
            if rho <= 0.0:
                break
            total += 2.0 * rho
        worst = max(worst, total)
    return worst


def groups_at(signals: list[Signals], tau: float, window: float, sigma: np.ndarray | None = None):
    """Groups, covariance, residual sigma per equation, cost, rows at lag ``tau``."""
    rows = stack([rows_of(s, tau, window) for s in signals])
    if sigma is None:
        g, _, _ = _solve(rows, np.ones(3))
        res = _residuals(rows, g)
        sigma = np.sqrt(np.mean(res**2, axis=0))
        sigma[sigma == 0] = 1.0
    g, inv, cost = _solve(rows, sigma)
    return g, inv, sigma, cost, rows


def fit(signals: list[Signals], window: float, base: np.ndarray) -> Fit:
    """The fit of the logs (``base``: starting parameters, ``PARAMETERS`` order).

    Raises:
        ValueError: The parameters cannot be recovered from the groups.
    """
    _, _, sigma, _, _ = groups_at(signals, 0.0, window)
    cost = lambda tau: groups_at(signals, tau, window, sigma)[3]  # noqa: E731
    grid = np.array([0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.75, TAU_MAX])
    costs = np.array([cost(t) for t in grid])
    i = int(np.argmin(costs))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
    tau = float(minimize_scalar(cost, bounds=(lo, hi), method="bounded",
                                options={"xatol": 1e-5}).x) if hi > lo else float(grid[i])
    g, inv, sigma, c0, rows = groups_at(signals, tau, window)
    res = _residuals(rows, g) / sigma
    infl = _inflation(res)
    dof = max(1, res.size - len(g) - 1)
    s2 = float(np.sum(res**2)) / dof * infl
    cov = inv * s2
    h = max(1e-4, 0.02 * tau)
    curv = (groups_at(signals, tau + h, window, sigma)[3] - 2 * c0
            + groups_at(signals, max(tau - h, 0.0), window, sigma)[3]) / h**2
    tau_sd = float(np.sqrt(2.0 * s2 / curv)) if curv > 0 else float("inf")
    condition = _excitation(rows, sigma)
    params, pcov = _parameters(g, cov, base)
    return Fit(fit_model().names, g, cov, params, pcov, tau, tau_sd, sigma, condition,
               len(rows.y))


def _excitation(rows: Rows, sigma: np.ndarray) -> float:
    """The condition number of the column-scaled weighted regressor.

    Raises:
        ValueError: Above :data:`CONDITION_MAX`, naming the group that leads the direction
            the logs do not excite.
    """
    A, _ = weighted(rows, sigma)
    norm = np.sqrt(np.sum(A * A, axis=0))
    names = fit_model().names
    if np.any(norm == 0):
        raise ValueError(f"not excited enough: group {names[int(np.argmin(norm))]} never "
                         f"moves in the logs")
    _, sv, vt = np.linalg.svd(A / norm, full_matrices=False)
    condition = float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf")
    if not condition < CONDITION_MAX:
        raise ValueError(f"not excited enough: the regressor's condition number is "
                         f"{condition:.3g} (at most {CONDITION_MAX:g}); the direction the "
                         f"logs miss is mostly group {names[int(np.argmax(np.abs(vt[-1])))]}")
    return condition


def _parameters(g: np.ndarray, cov: np.ndarray, base: np.ndarray):
    """Parameters whose groups match ``g`` in the metric of ``cov``, and their covariance."""
    fm = fit_model()
    w = np.linalg.cholesky(np.linalg.inv(cov))          # whitening: |w^T (g(P) - g)|
    sol = least_squares(lambda p: w.T @ (fm.groups(p) - g), base, jac=lambda p: w.T @ fm.jacobian(p),
                        method="lm", xtol=1e-14, ftol=1e-14)
    jac = fm.jacobian(sol.x)
    info = jac.T @ np.linalg.inv(cov) @ jac
    if np.linalg.matrix_rank(info) < len(PARAMETERS):
        raise ValueError("the groups do not determine every parameter")
    return sol.x, np.linalg.inv(info)
