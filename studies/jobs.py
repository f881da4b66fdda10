"""Batched closed-loop runs for the studies: designs of one law simulated together.

A study measures *designs* (a law with its gains) on *tables* of per-run sweep
values (the names of ``python -m sim sweep``). A :class:`Job` is one law on one
scenario and rate setting: every design of the job runs every row of its table,
and the designs of a job are simulated in one batch (the generated laws cost
about the same for one row as for two hundred), so a study's wall time grows with
its number of jobs, not of runs. Each row is computed exactly as it is alone
(the engine's rule), so a row here reproduces with ``python -m sim simulate`` or
``sweep`` and the design's options. Jobs run in worker processes
(:func:`run_jobs`); their results do not depend on how many.
"""
from __future__ import annotations

import dataclasses
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field

import numpy as np

from sim.model.thrust import ThrustLimits
from sim.run.engine import Batch, run_batch
from sim.run.metrics import Metrics
from sim.run.options import RunOptions, build
from sim.sweeps.runner import assemble, chunks

#: s: the plant's RK4 step under a held input in the studies (the engine's default is
#: 1 ms): the step of the continuous-control runs at 200 Hz, whose accuracy those show.
HELD_SUBSTEP = 5e-3


@dataclass(frozen=True)
class Design:
    """A law with its gains.

    Attributes:
        label: Its name in the tables.
        law: ``--law`` name.
        changes: :class:`RunOptions` fields that set its gains (``poles``, ``eps1``,
            ``gains``, ``ki``, ``law_dir``).
        p_law: Entries of the law's parameter vector set directly, index -> value
            (gains that no option places), or empty.
    """

    label: str
    law: str
    changes: dict = field(default_factory=dict)
    p_law: tuple = ()

    def options(self, opts: RunOptions) -> RunOptions:
        return opts.replace(law=self.law, **self.changes)


@dataclass(frozen=True)
class Job:
    """Every design on every row of a table, under the shared options ``opts``."""

    key: str
    opts: RunOptions
    designs: tuple
    table: dict

    def rows(self) -> int:
        return len(next(iter(self.table.values()))) * len(self.designs)


def _merge(parts) -> tuple:
    """One batch of the (law, commands, batch, metrics) of several builds of one law."""
    law, commands = parts[0][0], parts[0][1]
    bs, ms = [p[2] for p in parts], [p[3] for p in parts]
    cat = lambda name: np.concatenate([getattr(b, name) for b in bs])  # noqa: E731
    limits = None if bs[0].limits is None else ThrustLimits(np.concatenate([b.limits.rig for b in bs]))
    batch = Batch(cat("p_ctrl"), cat("p_plant"), cat("x0"), cat("delay"), cat("noise"), cat("seed"),
                  limits, cat("p_law"))
    m = ms[0]
    metrics = Metrics(m.ref, m.cmd, np.concatenate([x.p for x in ms]), m.A, m.t_tail, m.flat)
    return law, commands, batch, metrics


def _simulate(opts: RunOptions, over: dict, rows: np.ndarray, designs) -> list[dict]:
    parts = []
    for d in designs:
        part = build(d.options(opts), over, len(rows), seeds=opts.seed + rows)
        for i, v in d.p_law:
            part[2].p_law[:, i] = v
        parts.append(part)
    groups: dict = {}
    for i, part in enumerate(parts):  # rows with and without thrust limits never share a batch
        groups.setdefault(part[2].limits is None, []).append(i)
    out: list = [None] * len(designs)
    for members in groups.values():
        law, commands, batch, metrics = _merge([parts[i] for i in members])
        run_batch(law, commands, batch, metrics, opts.scenario_obj.t_final, opts.rate, opts.hold,
                  dt_out=opts.dt_out, max_substep=HELD_SUBSTEP, stop_when_lost=True)
        summary = metrics.summary()
        for k, i in enumerate(members):
            sl = slice(k * len(rows), (k + 1) * len(rows))
            out[i] = {name: v[sl] for name, v in summary.items()}
    return out


def run_job(job: Job) -> dict[str, dict[str, np.ndarray]]:
    """Design label -> the table with every figure of merit appended (as ``run_sweep``)."""
    parts: dict = {d.label: [] for d in job.designs}
    for o, over, rows in chunks(job.opts, job.table, 1000):
        for d, res in zip(job.designs, _simulate(o, over, rows, job.designs)):
            parts[d.label].append((rows, res))
    return {label: assemble(job.table, p) for label, p in parts.items()}


def workers() -> int:
    """Worker processes: ``HELI3DOF_JOBS`` or the machine's cores."""
    return max(1, int(os.environ.get("HELI3DOF_JOBS", os.cpu_count() or 1)))


def run_jobs(jobs, bar=None, n: int | None = None) -> dict[str, dict]:
    """Runs the jobs (in ``n`` worker processes, default :func:`workers`; give the longest
    first); job key -> :func:`run_job`'s result. ``bar.advance(1)`` is called as each job ends."""
    n = workers() if n is None else n
    out = {}
    if n == 1 or len(jobs) == 1:
        for job in jobs:
            out[job.key] = run_job(job)
            if bar is not None:
                bar.advance(1)
        return out
    with ProcessPoolExecutor(n) as pool:
        futures = {pool.submit(run_job, job): job.key for job in jobs}
        for fut in as_completed(futures):
            out[futures[fut]] = fut.result()
            if bar is not None:
                bar.advance(1)
    return out


def replace(design: Design, **changes) -> Design:
    """A copy of ``design`` with fields changed."""
    return dataclasses.replace(design, **changes)
