"""Command signals with their time derivatives: raw step, smooth step, sinusoid.

Every signal has ``derivatives(t, order)``, returning an array of shape
``(order + 1,) + shape(t)`` with the value and derivatives ``1 .. order``.
The two-timescale law needs derivatives 0..4 of each flat-output command
(``ref`` of the interface contract); Remark 3 needs a few more (see
:mod:`sim.model.remark3`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.polynomial import Polynomial
from numpy.polynomial.polynomial import polyval


class Signal(Protocol):
    """A scalar command signal that can be differentiated any number of times."""

    def derivatives(self, t: np.ndarray | float, order: int) -> np.ndarray:
        """Returns the value and derivatives 1..order at time(s) ``t``."""
        ...


@dataclass(frozen=True)
class Step:
    """Raw step of the paper's Figs. 2-3: ``amplitude`` for ``t >= t0``, 0 before.

    All derivatives are zero (the impulse at ``t0`` is not represented), which
    is what the paper feeds the law.
    """

    amplitude: float
    t0: float = 0.0

    def derivatives(self, t: np.ndarray | float, order: int) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        out = np.zeros((order + 1,) + t.shape)
        out[0] = np.where(t >= self.t0, self.amplitude, 0.0)
        return out


@dataclass(frozen=True)
class SmoothStep:
    """Smooth step prefilter: a polynomial transition from 0 to ``amplitude``.

    The transition on ``[t0, t0 + duration]`` is the degree ``2m + 1``
    polynomial (``m = smoothness``) whose derivatives 1..m vanish at both ends,
    so the signal is ``m`` times continuously differentiable. ``m = 4`` (degree
    9) gives the continuous 4th derivative the law needs.
    """

    amplitude: float
    duration: float
    t0: float = 0.0
    smoothness: int = 4
    _coeffs: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not (self.duration > 0.0 and math.isfinite(self.duration)):
            raise ValueError(f"smooth step duration must be > 0, got {self.duration!r}")
        if self.smoothness < 1:
            raise ValueError(f"smoothness must be >= 1, got {self.smoothness!r}")
        m = self.smoothness
        bump = Polynomial([0.0, 1.0]) ** m * Polynomial([1.0, -1.0]) ** m
        ramp = bump.integ()
        ramp = ramp / ramp(1.0)
        derivs = [ramp.deriv(k).coef for k in range(2 * m + 2)]
        object.__setattr__(self, "_coeffs", tuple(derivs))

    def derivatives(self, t: np.ndarray | float, order: int) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        tau = (t - self.t0) / self.duration
        inside = (tau > 0.0) & (tau < 1.0)
        out = np.zeros((order + 1,) + t.shape)
        tau = np.clip(tau, 0.0, 1.0)
        for k in range(min(order + 1, len(self._coeffs))):
            scale = self.amplitude / self.duration**k
            out[k] = np.where(inside, scale * polyval(tau, self._coeffs[k]), 0.0)
        out[0] = np.where(tau >= 1.0, self.amplitude, out[0])
        return out


@dataclass(frozen=True)
class Sine:
    """``offset + amplitude * sin(omega t + phase)`` (the paper's Figs. 4-6)."""

    offset: float
    amplitude: float
    omega: float
    phase: float = 0.0

    def derivatives(self, t: np.ndarray | float, order: int) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        arg = self.omega * t + self.phase
        s, c = np.sin(arg), np.cos(arg)
        cycle = (s, c, -s, -c)  # d/d(arg) of sin, repeating with period 4
        out = np.stack([self.amplitude * self.omega**k * cycle[k % 4] for k in range(order + 1)])
        out[0] += self.offset
        return out


@dataclass(frozen=True)
class SineSum:
    """``(offset + sum_k a_k sin(omega_k t)) e(t)``: ``terms`` are ``(a_k, omega_k)`` pairs,
    ``e`` the smooth step from 0 to 1 over ``ramp`` s (:class:`SmoothStep`), so the signal
    and its four derivatives start at 0 (a flight from rest)."""

    offset: float
    terms: tuple[tuple[float, float], ...]
    ramp: float = 10.0

    def derivatives(self, t: np.ndarray | float, order: int) -> np.ndarray:
        s = sum(Sine(0.0, a, w).derivatives(t, order) for a, w in self.terms)
        s[0] += self.offset
        e = SmoothStep(1.0, self.ramp).derivatives(t, order)
        return np.stack([sum(math.comb(n, k) * s[k] * e[n - k] for k in range(n + 1))
                         for n in range(order + 1)])       # Leibniz: (s e)^(n)


def stack_reference(psib: np.ndarray, thb: np.ndarray) -> np.ndarray:
    """Packs derivatives 0..4 of (psib_c, thb_c), shapes (>=5, N), into ``ref`` (N, 10)."""
    return np.concatenate([psib[:5], thb[:5]]).T


def stack_command(psi: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Packs derivatives 0..2 of (psi_c, theta_c), shapes (>=3, N), into ``cmd`` (N, 6)."""
    return np.concatenate([psi[:3], theta[:3]]).T
