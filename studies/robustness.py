"""``make robustness``: docs/robustness.md and its figures, from batched sweeps.

Each section is one sweep of :mod:`sim.sweeps.runner` (the same engine as
``python -m sim sweep``); the tables are its results, the text states what
they show. The sweeps and their commands are listed in ``SECTIONS``.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from heli3dof.cli import Parser
from sim.cli.progress import Progress, Sections
from sim.run.feasibility import infeasible_rows
from sim.run.options import RunOptions
from studies.footer import footer
from studies.pages import Page, page_main
from sim.model.thrust import apply_matrix, thrust_matrix
from sim.sweeps.outputs import curves, heat_maps, histograms
from sim.sweeps.runner import chunks, design, run_sweep, work

SINE = RunOptions(scenario="sine", integrator="rk4", t_final=40.0)
STEP = RunOptions(scenario="step", integrator="rk4", t_final=20.0)
EDGE = "phi0_deg=-89.95,-89.9,-89.8,-89.5,-89,89,89.5,89.8,89.9,89.95"


def _cmd(opts: RunOptions, grid=(), vary=(), runs=None) -> str:
    parts = [f"python -m sim sweep --scenario {opts.scenario} --params {opts.params}",
             f"--t-final {opts.t_final:g}"]
    if opts.rate != 1000.0:
        parts.append(f"--rate {opts.rate:g}")
    if opts.hold:
        parts.append("--hold")
    parts += [f"--grid {g}" for g in grid] + [f"--vary {v}" for v in vary]
    if runs:
        parts.append(f"--runs {runs} --seed {opts.seed}")
    return " ".join(parts)


def _sweep(opts, grid=(), vary=(), runs=None):
    start = time.perf_counter()
    table = design(list(grid), list(vary), runs, opts.seed)
    bar = Progress(sum(work(o, rows) for o, _, rows in chunks(opts, table, 1000)),
                   "robustness: sweep", lines=False)  # drawn on a terminal only
    res = run_sweep(opts, table, progress=bar)
    bar.close(None)
    return res, _cmd(opts, grid, vary, runs), time.perf_counter() - start


def _table(res, cols, fmt) -> list[str]:
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for i in range(len(res[cols[0]])):
        lines.append("| " + " | ".join(f(res[c][i]) for c, f in zip(cols, fmt)) + " |")
    return lines


def _e(v) -> str:
    return f"{v:.2e}"


def _g(v) -> str:
    return f"{v:g}"


def _block(title: str, cmd: str, wall: float, body: list[str]) -> list[str]:
    return [f"## {title}", "", "```sh", cmd, "```", "",
            f"({wall:.0f} s on this 2-core machine.)", ""] + body + [""]


def mismatch(figs: Path) -> tuple[str, list[str]]:
    out, found = [], []
    for params in ("lab", "vtol"):
        opts = SINE.replace(params=params)
        res, cmd, wall = _sweep(opts, ["Omega2_scale=0.8,0.9,1,1.1,1.2", "epsilon_scale=0.5,1,2"])
        om2 = opts.controller_params.Omega2
        res["predicted_thb"] = (om2 - om2 * res["Omega2_scale"]) * 0.2**2 / 1.0
        heat_maps(res, "Omega2_scale", "epsilon_scale", figs / f"robustness_mismatch_{params}.png")
        out += _block(f"Model mismatch, {params} set (sine, 40 s)", cmd, wall, _table(
            res, ["Omega2_scale", "epsilon_scale", "final_err_thb", "predicted_thb",
                  "final_err_psib", "max_abs_phi_deg"], [_g, _g, _e, _e, _e, _g]))
        exact = res["epsilon_scale"] == 1.0
        dev = np.max(np.abs(res["final_err_thb"][exact] - res["predicted_thb"][exact]))
        eps_only = (res["Omega2_scale"] == 1.0) & ~exact
        found.append(f"{np.max(np.abs(res['predicted_thb'])):.1e} rad of pitch and "
                     f"{np.max(np.abs(res['final_err_psib'][exact])):.1e} rad of yaw ({params})")
        out += [f"With epsilon exact the pitch offset is the prediction to {dev:.1e} rad; at "
                f"+-20% of Omega2 it is {np.max(np.abs(res['predicted_thb'])):.2e} rad and the "
                f"yaw offset up to {np.max(np.abs(res['final_err_psib'][exact])):.2e} rad. "
                f"Epsilon x0.5..2 alone leaves at most "
                f"{np.max(np.abs(res['final_err_thb'][eps_only])):.1e} rad (pitch) and "
                f"{np.max(np.abs(res['final_err_psib'][eps_only])):.1e} rad (yaw).", "",
                f"![mismatch, {params}](figures/robustness_mismatch_{params}.png)\n"]
    finding = ("**Omega2 mismatch leaves a steady offset.** The law cancels gravity with its own "
               "Omega2; the rest, Omega2_ctrl - Omega2_plant, is a constant force on the pitch "
               "error, e'' + (k2/eps1) e' + (k1/eps1^2) e = Omega2_ctrl - Omega2_plant, so "
               "e = (Omega2_ctrl - Omega2_plant) eps1^2/k1 in steady state: at +-20 %, "
               + " and ".join(found) + ". It scales with eps1^2 (a faster pitch loop shrinks "
               "it); removing it needs integral action. A wrong epsilon (x0.5..2) is nearly "
               "harmless.")
    return finding, out


def sampling(figs: Path) -> tuple[str, list[str]]:
    opts = SINE.replace(hold=True)
    res, cmd, wall = _sweep(opts, ["rate=5,10,20,50,100,1000", "delay=0,1,2"])
    heat_maps(res, "rate", "delay", figs / "robustness_sampling.png")
    lost = res["lost_control"].astype(bool)
    worst = [f"{r:g} Hz with {int(d)} sample{'s' if d != 1 else ''} of delay" for r, d in
             zip(res["rate"][lost], res["delay"][lost])]
    at50 = (res["rate"] == 50) & (res["delay"] == 0)
    note = (f"Lost control: {', '.join(worst) or 'none'}. At 50 Hz without delay the final "
            f"errors are {abs(res['final_err_psib'][at50][0]):.1e} (yaw) and "
            f"{abs(res['final_err_thb'][at50][0]):.1e} rad (pitch).")
    tracked = ~lost & (np.abs(res["final_err_psib"]) < 1e-3) & (np.abs(res["final_err_thb"]) < 1e-3)
    lowest = {d: min(res["rate"][tracked & (res["delay"] == d)], default=np.nan) for d in (0, 1, 2)}
    finding = (f"**Sample rate and delay.** With a zero-order hold the law tracks (both "
               f"errors below 1e-3 rad at the end) down to {lowest[0]:g} Hz without delay, "
               f"{lowest[1]:g} Hz with one sample and {lowest[2]:g} Hz with two samples of "
               f"delay. {note}")
    return finding, _block("Sampled control: rate and delay (lab set, sine, 40 s, zero-order "
                           "hold)", cmd, wall, _table(
        res, ["rate", "delay", "final_err_psib", "final_err_thb", "max_abs_phi_deg",
              "lost_control"], [_g, _g, _e, _e, _g, _g])) + [
        note, "", "![sampling](figures/robustness_sampling.png)\n"]


def noise(figs: Path) -> tuple[str, list[str]]:
    out, found = [], []
    for params in ("lab", "vtol"):
        opts = SINE.replace(params=params, hold=True)
        res, cmd, wall = _sweep(opts, ["noise_angle=0,1e-4,1e-3", "noise_rate=0,1e-3,1e-2"])
        out += _block(f"Measurement noise, {params} set (1 kHz, held)", cmd, wall, _table(
            res, ["noise_angle", "noise_rate", "rms_err_psib", "rms_err_thb", "final_err_psib",
                  "final_err_thb"], [_g, _g, _e, _e, _e, _e]))
        top = (res["noise_angle"] == 1e-3) & (res["noise_rate"] == 1e-2)
        found.append(f"{abs(res['final_err_psib'][top][0]):.1e} rad of yaw and "
                     f"{abs(res['final_err_thb'][top][0]):.1e} rad of pitch error ({params})")
    return ("**Noise.** 1e-3 rad on the angles and 1e-2 rad/s on the rates leave "
            + " and ".join(found) + " at the end of the run; the yaw error is the larger one.", out)


def attraction(figs: Path) -> tuple[str, list[str]]:
    res, cmd, wall = _sweep(SINE.replace(t_final=20.0), [EDGE, "eps1=0.05,0.1,0.2,0.5"])
    ok = ~res["lost_control"].astype(bool)
    curves(res, "eps1", figs / "robustness_attraction.png")
    conv = ok & (np.abs(res["final_err_psib"]) < 1e-2) & (np.abs(res["final_err_thb"]) < 1e-2)
    lines = ["| eps1 | kept \\|phi\\| < 90 deg | and both errors < 1e-2 rad at 20 s |",
             "|---|---|---|"]
    for e in np.unique(res["eps1"]):
        m = res["eps1"] == e
        lines.append(f"| {e:g} | {int(ok[m].sum())} of {int(m.sum())} | "
                     f"{int(conv[m].sum())} of {int(m.sum())} |")
    counts = ", ".join(f"eps1 = {e:g}: {int(ok[res['eps1'] == e].sum())}"
                       for e in np.unique(res["eps1"]))
    kept = [int(ok[res["eps1"] == e].sum()) for e in np.unique(res["eps1"])]
    trend = ("more of them keep control the larger eps1 (the slower the pitch loop)"
             if kept == sorted(kept) and kept[0] < kept[-1] else "keeping control depends on eps1")
    finding = (f"**Region of attraction.** Of "
               f"{int((res['eps1'] == res['eps1'][0]).sum())} runs starting within 0.05..1 deg "
               f"of 90 deg of roll (lab set), {trend}: {counts}.")
    return finding, _block("Region of attraction: initial roll near 90 deg (lab set, sine, "
                           "20 s)", cmd, wall, lines) + [
        "![attraction](figures/robustness_attraction.png)\n"]


def monte_carlo(figs: Path) -> tuple[str, list[str]]:
    opts = SINE.replace(seed=1)
    vary = ["Omega2_scale=0.8:1.2", "epsilon_scale=0.5:2", "phi0_deg=-30:30"]
    res, cmd, wall = _sweep(opts, vary=vary, runs=200)
    histograms(res, figs / "robustness_monte_carlo.png")
    lost = res["lost_control"].astype(bool)
    q = np.quantile(np.abs(res["final_err_thb"][~lost]), [0.5, 0.95, 1.0])
    finding = (f"**All together.** {len(lost)} random draws of Omega2 (+-20 %), epsilon "
               f"(x0.5..2) and initial roll (+-30 deg): {int(lost.sum())} lost control, the "
               f"pitch offset stays below {q[2]:.1e} rad.")
    return finding, _block("Monte Carlo: mismatch and initial roll together (lab set, sine, "
                           "40 s)", cmd, wall, [f"{int(lost.sum())} of {len(lost)} runs lost control; |final pitch "
                         f"error| median {q[0]:.2e}, 95% {q[1]:.2e}, max {q[2]:.2e} rad.",
                         "", "![monte carlo](figures/robustness_monte_carlo.png)"])


def thrust(figs: Path) -> tuple[str, list[str]] | None:
    """Rotor thrust limits as multiples of the hover thrust (needs the generated allocation)."""
    try:
        a = thrust_matrix("lab")
    except ValueError:
        return None
    hover = float(apply_matrix(a, np.array([[SINE.controller_params.Omega2, 0.0]]))[0, 0])
    factors = (0.95, 1.05, 1.2, 1.5, 2.0, 4.0)
    grid = ["thrust_max=" + ",".join(f"{f * hover:.6g}" for f in factors)]
    out, found = [], []
    for opts in (STEP, SINE):
        res, cmd, wall = _sweep(opts, grid)
        res["x_hover"] = res["thrust_max"] / hover
        res["feasible"] = ~infeasible_rows(opts, {"thrust_max": res["thrust_max"]})
        out += _block(f"Thrust limits, lab set ({opts.scenario}, {opts.t_final:g} s; rotors in "
                      f"[0, FMAX], hover {hover:.4g} N)", cmd, wall, _table(
            res, ["thrust_max", "x_hover", "feasible", "final_err_psib", "final_err_thb",
                  "max_abs_phi_deg", "lost_control"], [_g, _g, _g, _e, _e, _g, _g]))
        lost = res["lost_control"].astype(bool)
        tracked = ~lost & (np.abs(res["final_err_psib"]) < 1e-3) & (np.abs(res["final_err_thb"]) < 1e-3)
        found.append(
            f"{opts.scenario}: tracked from {min(res['x_hover'][tracked], default=np.nan):g} x "
            f"hover; lost control at the feasible "
            f"{', '.join(f'{v:g}' for v in res['x_hover'][lost & res['feasible']]) or 'none'} "
            f"x hover; flagged infeasible "
            f"{', '.join(f'{v:g}' for v in res['x_hover'][~res['feasible']]) or 'none'} x hover")
    return ("**Thrust limits.** " + "; ".join(found) + ". A limit that suffices for the "
            "command can still be too tight for the start-up transient: the law knows no "
            "limits (no anti-windup), the rotors saturate and the roll runs past 90 deg. "
            "Leave margin above what the feasibility check reports.", out)


SECTIONS = (mismatch, sampling, noise, attraction, monte_carlo, thrust)


INTRO = """# Before flying it: robustness of the two-timescale law

Written by `make robustness` (`python -m studies.robustness --out docs/robustness.md`)
from batched sweeps of `python -m sim sweep` with the default gains
(eps1 = 0.2, k1 = 1, k2 = 2, slow poles at -1 rad/s) and RK4 at 1 kHz unless
a table says otherwise; each section gives the command that reproduces its
table. Errors are flat output minus command (rad, the controller's epsilon) at
the end of the run; a run has lost control when |phi| or |theta| reached 90 deg
or the state became non-finite (then its errors are nan).

## What to conclude
"""


def write(out: str | Path = "docs/robustness.md", job: Sections | None = None,
          force: bool = False) -> Path:
    """Runs every section and writes the report (figures next to it in figures/);
    ``job`` reports each section's elapsed time (default: none); ``force``: see
    :class:`studies.pages.Page` (raises its OutputError before any run)."""
    out = Path(out)
    page = Page(out, "robustness", force)
    page.prepare()
    figs = page.figures
    start = time.perf_counter()
    findings, body = [], []
    for section in SECTIONS:
        if job is None:
            result = section(figs)
        else:
            with job.section(section.__name__.replace("_", " ")):
                result = section(figs)
        if result is None:  # a section that needs what the generated package lacks
            continue
        finding, lines = result
        findings.append(f"- {finding}")
        body += lines
    foot = footer("make robustness", time.perf_counter() - start)
    page.finish("\n".join([INTRO] + findings + [""] + body + foot))
    return out


def main(argv: list[str] | None = None) -> int:
    """``python -m studies.robustness [--out FILE]`` (``make robustness``)."""
    ap = Parser(prog="python -m studies.robustness", description=__doc__)
    ap.add_argument("--out", default="docs/robustness.md", help="report (figures go next to it)")
    return page_main(ap, argv, "robustness", len(SECTIONS),
                     lambda args, job: write(args.out, job, args.force))


if __name__ == "__main__":
    raise SystemExit(main())
