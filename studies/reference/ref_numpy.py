"""Hand-written NumPy reference of the heli3dof numerical contract, for tests.

Written by hand from the paper's mathematics (no SymPy, no CasADi), so that the
generated code can be cross-checked against an independent implementation.
Vectors: x = (psi, psi_dot, theta, theta_dot, phi, phi_dot); ref = psib_c and
its derivatives 1..4, then thb_c and its derivatives 1..4; p = (eps, Om2, eps1,
k1..k6); cmd = (psi_c, psi_c', psi_c'', theta_c, theta_c', theta_c'').

Every function accepts rows (N, k) or single vectors (k,); p may be (9,) or
(N, 9). The result is (N, m), or (m,) when every input is a single vector.
Unlike the generated package, nothing raises: `controller` mirrors the C
status semantics instead (zero output for status bits 1, 8 and 16).
"""
import numpy as np
from numpy.typing import ArrayLike, NDArray

COS_PHI_MIN = 1e-2  # |cos phi| floor of the controller (status bit 2)
A_MIN = 1e-2  # floor of a = thb_c'' + Om2 (status bit 4)
EPS1_MIN, EPS1_MAX, GAIN_MAX = 1e-4, 1e4, 1e12  # valid eps1 and k1..k6 (else E_PARAM)
OK, E_NONFINITE, E_COS_PHI, E_THRUST, E_PARAM, E_OVERFLOW = 0, 1, 2, 4, 8, 16


def _rows(*arrays: ArrayLike) -> tuple[bool, list[NDArray]]:
    """Returns (all inputs were 1-D, inputs as float rows broadcast to (N, k))."""
    arrs = [np.asarray(a, dtype=float) for a in arrays]
    single = all(a.ndim == 1 for a in arrs)
    arrs = [np.atleast_2d(a) for a in arrs]
    n = max(a.shape[0] for a in arrs)
    return single, [np.broadcast_to(a, (n, a.shape[1])) for a in arrs]


def _out(single: bool, *cols: NDArray) -> NDArray:
    out = np.stack(np.broadcast_arrays(*cols), axis=-1)
    return out[0] if single else out


def plant(x: ArrayLike, u: ArrayLike, p: ArrayLike) -> NDArray:
    """Plant xdot = f(x, u), Eqs. 1-3 (Eq. 2 psi, Eq. 1 theta, Eq. 3 phi).

    Returns:
        xdot, (6,) or (N, 6).
    """
    single, (x, u, p) = _rows(x, u, p)
    _, psid, _, thd, phi, phid = x.T
    us, ud, eps, om2 = u[:, 0], u[:, 1], p[:, 0], p[:, 1]
    s, c = np.sin(phi), np.cos(phi)
    eud = eps * ud
    return _out(single, psid, -us * s + eud * c, thd, us * c + eud * s - om2, phid, ud)


def flat_outputs(x: ArrayLike, p: ArrayLike) -> NDArray:
    """Flat outputs (psib, psib', thb, thb') of Eqs. 11-12 and their derivatives.

    psib = psi - eps sin phi, psib' = psi_dot - eps cos(phi) phi_dot,
    thb = theta + eps cos phi, thb' = theta_dot - eps sin(phi) phi_dot.

    Returns:
        y = (psib, psib', thb, thb'), (4,) or (N, 4).
    """
    single, (x, p) = _rows(x, p)
    psi, psid, th, thd, phi, phid = x.T
    es, ec = p[:, 0] * np.sin(phi), p[:, 0] * np.cos(phi)
    return _out(single, psi - es, psid - ec * phid, th + ec, thd - es * phid)


def normal_form(x: ArrayLike, cmd: ArrayLike, p: ArrayLike) -> NDArray:
    """Normal-form coordinates of Eq. 4.

    Returns:
        z = (e1, e2, e3, e4, eta1, eta2), (6,) or (N, 6), with eta1 = phi and
        eta2 = eps phi_dot - e2 cos phi - e4 sin phi.
    """
    single, (x, cmd, p) = _rows(x, cmd, p)
    psi, psid, th, thd, phi, phid = x.T
    e1, e2 = psi - cmd[:, 0], psid - cmd[:, 1]
    e3, e4 = th - cmd[:, 3], thd - cmd[:, 4]
    eta2 = p[:, 0] * phid - e2 * np.cos(phi) - e4 * np.sin(phi)
    return _out(single, e1, e2, e3, e4, phi, eta2)


def baseline(x: ArrayLike, cmd: ArrayLike, p: ArrayLike) -> NDArray:
    """Input-output linearizing baseline of Eq. 5 (nonminimum phase).

    Returns:
        u = (u_s, u_d), (2,) or (N, 2); zero in rows with eps == 0 (E_PARAM).
    """
    single, (x, cmd, p) = _rows(x, cmd, p)
    psi, psid, th, thd, phi, _ = x.T
    eps, om2, eps1, k1, k2 = p[:, :5].T
    g1, g2 = k1 / eps1**2, k2 / eps1
    w1 = -g1 * (psi - cmd[:, 0]) - g2 * (psid - cmd[:, 1]) + cmd[:, 2]  # v1 + psi_c''
    w2 = -g1 * (th - cmd[:, 3]) - g2 * (thd - cmd[:, 4]) + cmd[:, 5] + om2  # v2 + th_c'' + Om2
    s, c = np.sin(phi), np.cos(phi)
    ok = eps != 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        ud = np.where(ok, (w2 * s + w1 * c) / np.where(ok, eps, 1.0), 0.0)
    return _out(single, np.where(ok, w2 * c - w1 * s, 0.0), ud)


def _law(x: ArrayLike, ref: ArrayLike, p: ArrayLike,
         cos_law: float | None = None) -> tuple[bool, NDArray, NDArray, NDArray]:
    """Two-timescale law, Eqs. 55-65, with the c_safe / a_safe guards.

    ``cos_law``, if given, is the cosine the law divides by (instead of the guarded
    cos phi); the flat outputs keep the true cos phi.
    """
    single, (x, r, p) = _rows(x, ref, p)
    psi, psid, th, thd, phi, phid = x.T
    eps, om2, eps1, k1, k2, k3, k4, k5, k6 = p.T
    pb0, pb1, pb2, pb3, pb4, tb0, tb1, tb2, tb3, tb4 = r.T
    s, c = np.sin(phi), np.cos(phi)
    c_safe = np.copysign(np.maximum(np.abs(c), COS_PHI_MIN), c) if cos_law is None else cos_law
    a = tb2 + om2
    a_safe = np.maximum(a, A_MIN)
    t, ic = s / c_safe, 1.0 / c_safe
    e1 = th + eps * c - tb0  # Eq. 60 times eps1^2
    e2 = thd - eps * s * phid - tb1  # Eq. 61 times eps1
    v1 = tb2 - (k2 / eps1) * e2 - (k1 / eps1**2) * e1  # Eq. 57: the gains bound the scale
    us = (v1 + om2) * ic + eps * phid**2  # Eqs. 55-56
    e3 = psi - eps * s - pb0  # Eq. 62
    e4 = psid - eps * c * phid - pb1  # Eq. 63
    e5 = -a_safe * t - pb2  # Eq. 64
    e6 = -tb3 * t - a_safe * phid * ic**2 - pb3  # Eq. 65
    v2 = pb4 - k6 * e6 - k5 * e5 - k4 * e4 - k3 * e3  # Eq. 59
    # Eq. 58 with the sign of 2 phid^2 tan(phi) as derived (printed Eq. 29 is opposite).
    ud = -2.0 * phid**2 * t - (c_safe**2 / a_safe) * (v2 + tb4 * t + 2.0 * tb3 * phid * ic**2)
    bits = E_COS_PHI * (np.abs(c) < COS_PHI_MIN) | E_THRUST * (a < A_MIN)
    bits |= E_OVERFLOW * ~(np.isfinite(us) & np.isfinite(ud))
    finite = np.isfinite(x).all(1) & np.isfinite(r).all(1) & np.isfinite(p).all(1)
    bad_p = ~(eps1 > 0)         # per call; the range rule is params_check's
    status = np.where(~finite, E_NONFINITE, np.where(bad_p, E_PARAM, bits))
    return single, us, ud, status


def controller(x: ArrayLike, ref: ArrayLike, p: ArrayLike) -> NDArray:
    """Two-timescale tracking law, Eqs. 55-65, with the c_safe / a_safe fallbacks.

    Returns:
        u = (u_s, u_d), (2,) or (N, 2); zero in rows whose status has bit 1, 8 or 16.
    """
    with np.errstate(all="ignore"):
        single, us, ud, status = _law(x, ref, p)
    bad = (status & (E_NONFINITE | E_PARAM | E_OVERFLOW)) != 0
    return _out(single, np.where(bad, 0.0, us), np.where(bad, 0.0, ud))


def law_with_cosine(x: ArrayLike, ref: ArrayLike, p: ArrayLike, cos_law: float) -> NDArray:
    """Eqs. 55-65 dividing by ``cos_law`` in place of cos phi (tan phi = sin phi / cos_law).

    Returns:
        u = (u_s, u_d), (2,) or (N, 2), with no guard on cos phi.
    """
    with np.errstate(all="ignore"):
        single, us, ud, _ = _law(x, ref, p, cos_law)
    return _out(single, us, ud)


def controller_status(x: ArrayLike, ref: ArrayLike, p: ArrayLike) -> NDArray | int:
    """Status bits of the controller, exactly as the C functions return them.

    Returns:
        OR of E_COS_PHI, E_THRUST, E_OVERFLOW per row; E_NONFINITE alone if an
        input entry is NaN/Inf, else E_PARAM alone if eps1 <= 0 (the range rule is
        :func:`params_check`'s). An int for single vectors, else an int64 array (N,).
    """
    with np.errstate(all="ignore"):
        single, _, _, status = _law(x, ref, p)
    return int(status[0]) if single else status.astype(np.int64)


def params_check(p: ArrayLike) -> NDArray | int:
    """The range rule, checked once when p changes: every entry finite, eps1 in
    [EPS1_MIN, EPS1_MAX], each gain k1..k6 in (0, GAIN_MAX].

    Returns:
        OK or E_PARAM: an int for one vector, else an int64 array (N,).
    """
    p = np.asarray(p, dtype=float)
    rows = np.atleast_2d(p)
    gains = rows[:, 3:9]
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(rows).all(1) & (rows[:, 2] >= EPS1_MIN) & (rows[:, 2] <= EPS1_MAX)
        ok &= np.all((gains > 0) & (gains <= GAIN_MAX), 1)
    status = np.where(ok, OK, E_PARAM).astype(np.int64)
    return int(status[0]) if p.ndim == 1 else status
