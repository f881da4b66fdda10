"""Reusable random samples of (x, ref, p) inside the controller's valid region."""
import numpy as np
from numpy.typing import NDArray


def random_inputs(rng: np.random.Generator, n: int) -> tuple[NDArray, NDArray, NDArray]:
    """Draws n random controller inputs away from the guards.

    phi in (-1.2, 1.2) rad (so |cos phi| > 0.36), psi and theta in (-2 pi, 2 pi),
    rates in (-2, 2); ref entries in (-1, 1) except thb_c'', chosen so that
    thb_c'' + Om2 lies in (0.5, 5); eps in (-0.3, 0.3), Om2 in (0.5, 10),
    eps1 in (0.05, 1), k1..k6 in (0.1, 10).

    Args:
        rng: NumPy random generator (seed it for reproducible tests).
        n: Number of rows.

    Returns:
        (x, ref, p) with shapes (n, 6), (n, 10), (n, 9).
    """
    x = np.empty((n, 6))
    x[:, [0, 2]] = rng.uniform(-2 * np.pi, 2 * np.pi, (n, 2))
    x[:, 4] = rng.uniform(-1.2, 1.2, n)
    x[:, [1, 3, 5]] = rng.uniform(-2.0, 2.0, (n, 3))
    p = np.empty((n, 9))
    p[:, 0] = rng.uniform(-0.3, 0.3, n)
    p[:, 1] = rng.uniform(0.5, 10.0, n)
    p[:, 2] = rng.uniform(0.05, 1.0, n)
    p[:, 3:] = rng.uniform(0.1, 10.0, (n, 6))
    ref = rng.uniform(-1.0, 1.0, (n, 10))
    ref[:, 7] = rng.uniform(0.5, 5.0, n) - p[:, 1]
    return x, ref, p


def argument_samples(rng: np.random.Generator, n: int) -> dict[tuple[str, int], NDArray]:
    """One valid batch per (argument name, size) of the generated functions.

    ``p`` of 9 entries from :func:`random_inputs`; of 10 (dynamic extension: epsilon,
    Omega2, a0..a3, b0..b3) and 11 (integral law: p, ki_psi, ki_th) with gains in
    (0.5, 5); ``xi = (ubar_s, ubar_s')`` with ubar_s in (0.5, 5), away from its guard;
    valid estimator settings ``q`` (a third without rotor lag) and command-generator settings
    (``("q_ref", 7)``: both have 7 entries, :func:`sample_of` tells them apart) at 0.5-5 kHz;
    the estimators' state ``s`` (``x``, delivered inputs, whether they are known);
    accelerations ``qdd`` and lagged voltages ``w`` of the regressor.
    """
    from heli3dof import generated

    x, ref, p = random_inputs(rng, n)
    gains = rng.uniform(0.5, 5.0, (n, 8))
    physical = np.tile(generated.LAB_PHYSICAL, (n, 1))
    physical[:, :4] *= rng.uniform(0.8, 1.2, (n, 4))        # other rigs, same limits
    physical[:, 6] *= rng.uniform(0.8, 1.2, n)               # other motors
    dt = rng.uniform(2e-4, 2e-3, n)                          # estimator, command generator
    lag = np.where(rng.random(n) < 1 / 3, 0.0, rng.uniform(0.0, 0.5, n))
    q_est = np.c_[dt, rng.uniform(1.0, 100.0, (n, 3)), rng.uniform(0.5, 1.5, n), lag,
                  dt * rng.uniform(2.0, 50.0, n)]
    q_ref = np.c_[dt, rng.uniform(0.1, 10.0, (n, 2)), rng.uniform(0.1, 3.0, (n, 2)),
                  rng.uniform(-0.6, -0.2, n), rng.uniform(0.2, 0.6, n)]
    return {("x", 6): x, ("ref", 10): ref, ("p", 9): p, ("u", 2): rng.uniform(-5, 5, (n, 2)),
            ("cmd", 6): rng.uniform(-1, 1, (n, 6)), ("physical", 9): physical,
            ("F", 2): rng.uniform(-0.5, 3.5, (n, 2)),            # some outside [F_min, F_max]
            ("p", 10): np.hstack([p[:, :2], gains]), ("p", 11): np.hstack([p, gains[:, :2]]),
            ("xi", 2): np.c_[rng.uniform(0.5, 5, n), rng.uniform(-1, 1, n)],
            ("z", 2): rng.uniform(-1, 1, (n, 2)),
            ("u_applied", 2): rng.uniform(-5, 5, (n, 2)),      # applied input of the anti-windup rule
            ("s", 9): np.c_[x + rng.normal(0.0, 0.01, (n, 6)), rng.uniform(-5, 5, (n, 2)),
                            rng.random(n) < 0.8], ("y", 3): x[:, ::2],
            ("q", 7): q_est, ("q_ref", 7): q_ref, ("setpoint", 2): rng.uniform(-1, 1, (n, 2)),
            ("V", 2): rng.uniform(-30, 30, (n, 2)),            # some outside [V_min, V_max]
            ("qdd", 3): rng.uniform(-3, 3, (n, 3)), ("w", 2): rng.uniform(-24, 24, (n, 2))}


def sample_of(samples: dict, function: str, name: str, size: int) -> NDArray:
    """The batch of argument ``name`` (``size`` entries) of ``function`` from
    :func:`argument_samples`: the command generator's ``q`` is ``("q_ref", 7)``."""
    key = ("q_ref", size) if (function, name) == ("reference_update", "q") else (name, size)
    return samples[key]
