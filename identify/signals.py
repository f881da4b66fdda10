"""Smoothing, differentiation and the rotor lag, on signals sampled at one tick.

Encoder angles are staircases: a finite difference of one count over one tick is a
spike. :func:`derivatives` fits a cubic to a window of ``window`` seconds about each
sample (Savitzky-Golay), so a count step moves each derivative by a bounded amount
spread over the window instead of a spike. :func:`smooth` is the same kernel's
zero-th derivative: the fit applies it to both sides of each equation, which keeps the
equations exact for the smoothed signals.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.signal import fftconvolve, savgol_coeffs, savgol_filter

#: The polynomial order of the Savitzky-Golay fits.
ORDER = 3


def window_ticks(window: float, dt: float) -> int:
    """An odd number of ticks covering ``window`` s (at least ``ORDER + 2``)."""
    n = max(ORDER + 2, int(round(window / dt)))
    return n if n % 2 else n + 1


def _apply(a: np.ndarray, n: int, deriv: int, dt: float) -> np.ndarray:
    """The Savitzky-Golay kernel (``n`` ticks, derivative ``deriv``) along axis 0, by FFT;
    the first and last ``n // 2`` samples are those of the one-sided fits."""
    a = np.asarray(a, float)
    kernel = savgol_coeffs(n, ORDER, deriv=deriv, delta=dt, use="conv")
    shape = (-1,) + (1,) * (a.ndim - 1)
    out = fftconvolve(a, kernel.reshape(shape), mode="same", axes=0)
    h = n // 2
    if len(a) > n:
        for sl in (slice(0, n), slice(len(a) - n, len(a))):
            edge = savgol_filter(a[sl], n, ORDER, deriv=deriv, delta=dt, axis=0, mode="interp")
            if sl.start == 0:
                out[:h] = edge[:h]
            else:
                out[len(a) - h:] = edge[n - h:]
    return out


def derivatives(q: np.ndarray, dt: float, window: float) -> tuple[np.ndarray, ...]:
    """``(q, q', q'')`` smoothed over ``window`` s, along axis 0."""
    n = window_ticks(window, dt)
    return tuple(_apply(q, n, k, dt) for k in range(3))


def smooth(a: np.ndarray, dt: float, window: float) -> np.ndarray:
    """The smoothing kernel of :func:`derivatives` applied along axis 0."""
    return _apply(a, window_ticks(window, dt), 0, dt)


def lagged(volts: np.ndarray, dt: float, tau: float) -> np.ndarray:
    """The voltages the rotors act on at each tick, ``w' = (V - w) / tau`` with ``V`` held
    over each tick (exact), ``w`` starting at 0 (the rotors were off before the log's first
    tick); ``tau = 0``: ``V`` itself."""
    if tau <= 0.0:
        return np.asarray(volts, float).copy()
    a = math.exp(-dt / tau)
    from scipy.signal import lfilter

    v = np.asarray(volts, float)
    # w_k = a w_{k-1} + (1 - a) V_{k-1}, w_0 = 0
    return lfilter([0.0, 1.0 - a], [1.0, -a], v, axis=0)
