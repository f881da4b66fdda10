"""heli3dof-identify on a log that an independent simulation wrote (studies/reference/rig_flight.py).

The rig differs from the lab model as the identification issue's rig does (Omega2 x1.15,
K_f x0.9, epsilon x1.3, friction 0.2/0.1, nu 0.9, the pendulum 1.25 rad/s^2, the rotor lag
1/6 s); the paper's law flies 60 s of several sines on it, at 1 kHz, with the lab encoders.
The command writes a rig file; its values must be the rig's (tolerances below, from the
smoothing's bias and the encoders' steps), the held-out free runs must beat the lab
model's by far, and a log it cannot use gets one line and exit 2.
"""
from __future__ import annotations

import tomllib

import numpy as np
import pytest

import generated
from heli3dof.logfile import write_log
from identify.cli import main
from identify.log import Log
from identify.model import PARAMETERS, nominal
from identify.run import Settings, validate
from studies.reference import rig_flight as rig_log

#: Relative tolerance per parameter (epsilon: the elevation equation barely excites it).
TOLERANCE = {"epsilon": 0.15, "Omega2": 0.01, "J_ratio": 0.01, "nu": 0.03, "c_theta": 0.05,
             "c_psi": 0.01, "omega2": 0.01, "a": 0.01, "b": 0.01, "motor_lag": 0.02}


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    """``(log path, t, counts, volts, true state)`` of a 60 s flight."""
    t, counts, volts, x = rig_log.fly(60.0)
    path = tmp_path_factory.mktemp("identify") / "flight.csv"
    write_log(path, t, counts, volts)
    return path, t, counts, volts, x


@pytest.fixture(scope="module")
def identified(flight, tmp_path_factory):
    """The rig file the command writes, read back, and what it printed."""
    out = tmp_path_factory.mktemp("rig") / "rig.toml"
    plot = out.with_name("validation.png")
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert main([str(flight[0]), "--out", str(out), "--plot", str(plot)]) == 0
    with open(out, "rb") as f:
        return tomllib.load(f), buf.getvalue(), plot


def test_values_are_the_rigs(identified):
    data, _, _ = identified
    fit = data["fit"]
    for name, tol in TOLERANCE.items():
        value, low, high = fit[name]
        true = rig_log.TRUE[name]
        assert abs(value - true) <= tol * abs(true), (name, value, true)
        assert low <= value <= high and high - low < 0.5 * abs(true), (name, low, high)
    for name in ("epsilon", "Omega2", "J_ratio", "nu", "c_theta", "c_psi", "omega2"):
        assert data["model"][name] == fit[name][0]


def test_physical_set_carries_the_gains_and_the_lag(identified):
    """I_thetatheta and I_phiphi are those of the identified gains with the base's l1, d,
    K_f; the file loads as a --rig file, with its motor_lag and [fit]."""
    from sim.model.rigfile import base_rig, load_rig

    data, _, plot = identified
    ph, fit = data["physical"], data["fit"]
    assert ph["l1"] * ph["K_f"] / ph["I_thetatheta"] == pytest.approx(fit["a"][0], rel=1e-12)
    assert ph["d"] * ph["K_f"] / ph["I_phiphi"] == pytest.approx(fit["b"][0], rel=1e-12)
    rig = load_rig(plot.with_name("rig.toml"), base_rig("lab"))
    assert rig.motor_lag == ph["motor_lag"] == fit["motor_lag"][0]
    assert rig.model["omega2"] == data["model"]["omega2"] and rig.fit["a"][0] == fit["a"][0]


def test_validation_beats_the_lab_model(identified, flight):
    """The held-out free runs of the identified model against those of the lab model (the
    law's own values, no lag): at least 5 times smaller errors on every axis."""
    data, printed, plot = identified
    assert "validation on the held-out part of flight.csv" in printed and plot.stat().st_size > 0
    path, t, counts, volts, x = flight
    log = Log("flight", t, counts, volts)
    s = Settings(counts=rig_log.COUNTS)
    lab = nominal(generated.LAB_PHYSICAL)
    fit = data["fit"]
    runs = {}
    for label, p, tau in (("lab", [lab[n] for n in PARAMETERS], 0.0),
                          ("fit", [fit[n][0] for n in PARAMETERS], fit["motor_lag"][0])):
        runs[label] = validate(log, p, tau, s, x).rms
    assert np.all(runs["fit"] * 5 < runs["lab"]), runs


def _run(args, capsys) -> tuple[int, str]:
    code = main([str(a) for a in args])
    return code, capsys.readouterr().err


def test_refusals(flight, tmp_path, capsys):
    """Each log it cannot use: one line naming what is wrong, exit 2, nothing written."""
    path, t, counts, volts, _ = flight
    out = tmp_path / "rig.toml"
    bad = tmp_path / "bad.csv"
    cases = []
    bad.write_text("t,psi,theta\n0,0,0\n")
    cases.append(("the header must be", bad))
    short = tmp_path / "short.csv"
    write_log(short, t[:50], counts[:50], volts[:50])
    cases.append(("too short", short))
    gap = tmp_path / "gap.csv"
    keep = np.r_[0:20000, 20100:len(t)]
    write_log(gap, t[keep], counts[keep], volts[keep])
    cases.append(("a gap in t after t = 19.999 s", gap))
    frac = tmp_path / "frac.csv"
    frac.write_text(path.read_text().replace("\n0.001,0,0,0,", "\n0.001,0.5,0,0,", 1))
    cases.append(("line 3: psi_counts '0.5' is not an integer count", frac))
    sat = tmp_path / "sat.csv"
    v = volts.copy()
    v[:5000, 0] = 24.0
    write_log(sat, t, counts, v)
    cases.append(("saturated: V1 is at its limit in 8.3 %", sat))
    hover = tmp_path / "hover.csv"
    write_log(hover, t, np.zeros_like(counts), np.full_like(volts, 4.0))
    cases.append(("not excited enough", hover))
    for message, log in cases:
        code, err = _run([log, "--out", out], capsys)
        assert code == 2 and message in err and len(err.strip().splitlines()) == 1, (message, err)
        assert not out.exists()
    out.write_text("mine")
    with pytest.raises(SystemExit) as exc:
        main([str(path), "--out", str(out)])
    assert exc.value.code == 2 and "exists: give --force" in capsys.readouterr().err
    assert out.read_text() == "mine"


def test_expected_errors_predict_the_fit(identified):
    """identify.design on the flight's commands (the fitted 45 s) predicts, from the encoders'
    rounding alone, intervals within a factor of 4 of those the fit found (it leaves out the
    smoothing's residual, so the fit's are wider), and a small condition number."""
    from heli3dof.models import PlantParams
    from identify.design import expected

    data, _, _ = identified
    t = np.arange(0.0, 45.0, 1e-3)
    ref = rig_log.EXCITATION.reference(t, PlantParams("lab", 0.0072, 0.527))
    nominal = {k: v for k, v in rig_log.TRUE.items() if k != "motor_lag"}
    e = expected(ref, 1e-3, nominal, rig_log.COUNTS)
    assert e["condition"] < 100
    for name, value, sd in e["parameters"]:
        v, lo, hi = data["fit"][name]
        ratio = (hi - lo) / 2 / (1.96 * sd)
        assert 0.5 < ratio < 4.0, (name, ratio)


def test_excitation_starts_at_rest_and_its_derivatives_are_consistent():
    """The excitation commands and their four derivatives are 0 at t = 0, and each derivative
    is the finite difference of the one before (the fade-in's product rule)."""
    from heli3dof.models import PlantParams

    pp = PlantParams("lab", 0.0, 1.0)
    assert np.all(rig_log.EXCITATION.reference(np.array([0.0]), pp) == 0.0)
    t = np.linspace(0.5, 30.0, 400)
    h = 1e-5
    lo, mid, hi = (rig_log.EXCITATION.reference(t + d, pp) for d in (-h, 0.0, h))
    for base in (0, 5):
        for k in range(4):
            fd = (hi[:, base + k] - lo[:, base + k]) / (2 * h)
            np.testing.assert_allclose(fd, mid[:, base + k + 1], rtol=1e-5, atol=1e-7)


def test_excitation_lines_need_no_python_control():
    """The simulator's expected errors of --scenario excitation run without python-control
    (the [identify] extra does not bring it): heli3dof.flat_maps is NumPy only."""
    import subprocess
    import sys

    code = ("import sys; sys.modules['control'] = None\n"
            "from sim.cli.main import main\n"
            "sys.exit(main(['simulate', '--scenario', 'excitation', '--t-final', '12']))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "excitation: expected from the encoders' rounding" in r.stdout
