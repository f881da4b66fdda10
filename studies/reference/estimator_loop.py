"""The lab sine at 1 kHz as a rig's firmware sees it, for choosing estimator settings.

``python -m studies.reference.estimator_loop [--lag TAU] [--seconds T] ESTIMATOR ...``
where each ESTIMATOR is ``full`` (the plant state), ``diff:F`` or ``obs:F`` (the
differentiator or the observer, F Hz on every axis, or ``F_psi,F_theta,F_phi``). All run
together (batched): RK4 plant, zero-order hold, encoder angles (8192 counts/rev on travel,
4096 on elevation and pitch), one sample of delay, an optional first-order rotor lag
``TAU`` s. Prints the largest flat-output errors over the last quarter of the run.
"""
from __future__ import annotations

import argparse
import math

import numpy as np

import heli3dof
from heli3dof import generated as g
from heli3dof.models import get_params
from sim.model.scenarios import get_scenario

#: Encoder steps (rad) of psi, theta, phi.
COUNTS = np.array([2 * math.pi / 8192, 2 * math.pi / 4096, 2 * math.pi / 4096])


def settings(spec: str, dt: float) -> tuple[str, np.ndarray]:
    """``("full" | "diff" | "obs", q)`` of one command-line ESTIMATOR."""
    kind, _, f = spec.partition(":")
    if kind == "full":
        return kind, heli3dof.estimator_settings(dt=dt)
    if kind not in ("diff", "obs") or not f:
        raise SystemExit(f"estimator_loop: ESTIMATOR must be full, diff:F or obs:F, got {spec!r}")
    fs = [float(v) for v in f.split(",")] * (3 if "," not in f else 1)
    return kind, heli3dof.estimator_settings(dt, *fs, kind="observer" if kind == "obs" else "differentiator")


def run(specs: list[str], t_final: float = 40.0, dt: float = 1e-3, lag: float = 0.0) -> np.ndarray:
    """Largest |psib - psib_c| and |thb - thb_c| over the last quarter, one row per spec."""
    kinds, qs = zip(*(settings(s, dt) for s in specs))
    n, plant = len(specs), get_params("lab")
    p, q = np.tile(heli3dof.LAB_P, (n, 1)), np.array(qs)
    steps = int(round(t_final / dt))
    ref = get_scenario("sine").reference(np.arange(steps + 1) * dt, plant)
    pick = {k: np.array([kk == k for kk in kinds])[:, None] for k in ("obs", "diff")}
    x = np.zeros((n, 6))
    y = np.round(x[:, ::2] / COUNTS) * COUNTS
    s_obs, s_diff = g.estimator_init(y, p, q), g.differentiator_init(y, p, q)
    applied = rotor = np.tile([plant.Omega2, 0.0], (n, 1))
    worst = np.zeros((n, 2))
    for k in range(steps):
        y = np.round(x[:, ::2] / COUNTS) * COUNTS
        s_obs, x_obs = g.estimator_update(s_obs, y, applied, p, q)
        s_diff, x_diff = g.differentiator_update(s_diff, y, applied, p, q)
        xhat = np.where(pick["obs"], x_obs, np.where(pick["diff"], x_diff, x))
        u = g.controller(xhat, np.tile(ref[k], (n, 1)), p)   # applied at the next sample
        rotor = rotor + (1 - math.exp(-dt / lag)) * (applied - rotor) if lag > 0 else applied
        k1 = g.plant(x, rotor, p)
        k2 = g.plant(x + dt / 2 * k1, rotor, p)
        k3 = g.plant(x + dt / 2 * k2, rotor, p)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + g.plant(x + dt * k3, rotor, p))
        applied = u
        if (k + 1) * dt >= 0.75 * t_final:
            fo = g.flat_outputs(x, p)
            worst = np.maximum(worst, np.abs(fo[:, [0, 2]] - ref[k + 1, [0, 5]]))
    return worst


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("estimators", nargs="+", metavar="ESTIMATOR")
    ap.add_argument("--lag", type=float, default=0.0, help="rotor lag, s (default none)")
    ap.add_argument("--seconds", type=float, default=40.0, help="run length, s (default 40)")
    args = ap.parse_args()
    for spec, (e_psi, e_th) in zip(args.estimators, run(args.estimators, args.seconds, lag=args.lag)):
        print(f"{spec:>16}  max |psib err| {e_psi:.2e} rad  max |thb err| {e_th:.2e} rad")


if __name__ == "__main__":
    main()
