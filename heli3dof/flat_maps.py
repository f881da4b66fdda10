"""The flat outputs' maps of the paper's plant (Eqs. 11-12), NumPy only.

``psib = psi - epsilon sin(phi)``, ``thb = theta + epsilon cos(phi)``. With
``ubar_s = u_s - epsilon phi'^2`` (Eq. 17), ``psib'' = -ubar_s sin(phi)`` and
``thb'' = ubar_s cos(phi) - Omega2``: the flag ``(z, z', ..., z'''')`` of both
outputs gives ``phi``, ``ubar_s`` (second derivatives), ``phi'``, ``ubar_s'``
(third) and ``phi'' = u_d``, ``ubar_s''`` (fourth), hence state and input
(:func:`reverse`, exact wherever ``ubar_s > 0``).

The flag needs ``u_s'`` and ``u_s''``, which a state and an input do not
hold: :func:`forward` takes them as 0, and ``u_d' = 0`` (exact at rest and
at the hover points ``fs.point_to_point`` joins; ``reverse(forward(x, u))`` is
``(x, u)`` for every ``x``, ``u``). :mod:`heli3dof.flat` makes them a python-control
``FlatSystem``.
"""
from __future__ import annotations

from typing import Mapping

import numpy as np

from heli3dof.parameters import LAB


def forward(x: np.ndarray, u: np.ndarray, params: Mapping[str, float]) -> list[np.ndarray]:
    """``[psib, psib', ..., psib''''], [thb, ..., thb'''']`` (``u_s' = u_s'' = u_d' = 0``)."""
    eps = params.get("epsilon", LAB["epsilon"])
    omega2 = params.get("Omega2", LAB["Omega2"])
    psi, psi_d, theta, theta_d, phi, phi_d = x
    s, c = np.sin(phi), np.cos(phi)
    ubar = u[0] - eps * phi_d**2
    phi_dd = u[1]
    ubar_d = -2 * eps * phi_d * phi_dd
    ubar_dd = -2 * eps * phi_dd**2
    r = ubar_dd - ubar * phi_d**2
    q = 2 * ubar_d * phi_d + ubar * phi_dd
    return [np.array([psi - eps * s, psi_d - eps * phi_d * c, -ubar * s,
                      -(ubar_d * s + ubar * phi_d * c), -(r * s + q * c)]),
            np.array([theta + eps * c, theta_d - eps * phi_d * s, ubar * c - omega2,
                      ubar_d * c - ubar * phi_d * s, r * c - q * s])]


def reverse(zflag, params: Mapping[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """State and input from the flags of ``psib`` and ``thb`` (derivatives 0..4)."""
    eps = params.get("epsilon", LAB["epsilon"])
    omega2 = params.get("Omega2", LAB["Omega2"])
    zp, zt = (np.asarray(z, dtype=float) for z in zflag)
    phi = np.arctan2(-zp[2], zt[2] + omega2)
    ubar = np.hypot(zp[2], zt[2] + omega2)
    s, c = np.sin(phi), np.cos(phi)
    ubar_d = zt[3] * c - zp[3] * s
    phi_d = -(zp[3] * c + zt[3] * s) / ubar
    q = -(zp[4] * c + zt[4] * s)
    phi_dd = (q - 2 * ubar_d * phi_d) / ubar
    x = np.array([zp[0] + eps * s, zp[1] + eps * phi_d * c,
                  zt[0] - eps * c, zt[1] + eps * phi_d * s, phi, phi_d])
    return x, np.array([ubar + eps * phi_d**2, phi_dd])
