"""The summary ``simulate`` prints, and its exit status.

Exit status: 0 tracked and bounded; 1 loss of control (``|phi| >= 90 deg`` at
any time, a non-finite state, or the dynamic extension's ``|ubar_s| < UBAR_MIN``); 3 the command needs thrusts outside the
limits (``--thrust-limits``, else the physical set's ``F_min, F_max``; reported
before simulating; 1 takes precedence).
"""
from __future__ import annotations

import numpy as np

from heli3dof.generated import UBAR_MIN

from sim.model.rigfile import PHYSICAL_NAMES, PHYSICAL_UNITS
from sim.run.result import SimResult
from sim.run.options import RunOptions

EXIT_OK, EXIT_LOST, EXIT_USAGE, EXIT_INFEASIBLE = 0, 1, 2, 3
ROWS = (("flat", "psib", "psib - psib_c"), ("flat", "thb", "thb - thb_c"),
        ("original", "psi", "psi - psi_c"), ("original", "theta", "theta - theta_c"))


def _settled(t: float, t_final: float) -> str:
    return "not settled" if not t < t_final - 1e-9 else f"{t:.3g} s"


def summary_lines(r: SimResult, opts: RunOptions) -> list[str]:
    """The summary: errors, settling times, peaks as applied, loss of control."""
    s, tf = r.summary, r.t[-1]
    how = opts.integrator if opts.integrator == "adaptive" else (
        f"rk4 {opts.rate:g} Hz" + (", held" if opts.hold else "")
        + (f", delay {opts.delay}" if opts.delay else "")
        + (f", noise {opts.noise[0]:g} rad, {opts.noise[1]:g} rad/s" if any(opts.noise) else ""))
    lines = [f"{r.scenario.name} / {r.law_label} / {r.plant.description} / {how}, "
             f"t = 0..{tf:g} s, {r.wall_time:.2f} s wall"]
    if opts.rig is not None or opts.model or opts.law_dir is not None:
        rig = opts.rig_obj
        lines.append(f"rig: {rig.name}" + (f" ({rig.source})" if rig.source else "")
                     + f": {rig.description}")
        lines.append("controller model: " + ", ".join(f"{k} = {v:.6g}"
                                                      for k, v in opts.model_values.items()))
    if opts.physical is not None:
        lines.append("physical set: " + ", ".join(
            f"{n} = {v:.6g} {u}" for n, v, u in zip(PHYSICAL_NAMES, opts.physical,
                                                    PHYSICAL_UNITS)))
    if opts.law_dir is not None:
        ctrl, plant = opts.model_values, opts.plant_values
        diff = [k for k in ctrl if plant[k] != ctrl[k]]
        if diff:
            lines.append("plant: " + ", ".join(f"{k} = {plant[k]:.6g}" for k in diff)
                         + " (controller: " + ", ".join(f"{ctrl[k]:.6g}" for k in diff) + ")")
    elif r.p_plant is not None and np.any(r.p_plant[:2] != r.p[:2]):
        lines.append(f"plant: epsilon = {r.p_plant[0]:.6g}, Omega^2 = {r.p_plant[1]:.6g} "
                     f"(controller: {r.p[0]:.6g}, {r.p[1]:.6g})")
    lines.append(f"{'error (rad)':<27}{'final':>12}{'RMS':>12}   settled to 1e-3 rad")
    if s["nonfinite"]:
        lines.append("(the state became non-finite: no errors at the end)")
    for kind, key, label in ROWS:
        lines.append(f"{kind + ' ' + label:<27}{s[f'final_err_{key}']:>12.3e}"
                     f"{s[f'rms_err_{key}']:>12.3e}   {_settled(s[f'settle_{key}'], tf)}")
    applied = "held input, as applied" if opts.hold else "as applied"
    lines.append(f"max |roll| = {s['max_abs_phi_deg']:.4g} deg, max |u_s| = {s['max_abs_u_s']:.4g}, "
                 f"max |u_d| = {s['max_abs_u_d']:.4g} rad/s^2 ({applied})")
    if "max_F1" in s:
        lines.append(f"rotor thrusts: F1 in [{s['min_F1']:.4g}, {s['max_F1']:.4g}] N, "
                     f"F2 in [{s['min_F2']:.4g}, {s['max_F2']:.4g}] N")
    bits = sorted(set(np.unique(r.status).tolist()) - {0})
    if bits:
        lines.append(f"controller status bits seen: {bits}")
    return lines


def loss_line(r: SimResult) -> str | None:
    """One line saying when control was lost, or None."""
    if r.lost_at is None:
        return None
    phi = r.summary["max_abs_phi_deg"] >= 90.0
    what = "|phi| reached 90 deg" if phi else "the state became non-finite"
    if r.summary.get("t_singular") == r.lost_at:
        what = f"|ubar_s| fell below {UBAR_MIN:g} (the dynamic extension is singular)"
    return f"loss of control: {what} at t = {r.lost_at:.4g} s"
