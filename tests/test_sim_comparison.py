"""The stateful comparison laws (dynamic extension, integral action) in simulate and sweep.

Runs are short (2-20 s of simulated time); angles in rad.
"""
from __future__ import annotations

import numpy as np
import pytest

import generated as gen
from sim.cli.main import main
from sim.model.law_gains import dynext_gains, integral_gains
from heli3dof.models import DEFAULT_GAINS
from sim.run.integrate import run
from sim.run.options import RunOptions
from sim.sweeps.runner import design, run_sweep
from studies.reference import closed_loop as cl
from studies.reference import ref_numpy as rn

VTOL = RunOptions(scenario="sine", params="vtol", integrator="rk4", rate=100.0)


def _final(summary: str, name: str) -> float:
    """The final flat-output error of the summary's ``flat NAME - NAME_c`` line."""
    return float(next(l for l in summary.splitlines() if l.startswith(f"flat {name} ")).split()[4])


def test_default_gains_place_the_documented_poles():
    # dynext: yaw (s+1)^4, pitch (s+5)^2 (s+1)^2 = s^4 + 12 s^3 + 46 s^2 + 60 s + 25;
    # integral: (s+1)^3 in fast time (eps1 = 0.2), (s+1)^5.
    assert dynext_gains().tolist() == [1, 4, 6, 4, 25, 60, 46, 12]
    got = integral_gains(None, None, DEFAULT_GAINS, None)
    assert np.allclose(got, [0.2, 3, 3, 5, 10, 10, 5, 1, 1], rtol=1e-12)
    # --poles: complex fast pair and the slowest slow pole twice:
    # (s^2 + 6 s + 10)(s + 2)^2 = s^4 + 10 s^3 + 38 s^2 + 64 s + 40.
    b = dynext_gains((-3 + 1j, -3 - 1j, -2, -2, -4, -4))[4:]
    assert np.allclose(b, [40, 64, 38, 10], rtol=1e-12)


@pytest.mark.parametrize("law", ["dynext", "integral"])
def test_stateful_law_matches_the_reference_closed_loop(law, monkeypatch):
    # The hand-written closed loop (studies/reference/closed_loop.py: its own plant, RK4 over
    # the plant and controller state, xi(0) = dynext_init, z(0) = 0) with the gains the
    # options place by default. Same RK4 step (10 ms) and same operations, so only the
    # order of floating-point operations differs: 1e-9 rad is 1e4 x the roundoff seen.
    name = {"dynext": "dynamic extension", "integral": "integral"}[law]
    fn, n_state, _ = cl.LAWS[name]
    gains = dynext_gains() if law == "dynext" else integral_gains(None, None, DEFAULT_GAINS, None)
    monkeypatch.setitem(cl.LAWS, name, (fn, n_state, tuple(gains)))
    t, y, err = cl.track_sine(name, t_final=10.0, dt=0.01)
    r = run(VTOL.replace(law=law, x0=tuple(cl.X0), t_final=10.0, dt_out=0.01))
    assert np.abs(r.x - y[:, :6]).max() < 1e-9
    assert np.abs(r.xc - y[:, 6:]).max() < 1e-9 * max(1.0, np.abs(y[:, 6:]).max())
    assert np.abs(r.flat_error - err).max() < 1e-9


def test_dynext_tracks_the_sine(capsys):
    # Exact linearization (Remark 1): after the (s+1)^4 yaw transient of the 0.3 rad initial
    # error (e^-20 * 20^3/6 ~ 3e-6 at 20 s) the flat errors are at the RK4 error level.
    argv = ["simulate", "--scenario", "sine", "--params", "vtol", "--law", "dynext",
            "--x0", "0.3,0,0.2,0.1,0.05,0", "--t-final", "20", "--integrator", "rk4", "--rate", "200"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert abs(_final(out, "psib")) < 2e-5 and abs(_final(out, "thb")) < 1e-9


def test_integral_law_removes_the_omega2_offset_through_the_cli(capsys):
    # Plant Omega2 = 1.2 x the controller's (vtol): the plain law leaves
    # (Omega2_c - Omega2_p) eps1^2 / k1 = -0.2 * 9.81 * 0.04 = -7.848e-2 rad of pitch; the
    # integral law removes it (its (s+5)^3 pitch transient is e^-50 gone after 10 s; the
    # sine command moves, so the bound 1e-8 rad leaves room for the RK4 error). With
    # --track-tol 0.05 rad (the yaw, on its -1 rad/s poles, is within 0.042 rad over the last
    # quarter) the offset alone makes the plain law's exit status 4, bounded but not tracking.
    base = ["simulate", "--scenario", "sine", "--params", "vtol", "--plant-params",
            f"Omega2={1.2 * 9.81!r}", "--t-final", "10", "--integrator", "rk4", "--rate", "200",
            "--track-tol", "0.05"]
    finals = {}
    for law, status in (("two-timescale", 4), ("integral", 0)):
        assert main(base + ["--law", law]) == status
        finals[law] = _final(capsys.readouterr().out, "thb")
    assert finals["two-timescale"] == pytest.approx(-0.2 * 9.81 * 0.2**2, rel=1e-5)
    assert abs(finals["integral"]) < 1e-8


@pytest.mark.parametrize("law", ["dynext", "integral"])
def test_sweep_row_equals_simulate(law):
    # Sampled control with noise and delay: the controller state under --hold is updated by
    # forward Euler at the sample; row i draws noise from seed + i. Bit-identical.
    base = VTOL.replace(law=law, scenario="smooth-step", rate=50.0, hold=True, t_final=2.0,
                        noise=(1e-3, 1e-2), seed=3)
    table = design(["delay=0,1", "Omega2_scale=0.9,1.1"], [], None, 3)
    res = run_sweep(base, table, batch=3)
    for i in (0, 3):
        one = run(base.replace(delay=int(table["delay"][i]), seed=3 + i,
                               plant_params={"Omega2": 9.81 * table["Omega2_scale"][i]}))
        for key in ("final_err_psib", "final_err_thb", "rms_err_thb", "max_abs_phi_deg"):
            assert res[key][i] == one.summary[key], (law, i, key)


def test_held_controller_state_is_forward_euler():
    # A hand loop of the integral law at 20 Hz: u and z_dot from the state at each sample,
    # u held over 50 substeps of 1 ms RK4 on the hand-written plant, z += z_dot / 20.
    opts = VTOL.replace(law="integral", scenario="step", rate=20.0, hold=True, t_final=1.0,
                        dt_out=0.05, x0=(0.1, 0, 0.05, 0, 0, 0))
    r = run(opts)
    p = np.array([0.05, 9.81, 0.2, 3, 3, 5, 10, 10, 5, 1, 1])
    x, z, h = np.array(opts.x0, float), np.zeros(2), 0.05
    for k in range(20):
        u, z_dot = gen.integral_controller(x, z, r.ref[k], p)
        for _ in range(50):
            x = cl.rk4(lambda t, y: rn.plant(y, u, p[:2]), x, h / 50, 1)[1][-1]
        z = z + h * z_dot
        assert np.abs(x - r.x[k + 1]).max() < 1e-12 and np.abs(z - r.xc[k + 1]).max() < 1e-12


def test_ubar_s_singularity_is_loss_of_control(capsys):
    # 89.5 deg of roll at rest: dynext_init gives ubar_s = cos(phi) Omega2 = 4.6e-3 < UBAR_MIN,
    # status bit 64 at t = 0, reported as loss of control (exit 1) although |phi| < 90 deg.
    x0 = f"0,0,0,0,{float(np.radians(89.5))!r},0"
    argv = ["simulate", "--scenario", "step", "--law", "dynext", "--x0", x0, "--t-final", "0.5",
            "--integrator", "rk4", "--rate", "100"]
    assert main(argv) == 1
    assert capsys.readouterr().err.strip() == (
        "loss of control: |ubar_s| fell below 0.01 (the dynamic extension is singular) at t = 0 s")
    r = run(RunOptions(scenario="step", law="dynext", x0=(0, 0, 0, 0, np.radians(89.5), 0),
                       t_final=0.5, integrator="rk4", rate=100.0))
    assert r.status[0] & gen.E_UBAR_S and r.summary["t_singular"] == 0.0
    ok = run(RunOptions(scenario="step", law="dynext", t_final=0.5, integrator="rk4", rate=100.0))
    assert np.isnan(ok.summary["t_singular"]) and not np.any(ok.status & gen.E_UBAR_S)


def test_dynext_omega2_offset_has_the_plain_laws_sign():
    # Plant Omega2 = controller's + dOmega2: the dynamic extension's pitch chain takes
    # thb'' from its model, thb''_model = thb'' + dOmega2, so the error obeys
    # e'''' + b3 e''' + b2 (e'' + dOmega2) + b1 e' + b0 e = 0 and settles at
    # -b2 dOmega2 / b0: the sign of the plain law's -eps1^2 dOmega2 / k1 (a "+" fails).
    omega2 = gen.LAB_HELICOPTER["Omega2"]
    d_omega2 = 0.2 * omega2
    opts = RunOptions(scenario="sine", law="dynext", integrator="rk4", rate=200.0,
                      t_final=30.0, plant_params={"Omega2": omega2 + d_omega2})
    b = dynext_gains(None)[4:]                         # b0..b3: (s+5)^2 (s+1)^2
    predicted = -b[2] * d_omega2 / b[0]
    assert predicted < 0
    r = run(opts)
    assert r.lost_at is None
    assert r.summary["final_err_thb"] == pytest.approx(predicted, rel=1e-3)
    plain = run(opts.replace(law="two-timescale"))
    assert np.sign(plain.summary["final_err_thb"]) == np.sign(predicted)
