"""One identification: logs in, the fit, its validation and the rig file's text out."""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from identify.fit import Fit, fit
from identify.rows import prepare
from identify.log import LAB_COUNTS, Log
from identify.model import PARAMETERS
from identify.validate import Validation, free_runs
from identify.signals import lagged

#: A parameter whose 95 % half-width exceeds both its value and this floor is refused
#: (the floors: what a rig may have as zero, friction and pendulum, gets a scale of its own).
FLOOR = {"epsilon": 1e-3, "c_theta": 0.02, "c_psi": 0.02, "omega2": 0.05}
#: Ticks with a voltage at its limit, at most (the fit assumes the voltages act as logged).
SATURATED_MAX = 0.02


@dataclass(frozen=True)
class Settings:
    """The options of one identification (the command line's)."""

    counts: tuple = LAB_COUNTS
    theta_rest: float = 0.0
    holdout: float = 0.25
    smooth: float = 0.2
    window: float = 1.0
    horizon: float = 2.0


def check_log(log: Log, v_limits: tuple[float, float], where: str) -> None:
    """Refuses a log whose voltages sit at their limits too often."""
    for j in range(2):
        v = log.volts[:, j]
        at = np.mean((v <= v_limits[0] + 1e-9) | (v >= v_limits[1] - 1e-9))
        if at > SATURATED_MAX:
            raise ValueError(f"{where}: saturated: V{j + 1} is at its limit in {100 * at:.1f} % "
                             f"of the ticks (at most {100 * SATURATED_MAX:g} %)")


def identify(logs: list[Log], base: np.ndarray, s: Settings):
    """``(fit, validations)`` of the logs (``base``: starting values, PARAMETERS order).

    Raises:
        ValueError: One line: logs of different ticks, a part too short, or a group the
            logs do not excite.
    """
    dt = logs[0].dt
    for log in logs[1:]:
        if not math.isclose(log.dt, dt, rel_tol=1e-6):
            raise ValueError(f"{log.name}: its tick {log.dt:g} s is not {logs[0].name}'s {dt:g} s")
    sigs = []
    for log in logs:
        stop = held_out_start(len(log.t), s)
        sig = prepare(log.angles(s.counts, s.theta_rest), log.volts, dt, s.smooth)
        if (stop * dt) < 4 * s.window:
            raise ValueError(f"{log.name}: too short: {stop * dt:.3g} s to fit (at least "
                             f"{4 * s.window:g} s with --window {s.window:g})")
        sigs.append(replace(sig, stop=stop))
    result = fit(sigs, s.window, base)
    _check_excitation(result)
    checks = [(log.name, validate(log, result.params, result.tau, s, sig.x))
              for log, sig in zip(logs, sigs) if sig.stop < len(log.t) - 1]
    return result, checks


def held_out_start(n: int, s: Settings) -> int:
    """The first of a log's ``n`` ticks kept out of the fit."""
    return int(round(n * (1.0 - s.holdout)))


def validate(log: Log, params, tau: float, s: Settings, x: np.ndarray | None = None) -> Validation:
    """Free runs of a model (``params`` in PARAMETERS order, rotor lag ``tau``) over the
    held-out part of ``log``, from its smoothed state ``x`` (smoothed here if not given)."""
    dt, stop = log.dt, held_out_start(len(log.t), s)
    q = log.angles(s.counts, s.theta_rest)
    if x is None:
        x = prepare(q, log.volts, dt, s.smooth).x
    w = lagged(log.volts, dt, tau)
    return free_runs(log.t[stop:], q[stop:], x[stop:], w[stop:], log.volts[stop:], dt, params,
                     tau, s.horizon, 2 * math.pi / np.asarray(s.counts, float))


def _check_excitation(f: Fit) -> None:
    for name in PARAMETERS:
        v, lo, hi = f.interval(name)
        if (hi - lo) / 2 > max(abs(v), FLOOR.get(name, 1e-3)):
            groups = [g for g in f.names if name in g.replace("*", " ").replace("/", " ").split()]
            raise ValueError(f"not excited enough: {name} = {v:.4g} +- {(hi - lo) / 2:.3g} "
                             f"(95 %; it is in the group(s) {', '.join(groups)}): fly a log that "
                             f"moves them")


def summary(f: Fit, checks: list[tuple[str, Validation]]) -> list[str]:
    """The lines the command prints."""
    lines = [f"fit: {f.rows} rows, condition number {f.condition:.3g}, residual sigma "
             + ", ".join(f"{v:.3g}" for v in f.sigma) + " rad/s^2 (psi'', theta'', phi'')"]
    for n in PARAMETERS + ("motor_lag",):
        v, lo, hi = f.interval(n)
        lines.append(f"  {n:10s} {v: .6g}   95 % [{lo:.6g}, {hi:.6g}]")
    for name, v in checks:
        lines.append(f"validation on the held-out part of {name}: {v.windows} free runs of "
                     f"{v.horizon:g} s with the logged voltages; rms error psi, theta, phi "
                     + ", ".join(f"{e:.3g}" for e in v.rms) + " rad ("
                     + ", ".join(f"{c:.3g}" for c in v.counts_rms) + " counts), peak "
                     + ", ".join(f"{e:.3g}" for e in v.peak) + " rad")
    return lines
