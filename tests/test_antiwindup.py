"""The integral law's anti-windup rule (integral_antiwindup): exact where nothing saturates,
the hand-computed stop condition, C double / float / NumPy agreement, and the closed loop
under thrust limits (sim law ``integral-aw``)."""
import ctypes

import numpy as np
import pytest

import generated as gen
from tests.conftest import REPO
from studies.reference.cbuild import STRICT_FLOAT, build_shared, call_c
from studies.reference.sampling import random_inputs
from sim.model.thrust import apply_matrix, thrust_matrix
from sim.run.integrate import run
from sim.run.options import RunOptions

CDIR = REPO / "generated" / "c"
NAMES = ("integral_controller", "integral_antiwindup")


@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    out, found = tmp_path_factory.mktemp("antiwindup_c"), {}
    for kind, prefix, flags in (("double", "heli3dof_", ()), ("float", "heli3dof_f32_", STRICT_FLOAT)):
        lib = build_shared([CDIR / f"{prefix}{n}.c" for n in NAMES], out / f"lib{kind}.so", flags)
        found[kind] = {n: getattr(lib, prefix + n) for n in NAMES}
        for fn in found[kind].values():
            fn.argtypes, fn.restype = [ctypes.c_void_p] * 6, ctypes.c_int
    return found


def _batch(n=2000):
    rng = np.random.default_rng(31)
    x, ref, p9 = random_inputs(rng, n)
    return x, rng.uniform(-1.0, 1.0, (n, 2)), ref, np.column_stack([p9, rng.uniform(0.1, 10.0, (n, 2))])


def test_unsaturated_rule_is_the_integral_laws_z_dot_exactly(libs):
    """u_applied = u: z_dot bit for bit as integral_controller's, NumPy, C double and C float."""
    x, z, ref, p = _batch()
    u, z_dot = gen.integral_controller(x, z, ref, p)
    assert np.array_equal(gen.integral_antiwindup(x, z, ref, p, u), z_dot)
    for kind, dtype in (("double", np.float64), ("float", np.float32)):
        args = [a.astype(dtype) for a in (x, z, ref, p)]
        (u_c, zd_c), st = call_c(libs[kind]["integral_controller"], (2, 2), *args, dtype=dtype)
        got, st_aw = call_c(libs[kind]["integral_antiwindup"], 2, *args, u_c, dtype=dtype)
        assert np.all(st == 0) and np.all(st_aw == 0)
        assert np.array_equal(got, zd_c), kind


# Hand case: phi = 0 (cos phi = 1), ref = 0, epsilon = 0.1, Omega2 = 0.5, eps1 = 0.5,
# k1..k6 = 1, ki_psi = 2, ki_th = 3. Then z_dot = (psi, theta + 0.1),
# du_s/dz_th = -ki_th / eps1^3 = -24, du_d/dz_psi = ki_psi cos^2 / (thb_c'' + Omega2) = 4,
# du_s/dz_psi = du_d/dz_th = 0.
P_HAND = np.array([0.1, 0.5, 0.5, 1, 1, 1, 1, 1, 1, 2.0, 3.0])
# (theta, excess u - u_applied) -> expected z_dot with psi = 0.1
HAND = [
    (0.05, (1.0, 0.0), (0.1, 0.15)),    # u_s above its limit: (+1)(-24)(0.15) < 0, keeps z_th
    (0.05, (-1.0, 0.0), (0.1, 0.0)),    # u_s below: (-1)(-24)(0.15) = 3.6 > 0, stops z_th only
    (0.05, (0.0, 1.0), (0.0, 0.15)),    # u_d above: (+1)(4)(0.1) = 0.4 > 0, stops z_psi only
    (0.05, (0.0, -1.0), (0.1, 0.15)),   # u_d below: -0.4 < 0, keeps both
    (0.05, (-1.0, 1.0), (0.0, 0.0)),    # both drive their input further past the limit
    (-0.3, (1.0, 0.0), (0.1, 0.0)),     # z_dot_th = -0.2 flips the sign: (+1)(-24)(-0.2) > 0
    (-0.3, (-1.0, -1.0), (0.1, -0.2)),  # (-1)(-24)(-0.2) < 0 and (-1)(4)(0.1) < 0: kept
]


@pytest.mark.parametrize("theta, excess, want", HAND)
def test_hand_computed_stop_condition(theta, excess, want, libs):
    x, ref, z = np.array([0.1, 0, theta, 0, 0, 0]), np.zeros(10), np.array([0.3, -0.2])
    u, z_dot = gen.integral_controller(x, z, ref, P_HAND)
    assert z_dot == pytest.approx([0.1, theta + 0.1], abs=1e-15)
    ua = u - np.array(excess)
    np.testing.assert_allclose(gen.integral_antiwindup(x, z, ref, P_HAND, ua), want, atol=1e-15)
    for kind, dtype in (("double", np.float64), ("float", np.float32)):
        # each precision's own u (a zero excess must be exactly zero in that precision)
        (u_c, _), _ = call_c(libs[kind]["integral_controller"], (2, 2), x, z, ref, P_HAND,
                             dtype=dtype)
        got, st = call_c(libs[kind]["integral_antiwindup"], 2, x, z, ref, P_HAND,
                         u_c - np.array(excess, dtype), dtype=dtype)
        assert st[0] == 0
        np.testing.assert_allclose(got[0], want, atol=1e-6)


def test_statuses_and_bad_u_applied(libs):
    x, z, ref, p = (a[:3] for a in _batch())
    ua = np.array([[0.0, np.nan], [np.inf, 0.0], [1.0, 1.0]])
    assert list(gen.integral_antiwindup_status(x, z, ref, p, ua)) == [1, 1, 0]
    with pytest.raises(ValueError, match="'u_applied' has a non-finite"):
        gen.integral_antiwindup(x, z, ref, p, ua)
    got, st = call_c(libs["double"]["integral_antiwindup"], 2, x, z, ref, p, ua)
    assert list(st) == [1, 1, 0] and np.all(got[:2] == 0.0)
    bad = p.copy()
    bad[:, 9] = 0.0                          # ki_psi = 0: params_check's E_PARAM, as the law's
    assert np.all(gen.integral_params_check(bad) == 8)
    bad[:, 2] = -1.0                         # eps1 <= 0: E_PARAM per call as well
    assert np.all(gen.integral_antiwindup_status(x, z, ref, bad, ua[2]) == 8)


# ---------------------------------------------------------------- closed loop

HOVER = float(apply_matrix(thrust_matrix("lab"), np.array([[gen.LAB_HELICOPTER["Omega2"], 0.0]]))[0, 0])


def _sine(law, f_max, f_min=0.0, **kw):
    opts = dict(scenario="sine", law=law, integrator="rk4", rate=100.0, t_final=8.0,
                thrust_limits=(f_min, f_max))
    return run(RunOptions(**{**opts, **kw})).summary


@pytest.mark.parametrize("hold, rate", [(False, 100.0), (True, 50.0)])
def test_anti_windup_keeps_the_sine_the_integral_law_loses_at_2x_hover(hold, rate):
    """Rotors limited to [0, 2 x hover] on the lab sine, 8 s (RK4 at 100 Hz with the rule at
    every stage; sampled control at 50 Hz, the rule once per sample). Measured without the
    rule: |theta| reaches 90 deg at 6.43 s (sampled 6.46 s), max pitch error in the last
    quarter 3.7 rad (3.8); with it: kept, |phi| <= 47.0 deg (46.2), |theta| <= 31.3 deg
    (31.7), last-quarter pitch error 1.1e-5 rad (2.7e-5), yaw 0.44 rad (0.40, still
    converging on the slow poles)."""
    wound = _sine("integral", 2 * HOVER, hold=hold, rate=rate)
    kept = _sine("integral-aw", 2 * HOVER, hold=hold, rate=rate)
    assert wound["lost_control"] and 5.0 < wound["t_lost"] < 8.0
    assert wound["max_abs_theta_deg"] >= 90.0 and wound["max_err_thb"] > 1.0
    assert not kept["lost_control"]
    assert kept["max_abs_phi_deg"] < 60.0 and kept["max_abs_theta_deg"] < 45.0
    assert kept["max_err_thb"] < 1e-3 and kept["max_err_psib"] < 0.6


def test_anti_windup_is_the_integral_law_where_no_rotor_saturates():
    """Limits [-100, 100] N never act (with F_min = 0 a rotor touches 0 N on this sine):
    integral-aw runs bit for bit as integral (the rule gets u itself, not its round trip
    through the thrusts)."""
    a = _sine("integral", 100.0, -100.0, t_final=2.0)
    b = _sine("integral-aw", 100.0, -100.0, t_final=2.0)
    for k in ("max_err_psib", "max_err_thb", "max_abs_phi_deg", "max_abs_u_s", "max_abs_u_d"):
        assert a[k] == b[k], k
