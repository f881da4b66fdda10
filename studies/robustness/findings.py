"""The conclusions of docs/robustness.md, each computed from a table of the page."""
from __future__ import annotations

import numpy as np

from studies.robustness.report import _col, mismatch_fit, sampling_floor
from studies.tables import num, window


def _mismatch(d: dict) -> str:
    parts = []
    for p in ("lab", "vtol"):
        s = d["sweeps"][f"mismatch_{p}"]
        g, thb, psib = s["grid"], _col(s, "max_err_thb"), _col(s, "max_err_psib")
        at20 = [i for i, v in enumerate(g["Omega2_scale"]) if v in (0.8, 1.2)]
        eps_only = [i for i, v in enumerate(g["Omega2_scale"]) if v == 1.0 and g["epsilon_scale"][i] != 1.0]
        parts.append(f"{p}: the offset is the prediction to {num(mismatch_fit(d, p))} rad; at +-20 % "
                     f"the largest errors over {window(d['durations']['sine'])} reach {num(np.nanmax(thb[at20]))} rad (pitch) "
                     f"and {num(np.nanmax(psib[at20]))} rad (yaw); epsilon x0.5..2 alone "
                     f"{num(np.nanmax(thb[eps_only]))} / {num(np.nanmax(psib[eps_only]))} rad")
    return ("- **Omega2 mismatch leaves a steady pitch offset** (*Model mismatch*): the law "
            "cancels gravity with its own Omega2, so the pitch error obeys "
            "`e'' + (k2/eps1) e' + (k1/eps1^2) e = Omega2_ctrl - Omega2_plant` and settles at "
            "`(Omega2_ctrl - Omega2_plant) eps1^2 / k1`; " + "; ".join(parts) + ". It scales with "
            "eps1^2; removing it takes integral action (docs/comparison.md).")


def _attraction(d: dict) -> str:
    s = d["sweeps"]["attraction"]
    g = s["grid"]
    parts = []
    for lb, r in s["designs"].items():
        kept = {e: sum(1 for i, v in enumerate(g["eps1"]) if v == e and not r["lost_control"][i])
                for e in sorted(set(g["eps1"]))}
        counts = ", ".join(f"eps1 {e:g}: {k}" for e, k in kept.items())
        vals = list(kept.values())
        trend = ("more keep control the larger eps1" if vals == sorted(vals) and vals[0] < vals[-1]
                 else "the count does not grow with eps1" if len(set(vals)) > 1 else "the same count for every eps1")
        parts.append(f"{lb}: {counts} ({trend})")
    n = sum(1 for v in g["eps1"] if v == g["eps1"][0])
    return (f"- **Region of attraction** (*Region of attraction*), of {n} starts near 90 deg of "
            "roll, runs that kept control: " + "; ".join(parts) + ". Rows *no clamp* are the law "
            "emitted with `--guard-floor`: where they differ, the clamp decided the result.")


def _thrust(d: dict) -> str:
    parts = []
    for name in ("thrust_step", "thrust_sine"):
        s = d["sweeps"][name]
        r = s["designs"]["two-timescale"]
        f = d["thrust_factors"]
        tracked = [f[i] for i in range(len(f)) if r["tracked"][i]]
        lost_feasible = [f[i] for i in range(len(f)) if r["lost_control"][i] and s["feasible"][i]]
        infeasible = [f[i] for i in range(len(f)) if not s["feasible"][i]]
        parts.append(f"{name.split('_')[1]}: tracked at {', '.join(f'{v:g}' for v in tracked) or 'none'} "
                     f"x hover; lost though feasible at {', '.join(f'{v:g}' for v in lost_feasible) or 'none'}; "
                     f"flagged infeasible at {', '.join(f'{v:g}' for v in infeasible) or 'none'}")
    return ("- **Thrust limits** (*Thrust limits*): " + "; ".join(parts) + ". The law knows no "
            "limits: a limit that suffices for the command can be too tight for the start-up "
            "transient. Leave margin above what the feasibility check reports.")


def lines(d: dict, noise_lab: list[str], noise_vtol: list[str]) -> list[str]:
    floors = ", ".join(f"{sampling_floor(d, dl):g} Hz with {dl:g} sample{'s' if dl != 1 else ''} of delay"
                       for dl in sorted(set(d["sweeps"]["sampling"]["grid"]["delay"])))
    mc = d["sweeps"]["monte_carlo"]["designs"]["two-timescale"]
    return [
        _mismatch(d),
        f"- **Sample rate and delay** (*Sampled control*): with a zero-order hold the law tracks "
        f"(both errors within 1e-2 rad over "
        f"{window(d['durations']['short'])}) at every rate down to {floors} (lowest rate "
        "of the grid from which every faster rate tracks; nan: not even the fastest).",
        "- **Noise** (*Measurement noise*, Monte Carlo): which error is the larger, only where the "
        "95 % intervals separate: lab " + "; ".join(noise_lab) + "; vtol " + "; ".join(noise_vtol) + ".",
        _attraction(d),
        f"- **All together** (*Monte Carlo*): {sum(1 for v in mc['lost_control'] if v)} of "
        f"{len(mc['lost_control'])} draws lost control.",
        _thrust(d),
    ]
