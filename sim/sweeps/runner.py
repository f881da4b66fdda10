"""Grids and Monte Carlo sets of runs, simulated together as batched arrays.

A design is a table of per-run values of ``SWEEP_NAMES`` (one array per name).
Runs are grouped by ``rate`` (one time grid per batch) and cut into batches of
at most ``batch`` runs; each batch is one call of the fixed-step engine. Run
``i`` (0-based row of the table) draws its noise from seed ``opts.seed + i``,
so ``simulate`` with the row's values and that seed reproduces it.
"""
from __future__ import annotations

import itertools
from typing import Callable, Iterable

import numpy as np

from sim.run import backends
from sim.run.engine import steps
from sim.run.metrics import GUARDS
from sim.run.options import SWEEP_NAMES, RunOptions, build

#: results.csv's columns after the swept names: the contract's, then (not in the
#: contract) the guard-activity fractions of sim.run.metrics.
OUTPUTS = ("final_err_psib", "final_err_thb", "rms_err_psib", "rms_err_thb",
           "max_abs_phi_deg", "lost_control", "max_err_psib", "max_err_thb", "tracked",
           *GUARDS)
FLAGS = ("lost_control", "tracked")  # 0/1 columns
INTEGER_NAMES = ("delay",)
MC_STREAM = 0x5EED  # Monte Carlo draws use seed (S, MC_STREAM), apart from the noise seeds


def _check_name(name: str) -> None:
    if name not in SWEEP_NAMES:
        raise ValueError(f"unknown sweep name {name!r}; choose one of {list(SWEEP_NAMES)}")


def parse_assignment(item: str, sep: str) -> tuple[str, list[float]]:
    """``NAME=V1,V2`` (sep ",") or ``NAME=LO:HI`` (sep ":") -> (name, values)."""
    name, eq, text = item.partition("=")
    _check_name(name)
    try:
        values = [float(v) for v in text.split(sep)] if eq else []
    except ValueError:
        values = []
    if not values or (sep == ":" and len(values) != 2) or not np.all(np.isfinite(values)):
        form = "NAME=V1,V2,..." if sep == "," else "NAME=LO:HI"
        raise ValueError(f"expected {form}, got {item!r}")
    if sep == ":" and not values[0] < values[1]:
        raise ValueError(f"{item!r}: need LO < HI")
    return name, values


def design(grid: Iterable[str], vary: Iterable[str], runs: int | None,
           seed: int) -> dict[str, np.ndarray]:
    """The per-run table: the cartesian product of the grids, each point repeated with
    ``runs`` uniform draws of the varied names (Monte Carlo) when there are any."""
    axes = dict(parse_assignment(g, ",") for g in grid)
    ranges = dict(parse_assignment(v, ":") for v in vary)
    if set(axes) & set(ranges):
        raise ValueError(f"{sorted(set(axes) & set(ranges))} both in --grid and --vary")
    if ranges and not runs:
        raise ValueError("--vary needs --runs N (N >= 1)")
    if runs and not ranges:
        raise ValueError("--runs needs at least one --vary NAME=LO:HI")
    if not axes and not ranges:
        raise ValueError("nothing to sweep: give --grid NAME=V1,V2,... or --vary NAME=LO:HI --runs N")
    points = list(itertools.product(*axes.values())) or [()]
    n = runs or 1
    table = {k: np.repeat([p[i] for p in points], n) for i, k in enumerate(axes)}
    rng = np.random.default_rng((seed, MC_STREAM))
    for name, (lo, hi) in ranges.items():
        table[name] = rng.uniform(lo, hi, len(points) * n)
    for name in INTEGER_NAMES:
        if name in table:
            if name in ranges:
                table[name] = np.floor(table[name])
            if np.any(table[name] != np.round(table[name])) or np.any(table[name] < 0):
                raise ValueError(f"{name}: needs nonnegative integers")
    return table


def chunks(opts: RunOptions, table: dict[str, np.ndarray], batch: int):
    """(options, per-run values, run indices) of each batch."""
    r = len(next(iter(table.values())))
    rates = table.get("rate", np.full(r, opts.rate))
    if np.any(rates <= 0):
        raise ValueError("rate: needs positive values (Hz)")
    for rate in np.unique(rates):
        idx = np.flatnonzero(rates == rate)
        for start in range(0, len(idx), batch):
            rows = idx[start:start + batch]
            over = {k: v[rows] for k, v in table.items() if k != "rate"}
            yield opts.replace(rate=float(rate)), over, rows


def simulate_chunk(opts: RunOptions, over: dict[str, np.ndarray], rows: np.ndarray,
                   progress: Callable[[int], None] | None = None) -> dict[str, np.ndarray]:
    """The figures of merit of one batch (every key of ``Metrics.summary``)."""
    backends.check(opts.backend, opts.law, "rk4")
    law, commands, batch, metrics = build(opts, over, len(rows), seeds=opts.seed + rows)
    t_final = opts.scenario_obj.t_final
    backends.run_batch(opts.backend, law, commands, batch, metrics, t_final, opts.rate,
                       opts.hold, dt_out=opts.dt_out, progress=progress)
    return metrics.summary()


def work(opts: RunOptions, rows: np.ndarray) -> int:
    """Run-steps of a batch (the unit of the progress bar)."""
    return steps(opts.scenario_obj.t_final, opts.rate) * len(rows)


def run_sweep(opts: RunOptions, table: dict[str, np.ndarray], batch: int = 1000,
              progress=None) -> dict[str, np.ndarray]:
    """Simulates every run of the table in this process; returns the table with the
    figures of merit of each run appended (``OUTPUTS`` and the rest of the summary)."""
    parts = []
    for o, over, rows in chunks(opts, table, batch):
        parts.append((rows, simulate_chunk(o, over, rows, progress and progress.advance)))
    return assemble(table, parts)


def assemble(table: dict[str, np.ndarray], parts) -> dict[str, np.ndarray]:
    """Puts the batches' results back in the order of the table."""
    r = len(next(iter(table.values())))
    out = {k: np.asarray(v) for k, v in table.items()}
    for rows, res in parts:
        for key, values in res.items():
            if key not in out:
                out[key] = np.full(r, np.nan) if values.dtype != bool else np.zeros(r, bool)
            out[key][rows] = values
    return out
