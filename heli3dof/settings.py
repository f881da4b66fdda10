"""The settings ``q`` of the emitted estimators and command generator, by name (NumPy only).

``estimator_settings`` builds ``q`` of ``estimator_update`` (the observer) and of
``differentiator_update`` (the baseline), whose entries are ``generated.ESTIMATOR_Q_NAMES``;
``reference_settings`` builds ``q`` of ``reference_update`` (``REFERENCE_Q_NAMES``).
The defaults work for the lab set (``generated.LAB_HELICOPTER``) sampled at 1 kHz with
encoder angles (docs/estimator.md, docs/reference.md give the measurements).
"""
from __future__ import annotations

import math

import numpy as np

#: Observer bandwidths (Hz) per axis (psi, theta, phi) and damping: docs/estimator.md.
OBSERVER_DEFAULTS = {"f_psi": 2.0, "f_theta": 2.0, "f_phi": 2.0, "zeta": 0.9}
#: The usual filtered differentiator: 20 Hz on every angle, zeta 0.9.
DIFFERENTIATOR_DEFAULTS = {"f_psi": 20.0, "f_theta": 20.0, "f_phi": 20.0, "zeta": 0.9}
#: Elevation command range of the lab rigs (about +-27.5 deg, rad).
THB_LIMIT = math.radians(27.5)


def _vector(names: tuple[str, ...], values: dict[str, float], what: str) -> np.ndarray:
    for name, v in values.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ValueError(f"{what}: {name} must be a finite number, got {v!r}")
    return np.array([float(values[n]) for n in names])


#: The compensated rotors' time constant, in samples (``lag_follow = LAG_FOLLOW_SAMPLES dt``).
LAG_FOLLOW_SAMPLES = 5


def estimator_settings(dt: float = 1e-3, f_psi: float | None = None, f_theta: float | None = None,
                       f_phi: float | None = None, zeta: float | None = None,
                       motor_lag: float = 0.0, lag_follow: float | None = None,
                       kind: str = "observer") -> np.ndarray:
    """``q`` of the observer (``kind="observer"``) or of the differentiator (``"differentiator"``).

    Args:
        dt: Sample time, s.
        f_psi, f_theta, f_phi: Bandwidth per axis, Hz (the error polynomial
            ``s^2 + 2 zeta w s + w^2``, ``w = 2 pi f``); None takes ``kind``'s default.
        zeta: Damping ratio; None takes ``kind``'s default.
        motor_lag: The rotor lag the estimator predicts through, s (0: none).
        lag_follow: The time constant within which ``lag_command`` makes the delivered
            inputs follow the law's, s; None: ``LAG_FOLLOW_SAMPLES`` samples.
        kind: Whose defaults: ``observer`` (:data:`OBSERVER_DEFAULTS`) or
            ``differentiator`` (:data:`DIFFERENTIATOR_DEFAULTS`).

    Returns:
        ``q`` (7,), in the order of ``generated.ESTIMATOR_Q_NAMES``.

    Raises:
        ValueError: An unknown ``kind``, a value that is not a finite number, ``dt <= 0``,
            a bandwidth outside ``(0, 0.5/dt]``, ``zeta`` outside ``(0, 10]``, ``motor_lag
            < 0`` or ``lag_follow < 2 dt`` (one line).
    """
    from heli3dof import generated

    defaults = {"observer": OBSERVER_DEFAULTS, "differentiator": DIFFERENTIATOR_DEFAULTS}
    if kind not in defaults:
        raise ValueError(f"estimator_settings: kind must be 'observer' or 'differentiator', "
                         f"got {kind!r}")
    given = {"dt": dt, "f_psi": f_psi, "f_theta": f_theta, "f_phi": f_phi, "zeta": zeta,
             "motor_lag": motor_lag}
    values = {k: defaults[kind][k] if v is None else v for k, v in given.items()}
    values["lag_follow"] = LAG_FOLLOW_SAMPLES * dt if lag_follow is None else lag_follow
    q = _vector(generated.ESTIMATOR_Q_NAMES, values, "estimator_settings")
    if not q[0] > 0:
        raise ValueError(f"estimator_settings: dt must be > 0, got {dt!r}")
    for name, f in zip(("f_psi", "f_theta", "f_phi"), q[1:4]):
        if not 0 < f * q[0] <= 0.5:
            raise ValueError(f"estimator_settings: {name} must be in (0, 0.5/dt] = "
                             f"(0, {0.5 / q[0]:g}] Hz, got {f:g}")
    if not 0 < q[4] <= 10:
        raise ValueError(f"estimator_settings: zeta must be in (0, 10], got {q[4]:g}")
    if not q[5] >= 0:
        raise ValueError(f"estimator_settings: motor_lag must be a time >= 0 s, got {q[5]:g}")
    if not q[6] >= 2 * q[0]:
        raise ValueError(f"estimator_settings: lag_follow must be >= 2 dt = {2 * q[0]:g} s, "
                         f"got {q[6]:g}")
    return q


def reference_settings(dt: float = 1e-3, f_psib: float = 0.2, f_thb: float = 0.5,
                       rate_psib: float = 0.5, rate_thb: float = 0.3,
                       thb_min: float = -THB_LIMIT, thb_max: float = THB_LIMIT) -> np.ndarray:
    """``q`` of the command generator ``reference_update``.

    Args:
        dt: Sample time, s.
        f_psib, f_thb: Bandwidth of each channel, Hz (five poles at ``-2 pi f``).
        rate_psib, rate_thb: Largest ``|psib_c'|``, ``|thb_c'|``, rad/s.
        thb_min, thb_max: Range of the elevation command ``thb_c``, rad.

    Returns:
        ``q`` (7,), in the order of ``generated.REFERENCE_Q_NAMES``.

    Raises:
        ValueError: A value that is not a finite number, ``dt <= 0``, a bandwidth outside
            ``(0, 0.05/dt]``, a rate limit <= 0 or ``thb_min > thb_max`` (one line).
    """
    from heli3dof import generated

    values = {"dt": dt, "f_psib": f_psib, "f_thb": f_thb, "rate_psib": rate_psib,
              "rate_thb": rate_thb, "thb_min": thb_min, "thb_max": thb_max}
    q = _vector(generated.REFERENCE_Q_NAMES, values, "reference_settings")
    if not q[0] > 0:
        raise ValueError(f"reference_settings: dt must be > 0, got {dt!r}")
    for name, f in (("f_psib", f_psib), ("f_thb", f_thb)):
        if not 0 < f * dt <= 0.05:
            raise ValueError(f"reference_settings: {name} must be in (0, 0.05/dt] = "
                             f"(0, {0.05 / dt:g}] Hz, got {f:g}")
    for name, v in (("rate_psib", rate_psib), ("rate_thb", rate_thb)):
        if not v > 0:
            raise ValueError(f"reference_settings: {name} must be > 0, got {v:g}")
    if not thb_min <= thb_max:
        raise ValueError(f"reference_settings: need thb_min <= thb_max, got {thb_min:g} > {thb_max:g}")
    return q
