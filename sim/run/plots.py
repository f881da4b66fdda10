"""Matplotlib figures of closed-loop runs (angles in degrees, commands dashed)."""
from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sim.run.result import SimResult  # noqa: E402

RAD2DEG = 180.0 / np.pi
FIGSIZE = (10.0, 7.0)
DPI = 100
_TINY = 1e-16  # floor of log-scale error plots


def _finish(fig: plt.Figure, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_run(r: SimResult, path: str | Path, title: str | None = None,
             caption: str | None = None) -> Path:
    """Four panels: flat outputs vs commands, roll, tracking errors, inputs.

    Args:
        r: A two-timescale (or baseline) run.
        path: PNG file to write.
        title: Figure title; default names scenario, law and parameters.
        caption: More lines under the title (the rig loop the run flew: sensors,
            estimator, lag, limits), wrapped to the figure's width.
    """
    fig, ax = plt.subplots(2, 2, figsize=FIGSIZE, sharex=True)
    flat = r.law == "two-timescale"  # plot flat outputs psib, thb (Eqs. 11-12)
    y = r.flat(r.x, r.p)[:, [0, 2]] if flat else r.x[:, [0, 2]]
    c = r.ref[:, [0, 5]] if flat else r.cmd[:, [0, 3]]
    names = (r"$\bar\psi$", r"$\bar\theta$") if flat else (r"$\psi$", r"$\theta$")
    a = ax[0, 0]
    for k, (col, nm) in enumerate(zip(("C0", "C1"), names)):
        a.plot(r.t, y[:, k] * RAD2DEG, col, label=f"{nm} (yaw)" if k == 0 else f"{nm} (pitch)")
        a.plot(r.t, c[:, k] * RAD2DEG, "k", ls="--", lw=1.0, dashes=(4, 2 + 2 * k),
               label=f"{nm}$_c$ command")
    a.set(ylabel="angle [deg]", title="outputs vs commands")
    a.legend(fontsize=8)
    a = ax[0, 1]
    a.plot(r.t, r.x[:, 4] * RAD2DEG, "C2", label=r"roll $\phi$")
    a.plot(r.t, r.scenario.roll_ss(r.t, r.plant) * RAD2DEG, "k", ls="--", lw=0.8,
           label=r"$\phi_{ss}$ (Remark 3)")
    a.set(ylabel="roll angle [deg]", title="roll angle")
    a.legend(fontsize=8)
    a = ax[1, 0]
    err = r.flat_error if flat else r.output_error
    for k, (col, nm) in enumerate(zip(("C0", "C1"), names)):
        a.semilogy(r.t, np.maximum(np.abs(err[:, k]) * RAD2DEG, _TINY), col,
                   label=f"|{nm} - {nm}$_c$|")
    a.set(ylabel="|tracking error| [deg]", xlabel="time t [s]", title="tracking errors (log)")
    a.legend(fontsize=8)
    a = ax[1, 1]
    a.plot(r.t, r.u[:, 0], "C3", label=r"$u_s$ (collective)")
    a.plot(r.t, r.u[:, 1], "C4", label=r"$u_d$ (differential)")
    a.set(ylabel=r"input [rad/s$^2$]", xlabel="time t [s]", title="inputs")
    a.legend(fontsize=8)
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    head = title or (f"{r.scenario.name}: {r.law_label}" + (" law" if r.law_dir is None else "")
                     + f", {r.plant.description}")
    if caption:
        fig.suptitle(head + "\n" + "\n".join(textwrap.wrap(caption, 130)), fontsize=9)
    else:
        fig.suptitle(head)
    return _finish(fig, path)


def plot_baseline_comparison(runs: Sequence[tuple[str, SimResult]], path: str | Path) -> Path:
    """Side by side: original outputs (top) and roll angle (bottom) per run."""
    fig, ax = plt.subplots(2, len(runs), figsize=(4.2 * len(runs), 6.5), sharex=True, squeeze=False)
    for j, (label, r) in enumerate(runs):
        top, bottom = ax[0, j], ax[1, j]
        for k, (i, col, nm) in enumerate(((0, "C0", r"\psi"), (2, "C1", r"\theta"))):
            top.plot(r.t, r.x[:, i] * RAD2DEG, col, label=f"${nm}$")
            top.plot(r.t, r.cmd[:, 3 * k] * RAD2DEG, "k", ls="--", lw=1.0, dashes=(4, 2 + 2 * k),
                     label=f"${nm}_c$")
        top.set(title=label, ylabel="original outputs [deg]")
        top.legend(fontsize=8)
        peak = np.max(np.abs(r.x[:, 4])) * RAD2DEG
        bottom.plot(r.t, r.x[:, 4] * RAD2DEG, "C2",
                    label=rf"roll $\phi$, max $|\phi|$ = {peak:.3g} deg")
        bottom.set(xlabel="time t [s]", ylabel="roll angle [deg]")
        bottom.legend(fontsize=8)
        for a in (top, bottom):
            a.grid(True, alpha=0.3)
    fig.suptitle("Eq. 5 input-output linearization (baseline) vs the two-timescale law")
    return _finish(fig, path)


def plot_remark3(runs: Sequence[tuple[str, SimResult]], path: str | Path) -> Path:
    """Original-output errors |psi - psi_c|, |theta - theta_c| with and without Remark 3."""
    fig, ax = plt.subplots(1, 2, figsize=(10.0, 4.0), sharey=True)
    for label, r in runs:
        e = np.maximum(np.abs(r.output_error) * RAD2DEG, _TINY)
        for k in range(2):
            ax[k].semilogy(r.t, e[:, k], label=label)
    for a, nm in zip(ax, (r"|\psi - \psi_c|", r"|\theta - \theta_c|")):
        a.set(title=f"original output error ${nm}$", xlabel="time t [s]", ylabel="error [deg]")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(f"Remark 3: commands on (psi, theta), {runs[0][1].plant.description}")
    return _finish(fig, path)
