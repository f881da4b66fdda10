"""LQR with integral action at hover (``--law lqr-integral``, sim.model.lqr): its design on
the emitted Jacobians, its closed loops on the nonlinear plant, its batch and its errors."""
from __future__ import annotations

import importlib.util

import numpy as np
import pytest
import scipy.linalg as sl

from heli3dof import generated
from heli3dof.generated import E_NONFINITE
from heli3dof.models import DEFAULT_GAINS, get_params
from sim.cli.main import main
from sim.model import lqr, lqr_law
from sim.model.law_gains import LQR_DEVIATIONS, LQR_INPUT_DEVIATIONS
from sim.model.laws import get_law
from sim.run.integrate import run
from sim.run.options import RunOptions
from sim.sweeps.runner import design, run_sweep

LAB_P = DEFAULT_GAINS.vector(get_params("lab"))
STEP = RunOptions(scenario="step", law="lqr-integral")
FAST = STEP.replace(integrator="rk4", rate=200.0)


def _fd_jacobians(p: np.ndarray, h: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """Central differences of generated.plant at hover x = 0, u = (Omega2, 0)."""
    x0, u0 = np.zeros(6), np.array([p[1], 0.0])
    a = np.column_stack([(generated.plant(x0 + h * e, u0, p) - generated.plant(x0 - h * e, u0, p))
                         / (2 * h) for e in np.eye(6)])
    b = np.column_stack([(generated.plant(x0, u0 + h * e, p) - generated.plant(x0, u0 - h * e, p))
                         / (2 * h) for e in np.eye(2)])
    return a, b


def _augmented_fd(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a, b = _fd_jacobians(p)
    c = np.zeros((2, 6))
    c[0, 0] = c[1, 2] = 1.0  # z' = (psi - psib_c, theta - thb_c)
    return np.block([[a, np.zeros((6, 2))], [c, np.zeros((2, 2))]]), np.vstack([b, np.zeros((2, 2))])


@pytest.mark.parametrize("params", ["lab", "vtol"])
def test_design_uses_the_emitted_jacobians_at_hover(params):
    p = DEFAULT_GAINS.vector(get_params(params))
    assert np.abs(generated.plant(np.zeros(6), [p[1], 0.0], p)).max() < 1e-15  # hover is rest
    a, b = lqr.hover_jacobians(p)
    fa, fb = _fd_jacobians(p)
    assert np.abs(a - fa).max() < 1e-6 and np.abs(b - fb).max() < 1e-6
    assert a[1, 4] == pytest.approx(-p[1], rel=1e-12)  # psi'' = -Omega2 phi: the model is p's


@pytest.mark.parametrize("params", ["lab", "vtol"])
def test_gain_gives_the_reported_stable_eigenvalues_and_is_the_lqr_optimum(params):
    p = DEFAULT_GAINS.vector(get_params(params))
    a, b = _augmented_fd(p)
    k = lqr.design(p)
    reported = lqr.closed_loop_eigenvalues(p)
    got = np.linalg.eigvals(a - b @ k)
    got = got[np.lexsort((got.imag, got.real))]
    assert len(reported) == 8 and np.abs(got - reported).max() < 1e-5 * np.abs(reported).max()
    assert reported.real.max() < -0.1
    # K = R^-1 B' P with P of the Riccati equation of Bryson's weights (scipy, not python-control)
    q, r = np.diag(1 / np.square(LQR_DEVIATIONS)), np.diag(1 / np.square(LQR_INPUT_DEVIATIONS))
    pa, pb = lqr.augmented(*lqr.hover_jacobians(p))
    riccati = sl.solve_continuous_are(pa, pb, q, r)
    assert np.allclose(k, np.linalg.solve(r, pb.T @ riccati), rtol=1e-8, atol=1e-8)


def _linear_last_quarter(p: np.ndarray, t_final: float = 20.0) -> np.ndarray:
    """max |psi - psib_c|, |theta - thb_c| over the last quarter of the linearized closed loop's
    response to the step's initial error (-90 deg, -40 deg from rest)."""
    a, b = lqr.augmented(*lqr.hover_jacobians(p))
    acl, e0 = a - b @ lqr.design(p), np.zeros(8)
    e0[[0, 2]] = -np.radians([90.0, 40.0])
    ts = np.linspace(0.75 * t_final, t_final, 201)
    return np.abs(np.array([sl.expm(acl * t) @ e0 for t in ts])[:, [0, 2]]).max(axis=0)


def test_step_from_rest_keeps_control_and_settles(capsys):
    # Oracle: the linearized closed loop of the design (slowest pair -0.37 +- 0.54j rad/s on
    # the lab set) from the step's initial error stays within 9.4e-3 rad (yaw) and 6.5e-5 rad
    # (pitch) over the last quarter; the nonlinear run (64 deg of roll) ends at 1.1e-3 and
    # 6.6e-6 rad (adaptive integrator; RK4 at 1 kHz the same to 1e-9 rad). A flipped K loses
    # control at once (checked on RK4 first: it stops there, the adaptive solve does not).
    bound = _linear_last_quarter(LAB_P)
    for opts in (STEP.replace(integrator="rk4"), STEP):
        r = run(opts)
        err = r.x[-1, [0, 2]] - r.ref[-1, [0, 5]]
        assert np.all(np.abs(err) <= bound), (opts.integrator, err, bound)
        assert np.degrees(np.abs(r.x[:, 4]).max()) < 70.0 and np.all(r.status == 0)
    assert main(["simulate", "--law", "lqr-integral", "--scenario", "step"]) == 0
    assert "step / lqr-integral /" in capsys.readouterr().out


def _final_pitch(opts: RunOptions) -> float:
    r = run(opts)
    return float(r.x[-1, 2] - r.ref[-1, 5])


def test_integrator_removes_the_omega2_offset(monkeypatch):
    # Plant Omega2 = 1.2 x the model's: at rest u_s = Omega2_plant, so the law without its
    # integrator settles where K_theta e_theta = Omega2_model - Omega2_plant, -4.5e-2 rad on
    # the lab set (the run without it: -4.52394514e-2); with it the pitch error goes to 0
    # (measured -7.7e-6 rad after 20 s, bound 1/1000 of that offset).
    om_p = 1.2 * LAB_P[1]
    opts = FAST.replace(plant_params={"Omega2": om_p}, rate=100.0)
    k = lqr.design(LAB_P)
    offset = (LAB_P[1] - om_p) / k[0, 2]
    with_z = _final_pitch(opts)
    real_design = lqr.design
    monkeypatch.setattr(lqr, "design", lambda p: real_design(p) * [1, 1, 1, 1, 1, 1, 0, 0])
    without_z = _final_pitch(opts)
    assert without_z == pytest.approx(offset, rel=1e-5)
    assert abs(with_z) < abs(offset) / 1000


def test_sweep_row_equals_the_run_alone():
    base = FAST.replace(t_final=3.0, hold=True, rate=100.0, delay=1, noise=(1e-3, 1e-2), seed=5)
    table = design(["Omega2_scale=0.9,1.1", "phi0_deg=0,10"], [], None, 5)
    res = run_sweep(base, table, batch=4)
    for i in (1, 2):
        one = run(base.replace(seed=5 + i, x0=(0, 0, 0, 0, np.radians(table["phi0_deg"][i]), 0),
                               plant_params={"Omega2": LAB_P[1] * table["Omega2_scale"][i]}))
        for key in ("final_err_psib", "final_err_thb", "rms_err_psib", "max_abs_phi_deg"):
            assert res[key][i] == one.summary[key], (i, key)


def test_batch_designs_once_per_distinct_row_and_evaluates_rows_alone(monkeypatch):
    vtol = DEFAULT_GAINS.vector(get_params("vtol"))
    p_ctrl = np.stack([LAB_P, vtol, LAB_P])
    calls = []
    real_design = lqr.design
    monkeypatch.setattr(lqr, "design", lambda p: calls.append(tuple(p)) or real_design(p))
    rows = lqr.law_rows(p_ctrl)
    assert len(calls) == 2 and rows.shape == (3, len(lqr_law.P_NAMES))
    assert np.array_equal(rows[1, 2:], real_design(vtol).ravel())
    rng = np.random.default_rng(1)
    x, z, ref = rng.normal(size=(3, 6)), rng.normal(size=(3, 2)), rng.normal(size=(3, 10))
    law = get_law("lqr-integral")
    u, z_dot = law.evaluate(x, z, ref, rows)
    for i in range(3):
        ui, zi = lqr_law.lqr_controller(x[i], z[i], ref[i], rows[i])
        assert np.array_equal(u[i], ui) and np.array_equal(z_dot[i], zi)
        xc = np.array([ref[i, 0], ref[i, 1], ref[i, 5], ref[i, 6], 0, 0])
        k = rows[i, 2:].reshape(2, 8)
        assert np.allclose(ui, [rows[i, 1], 0] - k @ np.r_[x[i] - xc, z[i]], rtol=1e-13)
    assert np.array_equal(z_dot, np.c_[x[:, 0] - ref[:, 0], x[:, 2] - ref[:, 5]])


def test_nonfinite_rows_are_flagged_and_come_back_nan():
    rows = lqr.law_rows(np.stack([LAB_P, LAB_P]))
    x = np.zeros((2, 6))
    x[1, 3] = np.nan
    law = get_law("lqr-integral")
    assert law.status_of(x, np.zeros((2, 2)), np.zeros(10), rows).tolist() == [0, E_NONFINITE]
    with pytest.raises(ValueError, match="non-finite"):
        lqr_law.lqr_controller(x, np.zeros(2), np.zeros(10), rows)
    u, _ = law.evaluate(x, np.zeros((2, 2)), np.zeros(10), rows)
    assert np.array_equal(u[0], [LAB_P[1], 0.0]) and np.all(np.isnan(u[1]))
    with pytest.raises(ValueError, match=r"p must be \(18,\)"):
        lqr_law.lqr_controller(x, np.zeros(2), np.zeros(10), LAB_P)


@pytest.mark.parametrize("extra, words", [
    (["--poles", "-5,-5,-1,-1,-1,-1"], "no eps1, k1..k6 or poles"),
    (["--eps1", "0.1"], "no eps1, k1..k6 or poles"),
    (["--ki", "1,1"], "--ki (integral gains) applies to --law integral or integral-aw only"),
])
def test_bad_options_are_one_line(capsys, extra, words):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--law", "lqr-integral", "--scenario", "step", *extra])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and words in err and len(err.strip().splitlines()) == 1


def test_missing_python_control_is_one_line(capsys, monkeypatch):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "control" else real(name, *a))
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--law", "lqr-integral", "--scenario", "step"])
    err = capsys.readouterr().err.strip()
    assert exc.value.code == 2 and len(err.splitlines()) == 1
    assert "pip install 'heli3dof[control]'" in err and "lqr-integral" in err
