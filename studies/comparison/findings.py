"""The conclusions of docs/comparison.md, each computed from a table of the page."""
from __future__ import annotations

import math

from heli3dof.generated import COS_PHI_MIN, UBAR_MIN

from studies.comparison.text import (AW, DO, DS, IAB, IO, IS, LQR, TAB, TT, at, has,
                                     kept_value, one)
from studies.tables import limit, lost_text, num


def _each(d: dict, name: str, labels, f) -> str:
    return "; ".join(f"{lb} {f(lb)}" for lb in labels if has(d, name, lb))


def _x(v: float) -> str:
    return "none" if math.isnan(v) else f"{v:g}"


def _integral_verdict(d: dict) -> str:
    if not has(d, "mismatch", IO):
        return ""
    pitch = at(d, "mismatch", "Omega2_scale", 1.2, IO, "max_err_thb")
    yaw = at(d, "mismatch", "Omega2_scale", 1.2, IO, "max_err_psib")
    if pitch < 1e-6 < yaw:
        return (" The integral law removes the constant pitch offset, not the yaw error "
                "that the moving command leaves.")
    return ""


def lines(d: dict) -> list[str]:
    out = []
    tr = [lb for lb in d["sweeps"]["tracking_sine"]["designs"]
          if d["sweeps"]["tracking_sine"]["designs"][lb]["tracked"][0]]
    out.append(f"- **Exact model** (tables *Tracking from rest*): on the sine these track: "
               f"{', '.join(tr)}.")
    if has(d, "tracking_step", DO, DS):
        own, slow = (kept_value(d, "tracking_step", None, lb, "settle_thb") for lb in (DO, DS))
        settle = (f"its pitch settles in {num(slow, '.3g')} s on the step with its extra poles at -1"
                  + (f" and is {lost_text(d['sweeps']['tracking_step']['designs'][DO], 0)} with them "
                     "on its own loop" if math.isnan(own) else f" and in {num(own, '.3g')} s with them on its own loop"))
        out.append(
            f"- **The pole rule decides the dynamic extension's transient** (*The equal-footing "
            f"rule moved*): {settle}; at Omega2 x1.2 its largest pitch error is "
            f"{num(at(d, 'mismatch', 'Omega2_scale', 1.2, DO, 'max_err_thb'))} rad (own) and "
            f"{num(at(d, 'mismatch', 'Omega2_scale', 1.2, DS, 'max_err_thb'))} rad (slowest), "
            f"against {num(at(d, 'mismatch', 'Omega2_scale', 1.2, TT, 'max_err_thb'))} rad for the "
            f"two-timescale law (*Model mismatch*: the offsets are the predicted "
            f"`-b2 dOmega2 / b0` and `-eps1^2 dOmega2 / k1`).")
    if has(d, "tracking_sine", IO, IAB, TAB):
        peak = {lb: one(d, "tracking_sine", lb, "max_abs_u_s") for lb in (TT, TAB, IO, IAB)}
        gains = abs(peak[IAB] - peak[TT]) < abs(peak[IAB] - peak[IO]) and \
            abs(peak[TAB] - peak[IO]) < abs(peak[TAB] - peak[TT])
        out.append(
            f"- **Start-up collective** (*Design or gains*): the largest |u_s| on the sine is "
            f"{num(peak[TT], '.3g')} for the two-timescale law and {num(peak[IO], '.3g')} for the "
            f"integral law; swapping their pitch gains gives {num(peak[TAB], '.3g')} and "
            f"{num(peak[IAB], '.3g')}: the peak "
            + ("follows the pitch gains, not the integrator." if gains else
               "does not simply follow the pitch gains.")
            + f" On the step the integral law with the two-timescale gains peaks at "
            f"{num(one(d, 'tracking_step', IAB, 'max_abs_u_s'), '.3g')} (its pitch poles are "
            "those of `s^3 + k2 s^2 + k1 s + ki_th` in fast time, a lightly damped pair with "
            "these gains).")
    mm = d["sweeps"]["mismatch"]
    out.append("- **Omega2 x1.2** (*Model mismatch*), largest yaw / pitch error over the window: "
               + "; ".join(f"{lb} {num(at(d, 'mismatch', 'Omega2_scale', 1.2, lb, 'max_err_psib'))} / "
                           f"{num(at(d, 'mismatch', 'Omega2_scale', 1.2, lb, 'max_err_thb'))} rad"
                           for lb in mm["designs"]) + "." + _integral_verdict(d))
    out.append("- **Delay at 50 Hz**, largest delay (samples) that still tracks (control "
               "kept is not enough: a loop on its way out keeps |phi| under 90 deg for a "
               "while): " + _each(d, "delay", (TT, TAB, IO, IAB, DO, DS, LQR), lambda lb: _x(
                   limit(d["sweeps"]["delay"], "delay", lb, "up"))) + ".")
    out.append("- **Sample rate**, lowest rate (Hz) down to which every rate tracks: "
               + _each(d, "sampling", (TT, IO, IS, DO, DS, LQR),
                       lambda lb: _x(limit(d["sweeps"]["sampling"], "rate", lb, "down"))) + ".")
    h = d["hover"]
    out.append("- **Thrust limits**, lowest `thrust_max` (x hover) down to which control is "
               "kept: " + _each(d, "thrust", (TT, IO, IAB, AW, DO, DS, LQR), lambda lb: _x(round(
                   limit(d["sweeps"]["thrust"], "thrust_max", lb, "down", "kept") / h, 3))) + ".")
    roll = d["sweeps"]["roll"]
    reach = {lb: limit(roll, "phi0_deg", lb, "up", "kept") for lb in roll["designs"]}
    out.append("- **Initial roll**, largest start (deg) up to which control is kept: "
               + "; ".join(f"{lb} {_x(v)}" for lb, v in reach.items()) + f". The "
               f"`|cos phi| < {COS_PHI_MIN:g}` clamp acts from "
               f"{math.degrees(math.acos(COS_PHI_MIN)):.2f} deg and the dynamic extension's "
               f"`|ubar_s| < {UBAR_MIN:g}` guard at rest from "
               f"{math.degrees(math.acos(UBAR_MIN / d['Omega2'])):.2f} deg.")
    pairs = [(lb, reach[lb], reach[lb + ", no clamp"]) for lb in reach if lb + ", no clamp" in reach]
    moved = [f"{lb} from {_x(a)} to {_x(b)} deg" for lb, a, b in pairs
             if a != b and not (math.isnan(a) and math.isnan(b))]
    if pairs:
        out.append("- **The guards decide part of that range** (rows *no clamp*, the laws emitted "
                   "with `--guard-floor 1e-12`): without them the range moves for "
                   + (", ".join(moved) if moved else "none of the laws") + ".")
    return out
