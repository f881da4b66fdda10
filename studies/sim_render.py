"""The measured blocks of docs/simulation.md, rendered from its results file alone.

:func:`render_blocks` is pure: the same results give the same text, so a test can render
the page's blocks again from docs/simulation.results.json and find a figure edited by
hand or left behind by a change of the code.
"""
from __future__ import annotations


def _e(v: float, digits: int = 1) -> str:
    """``v`` in scientific notation without exponent padding: 6.6e-4, 2.0e4."""
    mantissa, exp = f"{v:.{digits}e}".split("e")
    return f"{mantissa}e{int(exp)}"


def _g(v: float) -> str:
    return f"{v:.3g}"


def _tol(v: float) -> str:
    """A tolerance as one writes it: 1e-8, 2.5e-9."""
    mantissa, exp = f"{v:e}".split("e")
    return f"{float(mantissa):g}e{int(exp)}"


def _rate(rate: float, hold: bool) -> str:
    name = f"{rate / 1000:g} kHz" if rate >= 1000 else f"{rate:g} Hz"
    return name + (", held control" if hold else "")


def _outcome(job: dict) -> str:
    """What a quoted command prints last, and its exit status."""
    line = job["loss"] or job["applied_warning"] or job["not_tracking"]
    said = f"prints `{line}` and " if line else ""
    return f"{said}exits {job['status']}"


def integrators(res: dict) -> str:
    it = res["integrators"]
    rows = [f"Measured on the `step` scenario (the hardest transient), lab parameters, first "
            f"{it['t_final']:g} s, at the RK4 steps, against DOP853 at "
            f"`rtol = {_tol(it['reference']['rtol'])}`, "
            f"`atol = {_tol(it['reference']['atol'])}`:", "",
            "| RK4 | max angle error | max rate error |", "|---|---|---|"]
    rows += [f"| {_rate(r['rate'], r['hold'])} | {_e(r['angle'])} rad | {_e(r['rate_err'])} rad/s |"
             for r in it["rows"]]
    return "\n".join(rows)


def exits(res: dict) -> str:
    base, held = res["exit-baseline"], res["exit-sampled"]
    return (f"For example `{base['command']}` (adaptive) {_outcome(base)}, and "
            f"`{held['command']}` (5 Hz sampled control) {_outcome(held)}.")


def infeasible(res: dict) -> str:
    sine, step = res["sine-lab"], res["step-lab"]
    return (f"`{sine['command']}` (DOP853, the default) prints `{sine['check_line']}` "
            f"(the command itself: about "
            f"hover), then `{sine['thrust_line']}` and `{sine['applied_warning']}`, and exits "
            f"{sine['status']}; `{step['command']}` likewise needs up to "
            f"{_g(step['max_thrust'])} N.")


def rig_file(res: dict) -> str:
    return f"```toml\n{res['rig']['rig_file'].rstrip()}\n```"


def rig_example(res: dict) -> str:
    rig = res["rig"]
    shown = [ln for ln in rig["summary"] if ln.startswith(("rig:", "controller model:",
                                                           "physical set:"))]
    thrust = rig["thrust_line"]
    return "\n".join([f"`{rig['command']}` with this file prints", "", "```text",
                      rig["check_line"], rig["summary"][0], *shown, "...", thrust, "```", "",
                      f"and exits {rig['status']} with `warning: infeasible run: ...` (the "
                      f"transient from rest needs up to {_g(rig['max_thrust'])} N of these "
                      f"{rig['limits'][1]:g} N rotors)."])


RESULT_ROWS = ("sine-lab", "sine-vtol", "step-lab", "step-vtol", "smooth-step-lab")


def results_table(res: dict) -> str:
    rows = ["| run | flat-output error at end | max roll | max u_s, u_d |", "|---|---|---|---|"]
    for key in RESULT_ROWS:
        r = res[key]
        rows.append(f"| {r['scenario']}, {r['params']}, t = {r['t_final']:g} s "
                    f"| {_e(r['final_err'][0], 0)}, {_e(r['final_err'][1], 0)} rad "
                    f"| {_g(r['max_roll_deg'])} deg | {_g(r['max_u'][0])}, {_g(r['max_u'][1])} |")
    tol = res["adaptive"]
    runs = ", ".join(f"`{res[k]['command'].removeprefix('python -m sim simulate ')}`"
                     for k in RESULT_ROWS)
    rows += ["", f"Each row is `python -m sim simulate` with DOP853 at "
                 f"`rtol = {_tol(tol['rtol'])}`, "
                 f"`atol = {_tol(tol['atol'])}` (its default): {runs}."]
    return "\n".join(rows)


def timescales(res: dict) -> str:
    lab, vtol = res["sine-lab"]["settle"], res["sine-vtol"]["settle"]
    step, smooth = res["step-lab"], res["smooth-step-lab"]
    return (f"The two timescales show in the sine runs: the pitch error stays below 1e-3 rad "
            f"after {_g(lab['0.001'][1])} s and below 1e-6 rad after {_g(lab['1e-06'][1])} s "
            f"({_g(vtol['0.001'][1])} s and {_g(vtol['1e-06'][1])} s with the VTOL numbers); "
            f"the yaw error only after {_g(lab['0.001'][0])} s and {_g(lab['1e-06'][0])} s with "
            f"the lab numbers ({_g(vtol['0.001'][0])} s and {_g(vtol['1e-06'][0])} s with the "
            f"VTOL ones). The smooth step prefilter cuts the peak collective input of the raw "
            f"step from {_g(step['max_u'][0])} to {_g(smooth['max_u'][0])} rad/s^2 (lab numbers, "
            f"the rows above).")


def _passes(r: dict) -> str:
    return (f"after {_g(r['lost_at'])} s" if r["lost_at"] is not None
            else f"not within {r['t_final']:g} s")


def baseline(res: dict) -> str:
    lab, vtol = res["baseline-lab"], res["baseline-vtol"]
    tol = lab["tol"]
    return (f"In the sine scenario (DOP853, `rtol = {_tol(tol['rtol'])}`, "
            f"`atol = {_tol(tol['atol'])}`, "
            f"as in the figure) the baseline's roll passes 90 deg {_passes(vtol)} with the VTOL "
            f"numbers and {_passes(lab)} with the lab numbers and keeps spinning: "
            f"{_e(vtol['final_roll_deg'])} deg and {_e(lab['final_roll_deg'])} deg after "
            f"{lab['t_final']:g} s. Under the two-timescale law the roll peaks at "
            f"{_g(res['sine-lab']['max_roll_deg'])} deg (lab) and "
            f"{_g(res['sine-vtol']['max_roll_deg'])} deg (VTOL) in the sine runs of the Results "
            f"table.")


def printed_code(res: dict) -> str:
    two, printed = res["printed-two-timescale"], res["printed-printed"]
    return "\n".join([
        "```python", "from sim import get_scenario, simulate",
        'for law in ("two-timescale", "printed"):',
        f'    r = simulate(get_scenario("sine", t_final={two["t_final"]!r}), law=law)'
        "   # lab helicopter",
        f"    print(law, abs(r.flat_error[-1, 0]))    # {_e(two['final_err'][0])} rad, "
        f"{_e(printed['final_err'][0])} rad", "```"])


def printed_chain(res: dict) -> str:
    two, printed = res["printed-two-timescale"], res["printed-printed"]
    t1, t2 = two["chain"]
    return (f"Over {t1:g}..{t2:g} s of the same run the yaw error departs from the linear chain "
            f"by {_e(printed['chain_defect'])} rad with the printed law and by "
            f"{_e(two['chain_defect'], 0)} rad (integration error) with the derived one "
            f"(DOP853 at `simulate`'s default `rtol = {_tol(res['adaptive']['rtol'])}`, "
            f"`atol = {_tol(res['adaptive']['atol'])}`; "
            f"`studies.sim_metrics.linear_chain_defect`, also used by `tests/test_sim.py`).")


def _cell(window: list[float]) -> str:
    whole, first, second = window
    decaying = whole > 1e-12 and second < 0.1 * first
    return f"{_e(whole)} rad" + (", still decaying" if decaying else "")


def remark3(res: dict) -> str:
    rows = (("unconverted (flat command = original command)", "sine-vtol"),
            ("Remark 3, 0 iterations (paper's approximation)", "remark3-0"),
            ("Remark 3, 1 fixed-point iteration (default)", "remark3-1"))
    t1, t2 = res["remark3-1"]["window"]
    tol = res["adaptive"]
    out = [f"Largest errors over {t1:g}..{t2:g} s of the sine scenario, VTOL numbers (DOP853, "
           f"`rtol = {_tol(tol['rtol'])}`; still decaying: the largest error over the second half "
           f"is below a tenth of the first half's):", "",
           "| commands | yaw psi - psi_c | pitch theta - theta_c |",
           "|---|---|---|"]
    out += [f"| {label} | {_cell(res[key]['window_err']['yaw'])} "
            f"| {_cell(res[key]['window_err']['pitch'])} |" for label, key in rows]
    return "\n".join(out)


def run(res: dict) -> str:
    """The footer of the run that measured the blocks (command, date, wall time, machine)."""
    from studies.footer import footer_lines

    lines = footer_lines(res["run"])
    start = next(i for i, ln in enumerate(lines) if ln.startswith("Written by"))
    return "\n".join(["The marked blocks of this page were w" + lines[start][1:],
                      *lines[start + 1:]]).strip()


RENDER = {"integrators": integrators, "exit-examples": exits, "infeasible-lab": infeasible,
          "rig-file": rig_file, "rig-example": rig_example, "results": results_table,
          "timescales": timescales, "baseline": baseline, "printed-code": printed_code,
          "printed-chain": printed_chain, "remark3": remark3, "run": run}


def render_blocks(results: dict) -> dict[str, str]:
    """Name -> body of every measured block of docs/simulation.md."""
    return {name: fn(results) for name, fn in RENDER.items()}
