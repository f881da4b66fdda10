"""Units of every entry of the emitted vectors (header, docstrings, report).

Angles are rad and time is s: ``psi, theta, phi`` and everything built from
them (the flat outputs of Eqs. 11-12, the commands, the normal-form errors of
Eq. 4) are rad, their n-th time derivatives rad/s^n; ``u_s, u_d`` are angular
accelerations (the thrusts scaled by ``l1/I_thetatheta`` and ``d/I_phiphi``, under
Eq. 3). The gains: with ``eps1`` in s, Eqs. 21-22 read ``s^2 + (k2/eps1) s +
k1/eps1^2`` in real time (``k1, k2`` dimensionless) and Eq. 31 ``s^4 + k6 s^3 +
k5 s^2 + k4 s + k3`` (``k3..k6``: s^-4..s^-1).
"""
from __future__ import annotations

import re

#: Parameters of ``p`` ("1": dimensionless).
PARAMETER_UNITS = {"epsilon": "1", "Omega2": "rad/s^2", "omega2": "rad/s^2", "J_ratio": "1",
                   "nu": "1", "c_theta": "s^-1", "c_psi": "s^-1",
                   "eps1": "s",
                   "k1": "1", "k2": "1", "k3": "s^-4", "k4": "s^-3", "k5": "s^-2",
                   "k6": "s^-1",
                   # dynamic extension: 4th-order error polynomials in a0..a3, b0..b3
                   "a0": "s^-4", "a1": "s^-3", "a2": "s^-2", "a3": "s^-1",
                   "b0": "s^-4", "b1": "s^-3", "b2": "s^-2", "b3": "s^-1",
                   # integral law: s^5 + k6 s^4 + ... + ki_psi (real time); ki_th in fast time
                   "ki_psi": "s^-5", "ki_th": "1"}
#: Physical quantities under Eq. 3 (thrusts, lengths, masses, inertias).
PHYSICAL_UNITS = {"F1": "N", "F2": "N", "F_1": "N", "F_2": "N", "F_min": "N", "F_max": "N",
                  "l0": "m", "l1": "m", "lc": "m", "l_0": "m", "l_1": "m", "l_c": "m",
                  "d": "m", "h": "m", "M": "kg", "Mc": "kg", "M_c": "kg", "mr": "kg",
                  "m_r": "kg", "g": "m/s^2", "I_thetatheta": "kg m^2", "I_phiphi": "kg m^2",
                  "kappa": "rad", "K_f": "N/V", "V_min": "V", "V_max": "V", "V1": "V", "V2": "V",
                  r"I_{\theta\theta}": "kg m^2", r"I_{\phi\phi}": "kg m^2"}
#: Estimator and command-generator settings and inputs (derive/emit/estimator_functions.py,
#: reference_functions.py): sample time, bandwidths, limits, measured angles, set-points.
SETTINGS_UNITS = {"dt": "s", "f_psi": "Hz", "f_theta": "Hz", "f_phi": "Hz", "zeta": "1",
                  "f_psib": "Hz", "f_thb": "Hz", "rate_psib": "rad/s", "rate_thb": "rad/s",
                  "thb_min": "rad", "thb_max": "rad", "psib_sp": "rad", "thb_sp": "rad",
                  "psi_meas": "rad", "theta_meas": "rad", "phi_meas": "rad",
                  "motor_lag": "s", "lag_follow": "s", "lag_known": "1"}
#: Entries whose base is an angle (rad); their derivatives add s^-1 each.
_ANGLES = {"psi", "theta", "phi", "psib", "thb", "psib_c", "thb_c", "psi_c", "theta_c",
           "e1", "e3", "eta1"}
#: Entries that are already a rate or an acceleration.
_RATES = {"e2": 1, "e4": 1, "eta2": 1, "u_s": 2, "u_d": 2, "ubar_s": 2, "u_s_applied": 2,
          "u_d_applied": 2, "u_s_rotor": 2, "u_d_rotor": 2, "u_s_cmd": 2, "u_d_cmd": 2}
#: Controller states of the integral law (integrals of angle errors) and their rates.
_INTEGRALS = {"z_psi": "rad s", "z_th": "rad s", "psib_err": "rad", "thb_err": "rad"}


def _rad_per(order: int) -> str:
    return "rad" if order == 0 else "rad/s" if order == 1 else f"rad/s^{order}"


def unit(name: str) -> str:
    """Unit of an entry name of the emitted functions (``psi_dot`` -> ``rad/s``).

    Raises:
        KeyError: For a name whose unit is not known (add it here).
    """
    for table in (PARAMETER_UNITS, PHYSICAL_UNITS, SETTINGS_UNITS, _INTEGRALS):
        if name in table:
            return table[name]
    m = re.fullmatch(r"(d_)?(.+?)((?:_d+ot)*)('*)", name)       # _dot, _ddot: 1st, 2nd derivative
    base = m.group(2)
    order = ((1 if m.group(1) else 0) + sum(len(d) for d in re.findall(r"_(d+)ot", m.group(3)))
             + len(m.group(4)))
    if base in _ANGLES:
        return _rad_per(order)
    if base in _RATES:
        return _rad_per(_RATES[base] + order)
    raise KeyError(f"no unit known for {name!r} (derive/units.py)")


def unit_or_unknown(name: str) -> str:
    """:func:`unit`, or ``"?"`` where none is known (tests require one for every plant)."""
    try:
        return unit(name)
    except KeyError:
        return "?"


def labelled(names: list[str]) -> list[str]:
    """``name [unit]`` for each name (the bare name where no unit is known; a test
    requires one for every entry of the emitted functions)."""
    return [n if unit_or_unknown(n) == "?" else f"{n} [{unit(n)}]" for n in names]
