"""The words of docs/comparison.md; every figure in them is taken from the results."""
from __future__ import annotations

import math

from studies.tables import limit, lost_text, num, table, window

COST_LAWS = {"two-timescale": ("two-timescale (paper)", "controller", 0),
             "printed": ("printed Eq. 58 (reference)", "printed_controller", 0),
             "integral": ("integral action", "integral_controller", 2),
             "dynext": ("dynamic extension", "dynext_controller", 2)}
TT, IO, IS, DO, DS = ("two-timescale", "integral (own)", "integral (slowest)", "dynext (own)",
                      "dynext (slowest)")
IAB, TAB, AW, LQR = ("integral, two-timescale k1 k2", "two-timescale, integral k1 k2",
                     "integral (own), anti-windup", "LQR + integral")
SWEEPS = (("mismatch", "Omega2_scale", "Model mismatch: plant Omega2 / the controller's (sine, {sine}; max |e_psib| / max |e_thb| over {w_sine}, rad)"),
          ("epsilon", "epsilon_scale", "Model mismatch: plant epsilon / the controller's (sine, {sine}; window {w_sine})"),
          ("sampling", "rate", "Sampled control: zero-order hold, no delay (sine, {sweep}; window {w_sweep}; 50 Hz: the delay table's row 0)"),
          ("delay", "delay", "Control delay at 50 Hz, zero-order hold (samples; sine, {sweep}; window {w_sweep})"),
          ("thrust", "thrust_max", "Rotor thrust limits: rotors in [0, thrust_max] N (sine, {sweep}; window {w_sweep})"),
          ("roll", "phi0_deg", "Initial roll near 90 deg (step from rest, {roll}, RK4 at {roll_rate}; window {w_roll})"))


def durations(d: dict) -> dict[str, str]:
    """Template values: each duration and its window."""
    out = {k: f"{v:g} s" for k, v in d["durations"].items()}
    out["roll_rate"] = f"{d['roll_rate']:g} Hz"
    out.update({f"w_{k}": window(v) for k, v in d["durations"].items()})
    return out


INTRO = """# Comparison: two-timescale law, integral action, dynamic extension, LQR

Written by `make comparison` (`python -m studies.comparison`) from
[comparison.results.json](comparison.results.json): the page is rendered from that
file alone, and `make test` renders it again and compares. Lab set (the 3DOF
helicopter), RK4 at {rate:g} Hz (held inputs: plant steps of at most 5 ms). Every
error is a flat-output error (rad) over a stated window, the last quarter of the
run: its largest absolute value (`max`) and, under noise, its RMS. The sine and its sweeps run 40 s, so that the window (30-40 s) starts after the start-up transient has decayed; over a 20 s run's 15-20 s it still dominates the yaw error at the higher rates. A run is
*lost* when `|phi|` or `|theta|` reaches 90 deg, the state blows up or a
controller is singular, and *tracked* when it is not lost and both largest
errors over the window stay within 1e-2 rad (`simulate`'s exit status 0).

**The equal-footing rule.** What the designs share gets the same closed-loop
poles: the pitch error pair at `-5, -5` rad/s and the yaw error quadruple at `-1`
(the two-timescale law's defaults, eps1 = 0.2). Each extra state adds one pole,
placed by a stated rule: **own**, on its own loop's pole (integral law: pitch
`(s+5)^3`, yaw `(s+1)^5`; dynamic extension: pitch `(s+5)^4`, yaw `(s+1)^4`), or
**slowest**, on the slowest closed-loop pole `-1` (integral law: pitch
`(s+5)^2 (s+1)`; dynamic extension: pitch `(s+5)^2 (s+1)^2`, its default in
`simulate`). The ablation rows give each law the other's pitch gains `k1, k2`.
The LQR baseline (the rig vendor's kind of lab controller: LQR with integrators
on elevation and travel, designed at hover with python-control on the emitted
Jacobians) places no poles; its weights give them.
"""
COST_NOTE = """Instructions per call: callgrind, gcc -O2, libm included, over 64 random valid rows
(`python -m studies.bench.comparison`). Flash: `arm-none-eabi-size` (.text + .data) of
the float objects (Cortex-M4F, -O2; the dynamic extension with `dynext_init`).
Cortex-M4F cycles: estimated from the instructions executed under QEMU
(docs/benchmarks.md). The LQR baseline is not emitted as C.
"""
TRACK_NOTE = """From rest, exact model. `RMS` is over the whole run (the transient);
`max` over the window; `settle` the last time an error exceeds 1e-3 rad;
`cos-phi clamp` the share of the run during which `|cos phi| < 1e-2` was clamped.
"""


def designs(d: dict) -> str:
    rows = []
    for lb, v in d["designs"].items():
        gains = ", ".join(f"{k} {_fmt(x)}" for k, x in v["changes"].items())
        if v["p_law"]:
            gains = "a0..a3, b0..b3 " + _fmt(v["p_law"])
        rows.append([lb, f"`--law {v['law']}`", gains or "defaults"])
    return table(["design", "law", "gains"], rows)


def _fmt(x) -> str:
    if isinstance(x, (list, tuple)):
        return "(" + ", ".join(f"{float(v):g}" for v in x) + ")"
    return f"{float(x):g}"


def has(d: dict, name: str, *labels) -> bool:
    return all(lb in d["sweeps"][name]["designs"] for lb in labels)


def at(d: dict, name: str, axis: str, value: float, label: str, metric: str) -> float:
    s = d["sweeps"][name]
    i = s["grid"][axis].index(value)
    v = s["designs"][label][metric][i]
    return math.nan if v is None else v


def one(d: dict, name: str, label: str, metric: str) -> float:
    v = d["sweeps"][name]["designs"][label][metric][0]
    return math.nan if v is None else v


def rules(d: dict) -> str:
    step = ("tracking_step", None)
    mm = ("mismatch", 1.2)
    metrics = (("settle thb, step (s)", step, "settle_thb"), ("max abs u_s, step", step, "max_abs_u_s"),
               ("max e_thb at Omega2 x1.2", mm, "max_err_thb"),
               ("max e_psib at Omega2 x1.2", mm, "max_err_psib"))
    rows = []
    for title, (sweep, scale), metric in metrics:
        for rule, (i_lb, d_lb) in (("own", (IO, DO)), ("slowest", (IS, DS))):
            vals = {k: kept_value(d, sweep, scale, lb, metric)
                    for k, lb in (("two-timescale", TT), ("integral", i_lb), ("dynext", d_lb))}
            order = sorted(vals, key=lambda k: (math.isnan(vals[k]), vals[k]))
            rows.append([title, rule, *("lost" if math.isnan(v) else num(v, ".3g") for v in vals.values()),
                         " < ".join(k if not math.isnan(vals[k]) else f"{k} (lost)" for k in order)])
    return ("Each metric under both rules (the two-timescale law has no extra state: its column "
            "does not move). Smaller is better in every column; a run that lost control ranks "
            "last.\n\n"
            + table(["metric", "rule", "two-timescale", "integral", "dynext", "ranking"], rows))


def kept_value(d: dict, sweep: str, scale, label: str, metric: str) -> float:
    """A design's metric in a sweep's row (the Omega2 scale, or the only row), NaN if lost."""
    s = d["sweeps"][sweep]
    i = 0 if scale is None else s["grid"]["Omega2_scale"].index(scale)
    r = s["designs"][label]
    v = r[metric][i]
    return math.nan if r["lost_control"][i] or v is None else v


def ablations(d: dict) -> str:
    rows = []
    for lb in (TT, TAB, IO, IAB):
        if not has(d, "tracking_step", lb):
            continue
        delay = limit(d["sweeps"]["delay"], "delay", lb, "up") if has(d, "delay", lb) else None
        thrust = (limit(d["sweeps"]["thrust"], "thrust_max", lb, "down", "kept") / d["hover"]
                  if has(d, "thrust", lb) else None)
        rows.append([lb, num(one(d, "tracking_step", lb, "max_abs_u_s"), ".3g"),
                     num(one(d, "tracking_sine", lb, "max_abs_u_s"), ".3g"), _reach(delay, "g"),
                     _reach(thrust, ".3g")])
    return ("Each law with its own pitch gains `k1, k2` and with the other's (the other gains "
            "kept).\n\n"
            + table(["design", "max abs u_s, step", "max abs u_s, sine",
                     "largest delay that tracks (samples at 50 Hz)",
                     "lowest thrust_max kept (x hover)"], rows))


def _reach(v, fmt: str) -> str:
    """A limit of :func:`studies.tables.limit`: "none" when even the easiest run fails,
    "not run" for a design the sweep does not measure."""
    if v is None:
        return "not run"
    return "none" if math.isnan(v) else format(v, fmt)


def offsets(d: dict) -> str:
    """Predicted pitch offsets under an Omega2 error, against the window's largest error."""
    om2, eps1, k1 = d["Omega2"], d["eps1"], d["k1"]
    rows = []
    for scale in d["sweeps"]["mismatch"]["grid"]["Omega2_scale"]:
        dom = om2 * (scale - 1.0)  # plant minus controller
        pred_tt = -dom * eps1 ** 2 / k1
        b = d["designs"][DO]["p_law"][4:] if DO in d["designs"] else None
        rows.append([f"{scale:g}", num(abs(pred_tt)), _measured(d, scale, TT)]
                    + ([num(abs(dom * b[2] / b[0])), _measured(d, scale, DO)] if b else []))
    head = ["Omega2_scale", "two-timescale: eps1^2 dOmega2 / k1", "measured"]
    if DO in d["designs"]:
        head += ["dynext (own): b2 dOmega2 / b0", "measured"]
    return ("The constant pitch offsets the error equations predict (both of the same sign, "
            "`-eps1^2 dOmega2 / k1` and `-b2 dOmega2 / b0` with dOmega2 = plant - controller), "
            "beside the largest pitch error over the window:\n\n" + table(head, rows))


def _measured(d: dict, scale: float, label: str) -> str:
    """The largest pitch error over the window at an Omega2 scale, or the loss."""
    s = d["sweeps"]["mismatch"]
    i = s["grid"]["Omega2_scale"].index(scale)
    r = s["designs"][label]
    return lost_text(r, i) or num(r["max_err_thb"][i])


def findings(d: dict) -> str:
    from studies.comparison.findings import lines

    return "\n".join(lines(d))
