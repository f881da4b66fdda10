"""The rig options of a run: checks, the per-run :class:`RigLoop`, its summary line.

``--sensors``, ``--encoder-counts``, ``--estimator``, ``--estimator-settings``,
``--motor-lag`` act under sampled control (``--integrator rk4 --hold``); the sweep
names ``RIG_SWEEP_NAMES`` override them per run: ``encoder_counts_scale`` multiplies
the three counts per revolution, ``motor_lag`` is the lag in s, ``estimator_f_psi``,
``estimator_f_theta``, ``estimator_f_phi`` the estimator's bandwidths in Hz. The estimator's ``motor_lag`` (the
lag it predicts through and the voltage path compensates) is the ``--rig`` file's, as its
model is the law's, unless ``--estimator-settings motor_lag=...`` gives it; ``--motor-lag``
is the simulated rotors' lag.
"""
from __future__ import annotations

import math

import numpy as np

import heli3dof
from heli3dof import generated
from sim.run.rig_io import ESTIMATORS, PREFIX, SENSORS, RigLoop, encoder_steps

RIG_SWEEP_NAMES = ("encoder_counts_scale", "motor_lag", "estimator_f_psi", "estimator_f_theta",
                   "estimator_f_phi")
SETTING_NAMES = tuple(n for n in generated.ESTIMATOR_Q_NAMES if n != "dt")


def check_rig(opts, swept: set[str] = frozenset()) -> None:
    """Refuses, with one line, a rig option (or swept rig name) that cannot apply.

    Raises:
        ValueError: The message names the option and what is wrong.
    """
    if opts.sensors not in SENSORS:
        raise ValueError(f"--sensors must be one of {list(SENSORS)}, got {opts.sensors!r}")
    if opts.estimator not in ESTIMATORS:
        raise ValueError(f"--estimator must be one of {list(ESTIMATORS)}, got {opts.estimator!r}")
    counts = tuple(opts.encoder_counts)
    if len(counts) != 3 or not all(math.isfinite(c) and c > 0 for c in counts):
        raise ValueError(f"--encoder-counts: need three counts per revolution > 0 "
                         f"(PSI,THETA,PHI), got {counts}")
    if not (math.isfinite(opts.motor_lag) and opts.motor_lag >= 0.0):
        raise ValueError(f"--motor-lag: the rotor lag must be a time >= 0 s, got {opts.motor_lag!r}")
    if opts.sensors == "encoders" and opts.estimator == "none":
        raise ValueError("--sensors encoders measures the angles only: the law needs the rates "
                         "too; give --estimator observer or differentiator")
    for name in opts.estimator_settings:
        if name not in SETTING_NAMES:
            extra = " (dt is the control period 1 / --rate)" if name == "dt" else ""
            raise ValueError(f"--estimator-settings: unknown name {name!r}; it has "
                             f"{list(SETTING_NAMES)}{extra}")
    if opts.estimator_settings and opts.estimator == "none":
        raise ValueError("--estimator-settings needs --estimator observer or differentiator")
    needs = {"encoder_counts_scale": opts.sensors == "encoders",
             **{f"estimator_{n}": opts.estimator != "none" for n in SETTING_NAMES}}
    for name in swept:
        if not needs.get(name, True):
            what = "--sensors encoders" if name.startswith("encoder") else "an --estimator"
            raise ValueError(f"sweep name {name} needs {what}")
    on = [o for o, v in (("--sensors encoders", opts.sensors != "ideal"),
                         ("--plant-rig", opts.input_gains != (1.0, 1.0)),
                         ("--estimator", opts.estimator != "none"),
                         ("--motor-lag", opts.motor_lag > 0.0 or "motor_lag" in swept)) if v]
    if on and not (opts.integrator == "rk4" and opts.hold):
        raise ValueError(f"{', '.join(on)} act on sampled control: add --integrator rk4 --hold")
    if opts.estimator != "none" and opts.law_dir is not None:
        module = opts.law_obj.module
        lacks = [f"{PREFIX[opts.estimator]}_update", "lag_command"]
        lacks = [n for n in lacks if not hasattr(module, n)]
        if lacks or tuple(getattr(module, "ESTIMATOR_Q_NAMES", ())) != generated.ESTIMATOR_Q_NAMES:
            raise ValueError(f"--law-dir {opts.law_dir}: its estimator is not this version's "
                             f"(emit the folder again with heli3dof-derive --out)")
    if opts.estimator != "none":
        estimator_q(opts, {}, 1)  # the settings' values, one line each


def estimator_q(opts, over: dict, r: int) -> np.ndarray:
    """The estimator's ``q`` of r runs (R, ESTIMATOR_NQ) at the control rate."""
    kind = "observer" if opts.estimator == "observer" else "differentiator"
    known = opts.rig.motor_lag if opts.rig is not None and opts.rig.motor_lag else 0.0
    base = {"motor_lag": known, **opts.estimator_settings}
    cols = {n: np.broadcast_to(np.asarray(over.get(f"estimator_{n}", base.get(n, np.nan)),
                                          float), (r,)) for n in SETTING_NAMES}
    rows = []
    for i in range(r):
        given = {n: None if math.isnan(cols[n][i]) else float(cols[n][i]) for n in SETTING_NAMES}
        try:
            rows.append(heli3dof.estimator_settings(dt=1.0 / opts.rate, kind=kind, **given))
        except ValueError as exc:
            raise ValueError(f"--estimator-settings: {exc}".replace("estimator_settings: ", ""))
    return np.array(rows)


def rig_loop(opts, over: dict, r: int, p_ctrl: np.ndarray) -> RigLoop | None:
    """The :class:`RigLoop` of r runs, or None when the law sees the state (no rig option);
    ``p_ctrl`` (R, NP) is the controller's ``p`` of the law's plant, the estimator's model."""
    lag = np.broadcast_to(np.asarray(over.get("motor_lag", opts.motor_lag), float), (r,)).copy()
    if np.any(~np.isfinite(lag) | (lag < 0.0)):
        raise ValueError(f"motor_lag: needs times >= 0 s, got {lag[(lag < 0) | ~np.isfinite(lag)][:3]}")
    gain = tuple(float(g) for g in opts.input_gains)
    if opts.sensors == "ideal" and opts.estimator == "none" and not np.any(lag > 0.0) \
            and gain == (1.0, 1.0):
        return None
    steps = None
    if opts.sensors == "encoders":
        scale = np.broadcast_to(np.asarray(over.get("encoder_counts_scale", 1.0), float), (r,))
        if np.any(~(scale > 0.0)) or np.any(~np.isfinite(scale)):
            raise ValueError("encoder_counts_scale: needs values > 0")
        steps = encoder_steps(np.asarray(opts.encoder_counts, float)[None, :] * scale[:, None])
    q = estimator_q(opts, over, r) if opts.estimator != "none" else \
        np.zeros((r, len(generated.ESTIMATOR_Q_NAMES)))
    module = opts.law_obj.module or generated
    return RigLoop(steps, opts.estimator, q, p_ctrl.copy(), lag, module, gain)


def rig_line(opts, swept: set[str] = frozenset()) -> str | None:
    """The summary's line on sensors, estimator, lag and voltage limits (None: none used);
    ``swept``: the sweep's names, whose values are each run's (named as such)."""
    swept = set(swept) & set(RIG_SWEEP_NAMES)
    if opts.sensors == "ideal" and opts.estimator == "none" and not opts.motor_lag \
            and opts.voltage_limits is None and opts.plant_rig is None and not swept:
        return None
    if opts.sensors == "encoders":
        c = opts.encoder_counts
        steps = ", ".join(f"{s:.3g}" for s in encoder_steps(c))
        sensors = (f"encoders {c[0]:g}, {c[1]:g}, {c[2]:g} counts/rev ({steps} rad a count, "
                   f"rounded)")
    else:
        sensors = "ideal sensors"
    if opts.estimator == "none":
        est = "the law sees the state"
    else:
        q = estimator_q(opts, {}, 1)[0]
        est = f"{opts.estimator} (" + ", ".join(
            f"{n} = {v:g}" for n, v in zip(generated.ESTIMATOR_Q_NAMES, q)) + ")"
    lag = f"rotor lag {opts.motor_lag:g} s" if opts.motor_lag else "no rotor lag"
    if "motor_lag" in swept:
        lag = "rotor lag per run (motor_lag)"
    volts = "no voltage limits" if opts.voltage_limits is None else (
        f"voltages clamped to [{opts.voltage_limits[0]:g}, {opts.voltage_limits[1]:g}] V")
    line = f"rig loop: {sensors}; {est}; {lag}; {volts}"
    if swept - {"motor_lag"}:
        line += "; per run: " + ", ".join(sorted(swept - {"motor_lag"}))
    if opts.plant_rig is not None:
        gs, gd = opts.input_gains
        line += (f"; the plant is rig {opts.plant_rig.name} (the rotors deliver {gs:.4g}, "
                 f"{gd:.4g} times the inputs written)")
    return line
