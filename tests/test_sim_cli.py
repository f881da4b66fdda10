"""simulate / sweep command lines: options, exit status, summary as applied, --out.

Runs are short (1-10 s of simulated time); angles in rad.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from generated import controller
from sim.cli.main import main
from sim.run.export import COLUMNS
from sim.run.integrate import run
from sim.run.options import RunOptions
from heli3dof.models import LAB_HELICOPTER_DEFAULTS as LAB
from sim.sweeps.runner import design, run_sweep
from sim.model.thrust import apply_matrix

VTOL = RunOptions(scenario="sine", params="vtol")


def test_known_loss_of_control_cases_exit_1(capsys):
    # Eq. 5 on the lab set: the roll passes 90 deg after 0.09 s (saddle zero dynamics).
    assert main(["simulate", "--scenario", "sine", "--law", "baseline", "--t-final", "2"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["loss of control: |phi| reached 90 deg at t = 0.09 s"]
    # 5 Hz sampled control diverges (the roll passes 90 deg at 6.4 s, then blows up).
    assert main(["simulate", "--scenario", "step", "--integrator", "rk4", "--rate", "5",
                 "--hold", "--t-final", "6.5"]) == 1
    assert "loss of control: |phi| reached 90 deg at t = 6.4 s" in capsys.readouterr().err


def test_printed_law_loses_control_where_the_derived_one_tracks(capsys):
    # From 1.2 rad (69 deg) of initial roll the derived law peaks at 71 deg and keeps control
    # (the yaw is still 3.6 rad behind after 3 s: bounded, not yet tracking, exit 4); with
    # the printed +2 phi'^2 tan(phi) of Eq. 58 the state grows without bound within 1.3 s.
    # (From rest or from 69 deg the lab transient needs more than the lab rotors' 2.85 N:
    # --allow-infeasible keeps the exit status that of the simulation.)
    argv = ["simulate", "--scenario", "sine", "--t-final", "3", "--x0", "0,0,0,0,1.2,0",
            "--allow-infeasible"]
    assert main(argv) == 4
    out, err = capsys.readouterr()
    assert "max |roll| = 70.96 deg" in out and "lab 3DOF" in out
    assert err.splitlines()[0].startswith("warning: infeasible run: ")   # --allow-infeasible: warned
    assert err.splitlines()[1].startswith(
        "not tracking: |psib - psib_c| reaches 3.59 rad after t = 2.25 s")
    assert main(argv + ["--law", "printed"]) == 1
    assert capsys.readouterr().err.startswith("loss of control: the adaptive integrator stopped")


def test_omega2_mismatch_leaves_the_predicted_pitch_offset():
    # With the plant's Omega2 = 1.2 x the controller's, the pitch error obeys
    # e'' + (k2/eps1) e' + (k1/eps1^2) e = Omega2_ctrl - Omega2_plant: a steady offset of
    # (Omega2_ctrl - Omega2_plant) eps1^2 / k1 = -0.2 * 9.81 * 0.04 = -7.85e-2 rad. The fast
    # poles at -5 rad/s leave e^-50 of the transient after 10 s; 1e-6 relative covers the
    # integrator tolerance.
    r = run(VTOL.replace(t_final=10.0, plant_params={"Omega2": 1.2 * 9.81}))
    assert r.summary["final_err_thb"] == pytest.approx(-0.2 * 9.81 * 0.2**2, rel=1e-6)
    assert abs(r.flat_error[-1, 1] - r.summary["final_err_thb"]) < 1e-15
    same = run(VTOL.replace(t_final=10.0))
    assert abs(same.summary["final_err_thb"]) < 1e-9


def test_summary_and_out_report_the_input_as_applied(tmp_path, capsys):
    # 50 Hz, held, 2 samples of delay: the applied input at t_k is the law at the state of
    # t_(k-2) (the first computed input before that); the summary's peaks are those of what
    # was applied (at 50 Hz every step is recorded).
    path = tmp_path / "run.csv"
    argv = ["simulate", "--scenario", "step", "--integrator", "rk4", "--rate", "50", "--hold",
            "--delay", "2", "--t-final", "2", "--out", str(path), "--allow-infeasible"]
    assert main(argv) == 4  # 2 s of a step: bounded, not yet within 1e-2 rad (thrusts warned)
    out = capsys.readouterr().out
    assert path.read_text().splitlines()[0] == ",".join(COLUMNS)
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    t, x, u = data[:, 0], data[:, 1:7], data[:, 7:9]
    np.testing.assert_allclose(np.diff(t), 0.02, atol=1e-12)
    r = run(RunOptions(scenario="step", integrator="rk4", rate=50.0, hold=True, delay=2,
                       t_final=2.0))
    law = controller(x, r.ref, r.p)
    np.testing.assert_allclose(u[2:], law[:-2], rtol=1e-15, atol=1e-15)  # 17 digits in the CSV
    np.testing.assert_allclose(u[:2], law[[0, 0]], rtol=1e-15)
    assert f"max |u_s| = {np.max(np.abs(u[:, 0])):.4g}, max |u_d| = {np.max(np.abs(u[:, 1])):.4g}" in out
    np.testing.assert_allclose(data[:, 9:], r.flat_error, atol=1e-15)


def test_npz_has_the_same_columns(tmp_path):
    path = tmp_path / "run.npz"
    assert main(["simulate", "--scenario", "step", "--t-final", "1", "--out", str(path),
                 "--track-tol", "10", "--allow-infeasible"]) == 0
    with np.load(path) as z:
        assert tuple(z.files) == COLUMNS and z["t"].shape == (101,)


@pytest.mark.parametrize("argv, message", [
    (["--x0", "0,0,0"], "--x0: expected 6 values"),
    (["--plant-params", "mass=2"], "NAME one of ['epsilon', 'Omega2']"),
    (["--plant-params", "Omega2=-1"], "Omega2 must be > 0"),
    (["--delay", "2"], "add --integrator rk4 --hold"),
    (["--noise", "1e-3", "--integrator", "rk4", "--hold"], "--noise: expected 2 values"),
    (["--gains", "1,2,3,4,5,6", "--poles=-5,-5,-1,-1,-1,-1"], "not allowed with"),
    (["--poles=-5,1,-1,-1,-1,-1"], "not in the open left half-plane"),
    (["--eps1", "0"], "positive"),
    (["--out", "run.txt"], ".csv or .npz"),
    (["--params", "vtol", "--thrust-limits", "0,10"], "has none (use --params lab)"),
    (["--thrust-limits", "5,1"], "FMIN < FMAX"),
])
def test_usage_errors_exit_2_with_one_line(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--scenario", "step", "--t-final", "1"] + argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


@pytest.mark.parametrize("argv, message", [
    (["--grid", "mass=1,2"], "unknown sweep name 'mass'"),
    (["--vary", "eps1=0.1:0.5"], "--vary needs --runs"),
    (["--vary", "eps1=0.5:0.1", "--runs", "3"], "LO < HI"),
    (["--grid", "delay=1,2"], "add --hold"),
    (["--grid", "eps1=0,0.2"], "eps1 = 0.0 s is outside [0.0001, 10000]"),
    (["--integrator", "adaptive", "--grid", "eps1=0.1"], "--integrator rk4"),
    ([], "nothing to sweep"),
])
def test_sweep_usage_errors_exit_2(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["sweep", "--scenario", "step", "--t-final", "0.1"] + argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


def test_sweep_row_equals_simulate_with_its_values_and_seed():
    # Sampled control with noise and delay: row i draws noise from seed + i. Every row is
    # computed as it would be alone, so the numbers agree to the last bit.
    base = RunOptions(scenario="smooth-step", integrator="rk4", rate=200.0, hold=True,
                      t_final=2.0, noise=(1e-3, 1e-2), seed=7)
    table = design(["delay=0,2", "Omega2_scale=0.8,1.2"], [], None, 7)
    res = run_sweep(base, table, batch=3)  # batches of 3 and 1: composition must not matter
    for i in (0, 3):
        one = run(base.replace(delay=int(table["delay"][i]), seed=7 + i,
                               plant_params={"Omega2": 0.5272083870967741 * table["Omega2_scale"][i]}))
        for key in ("final_err_psib", "final_err_thb", "rms_err_thb", "max_abs_phi_deg"):
            assert res[key][i] == one.summary[key], (i, key)
    assert res["rms_err_thb"][0] != res["rms_err_thb"][2]  # the noise differs between rows


def test_monte_carlo_is_seeded_and_writes_results(tmp_path, capsys):
    argv = ["sweep", "--scenario", "step", "--t-final", "0.5", "--rate", "200",
            "--vary", "phi0_deg=-80:80", "--vary", "Omega2_scale=0.8:1.2", "--runs", "6",
            "--seed", "3", "--out", str(tmp_path)]
    assert main(argv) == 0
    lines = (tmp_path / "results.csv").read_text().splitlines()
    assert lines[0] == ("phi0_deg,Omega2_scale,final_err_psib,final_err_thb,rms_err_psib,"
                        "rms_err_thb,max_abs_phi_deg,lost_control,max_err_psib,max_err_thb,"
                        "tracked,guard_cos_phi,guard_a,guard_ubar")
    assert len(lines) == 7 and (tmp_path / "histograms.png").stat().st_size > 10_000
    assert (tmp_path / "scatter.png").stat().st_size > 20_000  # each metric against each draw
    from sim.sweeps.outputs import scatter_title

    assert scatter_title({"phi0_deg": (-80, 80), "Omega2_scale": (0.8, 1.2)}, 6, 1) == (
        "6 runs, uniform draws of phi0_deg in [-80, 80], Omega2_scale in [0.8, 1.2]; 1 lost control")
    a = np.loadtxt(tmp_path / "results.csv", delimiter=",", skiprows=1)
    assert np.all(np.abs(a[:, 0]) <= 80) and len(np.unique(a[:, 0])) == 6
    np.testing.assert_array_equal(a[:, 6] >= 90.0, a[:, 7] == 1)  # lost <=> |phi| >= 90 deg
    again = design(["eps1=0.1"], ["phi0_deg=-80:80", "Omega2_scale=0.8:1.2"], 6, 3)
    np.testing.assert_allclose(again["phi0_deg"], a[:, 0], rtol=1e-15)
    assert not np.allclose(design([], ["phi0_deg=-80:80"], 6, 4)["phi0_deg"], a[:, 0])
    assert math.isfinite(a[:, 2:7].sum())


def test_dask_cluster_gives_the_in_process_results():
    # Two worker processes of a local dask.distributed cluster, two batches: the results are
    # the in-process ones to the last bit (rows do not depend on where they run).
    pytest.importorskip("dask.distributed")
    from sim.sweeps.distributed import run_sweep_dask

    base = RunOptions(scenario="step", integrator="rk4", rate=200.0, t_final=0.5)
    table = design(["phi0_deg=-60,-20,20,60", "eps1=0.1,0.3"], [], None, 0)
    here = run_sweep(base, table, batch=3)
    there = run_sweep_dask(base, table, batch=3, address="local", workers=2)
    for key, values in here.items():
        np.testing.assert_array_equal(there[key], values, err_msg=key)


def test_thrust_limits_clamp_the_applied_input_and_feasibility_warns(capsys):
    from sim.model.thrust import thrust_matrix

    a = thrust_matrix("lab")
    hover = apply_matrix(a, np.array([[LAB.Omega2, 0.0]]))[0]  # F1 = F2 at hover
    assert hover[0] == pytest.approx(hover[1]) and hover[0] > 0
    # Raw steps: the law asks for 17.8 rad/s^2 of collective (6x hover) at t = 0; with the
    # rotors limited to [0, 2 x hover] every applied thrust stays inside, and the command
    # itself (hover once the step is taken) is feasible: exit 0.
    f_max = 2.0 * hover[0]
    opts = RunOptions(scenario="step", integrator="rk4", rate=200.0, t_final=4.0,
                      thrust_limits=(0.0, f_max))
    r = run(opts)
    f = apply_matrix(a, r.u)
    assert f.min() >= -1e-12 and f.max() <= f_max * (1 + 1e-12)
    assert f.max() == pytest.approx(f_max)  # the limit is reached (clamped, not avoided)
    free = run(opts.replace(thrust_limits=None))
    assert apply_matrix(a, free.u).max() > 5 * hover[0]
    argv = ["simulate", "--scenario", "sine", "--t-final", "2", "--track-tol", "10",
            "--thrust-limits"]
    assert main(argv + [f"0,{1.2 * hover[0]}"]) == 0
    assert "infeasible" not in capsys.readouterr().err
    # Below hover thrust no command can be followed: warned before simulating, exit 3 or 1.
    assert main(argv + [f"0,{0.9 * hover[0]}"]) in (1, 3)
    assert "warning: infeasible command: the command needs rotor thrusts" in capsys.readouterr().err
