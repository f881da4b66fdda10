"""Error measure and assertion shared by the cross-check tests.

Error of an entry: |got - ref| / max(1, |ref|): relative for |ref| >= 1, absolute
below (the inputs u_s, u_d are rad/s^2 of order 1; near a zero crossing a purely
relative error measures only the cancellation in the reference).
"""
from __future__ import annotations

import numpy as np


def rel_err(got, ref) -> np.ndarray:
    """Entry-wise |got - ref| / max(1, |ref|)."""
    got, ref = np.asarray(got, float), np.asarray(ref, float)
    return np.abs(got - ref) / np.maximum(1.0, np.abs(ref))


def assert_close(got, ref, tol: float) -> float:
    """Same shape, all finite, and :func:`rel_err` <= ``tol``; returns the max error."""
    got, ref = np.asarray(got), np.asarray(ref)
    assert got.shape == ref.shape, (got.shape, ref.shape)
    assert np.all(np.isfinite(got)), "non-finite entries in the result"
    err = rel_err(got, ref)
    assert err.max() <= tol, (f"max relative error {err.max():.3g} > {tol:g} at "
                              f"{np.unravel_index(err.argmax(), err.shape)}")
    return float(err.max())
