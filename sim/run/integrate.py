"""Closed-loop simulation of one run, driven only by the generated functions.

Two integrators: scipy's adaptive ``solve_ivp`` (DOP853, tight tolerances) for
accuracy with continuous control, and the fixed-step engine of
:mod:`sim.run.engine` (RK4 at ``rate`` Hz; with ``hold`` sampled control with
delay and noise), the same code that runs the sweeps.
"""
from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from sim.run import backends
from sim.run.engine import limited_control, steps
from heli3dof.models import DEFAULT_GAINS, LAB_HELICOPTER_DEFAULTS, Gains, PlantParams
from sim.model.laws import LAWS
from sim.run.result import SimResult, SimulationError
from sim.run.options import RunOptions, build
from sim.model.scenarios import Scenario

INTEGRATORS = ("adaptive", "rk4")
__all__ = ["INTEGRATORS", "LAWS", "SimulationError", "simulate", "run"]


def simulate(scenario: Scenario, plant_params: PlantParams = LAB_HELICOPTER_DEFAULTS,
             gains: Gains = DEFAULT_GAINS, law: str = "two-timescale",
             integrator: str = "adaptive", rate: float = 1000.0, hold: bool = False,
             dt_out: float = 0.01, x0: np.ndarray | None = None, rtol: float = 1e-10,
             atol: float = 1e-12, **options) -> SimResult:
    """Simulates the plant (Eqs. 1-3) in closed loop with one of the laws.

    Args:
        scenario: Commands and duration (see :func:`sim.model.scenarios.get_scenario`).
        plant_params: Physical parameters (epsilon, Omega^2) of the controller, and
            of the plant unless ``plant_params=...`` is among ``options``.
        gains: Controller gains; the baseline uses eps1, k1, k2 on both channels.
        law: One of ``LAWS``: "two-timescale" (Eqs. 55-65), "printed" (Eq. 58 as
            printed), "baseline" (Eq. 5), "dynext" (Remark 1), "integral",
            "integral-aw" (the integral law with its anti-windup rule under thrust limits) or

            "lqr-integral" (LQR with integral action at hover, :mod:`sim.model.lqr`).
        integrator: "adaptive" (solve_ivp DOP853) or "rk4" (fixed step).
        rate: RK4 step (and control sample) rate in Hz.
        hold: RK4 only: sampled control, u held over each sample period.
        dt_out: Output sample period in s (at least one RK4 step).
        x0: Initial state; default rest at the origin.
        rtol: Relative tolerance of the adaptive integrator.
        atol: Absolute tolerance of the adaptive integrator.
        **options: Further fields of :class:`sim.run.options.RunOptions` (``plant_params``,
            ``delay``, ``noise``, ``seed``, ``thrust_limits``).

    Raises:
        ValueError: Unknown law or integrator, nonpositive rate or dt_out, sampled
            options without RK4 and hold.
        SimulationError: The adaptive integrator failed.
    """
    opts = RunOptions(scenario=scenario, params=plant_params, gains=gains, law=law,
                      integrator=integrator, rate=rate, hold=hold, dt_out=dt_out,
                      x0=tuple(np.zeros(6) if x0 is None else np.asarray(x0, float).reshape(6)),
                      **options)
    return run(opts, rtol=rtol, atol=atol)


def run(opts: RunOptions, rtol: float = 1e-10, atol: float = 1e-12, progress=None) -> SimResult:
    """Simulates one run described by ``opts`` (see :func:`simulate`).

    ``progress``, if given, is told the simulated time reached: ``progress.to(t)``
    (adaptive) or ``progress.advance(steps)`` (rk4, in steps of ``1 / opts.rate``);
    see :func:`progress_total` for its total.
    """
    if opts.integrator not in INTEGRATORS:
        raise ValueError(f"unknown integrator {opts.integrator!r}; choose one of {list(INTEGRATORS)}")
    if not (opts.rate > 0.0 and math.isfinite(opts.rate)) or not (opts.dt_out > 0.0):
        raise ValueError(f"rate (Hz) and dt_out (s) must be positive, got {opts.rate!r}, "
                         f"{opts.dt_out!r}")
    if opts.integrator == "adaptive" and opts.sampled:
        raise ValueError("--hold, --delay and --noise are sampled control: they need "
                         "--integrator rk4 --hold")
    if opts.sampled and not opts.hold:
        raise ValueError("--delay and --noise act on sampled control: add --hold")
    if opts.law == "baseline" and opts.controller_params.epsilon == 0.0:
        raise ValueError("the baseline of Eq. 5 divides by epsilon; it needs epsilon != 0")
    backends.check(opts.backend, opts.law, opts.integrator)
    law, commands, batch, metrics = build(opts, {}, 1)
    sc = opts.scenario_obj
    start = time.perf_counter()
    if opts.integrator == "rk4":
        out = backends.run_batch(opts.backend, law, commands, batch, metrics, sc.t_final,
                                 opts.rate, opts.hold, record=True, dt_out=opts.dt_out,
                                 progress=None if progress is None else progress.advance)
        t, x, u, xc = out["t"], out["x"][0], out["u"][0], out["s"][0]
        written = out["u_written"][0] if "u_written" in out else u
    else:
        out = {}
        t, x, u, xc = _adaptive(opts, law, batch, metrics, rtol, atol, progress)
        written = u
    wall = time.perf_counter() - start
    ctrl = opts.controller_params
    ref, cmd = sc.reference(t, ctrl), sc.command(t)
    finite = np.all(np.isfinite(x), axis=1)
    status = np.zeros(len(t), int)
    if "status" in out:  # the C backends: what the law returned at the samples
        status = out["status"][0].astype(int)
    else:
        status[finite] = law.status_of(x[finite], xc[finite],
                                       ref[finite] if law.kind == "ref" else cmd[finite],
                                       batch.p_law[0])
    summary = {k: v[0] for k, v in metrics.summary().items()}
    p = batch.p_ctrl[0]
    return SimResult(t, x, u, ref, cmd, p, sc, ctrl, law.name, opts.integrator,
                     status, wall, batch.p_plant[0], summary, xc, law.flat_outputs, law.folder,
                     law.ubar_min, written)


def progress_total(opts: RunOptions) -> float:
    """The total of the ``progress`` of :func:`run`: steps (rk4) or seconds (adaptive)."""
    t_final = opts.scenario_obj.t_final
    return steps(t_final, opts.rate) if opts.integrator == "rk4" else t_final


def _adaptive(opts: RunOptions, law, batch, metrics, rtol: float, atol: float, progress=None):
    sc, ctrl = opts.scenario_obj, opts.controller_params
    pc, pp, lim = batch.p_law[0], batch.p_plant[0], batch.limits
    command = (lambda t: sc.reference(t, ctrl)) if law.kind == "ref" else sc.command

    def control(x: np.ndarray, s: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return limited_control(law, lim, x, s, c, pc)

    def f(t: float, y: np.ndarray) -> np.ndarray:
        if progress is not None:
            progress.to(t)
        u, s_dot = control(y[None, :6], y[None, 6:], command(t)[0])
        if not np.all(np.isfinite(u)):  # the generated functions reject non-finite states
            raise SimulationError(f"closed loop diverged at t = {t:.4g} s")
        return np.concatenate([law.plant(y[:6], u[0], pp), s_dot[0]])

    n_out = int(round(sc.t_final / opts.dt_out))
    t = np.linspace(0.0, n_out * opts.dt_out, n_out + 1)
    s0 = law.start(batch.x0[:1], command(0.0)[0], pc)[0]
    try:
        sol = solve_ivp(f, (0.0, t[-1]), np.concatenate([batch.x0[0], s0]), method="DOP853",
                        t_eval=t, rtol=rtol, atol=atol)
    except ValueError as exc:
        raise SimulationError(f"closed loop diverged: {exc}") from exc
    if sol.status != 0:
        t_end = sol.t[-1] if len(sol.t) else 0.0
        raise SimulationError(f"the adaptive integrator stopped after t = {t_end:.4g} s "
                              f"({sol.message}); the state grows without bound")
    x, xc = sol.y.T[:, :6], sol.y.T[:, 6:]
    c = command(t)
    u = np.concatenate([control(x[j:j + 1], xc[j:j + 1], c[j])[0] for j in range(len(t))])
    bits = np.atleast_1d(law.status_of(x, xc, c, pc))
    for j in range(len(t)):  # the same figures of merit as the fixed-step engine
        metrics.check(x[j:j + 1], t[j])
        metrics.singular(law.singular(xc[j:j + 1]), t[j])
        metrics.update(t[j], x[j:j + 1], u[j:j + 1], True)
        metrics.guards(bits[j:j + 1], t[j])
    return t, x, u, xc
