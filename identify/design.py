"""What a flight will tell the fit, before it flies: each group's expected standard error.

Along the commands, the state and inputs are those of the flat outputs' flags
(:func:`heli3dof.flat_maps.reverse`, the paper's model with the controller's ``epsilon, Omega2``),
the voltages those of the inputs through the gains ``a, b``, the accelerations those of the
``quanser_full`` model at the nominal values (so the rows hold exactly). The noise is the
encoders' rounding, ``step / sqrt(12)`` per angle, through the fit's kernels into each
equation's measured side (the second-derivative kernel of ``--smooth`` convolved with the
smoothing of ``--window``), thinned as the fit thins its rows, with the same correlation
inflation. The covariance of the groups is then ``(A^T W A)^-1`` of the fit's weighted
least squares, and the condition number that of the column-scaled regressor.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.signal import savgol_coeffs

from identify.fit import Z95
from identify.rows import row_step, smoothed_rows, weighted
from identify.model import PARAMETERS, fit_model
from identify.signals import ORDER, window_ticks
from identify.validate import field


def _noise(steps: np.ndarray, dt: float, smooth_s: float, window: float, thin: int):
    """Per-equation sigma of the measured side, and the inflation of its correlation."""
    k2 = savgol_coeffs(window_ticks(smooth_s, dt), ORDER, deriv=2, delta=dt, use="conv")
    k0 = savgol_coeffs(window_ticks(window, dt), ORDER, deriv=0, use="conv")
    kernel = np.convolve(k2, k0)
    sigma = steps / math.sqrt(12.0) * float(np.sqrt(kernel @ kernel))
    auto = np.correlate(kernel, kernel, mode="full")[len(kernel) - 1:] / float(kernel @ kernel)
    lags = auto[::thin][1:]
    inflation = 1.0 + 2.0 * float(np.sum(lags[lags > 0]))
    return sigma, inflation


def expected(reference: np.ndarray, dt: float, nominal: dict, counts, smooth_s: float = 0.2,
             window: float = 1.0) -> dict:
    """Expected errors of a flight of flat-output commands ``reference`` (N, 10) per tick.

    Args:
        nominal: ``PARAMETERS`` by name (the model the flight is flown on).
        counts: Encoder counts per revolution (travel, elevation, roll).

    Returns:
        ``{"groups": [(name, value, sd)], "parameters": [(name, value, sd)], "condition": c}``.
    """
    from heli3dof.flat_maps import reverse

    x, u = reverse((reference[:, :5].T, reference[:, 5:].T),
                   {"epsilon": nominal["epsilon"], "Omega2": nominal["Omega2"]})
    x, u = x.T, u.T
    w = np.stack([(u[:, 0] / nominal["a"] + u[:, 1] / nominal["b"]) / 2,
                  (u[:, 0] / nominal["a"] - u[:, 1] / nominal["b"]) / 2], axis=1)
    qdd = field(x, w, nominal)[:, [1, 3, 5]]
    fm = fit_model()
    rows = smoothed_rows(fm.regressor(x, qdd, w), dt, window)
    steps = 2 * math.pi / np.asarray(counts, float)
    sigma, inflation = _noise(steps, dt, smooth_s, window, row_step(dt, window))
    A, _ = weighted(rows, sigma)
    norm = np.sqrt(np.sum(A * A, axis=0))
    sv = np.linalg.svd(A / np.where(norm > 0, norm, 1.0), compute_uv=False)
    cov = np.linalg.pinv(A.T @ A) * inflation
    p = np.array([nominal[n] for n in PARAMETERS])
    g = fm.groups(p)
    jac = fm.jacobian(p)
    pcov = np.linalg.pinv(jac.T @ np.linalg.pinv(cov) @ jac)
    return {"groups": [(n, float(v), float(math.sqrt(c))) for n, v, c in
                       zip(fm.names, g, np.diag(cov))],
            "parameters": [(n, float(v), float(math.sqrt(max(c, 0.0)))) for n, v, c in
                           zip(PARAMETERS, p, np.diag(pcov))],
            "condition": float(sv[0] / sv[-1]) if sv[-1] > 0 else math.inf}


def lines(e: dict) -> list[str]:
    """What the simulator prints before it flies the excitation."""
    out = [f"excitation: expected from the encoders' rounding alone (heli3dof-identify's "
           f"kernels): condition number {e['condition']:.3g}; 95 % half-widths:"]
    out += [f"  group {n:18s} {v: .5g} +- {Z95 * sd:.3g} ({100 * Z95 * sd / abs(v):.2g} %)"
            if v else f"  group {n:18s} {v: .5g} +- {Z95 * sd:.3g}" for n, v, sd in e["groups"]]
    out += [f"  {n:24s} {v: .5g} +- {Z95 * sd:.3g}" for n, v, sd in e["parameters"]]
    return out
