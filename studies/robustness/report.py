"""docs/robustness.md and its figures from the results file alone."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from heli3dof.generated import COS_PHI_MIN
from studies.results import block, interval, separated
from studies.tables import err_cell, limit, num, table, window

SOURCE = "docs/robustness.results.json by python -m studies.robustness"
INTRO = """# Before flying it: robustness of the two-timescale law

Written by `make robustness` (`python -m studies.robustness`) from
[robustness.results.json](robustness.results.json): the page and its figures are
rendered from that file alone, and `make test` renders the page again and
compares. Default gains (eps1 = 0.2, k1 = 1, k2 = 2, slow poles at -1 rad/s), RK4
at {rate:g} Hz (held inputs: plant steps of at most 5 ms). Errors are flat output
minus command (rad, the controller's epsilon) over a stated window, the last
quarter of each run: `max` is the largest absolute value there, `RMS` its RMS. The sine sweeps run 40 s, so that the window (30-40 s) starts after the start-up transient has decayed.
A run is *lost* when `|phi|` or `|theta|` reaches 90 deg or the state blows up,
and *tracked* when it is not lost and both `max` errors stay within 1e-2 rad
(`simulate`'s exit status 0). Each section gives the command of its sweep.
"""


def _col(s: dict, metric: str) -> np.ndarray:
    r = s["designs"]["two-timescale"]
    return np.array([np.nan if v is None else v for v in r[metric]], dtype=float)


def mismatch(d: dict, params: str) -> str:
    s = d["sweeps"][f"mismatch_{params}"]
    om2, g = d["Omega2"][params], s["grid"]
    pred = [abs(om2 * (1 - sc)) * d["eps1"] ** 2 / d["k1"] for sc in g["Omega2_scale"]]
    r = s["designs"]["two-timescale"]
    rows = [[f"{g['Omega2_scale'][i]:g}", f"{g['epsilon_scale'][i]:g}", num(r["max_err_thb"][i], ".3e"),
             num(pred[i], ".3e"), num(r["max_err_psib"][i], ".2e"), num(r["max_abs_phi_deg"][i], ".3g")]
            for i in range(len(pred))]
    return (f"```sh\n{d['commands'][f'mismatch_{params}']}\n```\n\n"
            + table(["Omega2_scale", "epsilon_scale", "max e_thb", "predicted |e_thb|", "max e_psib",
                     "max roll (deg)"], rows))


def mismatch_fit(d: dict, params: str) -> float:
    """Largest difference between the pitch offset and its prediction, epsilon exact."""
    s = d["sweeps"][f"mismatch_{params}"]
    g, r = s["grid"], _col(s, "max_err_thb")
    om2 = d["Omega2"][params]
    return max(abs(r[i] - abs(om2 * (1 - sc)) * d["eps1"] ** 2 / d["k1"])
               for i, sc in enumerate(g["Omega2_scale"]) if g["epsilon_scale"][i] == 1.0 and sc != 1.0)


def sampling(d: dict) -> str:
    s = d["sweeps"]["sampling"]
    g, r = s["grid"], s["designs"]["two-timescale"]
    delays, rates = sorted(set(g["delay"])), sorted(set(g["rate"]))
    idx = {(g["rate"][i], g["delay"][i]): i for i in range(len(g["rate"]))}
    rows = [[f"{rt:g}"] + [err_cell(r, idx[(rt, dl)]) for dl in delays] for rt in rates]
    return (f"```sh\n{d['commands']['sampling']}\n```\n\nLargest errors over "
            f"{window(d['durations']['short'])}, "
            "`max e_psib / max e_thb` (rad):\n\n"
            + table(["rate (Hz)"] + [f"delay {dl:g}" for dl in delays], rows))


def sampling_floor(d: dict, delay: float) -> float:
    s = d["sweeps"]["sampling"]
    keep = [i for i, v in enumerate(s["grid"]["delay"]) if v == delay]
    sub = {"grid": {"rate": [s["grid"]["rate"][i] for i in keep]},
           "designs": {"tt": {k: [v[i] for i in keep] for k, v in s["designs"]["two-timescale"].items()}}}
    return limit(sub, "rate", "tt", "down")


def noise(d: dict, params: str) -> tuple[str, list[str]]:
    s = d["sweeps"][f"noise_{params}"]
    g, r = s["grid"], s["designs"]["two-timescale"]
    levels = sorted(set(zip(g["noise_angle"], g["noise_rate"])))
    rows, verdicts = [], []
    for a, b in levels:
        rows_i = [i for i in range(len(g["noise_angle"])) if (g["noise_angle"][i], g["noise_rate"][i]) == (a, b)]
        iy = interval([r["tail_rms_err_psib"][i] for i in rows_i])
        ip = interval([r["tail_rms_err_thb"][i] for i in rows_i])
        rows.append([f"{a:g}", f"{b:g}", f"{num(iy[0], '.2e')} [{num(iy[1], '.2e')}, {num(iy[2], '.2e')}]",
                     f"{num(ip[0], '.2e')} [{num(ip[1], '.2e')}, {num(ip[2], '.2e')}]",
                     str(sum(1 for i in rows_i if r["lost_control"][i]))])
        larger = ("yaw" if iy[0] > ip[0] else "pitch") if separated(iy, ip) else None
        verdicts.append((a, b, larger))
    text = (f"```sh\n{d['commands'][f'noise_{params}']}\n```\n\n{d['seeds']} seeds per level "
            f"(noise seeds {d['noise_seed']} + i): RMS of each error over {window(d['durations']['short'])}, mean "
            "and 95 % interval of the mean.\n\n" + table(
                ["angle noise (rad)", "rate noise (rad/s)", "RMS e_psib", "RMS e_thb",
                 f"lost (of {d['seeds']})"], rows))
    words = [f"{a:g} rad / {b:g} rad/s: " + (f"{lg} larger" if lg else "intervals overlap")
             for a, b, lg in verdicts]
    return text, words


def attraction(d: dict) -> str:
    s = d["sweeps"]["attraction"]
    g = s["grid"]
    rows = []
    for e in sorted(set(g["eps1"])):
        idx = [i for i, v in enumerate(g["eps1"]) if v == e]
        row = [f"{e:g}"]
        for lb, r in s["designs"].items():
            kept = sum(1 for i in idx if not r["lost_control"][i])
            row.append(f"{kept} of {len(idx)}")
        rows.append(row)
    return (f"```sh\n{d['commands']['attraction']}\n```\n\nRuns that kept control, of the "
            f"starts at {', '.join(f'{v:g}' for v in sorted(set(g['phi0_deg'])))} deg of roll; "
            f"{sum(1 for v in set(g['phi0_deg']) if abs(v) > math.degrees(math.acos(COS_PHI_MIN)))} "
            f"of those starts are inside the clamp (|phi| > "
            f"{math.degrees(math.acos(COS_PHI_MIN)):.2f} deg, where |cos phi| < {COS_PHI_MIN:g}).\n\n"
            + table(["eps1"] + [f"kept: {lb}" for lb in s["designs"]], rows))


def thrust(d: dict, name: str) -> str:
    s = d["sweeps"][name]
    r = s["designs"]["two-timescale"]
    rows = [[f"{f:g}", f"{s['grid']['thrust_max'][i]:g}", "yes" if s["feasible"][i] else "no",
             err_cell(r, i), num(r["max_abs_phi_deg"][i], ".3g")]
            for i, f in enumerate(d["thrust_factors"])]
    return (f"```sh\n{d['commands'][name]}\n```\n\n"
            + table(["x hover", "thrust_max (N)", "feasible", "max e_psib / max e_thb", "max roll (deg)"], rows))


def monte_carlo(d: dict) -> str:
    s = d["sweeps"]["monte_carlo"]
    r = s["designs"]["two-timescale"]
    lost = sum(1 for v in r["lost_control"] if v)
    thb = np.array([v for v, l in zip(r["max_err_thb"], r["lost_control"]) if not l and v is not None])
    q = np.quantile(thb, [0.5, 0.95, 1.0]) if thb.size else [math.nan] * 3
    ranges = ", ".join(f"{n} in [{min(s['grid'][n]):.3g}, {max(s['grid'][n]):.3g}]"
                       for n in ("Omega2_scale", "epsilon_scale", "phi0_deg"))
    return (f"```sh\n{d['commands']['monte_carlo']}\n```\n\n{len(r['lost_control'])} uniform "
            f"draws ({ranges}): {lost} lost control; the largest pitch error over "
            f"{window(d['durations']['sine'])} has "
            f"median {num(q[0], '.2e')}, 95th percentile {num(q[1], '.2e')} and maximum "
            f"{num(q[2], '.2e')} rad. The figure plots each error against each drawn parameter.\n\n"
            "![monte carlo](figures/robustness_monte_carlo.png)")


def figures(d: dict, folder: Path) -> list[str]:
    """Draws the page's figures from the results; returns their names."""
    from sim.sweeps.outputs import scatter

    s = d["sweeps"]["monte_carlo"]
    res = {k: np.array(v, dtype=float) for k, v in s["grid"].items()}
    res.update({k: np.array([np.nan if x is None else x for x in v], dtype=float)
                for k, v in s["designs"]["two-timescale"].items()})
    ranges = {n: (min(s["grid"][n]), max(s["grid"][n])) for n in ("Omega2_scale", "epsilon_scale", "phi0_deg")}
    scatter(res, ranges, folder / "robustness_monte_carlo.png")
    return ["robustness_monte_carlo.png"]


def render(d: dict, footer: list[str]) -> str:
    from studies.robustness.findings import lines

    noise_lab, noise_vtol = noise(d, "lab"), noise(d, "vtol")
    parts = [INTRO.format(rate=d["rate"]), "## What to conclude", "",
             block("findings", "\n".join(lines(d, noise_lab[1], noise_vtol[1])), SOURCE), ""]
    long, short = (f"{d['durations'][k]:g} s" for k in ("sine", "short"))
    for title, name, body in (
            (f"Model mismatch, lab set (sine, {long})", "mismatch-lab", mismatch(d, "lab")),
            (f"Model mismatch, vtol set (sine, {long})", "mismatch-vtol", mismatch(d, "vtol")),
            (f"Monte Carlo: mismatch and initial roll together (lab set, sine, {long})",
             "monte-carlo", monte_carlo(d)),
            (f"Sampled control: rate and delay (lab set, sine, {short}, zero-order hold)",
             "sampling", sampling(d)),
            (f"Measurement noise, lab set ({d['noise_rate']:g} Hz, held; sine, {short})", "noise-lab", noise_lab[0]),
            (f"Measurement noise, vtol set ({d['noise_rate']:g} Hz, held; sine, {short})", "noise-vtol", noise_vtol[0]),
            (f"Region of attraction: initial roll near 90 deg (lab set, sine, "
             f"{d['durations']['roll']:g} s, RK4 at {d['roll_rate']:g} Hz)",
             "attraction", attraction(d)),
            (f"Thrust limits, lab set (step, {short}; rotors in [0, thrust_max])", "thrust-step",
             thrust(d, "thrust_step")),
            (f"Thrust limits, lab set (sine, {short}; rotors in [0, thrust_max])", "thrust-sine",
             thrust(d, "thrust_sine"))):
        parts += [f"## {title}", "", block(name, body, SOURCE), ""]
    return "\n".join(parts + footer)
