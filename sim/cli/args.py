"""Argument parsing shared by ``simulate`` and ``sweep``: the options of one run.

Every malformed value stops with exit status 2 and one line naming the option.
"""
from __future__ import annotations

import argparse
import math

from heli3dof.cli import program_name as shared_program_name
from sim.model.laws import LAWS
from heli3dof.models import PARAM_SETS
from sim.run.backends import BACKENDS, check as check_backend
from sim.run.options import PLANT_NAMES, RunOptions
from sim.model.scenarios import SCENARIOS
from sim.model import setpoint as sp
from sim.run.rig_io import ENCODER_COUNTS, ESTIMATORS, SENSORS


def program_name(argv0: str | None = None) -> str:
    """``heli3dof-sim`` when run as the console script, else ``python -m sim``."""
    return shared_program_name("heli3dof-sim", "python -m sim", argv0)


def numbers(n: int | None, kind=float, sep: str = ","):
    """Type for ``A,B,...``: ``n`` numbers (any count if None), each finite."""
    def parse(text: str):
        try:
            values = [kind(v) for v in text.split(sep)]
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected numbers separated by '{sep}', "
                                             f"got {text!r}") from None
        if n is not None and len(values) != n:
            raise argparse.ArgumentTypeError(f"expected {n} values, got {len(values)} in {text!r}")
        if not all(math.isfinite(abs(v)) for v in values):
            raise argparse.ArgumentTypeError(f"values must be finite, got {text!r}")
        return tuple(values)
    return parse


def positive(text: str) -> float:
    (value,) = numbers(1)(text)
    if not value > 0.0:
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value


def nonnegative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text!r}")
    return value


def assignments(text: str) -> dict[str, float]:
    """``NAME=VALUE,...`` of the plant parameters (``PLANT_NAMES``; with ``--law-dir``
    any identifier, checked against that law's names when the run is built)."""
    out = {}
    for item in text.split(","):
        name, eq, value = item.partition("=")
        if not eq or not name.isidentifier():
            raise argparse.ArgumentTypeError(
                f"expected NAME=VALUE with NAME one of {list(PLANT_NAMES)}, got {item!r}")
        out[name] = numbers(1)(value)[0]
    return out


def model_assignments(text: str) -> dict[str, float]:
    """``NAME=VALUE,...`` of the controller's model (names checked against the law later)."""
    out = {}
    for item in text.split(","):
        name, eq, value = item.partition("=")
        if not eq or not name.isidentifier():
            raise argparse.ArgumentTypeError(f"expected NAME=VALUE,..., got {item!r}")
        out[name] = numbers(1)(value)[0]
    return out


def add_run_options(p: argparse.ArgumentParser, integrator: str) -> None:
    """The options of one run (the ``simulate`` table of the docs)."""
    p.add_argument("--scenario", required=True, choices=sorted([*SCENARIOS, sp.NAME]))
    p.add_argument("--params", default="lab", choices=sorted(PARAM_SETS),
                   help="physical parameter set of the controller (and plant) (default lab)")
    p.add_argument("--rig", default=None, metavar="FILE.toml",
                   help="the controller's model ([model]) and the physical set ([physical]: "
                        "thrust geometry and limits) of your rig, over --params")
    p.add_argument("--plant-rig", default=None, metavar="FILE.toml",
                   help="the rig the plant is, when it differs from --rig's: its [model] "
                        "entries are the plant's (under --plant-params), its motor_lag the "
                        "rotors' (under --motor-lag), and its input gains l1 K_f / "
                        "I_thetatheta, d K_f / I_phiphi over --rig's scale what the rotors "
                        "deliver (sampled control)")
    p.add_argument("--model", type=model_assignments, default={}, metavar="NAME=VALUE,...",
                   help="entries of the controller's model (epsilon, Omega2, ...) over "
                        "--params and --rig")
    p.add_argument("--law", default="two-timescale", choices=LAWS)
    p.add_argument("--law-dir", default=None, metavar="DIR",
                   help="simulate the two-timescale law emitted with python -m derive --plant "
                        "PLANT --out DIR, on that folder's plant (its P_NAMES name the model "
                        "entries: give the missing ones in --rig FILE or --model)")
    p.add_argument("--plant-params", type=assignments, default={}, metavar="NAME=VALUE,...",
                   help="the plant's epsilon, Omega2 (with --law-dir, any model entry of "
                        "its law, e.g. J_ratio) where they differ from the controller's")
    p.add_argument("--x0", type=numbers(6), default=(0.0,) * 6,
                   metavar="psi,psi',theta,theta',phi,phi'", help="initial state, rad and rad/s")
    p.add_argument("--eps1", type=positive, default=None, help="timescale constant of Eq. 18")
    tune = p.add_mutually_exclusive_group()
    tune.add_argument("--gains", type=numbers(6), default=None, metavar="k1,...,k6")
    tune.add_argument("--poles", type=numbers(6, complex), default=None,
                      metavar="f1,f2,s1,s2,s3,s4",
                      help="2 fast (pitch) and 4 slow (yaw-roll) poles in rad/s, e.g. -5,-5,-1,-1,-1,-1")
    p.add_argument("--ki", type=numbers(2), default=None, metavar="KI_PSI,KI_TH",
                   help="--law integral: integral gains (default: placed on each loop's slowest pole)")
    p.add_argument("--integrator", default=integrator, choices=("adaptive", "rk4"))
    p.add_argument("--rate", type=positive, default=None, help="RK4 / control rate in Hz (default 1000)")
    p.add_argument("--hold", action="store_true", help="sampled control: u held over each sample")
    p.add_argument("--delay", type=nonnegative_int, default=0, help="control delay in samples")
    p.add_argument("--noise", type=numbers(2), default=(0.0, 0.0), metavar="SA,SR",
                   help="std of white noise on measured angles (rad) and rates (rad/s)")
    p.add_argument("--seed", type=nonnegative_int, default=0, help="noise (and Monte Carlo) seed")
    p.add_argument("--thrust-limits", type=numbers(2), default=None, metavar="FMIN,FMAX",
                   help="per-rotor thrust limits in N, applied through the thrust allocation "
                        "of the physical set (default: no clipping; the command is checked "
                        "against the physical set's F_min, F_max)")
    p.add_argument("--t-final", type=positive, default=None, help="duration in s")
    p.add_argument("--track-tol", type=positive, default=1e-2, metavar="RAD",
                   help="tracked: flat-output errors within this over the last quarter "
                        "of the run (default 1e-2 rad; above: exit status 4)")
    p.add_argument("--backend", default="numpy", choices=BACKENDS,
                   help="the fixed-step engine: numpy (default), c (the generated C in double, "
                        "built with gcc) or c-float (the law in the target's float code, the "
                        "plant in double); c and c-float need --integrator rk4")
    p.add_argument("--remark3", action="store_true",
                   help="treat the commands as (psi_c, theta_c) and convert them (Remark 3)")
    add_rig_options(p)


def add_rig_options(p: argparse.ArgumentParser) -> None:
    """The options of the rig as its firmware sees it (docs/rig-owner.md)."""
    p.add_argument("--sensors", default="ideal", choices=SENSORS,
                   help="ideal: the law sees the state; encoders: the angles as integer "
                        "counts (rounded), the rates from --estimator")
    p.add_argument("--encoder-counts", type=numbers(3), default=ENCODER_COUNTS,
                   metavar="PSI,THETA,PHI", help="counts per revolution of travel, elevation, "
                   "pitch/roll (default %s)" % ",".join(map(str, ENCODER_COUNTS)))
    p.add_argument("--estimator", default="none", choices=ESTIMATORS,
                   help="the emitted estimator that gives the law its state from the angles "
                        "and the input written (default none: the state itself)")
    p.add_argument("--estimator-settings", type=model_assignments, default={},
                   metavar="NAME=VALUE,...", help="f_psi, f_theta, f_phi (Hz), zeta, motor_lag, "
                   "lag_follow (s) over heli3dof.estimator_settings' defaults at the control "
                   "rate (motor_lag: the --rig file's, else 0)")
    p.add_argument("--motor-lag", type=numbers(1), default=None, metavar="TAU",
                   help="first-order lag of each rotor's thrust, s (default: the --rig file's "
                        "motor_lag, else 0: none)")
    p.add_argument("--voltage-limits", type=numbers(2), default=None, metavar="VMIN,VMAX",
                   help="motor voltages clamped to [VMIN, VMAX] V (F = K_f V of the physical "
                        "set; VMIN < 0: reverse thrust)")
    p.add_argument("--setpoint", type=numbers(2), default=None, metavar="PSIB,THB",
                   help="--scenario setpoint: the set-point in rad (default %g,%g)" % sp.SETPOINT)
    p.add_argument("--reference-settings", type=model_assignments, default={},
                   metavar="NAME=VALUE,...", help="--scenario setpoint: f_psib, f_thb (Hz), "
                   "rate_psib, rate_thb (rad/s), thb_min, thb_max (rad) of reference_update")


def rig_io(opts: RunOptions) -> tuple[str, ...]:
    """The rig-as-firmware-sees-it options ``opts`` uses, by their option names."""
    used = (("--sensors encoders", opts.sensors != "ideal"),
            ("--plant-rig", opts.plant_rig is not None),
            ("--estimator", opts.estimator != "none"), ("--motor-lag", opts.motor_lag != 0.0),
            ("--voltage-limits", opts.voltage_limits is not None),
            ("--scenario setpoint", getattr(opts.scenario, "name", opts.scenario) == sp.NAME))
    return tuple(name for name, on in used if on)


def run_options(args: argparse.Namespace, parser: argparse.ArgumentParser) -> RunOptions:
    """Checks the combination of options and returns the run they describe."""
    if args.integrator != "rk4" and (args.rate is not None or args.hold):
        parser.error("--rate and --hold apply to --integrator rk4 only")
    if (args.delay or any(args.noise)) and not args.hold:
        parser.error("--delay and --noise act on sampled control: add --integrator rk4 --hold")
    if any(v < 0 for v in args.noise):
        parser.error(f"--noise: standard deviations must be >= 0, got {args.noise}")
    if args.thrust_limits and not args.thrust_limits[0] < args.thrust_limits[1]:
        parser.error(f"--thrust-limits: need FMIN < FMAX, got {args.thrust_limits}")
    poles = None if args.poles is None else tuple(args.poles)
    if args.law_dir is None:
        for name, value in args.plant_params.items():
            if name not in PLANT_NAMES:
                parser.error(f"argument --plant-params: expected NAME=VALUE with NAME one of "
                             f"{list(PLANT_NAMES)}, got '{name}={value:g}'")
    else:
        from sim.model.laws import folder_law

        try:
            folder_law(args.law_dir, args.law)
        except ValueError as exc:
            parser.error(str(exc))
    rig = plant_rig = None
    if args.rig is not None or args.plant_rig is not None:
        from sim.model.rigfile import base_rig, load_rig

        try:
            rig = None if args.rig is None else load_rig(args.rig, base_rig(args.params))
            plant_rig = None if args.plant_rig is None else \
                load_rig(args.plant_rig, base_rig(args.params))
        except ValueError as exc:
            parser.error(str(exc))
    lags = [r.motor_lag for r in (plant_rig, rig) if r is not None and r.motor_lag is not None]
    opts = RunOptions(
        scenario=args.scenario, params=args.params, law=args.law, plant_params=args.plant_params,
        x0=args.x0, eps1=args.eps1, gains=args.gains, poles=poles, ki=args.ki,
        integrator=args.integrator,
        rate=args.rate or 1000.0, hold=args.hold, delay=args.delay, noise=args.noise,
        seed=args.seed, thrust_limits=args.thrust_limits, t_final=args.t_final,
        remark3=args.remark3, rig=rig, model=args.model, law_dir=args.law_dir,
        plant_rig=plant_rig,
        sensors=args.sensors, encoder_counts=args.encoder_counts, estimator=args.estimator,
        estimator_settings=args.estimator_settings,
        motor_lag=args.motor_lag[0] if args.motor_lag is not None else (lags + [0.0])[0],
        voltage_limits=args.voltage_limits, setpoint=args.setpoint or sp.SETPOINT,
        reference_settings=args.reference_settings, backend=args.backend)
    if args.scenario != sp.NAME and (args.setpoint is not None or args.reference_settings):
        parser.error("--setpoint and --reference-settings apply to --scenario setpoint")
    if args.scenario == sp.NAME and args.integrator != "rk4":
        parser.error("--scenario setpoint generates the command at the control rate: "
                     "use --integrator rk4")
    try:  # the law, the model and plant entries against its names, before anything runs
        from sim.run.rig_options import check_rig

        opts.law_obj, opts.controller_params, opts.plant_values
        check_backend(opts.backend, opts.law, opts.integrator, rig_io(opts))
        check_rig(opts)
        opts.limits_range, opts.scenario_obj
    except ValueError as exc:
        parser.error(str(exc))
    return opts
