"""docs/identification.md's table of rigs: what identification recovers on rigs away from
the lab values, and what it buys in flight.

For each rig of :data:`RIGS` (every group 10-30 % off the lab model, friction, the roll
pendulum, a rotor lag) the independent rig simulation (:mod:`studies.reference.rig_flight`)
flies the excitation for 60 s and ``heli3dof-identify`` fits its log. Then the
``quanser_full`` law (derived once, ``heli3dof-derive --plant quanser_full``) flies the
sine for 40 s in the flown loop (lab encoders, its own observer, 1 kHz, one sample of
delay, ``--backend c``) against the rig (``--plant-rig``: its model, its input gains, its
lag), once given the identified rig file and once the lab values, and the largest flat-
output errors over 30-40 s are kept. The flights of the two laws share everything but the
rig file the law is given.
"""
from __future__ import annotations

import contextlib
import io
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

from studies.reference import rig_flight

T_LOG, T_FLY = 60.0, 40.0
_LAB = {"epsilon": 0.0072170585, "Omega2": 0.5272083871, "a": 0.66 * 0.1188 / 0.93,
        "b": 0.177 * 0.1188 / 0.036}
#: The rigs, by name: the identification issue's (``rig_flight.TRUE``) and two others.
RIGS = {
    "A": dict(rig_flight.TRUE),
    "B": {"epsilon": _LAB["epsilon"] * 0.8, "Omega2": _LAB["Omega2"] * 0.85, "J_ratio": 1.2,
          "nu": 0.87, "c_theta": 0.1, "c_psi": 0.3, "omega2": 0.6, "a": _LAB["a"] * 1.2,
          "b": _LAB["b"] * 1.1, "motor_lag": 0.1},
    "C": {"epsilon": _LAB["epsilon"] * 1.2, "Omega2": _LAB["Omega2"] * 1.3, "J_ratio": 0.8,
          "nu": 0.99, "c_theta": 0.3, "c_psi": 0.05, "omega2": 2.0, "a": _LAB["a"] * 0.8,
          "b": _LAB["b"] * 0.75, "motor_lag": 0.25},
}
#: The goals of identification (relative error) and of the identified flight (rad).
GOALS = {"epsilon": 0.05, "Omega2": 0.01, "J_ratio": 0.01, "nu": 0.01, "c_theta": 0.02,
         "c_psi": 0.01, "omega2": 0.01, "a": 0.01, "b": 0.01, "motor_lag": 0.02}
FLY_GOALS = {"psib": 7.7e-4, "thb": 5e-4}


def rig_text(name: str, rig: dict) -> str:
    """The rig file of a rig: its [model], and the lab geometry, K_f and limits with the
    inertias that give its input gains (:func:`identify.rigfile.physical_of`)."""
    from heli3dof import generated
    from identify.model import MODEL_NAMES
    from identify.rigfile import physical_of

    physical = physical_of(generated.LAB_PHYSICAL, rig["a"], rig["b"], rig["motor_lag"])
    lines = [f'name = "{name}"', "[model]"] + [f"{n} = {rig[n]!r}" for n in MODEL_NAMES]
    lines += ["[physical]"] + [f"{k} = {v!r}" for k, v in physical.items()]
    return "\n".join(lines) + "\n"


def _identify(rig: dict, folder: Path) -> tuple[Path, float]:
    """A 60 s log of the rig, identified: the rig file written and the command's time."""
    from heli3dof.logfile import write_log
    from identify.cli import main

    log, out = folder / "flight.csv", folder / "identified.toml"
    write_log(log, *rig_flight.fly(T_LOG, rig)[:3])
    start = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        code = main([str(log), "--out", str(out)])
    if code != 0:
        raise RuntimeError(f"heli3dof-identify failed on a study log (exit {code})")
    return out, time.perf_counter() - start


def _fly(law_dir: Path, given: Path, plant: Path, lag: float) -> dict[str, float]:
    """Largest flat-output errors over the last quarter of the flown sine (rad)."""
    from sim.model.rigfile import base_rig, load_rig
    from sim.run.integrate import run
    from sim.run.options import RunOptions

    opts = RunOptions(scenario="sine", t_final=T_FLY, law_dir=str(law_dir), integrator="rk4",
                      hold=True, delay=1, sensors="encoders", estimator="observer",
                      rig=load_rig(given, base_rig("lab")),
                      plant_rig=load_rig(plant, base_rig("lab")), motor_lag=lag, backend="c")
    s = run(opts).summary
    return {"psib": float(s["max_err_psib"]), "thb": float(s["max_err_thb"])}


def measure() -> dict:
    """Every rig identified and flown (the ``rigs`` entry of the page's results)."""
    from heli3dof import generated
    from identify.model import MODEL_NAMES, nominal

    out = {"t_log": T_LOG, "t_fly": T_FLY, "rigs": {}}
    with tempfile.TemporaryDirectory() as tmp:
        law = Path(tmp) / "full_law"
        subprocess.run([sys.executable, "-m", "derive", "--plant", "quanser_full", "--prefix",
                        "full", "--out", str(law)], check=True, capture_output=True)
        lab = Path(tmp) / "lab.toml"
        lab.write_text(rig_text("lab", {**nominal(generated.LAB_PHYSICAL), "motor_lag": 0.0}))
        for name, rig in RIGS.items():
            folder = Path(tmp) / name
            folder.mkdir()
            plant = folder / "rig.toml"
            plant.write_text(rig_text(name, rig))
            ident, seconds = _identify(rig, folder)
            with open(ident, "rb") as f:
                fit = tomllib.load(f)["fit"]
            names = MODEL_NAMES + ("a", "b", "motor_lag")
            out["rigs"][name] = {
                "true": {n: rig[n] for n in names}, "identified": {n: fit[n][0] for n in names},
                "seconds": seconds,
                "flown": {"lab": _fly(law, lab, plant, rig["motor_lag"]),
                          "identified": _fly(law, ident, plant, rig["motor_lag"])}}
    return out


def render(data: dict) -> str:
    """The table: per rig, each value's identification error, then the flown errors."""
    rigs = data["rigs"]
    names = list(GOALS)
    head = "| | " + " | ".join(f"`{n}`" for n in names) + " | identify |"
    lines = [head, "|---|" + "---:|" * (len(names) + 1)]
    for rig, r in rigs.items():
        lines.append(f"| rig {rig} | " + " | ".join(f"{r['true'][n]:.4g}" for n in names)
                     + " | |")
        errs = [(r["identified"][n] - r["true"][n]) / r["true"][n] for n in names]
        lines.append(f"| error | " + " | ".join(f"{100 * e:+.2f} %" for e in errs)
                     + f" | {r['seconds']:.1f} s |")
    lines += ["", f"Flown ({data['t_fly']:g} s sine, lab encoders, the law's observer, 1 kHz, "
              "one sample of delay, the rig's lag; largest error over the last quarter), rad:", "",
              "| rig | psib, lab values | psib, identified | thb, lab values | thb, identified |",
              "|---|---:|---:|---:|---:|"]
    for rig, r in rigs.items():
        f = r["flown"]
        lines.append(f"| {rig} | {f['lab']['psib']:.3g} | {f['identified']['psib']:.3g} | "
                     f"{f['lab']['thb']:.3g} | {f['identified']['thb']:.3g} |")
    missed = [f"rig {rig} {n} ({100 * abs(r['identified'][n] / r['true'][n] - 1):.2f} % > "
              f"{100 * GOALS[n]:g} %)" for rig, r in rigs.items() for n in names
              if abs(r["identified"][n] / r["true"][n] - 1) > GOALS[n]]
    missed += [f"rig {rig} flown {y} ({r['flown']['identified'][y]:.3g} > {g:g} rad)"
               for rig, r in rigs.items() for y, g in FLY_GOALS.items()
               if not r["flown"]["identified"][y] <= g]
    lines += ["", "Goals: " + ", ".join(f"`{n}` {100 * g:g} %" for n, g in GOALS.items())
              + f"; flown with the identified values, psib {FLY_GOALS['psib']:g} rad (one "
              f"travel count), thb {FLY_GOALS['thb']:g} rad. "
              + ("Every rig meets them." if not missed else "Missed: " + "; ".join(missed) + ".")]
    return "\n".join(lines)
