"""Hand-written NumPy reference of the comparison controllers (dynamic extension, integral action).

Written by hand from the formulas (no SymPy, no CasADi). Paper's plant only:
psib = psi - eps sin(phi), thb = theta + eps cos(phi) (Eqs. 11-12),
psib'' = -ubar_s sin(phi), thb'' = ubar_s cos(phi) - Om2 (Eqs. 14-15).
Inputs as in ref_numpy: rows (N, k) or single vectors; nothing raises; statuses
follow the C semantics (outputs zero for bits 1, 8 and 16).
"""
import numpy as np
from numpy.typing import ArrayLike, NDArray

from studies.reference.ref_numpy import E_NONFINITE, E_PARAM, GAIN_MAX, _law, _rows

UBAR_MIN = 1e-2  # |ubar_s| floor of the dynamic extension (status bit 64)
E_UBAR_S = 64


def _finite(*arrays: NDArray) -> NDArray:
    return np.all([np.isfinite(a).all(1) for a in arrays], axis=0)


def _bad_gains(g: NDArray) -> NDArray:
    """Rows with a gain outside (0, GAIN_MAX] (E_PARAM)."""
    return ~np.all((g > 0) & (g <= GAIN_MAX), axis=1)


def dynext_params_check(p: ArrayLike) -> NDArray:
    """The dynamic extension's range rule: (N,) OK or E_PARAM (a0..b3 in (0, GAIN_MAX], all finite)."""
    p = np.atleast_2d(np.asarray(p, dtype=float))
    with np.errstate(invalid="ignore"):
        return np.where(_bad_gains(p[:, 2:10]) | ~np.isfinite(p).all(1), E_PARAM, 0)


def integral_params_check(p: ArrayLike) -> NDArray:
    """The integral law's range rule: the controller's and ki_psi, ki_th in (0, GAIN_MAX]."""
    from studies.reference.ref_numpy import params_check

    p = np.atleast_2d(np.asarray(p, dtype=float))
    with np.errstate(invalid="ignore"):
        return np.where(_bad_gains(p[:, 9:11]), E_PARAM, params_check(p[:, :9]))


def _pack(single: bool, *cols: NDArray) -> NDArray:
    out = np.stack(np.broadcast_arrays(*cols), axis=-1)
    return out[0] if single else out


def dynext_controller(x: ArrayLike, xi: ArrayLike, ref: ArrayLike, p: ArrayLike):
    """Dynamic extension: returns (u (.., 2), xi_dot (.., 2), status).

    Status: E_NONFINITE alone for a NaN/Inf input, else E_UBAR_S where
    |ubar_s| < UBAR_MIN (the gains' range is :func:`dynext_params_check`'s).
    """
    single, (x, xi, r, p) = _rows(x, xi, ref, p)
    psi, psid, th, thd, phi, phid = x.T
    eps, om2 = p[:, 0], p[:, 1]
    a, b = p[:, 2:6], p[:, 6:10]
    u1, u1d = xi.T                              # ubar_s, ubar_s'
    s, c = np.sin(phi), np.cos(phi)
    # Flat outputs and their derivatives 1..3 along the extended plant.
    yaw = (psi - eps * s, psid - eps * c * phid, -u1 * s, -u1d * s - u1 * c * phid)
    pitch = (th + eps * c, thd - eps * s * phid, u1 * c - om2, u1d * c - u1 * s * phid)
    v_psi = r[:, 4] - sum(a[:, k] * (yaw[k] - r[:, k]) for k in range(4))
    v_th = r[:, 9] - sum(b[:, k] * (pitch[k] - r[:, 5 + k]) for k in range(4))
    # (psib'''', thb'''') = [[-s, -u1 c], [c, -u1 s]] (w, u_d) + drift; solve by hand.
    d = np.copysign(np.maximum(np.abs(u1), UBAR_MIN), u1)
    w = u1 * phid**2 - s * v_psi + c * v_th
    ud = -(2.0 * u1d * phid + c * v_psi + s * v_th) / d
    us = u1 + eps * phid**2                     # Eq. 13
    status = E_UBAR_S * (np.abs(u1) < UBAR_MIN)   # the gains' range is dynext_params_check's
    status = np.where(_finite(x, xi, r, p), status, E_NONFINITE)
    bad = (status == E_NONFINITE) | (status == E_PARAM)
    z = lambda v: np.where(bad, 0.0, v)  # noqa: E731
    return _pack(single, z(us), z(ud)), _pack(single, z(u1d), z(w)), status


def dynext_init(x: ArrayLike, ref: ArrayLike, p: ArrayLike):
    """Least-squares ubar_s, ubar_s' for the commanded flat-output derivatives 2 and 3."""
    single, (x, r, p) = _rows(x, ref, p)
    s, c = np.sin(x[:, 4]), np.cos(x[:, 4])
    u1 = -s * r[:, 2] + c * (r[:, 7] + p[:, 1])
    u1d = -s * r[:, 3] + c * r[:, 8]
    status = np.where(_finite(x, r, p), E_UBAR_S * (np.abs(u1) < UBAR_MIN), E_NONFINITE)
    return _pack(single, u1, u1d), status


def integral_controller(x: ArrayLike, zs: ArrayLike, ref: ArrayLike, p: ArrayLike):
    """Eqs. 55-65 with -ki_th z_th/eps1^3 in v1 and -ki_psi z_psi in v2: (u, z_dot, status).

    v1 enters u_s as (v1 + Om2)/cos(phi), v2 enters u_d with the factor
    -cos^2(phi)/(thb_c'' + Om2) (Eq. 58), so the integral terms are added to the
    plain law's output.
    """
    single, (x, zs, r, p) = _rows(x, zs, ref, p)
    with np.errstate(all="ignore"):
        _, us, ud, status = _law(x, r, p[:, :9])
    eps, om2, eps1 = p[:, 0], p[:, 1], p[:, 2]
    phi = x[:, 4]
    c = np.cos(phi)
    c_safe = np.copysign(np.maximum(np.abs(c), 1e-2), c)
    a_safe = np.maximum(r[:, 7] + om2, 1e-2)
    us = us - p[:, 10] * zs[:, 1] / eps1**3 / c_safe
    ud = ud + c_safe**2 / a_safe * p[:, 9] * zs[:, 0]
    zdot = (x[:, 0] - eps * np.sin(phi) - r[:, 0], x[:, 2] + eps * c - r[:, 5])
    status = np.where(_finite(zs), status, E_NONFINITE)
    bad = (status & (E_NONFINITE | E_PARAM)) != 0
    z = lambda v: np.where(bad, 0.0, v)  # noqa: E731
    return _pack(single, z(us), z(ud)), _pack(single, z(zdot[0]), z(zdot[1])), status


def integral_antiwindup(x: ArrayLike, zs: ArrayLike, ref: ArrayLike, p: ArrayLike,
                        u_applied: ArrayLike):
    """Conditional integration of the integral law: (z_dot, status).

    By hand: u_s carries -ki_th z_th / (eps1^3 c_safe), u_d carries
    +ki_psi c_safe^2 z_psi / a_safe, so du_s/dz_th = -ki_th / (eps1^3 c_safe) and
    du_d/dz_psi = ki_psi c_safe^2 / a_safe (the cross terms are zero). Integrator i
    stops where (u - u_applied) . du/dz_i z_dot_i > 0.
    """
    single, (x, zs, r, p, ua) = _rows(x, zs, ref, p, u_applied)
    u, zdot, status = integral_controller(x, zs, r, p)
    c = np.cos(x[:, 4])
    c_safe = np.copysign(np.maximum(np.abs(c), 1e-2), c)
    a_safe = np.maximum(r[:, 7] + p[:, 1], 1e-2)
    with np.errstate(all="ignore"):
        push_psi = (u[:, 1] - ua[:, 1]) * p[:, 9] * c_safe**2 / a_safe * zdot[:, 0]
        push_th = (u[:, 0] - ua[:, 0]) * (-p[:, 10] / (p[:, 2]**3 * c_safe)) * zdot[:, 1]
    status = np.where(_finite(ua), status, E_NONFINITE)
    bad = (status & (E_NONFINITE | E_PARAM)) != 0
    out = np.where((push_psi > 0) | bad, 0.0, zdot[:, 0]), np.where((push_th > 0) | bad, 0.0, zdot[:, 1])
    return _pack(single, *out), status
