"""Closed-loop simulation (package sim): the paper's scenarios, baseline, RK4, errors.

Runs are cached per test process (tests/conftest.py ``simulated``: the documentation's
example in tests/test_readme.py reuses the two 40 s lab sines).
Angles in rad unless a name says deg.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from sim import (
    DEFAULT_GAINS, LAB_HELICOPTER_DEFAULTS, PLANAR_VTOL, PlantParams,
    design_gains, get_params, get_scenario, simulate,
)
from sim.cli.main import main
from sim.model.commands import Sine, SmoothStep, Step
from sim.model.remark3 import flat_commands
from studies.sim_metrics import linear_chain_defect, settling_time
from tests.conftest import simulated

TIGHT = {"rtol": 1e-10, "atol": 1e-12}
PARAMS = [LAB_HELICOPTER_DEFAULTS, PLANAR_VTOL]
DEG = math.pi / 180


@pytest.fixture(scope="module", params=PARAMS, ids=lambda p: p.name)
def sine_run(request):
    """Figs. 4-6 scenario, adaptive integrator, tight tolerances, up to t = 40 s."""
    return simulated(get_scenario("sine", t_final=40.0), request.param, **TIGHT)


@pytest.fixture(scope="module", params=PARAMS, ids=lambda p: p.name)
def step_run(request):
    """Figs. 2-3 scenario (raw steps), 20 s."""
    return simulated(get_scenario("step"), request.param, **TIGHT)


@pytest.fixture(scope="module")
def printed_sine_run():
    """The lab sine of Figs. 4-6 under Eq. 58 exactly as printed (law="printed")."""
    return simulated(get_scenario("sine", t_final=40.0), LAB_HELICOPTER_DEFAULTS, law="printed",
                     **TIGHT)


# --- paper scenarios ---------------------------------------------------------------------

def test_sine_flat_errors_below_1e_6_at_40_s(sine_run):
    assert sine_run.t[-1] == pytest.approx(40.0)
    assert np.all(np.abs(sine_run.flat_error[-1]) < 1e-6)


# The law makes the yaw flat-output error obey Eqs. 36-39 exactly once the fast pitch loop
# has settled (t >= 6 s: fast poles at -5, error ~ t e^(-5 t) < 1e-11). Measured departure
# over [6, 10] s: sine 7.6e-13 (lab), 3.1e-14 (vtol); step 1.3e-12 (lab), 6.3e-12 (vtol):
# integration error at rtol 1e-10. The printed law (+2 phi'^2 tan phi) departs by 1.2e-5,
# 1.2e-8, 4.1e-4 and 4.4e-7 on the same runs. 1e-9 rad sits between, 30x from each side.
LINEAR_CHAIN_TOL = 1e-9


def test_sine_yaw_error_follows_eqs_36_39(sine_run):
    assert linear_chain_defect(sine_run) < LINEAR_CHAIN_TOL


def test_step_yaw_error_follows_eqs_36_39(step_run):
    assert linear_chain_defect(step_run) < LINEAR_CHAIN_TOL


def test_printed_law_leaves_a_residual_on_the_lab_sine(printed_sine_run):
    """law="printed" (Eq. 58 as the paper prints it): the yaw error departs from the linear
    chain and 6.3e-6 rad remain at 40 s, where the derived law leaves 6e-14 (< 1e-6 above)."""
    assert linear_chain_defect(printed_sine_run) > 1e-6          # measured 1.2e-5
    residual = abs(printed_sine_run.flat_error[-1, 0])
    assert 3e-6 < residual < 3e-5                                # measured 6.3e-6
    # the printed law changes u_d only: the pitch loop is tracked as well as with the law
    assert abs(printed_sine_run.flat_error[-1, 1]) < 1e-12


def test_sine_states_and_inputs_bounded(sine_run):
    x, u = sine_run.x, sine_run.u
    assert np.all(np.isfinite(x)) and np.all(np.isfinite(u))
    # Roll: the yaw manoeuvre needs tan(phi) = -psib_c''/(thb_c'' + Omega^2); with the lab's
    # weak gravity (Omega^2 = 0.53) the start-up transient peaks near 20 deg. 30 deg keeps
    # a wide margin to the cos(phi) singularity at 90 deg.
    assert np.max(np.abs(x[:, 4])) < 30 * DEG
    assert np.max(np.abs(x[:, [0, 2]])) < 100 * DEG and np.max(np.abs(x[:, [1, 3, 5]])) < 2.0
    assert np.max(np.abs(u)) < 30.0
    assert not np.any(sine_run.status)  # no c_safe / a_safe fallback used


def test_sine_pitch_converges_faster_than_yaw(sine_run):
    t, e = sine_run.t, sine_run.flat_error
    for tol in (1e-3, 1e-6):
        t_yaw, t_pitch = settling_time(t, e[:, 0], tol), settling_time(t, e[:, 1], tol)
        assert t_pitch < 0.5 * t_yaw, (tol, t_pitch, t_yaw)


def test_feasibility_nominal_inputs_are_what_the_converged_loop_applies(sine_run):
    """The flat-output model's inputs along the command (the feasibility check) equal the
    law's output once the errors have decayed (<1e-9 rad after 30 s)."""
    from sim.run.feasibility import nominal_inputs

    late = sine_run.t >= 30.0
    pl = sine_run.plant
    nominal = nominal_inputs(sine_run.ref[late], pl.epsilon, pl.Omega2)
    # u_d peaks at 1.8e-3 (lab) and 1e-4 (vtol) here; observed differences 7e-10 and 2e-11.
    np.testing.assert_allclose(nominal, sine_run.u[late], rtol=0, atol=1e-8)
    assert np.max(np.abs(nominal[:, 1])) > 5e-5  # the check is not trivially satisfied


def test_step_converges_with_roll_inside_90_deg(step_run):
    e, x, u = step_run.flat_error, step_run.x, step_run.u
    assert np.all(np.abs(e[-1]) < 1e-4)  # quadruple pole at -1: ~7e-6 left at 20 s
    assert np.max(np.abs(x[:, 4])) < 90 * DEG
    assert np.max(np.abs(u)) < 30.0 and np.all(np.isfinite(u))


def test_smooth_step_needs_less_thrust_than_raw_step():
    raw = simulate(get_scenario("step", t_final=10.0), rtol=1e-8, atol=1e-10)
    smooth = simulate(get_scenario("smooth-step", t_final=10.0), rtol=1e-8, atol=1e-10)
    assert np.max(np.abs(smooth.u[:, 0])) < 0.25 * np.max(np.abs(raw.u[:, 0]))
    assert np.max(np.abs(smooth.x[:, 4])) < 90 * DEG
    # Eqs. 36-39 at rtol 1e-8: measured departure 2.5e-10 rad (printed law: 1.1e-2)
    assert linear_chain_defect(smooth) < 1e-7


# --- baseline of Eq. 5 -------------------------------------------------------------------

@pytest.mark.parametrize("params", PARAMS, ids=lambda p: p.name)
def test_baseline_roll_runs_away_for_positive_epsilon(params):
    sc = get_scenario("sine", t_final=5.0)
    base = simulate(sc, params, law="baseline", rtol=1e-9, atol=1e-11)
    two = simulate(sc, params, rtol=1e-9, atol=1e-11)
    assert np.max(np.abs(base.x[:, 4])) > 180 * DEG  # roll past the stated bound of 180 deg
    assert np.all(np.abs(base.output_error[-1]) < 1e-6)  # while psi, theta are tracked
    assert np.max(np.abs(two.x[:, 4])) < 30 * DEG  # same run, two-timescale law: bounded
    assert np.all(np.isfinite(two.u)) and np.max(np.abs(two.u)) < 30.0


def test_baseline_roll_oscillates_undamped_for_negative_epsilon():
    neg = PlantParams("vtol-neg", -PLANAR_VTOL.epsilon, PLANAR_VTOL.Omega2)
    r = simulate(get_scenario("sine", t_final=10.0), neg, law="baseline", rtol=1e-9, atol=1e-11)
    phi = r.x[:, 4]
    early, late = np.abs(phi[(r.t > 1) & (r.t < 3)]).max(), np.abs(phi[r.t > 8]).max()
    assert late > 0.8 * early > 5 * DEG  # no damping of the oscillation
    assert np.max(np.abs(phi)) < 90 * DEG


def test_baseline_needs_nonzero_epsilon():
    with pytest.raises(ValueError, match="epsilon"):
        simulate(get_scenario("step"), PlantParams("zero", 0.0, 1.0), law="baseline")


# --- RK4 ------------------------------------------------------------------------------

def test_rk4_1khz_agrees_with_adaptive():
    sc = get_scenario("step", t_final=2.0)  # the hardest transient: raw steps
    ref = simulate(sc, rtol=1e-12, atol=1e-13)
    rk4 = simulate(sc, integrator="rk4", rate=1000.0)
    assert np.max(np.abs(rk4.x - ref.x)) < 1e-9  # observed ~3e-11
    held = simulate(sc, integrator="rk4", rate=1000.0, hold=True)  # sampled-data firmware
    assert np.max(np.abs(held.x[:, [0, 2, 4]] - ref.x[:, [0, 2, 4]])) < 2e-3  # rad, observed 7e-4
    assert np.max(np.abs(held.x[:, [1, 3, 5]] - ref.x[:, [1, 3, 5]])) < 1e-2  # rad/s, observed 3e-3


# --- Remark 3 ---------------------------------------------------------------------------

def test_remark3_constant_commands_reduce_to_offset():
    t = np.linspace(0.0, 3.0, 4)
    psib, thb, phi = flat_commands(Step(1.0).derivatives(t, 8), Step(0.3).derivatives(t, 8),
                                   0.05, 9.81, iterations=1)
    np.testing.assert_allclose(psib[0], 1.0)
    np.testing.assert_allclose(thb[0], 0.3 + 0.05)
    np.testing.assert_allclose(phi, 0.0)


def test_remark3_fixed_point_and_derivatives():
    psi, theta, eps, om2 = Sine(0.0, 1.5, 0.4), Sine(0.3, 0.3, 0.2), 0.05, 9.81
    t, h = np.linspace(0.0, 20.0, 11), 1e-4

    def f(s):
        return flat_commands(psi.derivatives(s, 12), theta.derivatives(s, 12), eps, om2, 2)

    psib, thb, phi = f(t)
    np.testing.assert_allclose(phi, np.arctan2(-psib[2], thb[2] + om2), atol=1e-12)
    np.testing.assert_allclose(psib[0], psi.derivatives(t, 0)[0] - eps * np.sin(phi), atol=1e-12)
    (pp, tp, _), (pm, tm, _) = f(t + h), f(t - h)
    np.testing.assert_allclose((pp[:4] - pm[:4]) / (2 * h), psib[1:], atol=1e-6)
    np.testing.assert_allclose((tp[:4] - tm[:4]) / (2 * h), thb[1:], atol=1e-6)


def test_remark3_removes_original_output_error():
    kw = {"rtol": 1e-10, "atol": 1e-12}
    plain = simulate(get_scenario("smooth-step"), PLANAR_VTOL, **kw)
    conv = simulate(get_scenario("smooth-step", original=True), PLANAR_VTOL, **kw)
    assert abs(plain.output_error[-1, 1]) == pytest.approx(PLANAR_VTOL.epsilon, rel=1e-3)
    assert np.all(np.abs(conv.output_error[-1]) < 1e-5)


# --- commands, gains ------------------------------------------------------------------

def test_smooth_step_is_c4_with_consistent_derivatives():
    s = SmoothStep(2.0, duration=3.0, t0=1.0)
    ends = s.derivatives(np.array([1.0, 4.0]), 4)
    np.testing.assert_allclose(ends[0], [0.0, 2.0])
    # C4 at both ends: approaching an end, derivative k (k = 1..4) of a C4 transition
    # vanishes like distance^(5 - k), so 10x closer gives 10^-(5-k) of it (measured 1.04e-4,
    # 1.05e-3, 1.06e-2, 0.110). A C3 transition leaves the 4th derivative finite at the ends
    # (ratio 1.1); the values exactly at the ends are set to 0 and prove nothing.
    for end, inward in ((1.0, 1.0), (4.0, -1.0)):
        near, far = (s.derivatives(np.array([end + inward * h]), 4)[1:, 0] for h in (3e-3, 3e-2))
        np.testing.assert_allclose(np.abs(near / far), [1e-4, 1e-3, 1e-2, 1e-1], rtol=0.15)
    t, h = np.linspace(1.2, 3.8, 9), 1e-5
    d, dp, dm = s.derivatives(t, 4), s.derivatives(t + h, 4), s.derivatives(t - h, 4)
    np.testing.assert_allclose((dp[:4] - dm[:4]) / (2 * h), d[1:], rtol=1e-6, atol=1e-5)


def test_default_gains_from_pole_placement():
    g = DEFAULT_GAINS
    assert (g.eps1, g.k1, g.k2, g.k3, g.k4, g.k5, g.k6) == pytest.approx((0.2, 1, 2, 1, 4, 6, 4))
    lab = LAB_HELICOPTER_DEFAULTS
    np.testing.assert_allclose(g.vector(lab)[:3], [lab.epsilon, lab.Omega2, 0.2])
    fast, slow = [-3.0 + 1.0j, -3.0 - 1.0j], [-1.0, -1.5, -0.5 + 0.5j, -0.5 - 0.5j]
    placed = design_gains(fast, slow, eps1=0.3).poles()
    np.testing.assert_allclose(np.sort_complex(placed[0]), np.sort_complex(fast), atol=1e-9)
    np.testing.assert_allclose(np.sort_complex(placed[1]), np.sort_complex(slow), atol=1e-6)


@pytest.mark.parametrize("fast, slow, eps1, match", [
    ((-5.0, 1.0), (-1,) * 4, None, "not in the open left half-plane"),
    ((-5.0, -5.0), (-1, -1, -1, 0.0), None, "Hurwitz"),
    ((-5.0, -5.0), (-1, -1, 0.1 + 1j, 0.1 - 1j), None, "Hurwitz"),
    ((-5.0,), (-1,) * 4, None, "expected 2 poles"),
    ((-5.0, -5.0), (-1, -1, -1 + 1j, -1 + 2j), None, "conjugate pairs"),
    ((-5.0, -5.0), (-1,) * 4, -0.1, "eps1"),
    ((-5.0, -5.0), (-1,) * 4, 1e-5, r"eps1 = 1e-05 s is outside \[0.0001, 10000\]"),
    ((-5e4, -5e4), (-1e4,) * 4, 0.01, r"k3 = 1e\+16, k4 = 4.*: gains must be in \(0, 1e\+12\]"),
])
def test_design_gains_rejects_bad_choices(fast, slow, eps1, match):
    with pytest.raises(ValueError, match=match):
        design_gains(fast, slow, eps1=eps1)


def test_design_gains_warns_without_timescale_separation():
    with pytest.warns(UserWarning, match="timescale separation"):
        design_gains((-1.0, -1.0), (-2.0,) * 4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        design_gains()


# --- argument errors ------------------------------------------------------------------

@pytest.mark.parametrize("call, match", [
    (lambda: get_scenario("ramp"), "unknown scenario 'ramp'"),
    (lambda: get_scenario("sine", t_final=-1.0), "t_final"),
    (lambda: get_scenario("sine", original=True, iterations=-1), "iterations"),
    (lambda: get_params("mars"), "unknown parameter set 'mars'"),
    (lambda: simulate(get_scenario("step"), law="pid"), "unknown law 'pid'"),
    (lambda: simulate(get_scenario("step"), law="Printed"), "'printed'"),
    (lambda: simulate(get_scenario("step"), integrator="euler"), "unknown integrator 'euler'"),
    (lambda: simulate(get_scenario("step"), integrator="rk4", rate=0.0), "rate"),
    (lambda: SmoothStep(1.0, duration=0.0), "duration"),
    (lambda: PlantParams("bad", 0.01, -1.0), "Omega2"),
])
def test_bad_arguments_raise_clear_errors(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@pytest.mark.parametrize("argv, message", [
    (["simulate", "--scenario", "ramp"], "invalid choice: 'ramp'"),
    (["simulate", "--scenario", "step", "--params", "mars"], "invalid choice: 'mars'"),
    (["simulate", "--scenario", "step", "--integrator", "rk4", "--rate", "-5"], "positive"),
    (["simulate", "--scenario", "step", "--rate", "100"], "rk4 only"),
    (["simulate"], "--scenario"),
])
def test_cli_rejects_bad_arguments(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert message in capsys.readouterr().err


def test_cli_simulate_prints_summary(capsys):
    assert main(["simulate", "--scenario", "step", "--params", "vtol", "--t-final", "1",
                 "--integrator", "rk4", "--rate", "200", "--track-tol", "10"]) == 0
    out = capsys.readouterr().out
    assert "max |roll|" in out and "planar VTOL" in out



def test_sim_imports_only_generated_and_numeric_stack():
    """sim is driven by the generated functions alone: no derive, SymPy, CasADi, studies or
    tests (dask only in the optional distributed sweep, python-control only in the optional
    LQR design, sim/model/lqr.py, heli3dof-identify's design of an excitation flight only in
    sim/cli/simulate.py, with the identify extra), and the generated package only
    through the guarded path (``heli3dof.generated``, never a plain ``import generated``
    that a user's own package of that name would shadow)."""
    import ast
    import sys
    from pathlib import Path

    import sim

    allowed = {"sim", "heli3dof", "numpy", "scipy", "matplotlib", "__future__"}  # heli3dof: NumPy-only helpers
    allowed |= set(sys.stdlib_module_names)
    modules = sorted(Path(sim.__file__).parent.rglob("*.py"))
    assert len(modules) >= 25
    for path in modules:
        extra = {"distributed.py": {"dask"}, "lqr.py": {"control"},
                 "simulate.py": {"identify"}}.get(path.name, set())
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module or ""]
            else:
                continue
            for name in names:
                assert name.split(".")[0] in allowed | extra, f"{path.name} imports {name}"
