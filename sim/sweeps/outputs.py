"""What ``sweep --out DIR`` writes: ``results.csv`` and summary figures.

``results.csv``: one row per run, the swept names, then ``OUTPUTS`` (errors of
the flat outputs at ``t_final`` and over the run in rad, peak ``|phi|`` in deg,
``lost_control`` 0/1, the largest absolute flat-output errors over the last
quarter of the run ``max_err_psib, max_err_thb`` in rad, ``tracked`` 0/1 as exit
status 0 of ``simulate``; ``tracked`` is added by the ``sweep`` command with its
``--track-tol``), then, not in the contract, ``guard_cos_phi, guard_a, guard_ubar``:
the fraction of the run before any loss of control during which each singular-state
guard of the law was active (sim.run.metrics, sampled every ``dt_out``). Figures: with
two or more grid names, heat maps of the largest errors over the last quarter and
of the share of lost runs over the first two; with one, the same as curves; with
Monte Carlo draws, each of those errors and the peak roll against each varied name
(``scatter.png``, titled with what was varied over what range; lost runs marked),
and histograms.
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from heli3dof.csvfile import write_csv  # noqa: E402
from sim.sweeps.runner import FLAGS, OUTPUTS  # noqa: E402

_TINY = 1e-16


def write_results(results: dict[str, np.ndarray], names: list[str], path: Path) -> Path:
    cols = names + [c for c in OUTPUTS if c in results]
    data = np.column_stack([results[c].astype(float) for c in cols])
    return write_csv(path, cols, data, set(FLAGS))


def _cell(results, mask, key, how):
    v = results[key][mask].astype(float)
    return how(v) if v.size else np.nan


def heat_maps(results: dict[str, np.ndarray], x: str, y: str, path: Path,
              caption: str | None = None) -> Path:
    """|final error| (worst over the other names, log10) and share of lost runs over (x, y)."""
    xs, ys = np.unique(results[x]), np.unique(results[y])
    panels = (("max_err_psib", r"log10 worst max $|\bar\psi$ error|, last quarter [rad]"),
              ("max_err_thb", r"log10 worst max $|\bar\theta$ error|, last quarter [rad]"),
              ("lost_control", "share of runs that lost control"))
    fig, ax = plt.subplots(1, 3, figsize=(15.0, 4.5))
    for a, (key, title) in zip(ax, panels):
        grid = np.full((len(ys), len(xs)), np.nan)
        for i, yv in enumerate(ys):
            for j, xv in enumerate(xs):
                m = (results[x] == xv) & (results[y] == yv)
                if key == "lost_control":
                    grid[i, j] = _cell(results, m, key, np.mean)
                else:
                    grid[i, j] = np.log10(max(_cell(results, m, key, lambda v: np.max(np.abs(v))),
                                              _TINY))
        im = a.imshow(grid, origin="lower", aspect="auto", cmap="viridis",
                      vmin=0.0 if key == "lost_control" else None,
                      vmax=1.0 if key == "lost_control" else None)
        a.set_xticks(range(len(xs)), [f"{v:g}" for v in xs], rotation=45)
        a.set_yticks(range(len(ys)), [f"{v:g}" for v in ys])
        a.set(xlabel=x, ylabel=y, title=title)
        fig.colorbar(im, ax=a)
    return _save(fig, path, None, caption)


def curves(results: dict[str, np.ndarray], x: str, path: Path,
           caption: str | None = None) -> Path:
    xs = np.unique(results[x])
    fig, ax = plt.subplots(1, 2, figsize=(11.0, 4.0))
    for key, label in (("max_err_psib", r"$\bar\psi$"), ("max_err_thb", r"$\bar\theta$")):
        worst = [max(np.max(np.abs(results[key][results[x] == v])), _TINY) for v in xs]
        ax[0].semilogy(xs, worst, "o-", label=f"worst max |{label} error|, last quarter")
    ax[0].set(xlabel=x, ylabel="rad")
    ax[0].legend()
    ax[1].plot(xs, [np.mean(results["lost_control"][results[x] == v]) for v in xs], "o-")
    ax[1].set(xlabel=x, ylabel="share of runs that lost control", ylim=(-0.05, 1.05))
    return _save(fig, path, None, caption)


def histograms(results: dict[str, np.ndarray], path: Path, caption: str | None = None) -> Path:
    lost = results["lost_control"].astype(bool)
    fig, ax = plt.subplots(1, 3, figsize=(15.0, 4.0))
    for a, key in zip(ax[:2], ("max_err_psib", "max_err_thb")):
        v = np.abs(results[key][~lost & np.isfinite(results[key])])
        a.hist(np.log10(np.maximum(v, _TINY)), bins=30)
        a.set(xlabel=f"log10 {key} (last quarter) [rad]", ylabel="runs (kept control)")
    ax[2].hist(results["max_abs_phi_deg"][np.isfinite(results["max_abs_phi_deg"])].clip(0, 180),
               bins=36, range=(0, 180))
    ax[2].set(xlabel="max |phi| [deg] (clipped at 180)", ylabel="runs")
    return _save(fig, path, f"{len(lost)} runs, {int(lost.sum())} lost control", caption)


def scatter(results: dict[str, np.ndarray], varied: dict[str, tuple], path: Path,
            caption: str | None = None) -> Path:
    """Each metric against each varied name (one panel each); ``varied``: name -> (lo, hi)."""
    keys = (("max_err_psib", r"max $|\bar\psi$ error|, last quarter [rad]"),
            ("max_err_thb", r"max $|\bar\theta$ error|, last quarter [rad]"),
            ("max_abs_phi_deg", "max |phi| [deg]"))
    lost = results["lost_control"].astype(bool)
    fig, ax = plt.subplots(len(keys), len(varied), figsize=(4.5 * len(varied), 9.0), squeeze=False)
    for j, name in enumerate(varied):
        for i, (key, label) in enumerate(keys):
            a, v = ax[i, j], np.abs(results[key].astype(float))
            if key != "max_abs_phi_deg":
                a.set_yscale("log")
                v = np.maximum(v, _TINY)
            a.plot(results[name][~lost], v[~lost], ".", ms=4, label="kept control")
            if lost.any():
                a.plot(results[name][lost], np.where(np.isfinite(v[lost]), v[lost], np.nanmax(v, initial=1.0)),
                       "rx", ms=5, label="lost control")
            a.set(xlabel=name, ylabel=label)
    ax[0, 0].legend()
    return _save(fig, path, scatter_title(varied, len(lost), int(lost.sum())), caption)


def scatter_title(varied: dict[str, tuple], runs: int, lost: int) -> str:
    """What a Monte Carlo figure shows: the runs, what was drawn over what range, the losses."""
    ranges = ", ".join(f"{n} in [{lo:g}, {hi:g}]" for n, (lo, hi) in varied.items())
    return f"{runs} runs, uniform draws of {ranges}; {lost} lost control"


def _save(fig, path: Path, title: str | None = None, caption: str | None = None) -> Path:
    """Writes the figure; ``title`` and ``caption`` (the rig loop the runs flew, wrapped)
    above it."""
    lines = ([title] if title else []) + (textwrap.wrap(caption, 150) if caption else [])
    if lines:
        fig.suptitle("\n".join(lines), **({"fontsize": 9} if caption else {}))
    for a in fig.axes:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


#: Every file :func:`write_outputs` may write into its folder.
OUTPUT_NAMES = ("results.csv", "heatmap.png", "curves.png", "scatter.png", "histograms.png")


def write_outputs(results, grid_names: list[str], vary_names: list[str], out: str,
                  ranges: dict[str, tuple] | None = None,
                  caption: str | None = None) -> list[Path]:
    """Writes ``results.csv`` and the figures into ``out``; returns the paths
    (``ranges``: the ``--vary`` name -> (lo, hi), default the drawn values' span;
    ``caption``: a line under each figure's title, the rig loop the runs flew)."""
    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    paths = [write_results(results, grid_names + vary_names, d / "results.csv")]
    if len(grid_names) >= 2:
        paths.append(heat_maps(results, grid_names[0], grid_names[1], d / "heatmap.png", caption))
    elif len(grid_names) == 1:
        paths.append(curves(results, grid_names[0], d / "curves.png", caption))
    if vary_names:
        ranges = ranges or {n: (float(np.min(results[n])), float(np.max(results[n])))
                            for n in vary_names}
        paths.append(scatter(results, {n: ranges[n] for n in vary_names}, d / "scatter.png",
                             caption))
        paths.append(histograms(results, d / "histograms.png", caption))
    return paths
