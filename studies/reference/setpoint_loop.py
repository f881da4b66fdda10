"""From rest to a set-point through the command generator, as a rig's firmware would run it.

``python -m studies.reference.setpoint_loop [--seconds T] [NAME=VALUE ...]``: the lab set at
1 kHz, encoder angles, the observer's defaults, one sample of delay, RK4 plant; each
NAME=VALUE replaces an entry of ``heli3dof.reference_settings()`` (``f_psib=0.5``). Prints
the rotor thrusts and motor voltages the law asked for, the largest roll and the final
flat outputs, for the set-point ``(psib, thb) = (1.0, 0.3)`` rad.
"""
from __future__ import annotations

import argparse
import math

import numpy as np

import heli3dof
from heli3dof import generated as g
from studies.reference.estimator_loop import COUNTS


def run(seconds: float = 40.0, setpoint=(1.0, 0.3), **ref_settings: float) -> dict[str, float]:
    """The extremes of one run (thrusts without limits, voltages, |phi|) and its end."""
    p, dt = np.array(heli3dof.LAB_P), 1e-3
    q_ref, q_est = heli3dof.reference_settings(**ref_settings), heli3dof.estimator_settings()
    unlimited = np.array(g.LAB_PHYSICAL)
    unlimited[4:6] = -1e9, 1e9
    x, ref = np.zeros(6), np.zeros(10)
    s, applied = g.estimator_init(np.zeros(3), p, q_est), np.array([p[1], 0.0])
    f_lo, f_hi, v_abs, phi_abs = math.inf, -math.inf, 0.0, 0.0
    for _ in range(int(round(seconds / dt))):
        s, xhat = g.estimator_update(s, np.round(x[::2] / COUNTS) * COUNTS, applied, p, q_est)
        ref = g.reference_update(ref, setpoint, q_ref)
        u = g.controller(xhat, ref, p)
        f = g.thrusts(u, unlimited)
        f_lo, f_hi = min(f_lo, f.min()), max(f_hi, f.max())
        v_abs = max(v_abs, float(np.abs(g.voltages(u, g.LAB_PHYSICAL)).max()))
        k1 = g.plant(x, applied, p)
        k2 = g.plant(x + dt / 2 * k1, applied, p)
        k3 = g.plant(x + dt / 2 * k2, applied, p)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + g.plant(x + dt * k3, applied, p))
        applied = u
        phi_abs = max(phi_abs, abs(x[4]))
    fo = g.flat_outputs(x, p)
    return {"F_min": f_lo, "F_max": f_hi, "V_abs": v_abs, "phi_deg": math.degrees(phi_abs),
            "psib": fo[0], "thb": fo[2]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("settings", nargs="*", metavar="NAME=VALUE")
    ap.add_argument("--seconds", type=float, default=40.0)
    args = ap.parse_args()
    kw = {k: float(v) for k, v in (a.split("=", 1) for a in args.settings)}
    r = run(args.seconds, **kw)
    print(f"thrusts [{r['F_min']:.3f}, {r['F_max']:.3f}] N, |V| <= {r['V_abs']:.2f} V, "
          f"|phi| <= {r['phi_deg']:.1f} deg, final psib {r['psib']:.4f} thb {r['thb']:.4f} rad")


if __name__ == "__main__":
    main()
