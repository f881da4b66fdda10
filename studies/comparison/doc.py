"""Tables and figures of docs/comparison.md from the measurements of :mod:`studies.comparison.measure`."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from studies.comparison.measure import LAWS, SCENARIOS  # noqa: E402
from sim.model.laws import get_law  # noqa: E402

TITLES = {"two-timescale": "two-timescale (paper)", "printed": "printed Eq. 58 (reference)",
          "integral": "integral action", "dynext": "dynamic extension"}
SWEEP_KEYS = {  # sweep -> (grid names shown, figures of merit per cell)
    "mismatch": (("Omega2_scale", "epsilon_scale"), ("final_err_psib", "final_err_thb")),
    "sampling": (("rate",), ("final_err_psib", "final_err_thb")),
    "delay": (("delay",), ("final_err_psib", "final_err_thb")),
    "noise": (("noise_angle", "noise_rate"), ("final_err_psib", "final_err_thb")),
    "thrust": (("thrust_max",), ("final_err_psib", "final_err_thb")),
    "roll": (("phi0_deg",), ("final_err_psib", "final_err_thb")),
}


def table(cols: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)] + [
        "| " + " | ".join(r) + " |" for r in rows]


def cell(res: dict, i: int, keys) -> str:
    """``|e1| / |e2|`` of row i, or why the run lost control."""
    if res["lost_control"][i]:
        ts = res.get("t_singular", np.full(len(res["lost_control"]), np.nan))[i]
        return f"singular (ubar_s) at {ts:g} s" if np.isfinite(ts) else f"lost at {res['t_lost'][i]:.3g} s"
    return " / ".join(f"{abs(res[k][i]):.1e}" for k in keys)


def orders(data: dict) -> list[str]:
    rows = []
    for law in LAWS:
        fn = get_law(law).function.__name__
        n = get_law(law).n_state
        rows.append([TITLES[law], str(n), str(6 + n),
                     f"{data['instructions'][f'heli3dof_{fn}']:.0f}",
                     f"{data['instructions'][f'heli3dof_f32_{fn}']:.0f}",
                     f"{data['m4'][f'heli3dof_f32_{fn}']['instructions']:.0f}",
                     f"{data['m4'][f'heli3dof_f32_{fn}']['cycles']:.0f}", str(data["flash"][law])])
    return table(["law", "controller states", "closed-loop states", "x86 instr./call (double)",
                  "x86 instr./call (float)", "M4F instr./call", "M4F cycles (est.)",
                  "M4F flash (B)"], rows)


def tracking(data: dict, scenario: str) -> list[str]:
    rows = []
    for law in LAWS:
        s = data["tracking"][(law, scenario)][0]
        rows.append([TITLES[law], f"{s['rms_err_psib']:.3e}", f"{s['rms_err_thb']:.3e}",
                     f"{abs(s['final_err_psib']):.1e}", f"{abs(s['final_err_thb']):.1e}",
                     f"{s['settle_psib']:.3g}", f"{s['settle_thb']:.3g}",
                     f"{s['max_abs_phi_deg']:.1f}", f"{s['max_abs_u_s']:.3g}",
                     "yes" if s["lost_control"] else "no"])
    return table(["law", "RMS e_psib", "RMS e_thb", "final abs e_psib", "final abs e_thb",
                  "settle psib (s)", "settle thb (s)", "max abs roll (deg)", "max abs u_s", "lost"],
                 rows)


def sweep_table(data: dict, name: str) -> list[str]:
    names, keys = SWEEP_KEYS[name]
    first = data[name][LAWS[0]]
    rows = [[f"{first[n][i]:g}" for n in names] + [cell(data[name][law], i, keys) for law in LAWS]
            for i in range(len(first[names[0]]))]
    return table(list(names) + [TITLES[law] for law in LAWS], rows)


def figures(data: dict, out: Path) -> list[str]:
    """Writes the sine tracking errors and the Omega2 mismatch curve; returns their names."""
    fig, ax = plt.subplots(1, 2, figsize=(12.0, 4.0), sharey=True)
    for law in LAWS:
        r = data["tracking"][(law, "sine")][1]
        e = np.maximum(np.abs(r.flat_error), 1e-16)
        for a, j in zip(ax, (0, 1)):
            a.semilogy(r.t, e[:, j], label=TITLES[law])
    for a, name in zip(ax, (r"$\bar\psi$", r"$\bar\theta$")):
        a.set(xlabel="t [s]", title=f"|{name} - command| [rad], sine, lab set")
        a.grid(True, which="both", alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "comparison_sine.png", dpi=90)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.0, 4.0))
    for law in LAWS:
        res = data["mismatch"][law]
        sel = res["epsilon_scale"] == 1.0
        ax.semilogy(res["Omega2_scale"][sel], np.maximum(np.abs(res["final_err_thb"][sel]), 1e-16),
                    "o-", label=TITLES[law])
    ax.set(xlabel="plant Omega2 / controller Omega2", ylabel="|final pitch error| [rad]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "comparison_mismatch.png", dpi=90)
    plt.close(fig)
    return ["comparison_sine.png", "comparison_mismatch.png"]
