"""The rig as its firmware sees it: encoder angles, the emitted estimators in the loop,
the rotor lag, voltage limits, the set-point scenario through reference_update."""
from __future__ import annotations

import math

import numpy as np
import pytest

import heli3dof
from sim.cli.main import main
from sim.run.engine import _rk4_lagged
from sim.run.integrate import run
from sim.run.options import RunOptions
from sim.run.rig_io import RigLoop
from sim.sweeps.runner import run_sweep

STEP_PSI = 7.669903939428206e-4  # 2 pi / 8192 rad, by hand
STEP_TH = 1.5339807878856412e-3  # 2 pi / 4096 rad


def _loop(estimator="differentiator", steps=(STEP_PSI, STEP_TH, STEP_TH), tau=0.0, r=1):
    q = np.tile(heli3dof.estimator_settings(kind="differentiator"), (r, 1))
    return RigLoop(np.tile(steps, (r, 1)), estimator, q, np.tile(heli3dof.LAB_P, (r, 1)),
                   np.full(r, tau))


def test_encoder_angles_are_whole_counts_of_two_pi_over_counts():
    x = np.array([[0.001, 0.0, 0.002, 0.0, -0.0031, 0.0]])
    seen = _loop().sees(x, None)  # the differentiator passes the measured angles on
    # 0.001 / 7.67e-4 = 1.30 -> 1 count; 0.002 / 1.53e-3 = 1.30 -> 1; -0.0031 -> -2.02 -> -2
    np.testing.assert_allclose(seen[0, 0::2], [STEP_PSI, STEP_TH, -2 * STEP_TH], rtol=1e-12)
    np.testing.assert_array_equal(seen[0, 1::2], 0.0)  # zero rates at the start


def test_the_runs_encoders_read_the_lab_counts_per_revolution():
    """The rig loop a run builds (--sensors encoders, the default counts) reads whole counts
    of 2 pi / 8192 and 2 pi / 4096 rad (by hand above), as does its summary line; an encoder
    step of pi / counts (twice the resolution) fails here."""
    from sim.run.rig_options import rig_line, rig_loop

    opts = RunOptions(scenario="sine", integrator="rk4", hold=True, sensors="encoders",
                      estimator="differentiator")
    loop = rig_loop(opts, {}, 1, np.array([heli3dof.LAB_P]))
    x = np.array([[0.001, 0.0, 0.002, 0.0, -0.0031, 0.0]])
    np.testing.assert_allclose(loop.sees(x, None)[0, 0::2], [STEP_PSI, STEP_TH, -2 * STEP_TH],
                               rtol=1e-12)
    assert "(0.000767, 0.00153, 0.00153 rad a count" in rig_line(opts)


def test_a_slow_ramp_is_seen_in_steps_of_one_count():
    loop = _loop()
    ramp = np.linspace(0.0, 0.02, 2001)
    seen = []
    for k, a in enumerate(ramp):
        x = np.array([[a, 0.0, a, 0.0, a, 0.0]])
        seen.append(loop.sees(x, None if k == 0 else np.zeros((1, 2)))[0, 0::2])
    jumps = np.diff(np.array(seen), axis=0)
    for axis, step in enumerate((STEP_PSI, STEP_TH, STEP_TH)):
        nz = jumps[np.abs(jumps[:, axis]) > 0, axis]
        np.testing.assert_allclose(nz, step, rtol=1e-9)  # every change is one count
        assert len(nz) == math.floor(0.02 / step + 0.5)  # counts passed on the way


def test_rotor_lag_reaches_63_percent_at_tau():
    tau, h = 0.2, 1e-3
    loop = _loop("none", tau=tau)
    x, ud, u = np.zeros((1, 6)), np.zeros((1, 2)), np.array([[1.0, -2.0]])
    for _ in range(round(tau / h)):
        x, ud = _rk4_lagged(lambda y, v: np.zeros_like(y), loop, x, ud, u, h)
    np.testing.assert_allclose(ud[0], [0.632120559, -1.264241118], rtol=1e-9)  # 1 - 1/e


def test_without_lag_the_rotors_deliver_what_is_written():
    loop = _loop("none", tau=0.0)
    assert not loop.lagged
    np.testing.assert_array_equal(loop.lag_rate(np.zeros((1, 2)), np.ones((1, 2))), 0.0)


SINE = dict(scenario="sine", t_final=4.0, integrator="rk4", hold=True, delay=1)


def test_observer_on_ideal_sensors_tracks_as_the_full_state():
    full = run(RunOptions(**SINE)).summary
    obs = run(RunOptions(**SINE, estimator="observer")).summary
    for k in ("max_err_psib", "max_err_thb"):
        assert abs(obs[k] - full[k]) < 2e-5, (k, obs[k], full[k])
    assert abs(obs["rms_err_psib"] - full["rms_err_psib"]) < 1e-4 * full["rms_err_psib"]


def test_encoders_with_observer_record_delivered_lagged_input():
    o = RunOptions(**{**SINE, "t_final": 0.5}, sensors="encoders", estimator="observer",
                   motor_lag=0.1, dt_out=1e-3)
    r = run(o)
    w = run(o.replace(motor_lag=0.0))
    np.testing.assert_allclose(r.u[0], w.u[0])  # the rotors start at the first input written
    assert np.max(np.abs(r.u[5:50] - w.u[5:50])) > 1e-3  # then lag it


def test_the_voltage_path_compensates_the_lag_the_estimator_knows():
    """Rotors with a 1/6 s lag, the observer on ideal sensors, in one batch: told the lag
    (estimator_motor_lag), the estimator predicts through it and lag_command leads it, and
    the sine's flat errors over the last quarter fall by over 5x (measured 3.3e-5 ->
    1.9e-6 rad of psib, 2.7e-6 -> 3.0e-8 rad of thb)."""
    o = RunOptions(**{**SINE, "t_final": 40.0}, estimator="observer", motor_lag=1 / 6)
    res = run_sweep(o, {"estimator_motor_lag": np.array([0.0, 1 / 6])})
    for k in ("max_err_psib", "max_err_thb"):
        assert res[k][1] < res[k][0] / 5, (k, res[k])


def test_setpoint_reaches_the_setpoint_within_the_lab_voltages():
    o = RunOptions(scenario="setpoint", t_final=20.0, integrator="rk4", hold=True, delay=1,
                   sensors="encoders", estimator="observer", voltage_limits=(-24.0, 24.0))
    r = run(o)
    assert r.lost_at is None
    np.testing.assert_allclose(r.ref[-1, [0, 5]], [1.0, 0.3], atol=1e-6)  # the command arrived
    assert r.summary["max_err_psib"] < 5e-3 and r.summary["max_err_thb"] < 5e-3
    k_f_v = 0.1188 * 24.0
    for j in (1, 2):
        assert -k_f_v - 1e-9 <= r.summary[f"min_F{j}"] and r.summary[f"max_F{j}"] <= k_f_v + 1e-9


@pytest.mark.parametrize("extra, words", [
    (["--sensors", "encoders"], "--estimator observer or differentiator"),
    (["--sensors", "encoders", "--estimator", "observer", "--encoder-counts", "8192,-4096,4096"],
     "--encoder-counts"),
    (["--motor-lag", "-0.1"], "--motor-lag"),
    (["--estimator", "observer", "--estimator-settings", "f_psy=2"], "unknown name 'f_psy'"),
    (["--estimator", "observer", "--estimator-settings", "zeta=-1"], "zeta"),
    (["--estimator-settings", "f_psi=2"], "needs --estimator"),
    (["--voltage-limits", "24,-24"], "VMIN < VMAX"),
    (["--voltage-limits", "-24,24", "--thrust-limits", "0,2"], "give one"),
    (["--setpoint", "1,0.3"], "apply to --scenario setpoint"),
])
def test_bad_rig_values_are_one_line_and_exit_2(extra, words, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--scenario", "sine", "--integrator", "rk4", "--hold",
              "--t-final", "0.05", *extra])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert words in err[-1] and "Traceback" not in "".join(err)


def test_bad_setpoint_settings_and_no_hold(capsys):
    for extra, words in ((["--scenario", "setpoint", "--reference-settings", "f_psib=0"], "f_psib"),
                         (["--scenario", "setpoint", "--reference-settings", "dt=1"], "dt"),
                         (["--scenario", "sine", "--estimator", "observer"], "--hold")):
        with pytest.raises(SystemExit) as exc:
            main(["simulate", "--integrator", "rk4", "--t-final", "0.05", *extra])
        assert exc.value.code == 2 and words in capsys.readouterr().err


def test_sweep_names_of_the_rig():
    opts = RunOptions(scenario="sine", t_final=0.3, integrator="rk4", hold=True,
                      sensors="encoders", estimator="observer")
    table = {"encoder_counts_scale": np.array([1.0, 1.0, 0.01]),
             "motor_lag": np.array([0.0, 0.05, 0.0])}
    res = run_sweep(opts, table)
    alone = run(opts).summary
    assert res["rms_err_psib"][0] == alone["rms_err_psib"]  # a row is the run alone
    assert len(set(res["rms_err_psib"].tolist())) == 3
    with pytest.raises(ValueError, match="needs --sensors encoders"):
        run_sweep(opts.replace(sensors="ideal"), {"encoder_counts_scale": np.array([1.0])})


def test_a_plant_rig_is_the_plant_and_its_rotors(tmp_path, capsys):
    """--plant-rig: its [model] is the plant's, its motor_lag the rotors', and its K_f over
    the controller's (0.9: a weaker motor) scales what the rotors deliver."""
    from sim.model.rigfile import base_rig, load_rig

    plant = tmp_path / "weak.toml"
    plant.write_text('name = "weak"\n[model]\nOmega2 = 0.6\n[physical]\nl1 = 0.66\nd = 0.177\n'
                     'I_thetatheta = 0.93\nI_phiphi = 0.036\nF_min = 0.0\nF_max = 2.8512\n'
                     'K_f = 0.10692\nmotor_lag = 0.05\n')
    o = RunOptions(**{**SINE, "t_final": 0.3}, dt_out=1e-3,
                   plant_rig=load_rig(plant, base_rig("lab")))
    assert o.input_gains == pytest.approx((0.9, 0.9), rel=1e-12)
    assert o.plant_values["Omega2"] == 0.6 and o.model_values["Omega2"] != 0.6
    r = run(o)
    np.testing.assert_allclose(r.u[0], 0.9 * r.u_written[0], rtol=1e-12)   # delivered
    assert main(["simulate", "--scenario", "sine", "--integrator", "rk4", "--hold",
                 "--t-final", "0.05", "--plant-rig", str(plant), "--allow-infeasible",
                 "--track-tol", "10"]) == 0
    out = capsys.readouterr().out
    assert "rotor lag 0.05 s" in out and "the plant is rig weak (the rotors deliver 0.9, 0.9" in out
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--scenario", "sine", "--t-final", "0.05", "--plant-rig", str(plant)])
    assert exc.value.code == 2 and "--plant-rig" in capsys.readouterr().err


def test_the_plot_names_the_rig_loop_it_flew(tmp_path, monkeypatch):
    """--plot of a run through the rig loop: the title's caption names the encoders, the
    estimator, the rotor lag and the voltage limits (as the summary's rig line does)."""
    import matplotlib.figure

    titles = []
    monkeypatch.setattr(matplotlib.figure.Figure, "suptitle",
                        lambda self, t, **kw: titles.append(t))
    assert main(["simulate", "--scenario", "sine", "--integrator", "rk4", "--hold",
                 "--t-final", "0.05", "--sensors", "encoders", "--estimator", "observer",
                 "--motor-lag", "0.1", "--voltage-limits", "-24,24", "--params", "lab",
                 "--plot", str(tmp_path / "run.png"), "--track-tol", "10"]) == 0
    (title,) = titles
    caption = " ".join(title.splitlines()[1:])
    for words in ("encoders 8192, 4096, 4096 counts/rev", "observer (dt = 0.001",
                  "rotor lag 0.1 s", "voltages clamped to [-24, 24] V"):
        assert words in caption, (words, title)


def test_the_sweep_figures_name_the_rig_loop_they_flew(tmp_path, monkeypatch, capsys):
    """A sweep's summary and figures carry the rig line: encoders, estimator, and the lag
    named as each run's where it is swept."""
    import matplotlib.figure

    titles = []
    monkeypatch.setattr(matplotlib.figure.Figure, "suptitle",
                        lambda self, t, **kw: titles.append(t))
    assert main(["sweep", "--scenario", "sine", "--hold", "--t-final", "0.05", "--sensors",
                 "encoders", "--estimator", "differentiator", "--grid", "motor_lag=0,0.05",
                 "--out", str(tmp_path / "sw")]) == 0
    (title,) = titles                                     # curves.png
    caption = " ".join(title.splitlines())
    assert "rig loop: encoders" in capsys.readouterr().out
    for words in ("encoders 8192, 4096, 4096 counts/rev", "differentiator (dt = 0.001",
                  "rotor lag per run (motor_lag)"):
        assert words in caption, (words, title)
