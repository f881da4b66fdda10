"""Gains of the comparison controllers from the same pole options as the two-timescale law.

The six poles of ``--poles f1,f2,s1,s2,s3,s4`` (default ``-5,-5,-1,-1,-1,-1``) are
the two-timescale law's closed-loop poles: the pitch pair of Eqs. 21-22 and the
yaw-roll quadruple of Eq. 31. The comparison laws place theirs from them:

- Dynamic extension, ``p = (epsilon, Omega2, a0..a3, b0..b3)``: its 8 closed-loop
  poles are the two-timescale law's 6 and two for the controller's integrators of
  ``ubar_s``. The yaw error polynomial ``s^4 + a3 s^3 + ... + a0`` has the four slow
  poles; the pitch one (fourth order) has the fast pair and, twice, the slowest slow
  pole: ``(s - f1)(s - f2)(s - s_slow)^2``. Default: ``(s+1)^4`` and
  ``(s+5)^2 (s+1)^2``. (All four pitch poles fast, ``(s+5)^4``, asks the lab
  helicopter for more than 90 deg of roll on the paper's step: docs/comparison.md.)
- Integral law (also ``integral-aw``), ``p = (epsilon, Omega2, eps1, k1..k6, ki_psi, ki_th)``: each loop
  gains one pole, placed on its slowest pole: pitch ``(s - f1)(s - f2)(s - f_slow)``
  in real time (``s^3 + k2 s^2 + k1 s + ki_th`` in fast time ``eps1 d/dt``), yaw
  the four slow poles and ``s_slow``. Default: ``(s+5)^3`` and ``(s+1)^5``, eps1 = 0.2.
  With ``--ki`` the integral gains are taken as given and k1..k6 stay those of
  the two-timescale law (``--gains`` or ``--poles``).
- LQR with integral action (``--law lqr-integral``, :mod:`sim.model.lqr`), ``p =
  (epsilon, Omega2, K)``: not from the poles but from Bryson's rule, ``Q = diag(1/dx^2)``
  and ``R = diag(1/du^2)`` for the acceptable deviations below.
"""
from __future__ import annotations

import math

import numpy as np

from heli3dof.models import Gains
from heli3dof.parameters import DEFAULT_FAST_POLES, DEFAULT_SLOW_POLES, default_eps1, hurwitz_poly
from sim.model.laws import INTEGRAL_LAWS


#: LQR: acceptable deviations of psi, psi', theta, theta', phi, phi' from their command
#: (rad, rad/s) and of the integrals z_psi, z_theta (rad s).
LQR_DEVIATIONS = (1.0, 1.0, 0.5, 1.0, 0.5, 2.0, 1.0, 0.5)
#: LQR: acceptable deviations of u_s from Omega2 and of u_d from 0 (rad/s^2).
LQR_INPUT_DEVIATIONS = (0.5, 2.0)


def _slowest(poles) -> complex:
    return min((complex(r) for r in poles), key=lambda r: abs(r.real))


def dynext_gains(poles: tuple | None = None) -> np.ndarray:
    """``(a0..a3, b0..b3)`` of the dynamic extension for the six poles (fast 2, slow 4)."""
    fast, slow = (poles[:2], poles[2:]) if poles else (DEFAULT_FAST_POLES, DEFAULT_SLOW_POLES)
    a = hurwitz_poly(slow, 4, "slow")
    b = hurwitz_poly([*fast, _slowest(slow), _slowest(slow)], 4, "fast")
    return np.concatenate([a[:0:-1], b[:0:-1]])


def integral_gains(poles: tuple | None, eps1: float | None, gains: Gains,
                   ki: tuple | None) -> np.ndarray:
    """``(eps1, k1..k6, ki_psi, ki_th)`` of the integral law.

    Args:
        poles: The six poles, or None for the default ones.
        eps1: Timescale constant; None: ``1/sqrt(f1 f2)`` as for the two-timescale law.
        gains: The two-timescale law's gains (used with ``ki``).
        ki: ``(ki_psi, ki_th)`` as given, or None to place the extra poles.
    """
    if ki is not None:
        return np.array([gains.eps1, gains.k1, gains.k2, gains.k3, gains.k4, gains.k5,
                         gains.k6, *ki], dtype=float)
    fast, slow = (poles[:2], poles[2:]) if poles else (DEFAULT_FAST_POLES, DEFAULT_SLOW_POLES)
    if eps1 is None:
        eps1 = default_eps1(fast)
    pitch = hurwitz_poly([eps1 * complex(r) for r in (*fast, _slowest(fast))], 3,  # fast time
                         "fast")
    yaw = hurwitz_poly([*slow, _slowest(slow)], 5, "slow")
    k1, k2, ki_th = pitch[2], pitch[1], pitch[3]
    k6, k5, k4, k3, ki_psi = yaw[1:]
    return np.array([eps1, k1, k2, k3, k4, k5, k6, ki_psi, ki_th], dtype=float)


def law_params(name: str, opts, p_ctrl: np.ndarray, over: dict) -> np.ndarray:
    """The parameter rows of law ``name`` for runs whose two-timescale rows are ``p_ctrl``.

    Args:
        name: The law.
        opts: The :class:`sim.run.options.RunOptions` (``poles``, ``eps1``, ``gains``, ``ki``).
        p_ctrl: ``(epsilon, Omega2, eps1, k1..k6)`` per run, (R, 9), with the sweep's eps1.
        over: The sweep's per-run values (only ``eps1`` matters here).

    Raises:
        ValueError: An option that does not apply to the law, or integral gains <= 0.
    """
    if opts.ki is not None and name not in INTEGRAL_LAWS:
        raise ValueError("--ki (integral gains) applies to --law integral or integral-aw only")
    if name == "lqr-integral":
        if opts.gains is not None or opts.poles is not None or opts.eps1 is not None \
                or "eps1" in over:
            raise ValueError("--law lqr-integral has no eps1, k1..k6 or poles to set: its gain is "
                             "the LQR design of sim.model.lqr (Bryson's rule)")
        from sim.model.lqr import law_rows

        return law_rows(p_ctrl)
    if name == "dynext":
        if opts.gains is not None or opts.eps1 is not None or "eps1" in over:
            raise ValueError("the dynamic extension has no eps1 or k1..k6: tune it with --poles "
                             "(its gains a0..a3, b0..b3 are placed from them)")
        return np.column_stack([p_ctrl[:, :2], np.tile(dynext_gains(opts.poles), (len(p_ctrl), 1))])
    if name not in INTEGRAL_LAWS:
        return p_ctrl
    if opts.gains is not None and opts.ki is None:
        raise ValueError(f"--law {name} with --gains k1..k6 needs --ki KI_PSI,KI_TH "
                         "(or use --poles to place all of its poles)")
    if opts.ki is not None and not all(0.0 < k < math.inf for k in opts.ki):
        raise ValueError(f"--ki: integral gains must be positive, got {list(opts.ki)}")
    g = integral_gains(opts.poles, opts.eps1, opts.gains_obj, opts.ki)
    p = np.column_stack([p_ctrl[:, :2], np.tile(g, (len(p_ctrl), 1))])
    if "eps1" in over:
        p[:, 2] = p_ctrl[:, 2]  # a swept eps1 moves the fast poles, as for the two-timescale law
    return p
