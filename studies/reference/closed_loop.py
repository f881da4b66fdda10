"""Closed loops of the generated laws on the hand-written plant, for tests and comparison figures.

``python -m studies.reference.closed_loop`` prints the flat-output tracking errors of the
two-timescale law (6 states in closed loop), the dynamic extension (8) and the integral
law (8) on the paper's sinusoid, with the exact model and with Omega2 10 % off.
"""
from __future__ import annotations

import numpy as np

from heli3dof import generated as gen
from studies.reference import ref_numpy as rn

VTOL = (0.05, 9.81)                     # epsilon, Omega2 (planar VTOL numbers)
X0 = np.array([0.3, 0.0, 0.2, 0.1, 0.05, 0.0])
#: Pole choices: yaw (s+1)^4 for all laws; pitch (s+5)^2 (two-timescale, eps1 = 0.2),
#: (s+5)^4 (dynamic extension); integral law (s+1)^3 in fast time, (s+1)^5 for the yaw.
LAWS = {
    "two-timescale": (lambda x, s, r, p: (gen.controller(x, r, p), np.zeros(0)), 0,
                      (0.2, 1.0, 2.0, 1.0, 4.0, 6.0, 4.0)),
    "dynamic extension": (gen.dynext_controller, 2, (1.0, 4.0, 6.0, 4.0, 625.0, 500.0, 150.0, 20.0)),
    "integral": (gen.integral_controller, 2, (0.2, 3.0, 3.0, 5.0, 10.0, 10.0, 5.0, 1.0, 1.0)),
}


def rk4(f, y, dt: float, steps: int) -> tuple[np.ndarray, np.ndarray]:
    """Fixed-step RK4 of ``y' = f(t, y)``; returns ``(t, y)`` at every step."""
    ts, ys = [0.0], [y]
    for k in range(steps):
        t = k * dt
        k1 = f(t, y)
        k2 = f(t + dt / 2, y + dt / 2 * k1)
        k3 = f(t + dt / 2, y + dt / 2 * k2)
        k4 = f(t + dt, y + dt * k3)
        y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        ts.append(t + dt)
        ys.append(y)
    return np.array(ts), np.array(ys)


def sine_ref(t: float) -> np.ndarray:
    """The paper's sinusoid (Figs. 4-6): psib_c = 90 sin(pi t/20) deg, thb_c = 20 (1 + sin(pi t/40)) deg."""
    out = np.zeros(10)
    for base, amp, off, w in ((0, np.pi / 2, 0.0, np.pi / 20), (5, np.pi / 9, np.pi / 9, np.pi / 40)):
        for k in range(5):
            out[base + k] = amp * w**k * np.sin(w * t + k * np.pi / 2) + (off if k == 0 else 0.0)
    return out


def companion(coeffs) -> np.ndarray:
    """Companion matrix of ``s^n + c_{n-1} s^{n-1} + ... + c_0`` (``coeffs = c_0..c_{n-1}``)."""
    n = len(coeffs)
    a = np.eye(n, k=1)
    a[-1] = -np.asarray(coeffs)
    return a


def track_sine(name: str, omega2_plant: float = VTOL[1], t_final: float = 80.0,
               dt: float = 0.01) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(t, y, flat-output errors (N, 2))`` of one law on the sine from ``X0``."""
    law, n_state, gains = LAWS[name]
    p = np.array([*VTOL, *gains])
    pp = np.array([VTOL[0], omega2_plant])
    y0 = np.concatenate([X0, gen.dynext_init(X0, sine_ref(0.0), p) if name == "dynamic extension"
                         else np.zeros(n_state)])

    def f(t, y):
        u, sdot = law(y[:6], y[6:], sine_ref(t), p)
        return np.concatenate([rn.plant(y[:6], u, pp), sdot])

    t, y = rk4(f, y0, dt, int(round(t_final / dt)))
    fo = rn.flat_outputs(y[:, :6], pp)
    refs = np.array([sine_ref(tk) for tk in t])
    return t, y, np.column_stack([fo[:, 0] - refs[:, 0], fo[:, 2] - refs[:, 5]])


def main() -> None:
    """Print the comparison table (max |error| over 0-80 s and over 40-80 s, rad)."""
    print("law                 states  Omega2_plant  max|e_psib| 0-80  40-80     max|e_thb| 0-80  40-80")
    for omega2_plant in (VTOL[1], 1.1 * VTOL[1]):
        for name, (_, n_state, _) in LAWS.items():
            t, _, err = track_sine(name, omega2_plant)
            late = t >= 40.0
            print(f"{name:<20s}{6 + n_state:^8d}{omega2_plant:^13.4g}"
                  f"{np.abs(err[:, 0]).max():>12.3e}{np.abs(err[late, 0]).max():>10.3e}"
                  f"{np.abs(err[:, 1]).max():>16.3e}{np.abs(err[late, 1]).max():>10.3e}")


if __name__ == "__main__":
    main()
