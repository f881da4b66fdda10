"""One description of a closed-loop run, and its batch for R runs with per-run overrides.

:class:`RunOptions` holds what the ``simulate`` command line sets; the names of
``SWEEP_NAMES`` override one entry per run (``sweep --grid/--vary``).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from sim.model.law_gains import law_params
from sim.run.engine import Batch, sample_steps, steps
from heli3dof.models import DEFAULT_GAINS, Gains, PlantParams, design_gains, get_params
from heli3dof.parameters import GAIN_NAMES as K_NAMES, check_ranges
from sim.model.laws import TUNING, Law, folder_law, get_law
from sim.run.metrics import Metrics
from sim.model.scenarios import Scenario, get_scenario
from sim.model.rigfile import GAIN_NAMES, Rig, base_rig, model_values, named_physical
from sim.model.thrust import ThrustLimits, thrust_matrix
from sim.model.voltage import VoltageLimits
from sim.model import setpoint as sp
from sim.run.rig_io import ENCODER_COUNTS
from sim.run.rig_options import RIG_SWEEP_NAMES, check_rig, rig_loop

SWEEP_NAMES = ("epsilon_scale", "Omega2_scale", "phi0_deg", "psi0", "theta0", "eps1", "rate",
               "delay", "noise_angle", "noise_rate", "thrust_max", *RIG_SWEEP_NAMES)
PLANT_NAMES = ("epsilon", "Omega2")


@dataclass(frozen=True)
class RunOptions:
    """Everything that defines a run (the options of ``python -m sim simulate``)."""

    scenario: str | Scenario = "sine"
    params: str | PlantParams = "lab"  # the controller's (and by default the plant's) set
    law: str = "two-timescale"
    plant_params: dict | PlantParams = field(default_factory=dict)  # the plant's, if different
    x0: tuple = (0.0,) * 6
    eps1: float | None = None
    gains: tuple | Gains | None = None  # k1..k6, or all gains
    poles: tuple | None = None  # 2 fast, 4 slow (rad/s)
    ki: tuple | None = None  # integral law: (ki_psi, ki_th); None places its extra poles
    integrator: str = "adaptive"
    rate: float = 1000.0
    hold: bool = False
    delay: int = 0
    noise: tuple = (0.0, 0.0)
    seed: int = 0
    thrust_limits: tuple | None = None  # (f_min, f_max) N
    t_final: float | None = None
    remark3: bool = False
    dt_out: float = 0.01  # s, sample period of errors and recorded trajectories
    rig: Rig | None = None  # --rig FILE: the controller's model and the physical set
    model: dict = field(default_factory=dict)  # --model: entries of the controller's model
    law_dir: str | None = None  # --law-dir: a law emitted with python -m derive --out DIR
    plant_rig: Rig | None = None  # --plant-rig FILE: the rig the plant is, if not --rig's
    backend: str = "numpy"  # --backend: the engine (sim.run.backends)
    sensors: str = "ideal"  # --sensors {ideal,encoders}
    encoder_counts: tuple = ENCODER_COUNTS  # counts per revolution of psi, theta, phi
    estimator: str = "none"  # --estimator {none,differentiator,observer}
    estimator_settings: dict = field(default_factory=dict)  # f_psi, f_theta, f_phi, zeta
    motor_lag: float = 0.0  # s, first-order rotor lag (0: none)
    voltage_limits: tuple | None = None  # (V_min, V_max) V, through K_f of the physical set
    setpoint: tuple = sp.SETPOINT  # --scenario setpoint: (psib_sp, thb_sp) rad
    reference_settings: dict = field(default_factory=dict)  # of reference_update, by name

    @property
    def law_obj(self) -> Law:
        """The law: one of the generated package, or the one emitted into ``law_dir``."""
        return get_law(self.law) if self.law_dir is None else folder_law(self.law_dir, self.law)

    @property
    def model_names(self) -> tuple[str, ...]:
        """The law's plant-parameter names (its ``P_NAMES`` without the gains)."""
        if self.law_dir is None:
            return PLANT_NAMES
        return tuple(n for n in self.law_obj.p_names if n not in GAIN_NAMES)

    @property
    def rig_obj(self) -> Rig:
        """The rig: ``--rig FILE`` (read over ``--params``), else the named set."""
        if self.rig is not None:
            return self.rig
        if isinstance(self.params, PlantParams):
            return Rig(self.params.name, self.params.description, self.params.named(),
                       named_physical(self.params.name))
        return base_rig(self.params)

    @property
    def model_values(self) -> dict[str, float]:
        """The controller's plant-parameter entries actually used, by name."""
        law = self.law_obj
        label = f"the {law.label}" + (" law" if law.folder is None else "")
        return model_values(self.rig_obj, self.model_names, self.model, label)

    @property
    def physical(self) -> tuple | None:
        """``(l1, d, I_thetatheta, I_phiphi, F_min, F_max, K_f, V_min, V_max)`` of the rig,
        or None."""
        return self.rig_obj.physical

    def replace(self, **changes) -> "RunOptions":
        return dataclasses.replace(self, **changes)

    @property
    def controller_params(self) -> PlantParams:
        if self.rig is None and not self.model and self.law_dir is None:
            return get_params(self.params) if isinstance(self.params, str) else self.params
        rig, mv = self.rig_obj, self.model_values
        values = ", ".join(f"{k} = {v:.6g}" for k, v in mv.items())
        return PlantParams(rig.name, mv["epsilon"], mv["Omega2"], f"{rig.description} ({values})")

    @property
    def plant_over(self) -> dict[str, float]:
        """The plant's entries that differ from the controller's: ``--plant-rig``'s model
        under ``plant_params``."""
        base = {} if self.plant_rig is None else {
            k: v for k, v in self.plant_rig.model.items() if k in self.model_names}
        return {**base, **self.plant_params}

    @property
    def input_gains(self) -> tuple[float, float]:
        """What the rotors deliver over what the law wrote, per input: the ``--plant-rig``'s
        ``l1 K_f / I_thetatheta`` and ``d K_f / I_phiphi`` over those of the controller's
        physical set (1, 1 without a plant rig)."""
        if self.plant_rig is None or self.plant_rig.physical is None or self.physical is None:
            return (1.0, 1.0)
        gain = lambda ph: (ph[0] * ph[6] / ph[2], ph[1] * ph[6] / ph[3])
        return tuple(t / c for t, c in zip(gain(self.plant_rig.physical), gain(self.physical)))

    @property
    def plant(self) -> PlantParams:
        """The plant's parameters: the controller's set with ``plant_over`` applied."""
        c = self.controller_params
        if isinstance(self.plant_params, PlantParams):
            return self.plant_params
        names = self.model_names
        over = self.plant_over
        unknown = sorted(set(over) - set(names))
        if unknown:
            plant = "the plant of Eqs. 1-3" if self.law_dir is None else \
                f"the plant of {self.law_dir}"
            raise ValueError(f"plant parameter(s) {unknown} unknown; {plant} has {list(names)}")
        if not over:
            return c
        return PlantParams(f"{c.name}-plant", over.get("epsilon", c.epsilon),
                           over.get("Omega2", c.Omega2),
                           f"plant epsilon = {over.get('epsilon', c.epsilon):.4g}, "
                           f"Omega^2 = {over.get('Omega2', c.Omega2):.4g}")

    @property
    def plant_values(self) -> dict[str, float]:
        """The plant's plant-parameter entries by name: the controller's with ``plant_params``."""
        pl = self.plant
        over = self.plant_params.named() if isinstance(self.plant_params, PlantParams) else \
            self.plant_over
        return {**self.model_values, "epsilon": pl.epsilon, "Omega2": pl.Omega2, **over}

    @property
    def scenario_obj(self) -> Scenario:
        if self.scenario == sp.NAME:
            return self._setpoint_scenario()
        if isinstance(self.scenario, Scenario):
            return self.scenario if self.t_final is None else dataclasses.replace(
                self.scenario, t_final=float(self.t_final))
        return get_scenario(self.scenario, original=self.remark3, t_final=self.t_final)

    def _setpoint_scenario(self) -> Scenario:
        """The set-point scenario: ``reference_update`` at the control rate from rest."""
        if self.remark3:
            raise ValueError("--scenario setpoint generates flat-output commands: no --remark3")
        sp.check_settings(self.reference_settings)
        t_final = sp.T_FINAL if self.t_final is None else float(self.t_final)
        ctrl = self.controller_params
        dt = 1.0 / self.rate
        start = sp.flat_start(self.x0, np.asarray(self.gains_obj.vector(ctrl))[:9])
        ref = sp.generated_command(tuple(map(float, self.setpoint)),
                                   tuple(sorted(self.reference_settings.items())), dt, t_final,
                                   start)
        return Scenario(sp.NAME, sp.HeldSignal(ref[:, :5], dt), sp.HeldSignal(ref[:, 5:], dt),
                        t_final)

    @property
    def limits_range(self) -> tuple | None:
        """The rotor thrust range (N) the run is held to: ``--thrust-limits``, else
        ``K_f`` times ``--voltage-limits``, else the physical set's ``F_min, F_max``."""
        if self.thrust_limits:
            return tuple(self.thrust_limits)
        if self.voltage_limits is not None:
            return VoltageLimits.of(self.physical, *self.voltage_limits, 1).thrust_range
        return None if self.physical is None else tuple(self.physical[4:6])

    @property
    def gains_obj(self) -> Gains:
        if self.poles is not None:
            return design_gains(self.poles[:2], self.poles[2:], eps1=self.eps1)
        g = self.gains if isinstance(self.gains, Gains) else (
            DEFAULT_GAINS if self.gains is None else Gains(DEFAULT_GAINS.eps1, *self.gains))
        return g if self.eps1 is None else dataclasses.replace(g, eps1=float(self.eps1))

    @property
    def sampled(self) -> bool:
        return self.hold or self.delay > 0 or any(v > 0 for v in self.noise)


def _column(over: dict, name: str, default: float, r: int) -> np.ndarray:
    return np.broadcast_to(np.asarray(over.get(name, default), dtype=float), (r,)).copy()


def build(opts: RunOptions, over: dict[str, np.ndarray], r: int,
          seeds: np.ndarray | None = None) -> tuple[Law, np.ndarray, Batch, Metrics]:
    """The law, commands at the half steps, batch and metrics of r runs.

    Args:
        opts: Options shared by every run (``opts.rate`` must be the runs' rate).
        over: Per-run values of ``SWEEP_NAMES`` (arrays of length r), except ``rate``.
        r: Number of runs.
        seeds: Noise seed per run; default ``opts.seed`` for all.
    """
    law, sc, ctrl, pl = opts.law_obj, opts.scenario_obj, opts.controller_params, opts.plant
    p_ctrl = np.tile(opts.gains_obj.vector(ctrl), (r, 1))
    p_ctrl[:, 2] = _column(over, "eps1", p_ctrl[0, 2], r)
    p_plant = p_ctrl.copy()
    p_plant[:, 0] = pl.epsilon * _column(over, "epsilon_scale", 1.0, r)
    p_plant[:, 1] = pl.Omega2 * _column(over, "Omega2_scale", 1.0, r)
    x0 = np.tile(np.asarray(opts.x0, dtype=float), (r, 1))
    x0[:, 0] = _column(over, "psi0", x0[0, 0], r)
    x0[:, 2] = _column(over, "theta0", x0[0, 2], r)
    x0[:, 4] = np.radians(_column(over, "phi0_deg", np.degrees(x0[0, 4]), r))
    noise = np.stack([_column(over, "noise_angle", opts.noise[0], r),
                      _column(over, "noise_rate", opts.noise[1], r)], axis=1)
    delay = _column(over, "delay", opts.delay, r).astype(int)
    limits = None
    if opts.voltage_limits is not None:
        if opts.thrust_limits or "thrust_max" in over:
            raise ValueError("--voltage-limits and --thrust-limits (or thrust_max): give one")
        limits = VoltageLimits.of(opts.physical, *opts.voltage_limits, r)
    elif opts.thrust_limits or "thrust_max" in over:
        f_min, f_max = opts.thrust_limits or (0.0, np.inf)
        limits = ThrustLimits.of(opts.physical, np.full(r, float(f_min)),
                                 _column(over, "thrust_max", f_max, r))
    seeds = np.full(r, opts.seed, dtype=np.int64) if seeds is None else np.asarray(seeds)
    for eps1 in np.unique(p_ctrl[:, 2]):
        check_ranges({"eps1": float(eps1)})
    if not np.all(p_plant[:, 1] > 0.0):
        bad = p_plant[p_plant[:, 1] <= 0.0, 1]
        raise ValueError(f"Omega2 of the plant must be > 0, got {bad[:3].tolist()}")
    if np.any(delay < 0) or np.any(noise < 0):
        raise ValueError("delay and noise standard deviations must be >= 0")
    p_law = law_params(law.name, opts, p_ctrl, over)
    p_flat = p_ctrl
    if law.folder is not None:  # the emitted law's own p, by name, and its plant's
        p_law, p_ctrl, p_plant = _folder_rows(law, opts, p_ctrl, p_law, p_plant)
        p_flat = p_ctrl
    check_rig(opts, set(over))
    batch = Batch(p_ctrl, p_plant, x0, delay, noise, seeds, limits, p_law,
                  rig_loop(opts, over, r, p_ctrl))
    h = 1.0 / opts.rate
    t_half = np.arange(2 * steps(sc.t_final, opts.rate) + 1) * (h / 2)
    commands = sc.reference(t_half, ctrl) if law.kind == "ref" else sc.command(t_half)
    t_s = sample_steps(sc.t_final, opts.rate, opts.dt_out) * h
    metrics = Metrics(sc.reference(t_s, ctrl), sc.command(t_s), p_flat,
                      _thrust_matrix_or_none(opts.physical), t_tail=0.75 * t_s[-1],
                      flat=law.flat_outputs)
    return law, commands, batch, metrics


def _folder_rows(law: Law, opts: RunOptions, p_ctrl: np.ndarray, p_law: np.ndarray,
                 p_plant: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rows of an emitted law's ``p`` (by its ``p_names``), and of its plant's ``p``
    (by ``plant_p_names``) with the controller's and with the plant's values.

    The tuning entries are those the generated law of the same name would get
    (``p_ctrl``'s eps1, k1..k6; ``p_law``'s a0..b3 or eps1..ki_th after epsilon, Omega2);
    the plant rows take the plant's values, epsilon and Omega2 per run from ``p_plant``
    (the sweep's scales).
    """
    tuning = dict(zip(("eps1", *K_NAMES), p_ctrl[:, 2:].T))
    tuning.update(zip(TUNING.get(law.name, ()), p_law[:, 2:].T))
    missing = [n for n in law.p_names + law.plant_p_names
               if n not in GAIN_NAMES and n not in opts.model_names
               or n in GAIN_NAMES and n not in tuning]
    if missing:
        raise ValueError(f"--law-dir {law.folder}: its p has entries {sorted(set(missing))} "
                         f"that the simulator cannot set")
    r = len(p_ctrl)
    ctrl, plant = opts.model_values, {**opts.plant_values, "epsilon": p_plant[:, 0],
                                      "Omega2": p_plant[:, 1]}
    col = lambda values, n: np.broadcast_to(np.asarray(values.get(n, tuning.get(n)), float), (r,))
    rows = lambda values, names: np.stack([col(values, n) for n in names], axis=1)
    return (rows(ctrl, law.p_names), rows(ctrl, law.plant_p_names),
            rows(plant, law.plant_p_names))


def _thrust_matrix_or_none(physical: tuple | None) -> np.ndarray | None:
    return None if physical is None else thrust_matrix(physical)

