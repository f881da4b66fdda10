"""The regressor rows of the logs, as the fit (:mod:`identify.fit`) and the flight's design
(:mod:`identify.design`) take them.

Per log: angles -> smoothed ``q, q', q''`` over a short window (the ``Signals``'
``window``, :func:`identify.signals.derivatives`), the lagged voltages smoothed by the same
kernel -> regressor rows -> both sides of every equation smoothed by one longer kernel
(``window`` of the fit) and taken every ``window / 10``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from identify.model import fit_model
from identify.signals import derivatives, lagged, smooth


@dataclass(frozen=True)
class Rows:
    """Stacked regressor rows of the logs: ``A`` (n, 3, G), ``y`` (n, 3)."""

    A: np.ndarray
    y: np.ndarray


@dataclass(frozen=True)
class Signals:
    """One log's smoothed state and accelerations (``window``: the smoothing, s) and its
    voltages, per tick."""

    dt: float
    window: float
    x: np.ndarray
    qdd: np.ndarray
    volts: np.ndarray
    stop: int | None = None   # rows from here on are not fitted (held out)


def prepare(q: np.ndarray, volts: np.ndarray, dt: float, window: float) -> Signals:
    """Smoothed state ``(psi, psi', theta, theta', phi, phi')`` and ``q''`` of angles ``q``."""
    s, sd, sdd = derivatives(q, dt, window)
    x = np.stack([s[:, 0], sd[:, 0], s[:, 1], sd[:, 1], s[:, 2], sd[:, 2]], axis=1)
    return Signals(dt, window, x, sdd, np.asarray(volts, float))


def row_step(dt: float, window: float) -> int:
    """Ticks between the rows the fit keeps: ``window / 10``."""
    return max(1, int(round(window / (10 * dt))))


def smoothed_rows(m: np.ndarray, dt: float, window: float, stop: int | None = None) -> Rows:
    """Regressor matrices ``m`` (N, 3, G + 1) per tick, both sides smoothed by the fit's
    kernel, without the ends (one-sided fits) and the held-out part from ``stop``, every
    ``window / 10``."""
    m = smooth(m, dt, window)
    n = len(m) if stop is None else stop
    edge = int(round(window / dt))
    keep = slice(edge, n - edge, row_step(dt, window))
    return Rows(m[keep, :, :-1], m[keep, :, -1])


def rows_of(sig: Signals, tau: float, window: float) -> Rows:
    """The regressor rows of one log at lag ``tau``, both sides smoothed, thinned."""
    w = smooth(lagged(sig.volts, sig.dt, tau), sig.dt, sig.window)   # the angles' kernel
    return smoothed_rows(fit_model().regressor(sig.x, sig.qdd, w), sig.dt, window, sig.stop)


def stack(parts: list[Rows]) -> Rows:
    return Rows(np.concatenate([p.A for p in parts]), np.concatenate([p.y for p in parts]))


def weighted(rows: Rows, sigma: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The stacked equations, each divided by its residual sigma: ``A`` (3 n, G), ``y``."""
    return ((rows.A / sigma[None, :, None]).reshape(-1, rows.A.shape[2]),
            (rows.y / sigma[None, :]).ravel())
