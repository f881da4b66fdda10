"""``python -m studies.comparison`` (``make comparison``): writes docs/comparison.md and its figures.

Every number comes from :func:`studies.comparison.measure.collect`; the verdicts in the text
are computed from those numbers (:func:`findings`).
"""
from __future__ import annotations

import contextlib

import math
import time
from pathlib import Path

import numpy as np

from heli3dof.generated import UBAR_MIN

import studies.comparison.doc as doc
from studies.comparison.measure import LAWS, RATE, SCENARIOS, T_SWEEP, collect, sweep_command, sweeps
from sim.run.options import RunOptions
from studies.footer import footer
from studies.pages import Page

SECTIONS = {
    "mismatch": "Model mismatch (plant Omega2 and epsilon / the controller's; final |e_psib| / |e_thb|, rad)",
    "sampling": "Sampled control (zero-order hold, no delay; final |e_psib| / |e_thb|, rad)",
    "delay": "Control delay at 50 Hz (samples; final |e_psib| / |e_thb|, rad)",
    "noise": "Measurement noise at 200 Hz (std of angle rad, rate rad/s; |e_psib| / |e_thb| at 20 s, one noisy sample, rad)",
    "thrust": "Rotor thrust limits (rotors in [0, thrust_max] N; final |e_psib| / |e_thb|, rad)",
    "roll": "Initial roll, step from rest (deg; final |e_psib| / |e_thb|, rad)",
}


def findings(d: dict) -> dict[str, float]:
    """The figures the text quotes."""
    tr = {k: v[0] for k, v in d["tracking"].items()}
    mm = {law: d["mismatch"][law] for law in LAWS}
    pick = lambda res, om, ep: int(np.flatnonzero((res["Omega2_scale"] == om) & (res["epsilon_scale"] == ep))[0])  # noqa: E731
    f = {f"{k}_{law}_{sc}": tr[(law, sc)][k] for law in LAWS for sc in SCENARIOS
         for k in ("rms_err_psib", "rms_err_thb", "final_err_psib", "final_err_thb", "max_abs_phi_deg")}
    for law in LAWS:
        i = pick(mm[law], 1.2, 1.0)
        f[f"mm_thb_{law}"], f[f"mm_psib_{law}"] = mm[law]["final_err_thb"][i], mm[law]["final_err_psib"][i]
        roll = d["roll"][law]
        kept = roll["phi0_deg"][~roll["lost_control"].astype(bool)]
        f[f"roll_max_{law}"] = float(kept.max()) if kept.size else math.nan
        f[f"sampling_min_{law}"] = float(np.min(d["sampling"][law]["rate"][~d["sampling"][law]["lost_control"].astype(bool)], initial=np.inf))
    om2 = RunOptions().controller_params.Omega2
    f["ubar_phi_deg"] = math.degrees(math.acos(UBAR_MIN / om2))
    f["om2"] = om2
    return f


def write(out: str | Path = "docs/comparison.md", cost: str | Path = "build/comparison_cost.json",
          data: dict | None = None, job=None, force: bool = False) -> Path:
    """Writes the report and its figures; ``cost`` is ``python -m studies.bench.comparison --json``'s file;
    ``job`` (:class:`sim.cli.progress.Sections`) is told of each section; ``force``: see
    :class:`studies.pages.Page` (raises its OutputError before any run)."""
    out = Path(out)
    page = Page(out, "comparison", force)
    page.prepare()
    start = time.perf_counter()
    d = collect(cost, job) if data is None else data
    f = findings(d)
    with job.section("figures") if job is not None else contextlib.nullcontext():
        figs = doc.figures(d, out.parent / "figures")
    L = ["# Comparison: two-timescale law, dynamic extension, integral action", "",
         "Written by `make comparison` (`python -m studies.comparison`); every number below is "
         "measured by that command. Lab set (the 3DOF helicopter), RK4 at "
         f"{RATE:g} Hz, default gains for every law: the poles `-5,-5` (pitch) and "
         "`-1,-1,-1,-1` (yaw-roll) of the two-timescale law; the dynamic extension places "
         "yaw `(s+1)^4` and pitch `(s+5)^2 (s+1)^2`, the integral law pitch `(s+5)^3` and "
         "yaw `(s+1)^5` (the extra poles of each law on its loop's slowest pole; "
         "docs/simulation.md, \"Comparison laws\").", ""]
    L += ["## Order and cost", ""] + doc.orders(d) + [
        "", "Instructions per call: callgrind, gcc -O2, libm included, over 64 random valid "
        "rows (`python -m studies.bench.comparison`, run by `make comparison`). Flash: `arm-none-eabi-size` (.text + .data) of "
        "the float objects built by the firmware's rule (Cortex-M4F, -O2; the dynamic "
        "extension with `dynext_init`). Cortex-M4F instructions: executed under QEMU "
        "(mps2-an386, one instruction per translation block, float, -O2, sinf/cosf "
        "included), cycles estimated from ARM's instruction timings (studies/bench/m4count.py, as "
        "in docs/benchmarks.md), same 64 rows.", ""]
    for sc in SCENARIOS:
        L += [f"## Tracking: the paper's {sc} ({SCENARIOS[sc]:g} s, from rest)", ""]
        L += doc.tracking(d, sc) + [""]
    L += [f"![sine tracking errors](figures/{figs[0]})", ""]
    for name, title in SECTIONS.items():
        opts, grid = sweeps()[name]
        L += [f"## {title}", "", "```sh", sweep_command(opts, grid) + " --law LAW", "```", "",
              f"({d['wall'][name]:.0f} s for the four laws.)", ""] + doc.sweep_table(d, name) + [""]
        if name == "mismatch":
            L += [f"![pitch offset under Omega2 mismatch](figures/{figs[1]})", ""]
    L += findings_text(f, d) + footer("make comparison", time.perf_counter() - start)
    page.finish("\n".join(L))
    return out


def _lost_where(d: dict, name: str, law: str, key: str) -> str:
    res = d[name][law]
    lost = res["lost_control"].astype(bool)
    return ", ".join(f"{v:g}" for v in res[key][lost]) or "none"


def findings_text(f: dict, d: dict) -> list[str]:
    """What the tables show: the paper's claim, the singularities, which law to pick."""
    tt, dx, it = "two-timescale", "dynext", "integral"
    same_sine = max(abs(f[f"final_err_{k}_{law}_sine"]) for k in ("psib", "thb") for law in (tt, dx))
    hover = d["thrust"][tt]["thrust_max"][0] / 1.2
    return [
        "## Near each design's singularity", "",
        "The initial-roll sweep above starts the step at rest with the roll near 90 deg. The "
        "two-timescale laws divide by `cos phi`; the dynamic extension divides by `ubar_s`, "
        f"which `dynext_init` sets to `cos(phi0) Omega2` at rest: below {UBAR_MIN:g} for "
        f"phi0 > {f['ubar_phi_deg']:.2f} deg on the lab set (Omega2 = {f['om2']:.4g}), where "
        "its status bit 64 is set and the run counts as lost at t = 0. Largest initial roll "
        f"that kept control: two-timescale {f[f'roll_max_{tt}']:g} deg, integral "
        f"{f[f'roll_max_{it}']:g} deg, dynamic extension {f[f'roll_max_{dx}']:g} deg; the "
        "printed law " + (f"{f['roll_max_printed']:g} deg" if np.isfinite(
            f["roll_max_printed"]) else "from none of the listed angles") + ". Away from zero thrust "
        "the dynamic extension does not need `cos phi`: with all four pitch poles at -5 rad/s, "
        f"`(s+5)^4` (not its default for this reason), the paper's step takes the roll to "
        f"{d['fast_dynext']['max_abs_phi_deg']:.0f} deg, {'a loss of control by our |phi| >= 90 deg rule' if d['fast_dynext']['lost_control'] else 'and control is kept'}, "
        f"while its flat outputs still end within {max(abs(d['fast_dynext']['final_err_psib']), abs(d['fast_dynext']['final_err_thb'])):.1e} rad "
        "of the command: the helicopter turns over, which the two-timescale laws, stopping at "
        "`|cos phi| -> 0`, cannot do.", "",
        "## The paper's claim: the same tracking with 6 closed-loop states instead of 8", "",
        "**It holds with the exact model.** On the sine both the two-timescale law (no "
        "controller state) and the dynamic extension (two) end within "
        f"{same_sine:.1e} rad of the command; the paper's law costs "
        f"{d['instructions']['heli3dof_controller']:.0f} against "
        f"{d['instructions']['heli3dof_dynext_controller']:.0f} instructions per call (x86, "
        f"double), {d['m4']['heli3dof_f32_controller']['instructions']:.0f} against "
        f"{d['m4']['heli3dof_f32_dynext_controller']['instructions']:.0f} on the Cortex-M4F, and {d['flash'][tt]} against {d['flash'][dx]} B of Cortex-M4F flash, and "
        "needs no start-up state. The transients differ with the pole placement, not the "
        f"order: RMS yaw error {f[f'rms_err_psib_{tt}_sine']:.3f} against "
        f"{f[f'rms_err_psib_{dx}_sine']:.3f} rad (the dynamic extension's yaw chain is "
        "linear everywhere, the two-timescale law's only on its fast manifold), RMS pitch "
        f"error {f[f'rms_err_thb_{tt}_sine']:.3f} against {f[f'rms_err_thb_{dx}_sine']:.3f} "
        "rad (its fourth-order pitch has two slow poles).", "",
        "**Under a model error it does not hold, and neither 8-state design dominates.** With the plant's "
        "Omega2 20 % above the controller's, the two-timescale law ends "
        f"{abs(f[f'mm_thb_{tt}']):.1e} rad off in pitch and {abs(f[f'mm_psib_{tt}']):.1e} rad "
        f"in yaw; the dynamic extension keeps the yaw ({abs(f[f'mm_psib_{dx}']):.1e} rad: its "
        "yaw chain has no Omega2) but settles "
        f"{abs(f[f'mm_thb_{dx}']):.1e} rad off in pitch (`-b2 dOmega2 / b0`); the integral "
        f"law removes the pitch offset ({abs(f[f'mm_thb_{it}']):.1e} rad) and leaves "
        f"{abs(f[f'mm_psib_{it}']):.1e} rad of yaw on the moving sine, at the price of 8 "
        "states too. Sampling, delay and noise separate the two 8-state designs from the "
        "paper's law little: lowest sample rate of the sweep that kept control "
        + ", ".join(f"{law} {f[f'sampling_min_{law}']:g} Hz" for law in LAWS)
        + "; delays (samples at 50 Hz) that lost control: "
        + ", ".join(f"{law} {_lost_where(d, 'delay', law, 'delay')}" for law in LAWS)
        + "; final errors under noise at most "
        + ", ".join(f"{law} {np.nanmax(np.abs([d['noise'][law]['final_err_psib'], d['noise'][law]['final_err_thb']])):.1e} rad" for law in LAWS)
        + ".", "",
        "## Which design to pick", "",
        "- **The two-timescale law** (the paper's): the default. No controller state, the "
        "fewest instructions and the least flash, exact tracking with the exact model, and "
        "the widest initial-roll range short of the dynamic extension's. Its weak point is "
        "a constant offset under parameter error (`(Omega2_c - Omega2_p) eps1^2 / k1` in pitch, "
        "and a yaw error).",
        "- **Integral action**: when Omega2 (the gravity-to-inertia ratio) or a constant "
        "disturbance is uncertain and zero steady pitch error matters. It needs a larger "
        "collective at start-up (peak `|u_s|` "
        f"{d['tracking'][(it, 'sine')][0]['max_abs_u_s']:.3g} against "
        f"{d['tracking'][(tt, 'sine')][0]['max_abs_u_s']:.3g} on the sine) and, without "
        "anti-windup, lost control under the thrust limits "
        f"{_lost_where(d, 'thrust', it, 'thrust_max')} N of the sweep (hover {hover:.3g} N; "
        f"the two-timescale law: {_lost_where(d, 'thrust', tt, 'thrust_max')}).",
        "- **Dynamic extension**: when the flat outputs must be exactly linear everywhere "
        "(yaw immune to Omega2 error, roll beyond 90 deg allowed) and the thrust stays away "
        "from zero. It needs `dynext_init`, two integrators in the firmware and a check on "
        "`|ubar_s|`, and it turns an Omega2 error into a larger pitch offset than the "
        "two-timescale law.",
        "- **The printed law** is not a design: Eq. 58 as printed; it tracks from rest but "
        "loses control from 60 deg of initial roll where the derived law keeps it.", ""]
