"""A study's sweeps, grouped into as few batched jobs as the engine allows.

A :class:`Sweep` is a table of runs (a grid, repeated for noise seeds) under
shared options, measured for a set of designs. :func:`measure` puts the sweeps
that share a law and options into one :class:`studies.jobs.Job` (tables stacked,
every design of that law on every row: extra rows cost little in a batch), runs
the jobs in worker processes and hands back, per sweep, its grid and each design's
figures of merit as plain lists (what a results file holds).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.run.metrics import tracked
from sim.run.options import RunOptions
from sim.sweeps.runner import design
from studies.jobs import HELD_SUBSTEP, Design, Job, run_jobs

#: Figures of merit kept per run (those of the summary that a run has).
METRICS = ("final_err_psib", "final_err_thb", "rms_err_psib", "rms_err_thb", "max_err_psib",
           "max_err_thb", "tail_rms_err_psib", "tail_rms_err_thb", "max_abs_phi_deg",
           "max_abs_theta_deg", "max_abs_u_s", "max_abs_u_d", "settle_psib", "settle_thb",
           "lost_control", "tracked", "t_lost", "lost_why", "guard_cos_phi", "guard_a",
           "guard_ubar", "min_F1", "max_F1", "min_F2", "max_F2")


@dataclass(frozen=True)
class Sweep:
    """Runs of a grid under ``opts`` for each design.

    Attributes:
        name: Its key in the results.
        opts: Shared options (scenario, rate, hold, duration, noise, limits).
        grid: ``NAME=V1,V2,...`` items of ``python -m sim sweep --grid``.
        designs: The designs measured.
        seeds: Each grid point run this many times (noise seeds ``opts.seed + i``,
            ``i`` the run's row in its job).
        vary: ``NAME=LO:HI`` items of ``--vary`` (Monte Carlo: ``runs`` uniform draws
            per grid point, seeded with ``opts.seed``).
        runs: Draws per grid point with ``vary``.
    """

    name: str
    opts: RunOptions
    grid: tuple
    designs: tuple
    seeds: int = 1
    vary: tuple = ()
    runs: int | None = None

    def table(self) -> dict[str, np.ndarray]:
        t = design(list(self.grid), list(self.vary), self.runs, self.opts.seed)
        return {k: np.repeat(v, self.seeds) for k, v in t.items()}


def hover(params: str = "lab") -> float:
    """Per-rotor hover thrust (N) of a named set with a physical set."""
    from sim.model.thrust import apply_matrix, thrust_matrix

    om2 = RunOptions(params=params).controller_params.Omega2
    return float(apply_matrix(thrust_matrix(params), np.array([[om2, 0.0]]))[0, 0])


def group_key(s: Sweep, d: Design):
    """The job a design of a sweep runs in: one per law, law folder, options and limits."""
    return (d.law, d.changes.get("law_dir"), repr(s.opts), "thrust_max" in s.table())


def _clean(v: np.ndarray) -> list:
    return [None if (isinstance(x, float) and np.isnan(x)) else x for x in v.tolist()]


def measure(sweeps, bar=None, workers: int | None = None) -> dict[str, dict]:
    """Sweep name -> ``{"grid": {NAME: [...]}, "designs": {label: {metric: [...]}}}``."""
    groups: dict = {}
    for s in sweeps:
        for d in s.designs:
            g = groups.setdefault(group_key(s, d), {"sweeps": [], "designs": {}})
            if s not in g["sweeps"]:
                g["sweeps"].append(s)
            g["designs"][d.label] = d
    jobs, spans, sizes = [], {}, {}
    for i, g in enumerate(groups.values()):
        table, spans[i] = _stack(g["sweeps"])
        sizes[i] = len(next(iter(table.values())))
        jobs += _split(i, g["sweeps"][0].opts, tuple(g["designs"].values()), table)
    jobs.sort(key=lambda j: -j[1])  # longest first
    parts = run_jobs([job for job, _, _ in jobs], bar, workers)
    done: dict = {}  # group -> design -> metric -> column over the group's table
    for job, _, (i, rows) in jobs:
        for label, res in parts[job.key].items():
            whole = done.setdefault(i, {}).setdefault(label, {})
            for m, v in res.items():
                if m not in whole:
                    whole[m] = np.zeros(sizes[i], bool) if v.dtype == bool else np.full(sizes[i], np.nan)
                whole[m][rows] = v
    out: dict = {s.name: {"grid": {k: v.tolist() for k, v in s.table().items()}, "designs": {}}
                 for s in sweeps}
    for i, (key, g) in enumerate(groups.items()):
        for s in g["sweeps"]:
            a, b = spans[i][s.name]
            for d in s.designs:
                if group_key(s, d) != key:
                    continue
                res = dict(done[i][d.label])
                res["tracked"] = tracked(res)
                out[s.name]["designs"][d.label] = {
                    m: _clean(np.asarray(res[m][a:b], dtype=float)) for m in METRICS if m in res}
    for s in sweeps:  # the designs in the sweep's order
        have = out[s.name]["designs"]
        out[s.name]["designs"] = {d.label: have[d.label] for d in s.designs}
    return out


def _stack(sweeps) -> tuple[dict, dict]:
    """The sweeps' tables stacked (a name a sweep does not vary takes its options' value)
    and each sweep's span of rows."""
    tables = [s.table() for s in sweeps]
    names = sorted({n for t in tables for n in t})
    stacked, spans, start = {n: [] for n in names}, {}, 0
    for s, t in zip(sweeps, tables):
        r = len(next(iter(t.values())))
        for n in names:
            stacked[n].append(t[n] if n in t else np.full(r, _default(n, s.opts)))
        spans[s.name] = (start, start + r)
        start += r
    return {n: np.concatenate(v) for n, v in stacked.items()}, spans


def _split(group: int, opts: RunOptions, designs: tuple, table: dict) -> list:
    """One group's jobs, one per rate (each rate is a batch of its own anyway, and jobs
    run in parallel): (job, its cost in plant steps, (group, the table's rows it runs))."""
    r = len(next(iter(table.values())))
    rates = table.get("rate", np.full(r, opts.rate))
    out = []
    for rate in np.unique(rates):
        rows = np.flatnonzero(rates == rate)
        job = Job(f"{group}/{rate:g}", opts, designs, {n: v[rows] for n, v in table.items()})
        held = max(1, round(1.0 / (rate * HELD_SUBSTEP))) if opts.hold else 1
        out.append((job, opts.scenario_obj.t_final * rate * held, (group, rows)))
    return out


def _default(name: str, opts: RunOptions) -> float:
    """The value a run takes for a sweep name it does not vary (the options' own)."""
    x0 = dict(zip(("psi0", "_", "theta0"), opts.x0))
    return {"epsilon_scale": 1.0, "Omega2_scale": 1.0, "phi0_deg": float(np.degrees(opts.x0[4])),
            "psi0": x0["psi0"], "theta0": x0["theta0"],
            "eps1": opts.gains_obj.eps1, "rate": opts.rate, "delay": float(opts.delay),
            "noise_angle": opts.noise[0], "noise_rate": opts.noise[1]}[name]


def sweep_command(s: Sweep, design_: Design | None = None) -> str:
    """The ``python -m sim sweep`` line of a sweep (``--law LAW`` unless a design is given)."""
    o = s.opts
    parts = [f"python -m sim sweep --scenario {o.scenario} --integrator rk4 --rate {o.rate:g}",
             f"--t-final {o.scenario_obj.t_final:g}"] + (["--hold"] if o.hold else [])
    if o.thrust_limits:
        parts.append(f"--thrust-limits {o.thrust_limits[0]:g},{o.thrust_limits[1]:g}")
    parts += [f"--grid {g}" for g in s.grid] + [f"--vary {v}" for v in s.vary]
    if s.runs:
        parts.append(f"--runs {s.runs} --seed {o.seed}")
    if o.params != "lab":
        parts.insert(1, f"--params {o.params}")
    parts.append("--law LAW" if design_ is None else f"--law {design_.law}")
    return " ".join(parts)
