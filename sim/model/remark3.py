"""Remark 3: original-output commands (psi_c, theta_c) -> flat-output commands.

In steady state the roll angle is ``phi_ss = atan(-psib_c'' / (thb_c'' + Omega2))``
and Eqs. 11-12 give ``psib_c = psi_c - eps sin(phi_ss)``,
``thb_c = theta_c + eps cos(phi_ss)``. Since ``phi_ss`` depends on the flat
command itself, the map is a fixed point: iteration 0 uses ``psi_c''`` and
``theta_c''`` in place of ``psib_c''`` and ``thb_c''`` (the paper's
approximation); each further iteration substitutes the previous estimate.

The derivatives 0..4 the law needs are propagated exactly with truncated
Taylor-series arithmetic. Each iteration consumes two orders, so the commands
must provide derivatives ``0 .. 6 + 2 * iterations``.
"""
from __future__ import annotations

from math import factorial

import numpy as np


# Truncated Taylor series are lists of coefficients c_k = f^(k) / k!; each
# coefficient is a float (one time instant: fast scalar arithmetic inside the
# integrator) or an array over time instants.
Series = list


def _mul(a: Series, b: Series) -> Series:
    """Product of two truncated Taylor series."""
    return [sum(a[j] * b[k - j] for j in range(k + 1)) for k in range(len(a))]


def _div(a: Series, b: Series) -> Series:
    """Quotient a / b of truncated Taylor series (b[0] != 0)."""
    q: Series = []
    for k in range(len(a)):
        q.append((a[k] - sum(b[j] * q[k - j] for j in range(1, k + 1))) / b[0])
    return q


def _sqrt(a: Series) -> Series:
    """Square root of a truncated Taylor series with a positive constant term."""
    r: Series = [a[0] ** 0.5]
    for k in range(1, len(a)):
        r.append((a[k] - sum(r[j] * r[k - j] for j in range(1, k))) / (2.0 * r[0]))
    return r


def _taylor(derivs) -> Series:
    return [d / factorial(k) for k, d in enumerate(derivs)]


def _derivs(taylor: Series) -> Series:
    return [c * factorial(k) for k, c in enumerate(taylor)]


def flat_commands(
    psi_c: np.ndarray,
    theta_c: np.ndarray,
    epsilon: float,
    Omega2: float,
    iterations: int = 1,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Converts original-output commands to flat-output commands (Remark 3).

    Args:
        psi_c: Derivatives 0..K of the yaw command, shape ``(K + 1, N)``.
        theta_c: Derivatives 0..K of the pitch command, same shape.
        epsilon: Plant epsilon.
        Omega2: Omega^2 in rad/s^2.
        iterations: Fixed-point refinements of ``phi_ss`` (0 = paper's approximation).

    Returns:
        ``(psib_c, thb_c, phi_ss)``: derivatives 0..4 of both flat commands,
        shape ``(5, N)``, and the predicted steady-state roll angle, shape ``(N,)``.

    Raises:
        ValueError: Too few derivatives for the requested iterations, or a
            nonpositive ``theta_c'' + Omega2`` (no thrust direction defined).
    """
    psi_c, theta_c = np.asarray(psi_c, float), np.asarray(theta_c, float)
    need = 7 + 2 * iterations
    if iterations < 0 or len(psi_c) < need or len(theta_c) < need:
        raise ValueError(f"Remark 3 with {iterations} iteration(s) needs derivatives 0..{need - 1}")
    scalar = psi_c.shape[1:] == (1,)  # one instant: plain floats are ~20x faster
    unpack = (lambda v: [float(c[0]) for c in v]) if scalar else list
    psi_t, theta_t = _taylor(unpack(psi_c[:need])), _taylor(unpack(theta_c[:need]))
    psib, thb = _derivs(psi_t), _derivs(theta_t)  # derivatives of the current estimate
    for _ in range(iterations + 1):
        b = _taylor(psib[2:])  # series of psib_c''
        a = _taylor(thb[2:])  # series of thb_c'' + Omega2
        a[0] = a[0] + Omega2
        if np.any(np.asarray(a[0]) <= 0.0):
            raise ValueError("Remark 3: theta_c'' + Omega2 must stay positive")
        r = _sqrt([x + y for x, y in zip(_mul(a, a), _mul(b, b))])
        sin_ss, cos_ss = _div(b, r), _div(a, r)  # sin(phi_ss) = -b/r, cos(phi_ss) = a/r
        psib = _derivs([p + epsilon * s for p, s in zip(psi_t, sin_ss)])  # psi_c - eps sin
        thb = _derivs([t + epsilon * c for t, c in zip(theta_t, cos_ss)])  # theta_c + eps cos
        phi_ss = np.arctan2(-np.asarray(b[0]), np.asarray(a[0]))
    if scalar:
        return np.array(psib[:5]).reshape(5, 1), np.array(thb[:5]).reshape(5, 1), phi_ss.reshape(1)
    return np.stack(psib[:5]), np.stack(thb[:5]), phi_ss
