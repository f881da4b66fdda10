"""Emitted comparison controllers (dynamic extension, integral action): generated NumPy and C
against the hand-written reference (studies/reference/ref_comparison.py), statuses, closed loops.
"""
import ctypes

import numpy as np
import pytest
from scipy.linalg import expm

import generated as gen
from tests.conftest import REPO
from studies.reference import ref_comparison as rc
from studies.reference import ref_numpy as rn
from studies.reference.cbuild import STRICT_FLOAT, build_shared, call_c
from studies.reference.closed_loop import LAWS, VTOL, companion, rk4, sine_ref, track_sine
from studies.reference.compare import assert_close
from studies.reference.sampling import random_inputs

N = 2000
CDIR = REPO / "generated" / "c"
# name -> (keys of `data` in call order, output sizes)
CASES = {"dynext_controller": (("x", "xi", "ref", "pd"), (2, 2)),
         "dynext_init": (("x", "ref", "pd"), 2),
         "integral_controller": (("x", "z", "ref", "pi"), (2, 2)),
         "integral_antiwindup": (("x", "z", "ref", "pi", "ua"), 2)}
# Double: same argument as tests/test_codegen_python.py (roundoff 1e-16 times a condition
# below ~1e4 in the sampled region; the integral term adds ki z/eps1^3 <= 10/1.25e-4 = 8e4,
# one product, no cancellation). Measured max (relative, floor max(1, |ref|)) on these
# rows: dynext_controller 1.4e-14, dynext_init 1.3e-15, integral_controller 2.5e-14,
# integral_antiwindup 3.4e-16 (z_dot is the flat-output error, no gain acts on it);
# generated C double equals generated NumPy bit for bit.
TOL = 1e-12
# Float: unit roundoff 6e-8 times the same conditions. Measured max: dynext_controller
# 7.0e-6, dynext_init 6.8e-7, integral_controller 9.9e-6, integral_antiwindup 1.1e-7 (the
# flat-output error; no row's stop condition is within roundoff of 0); tolerances ~10-20x.
TOL_F32 = {"dynext_controller": 7e-5, "dynext_init": 7e-6, "integral_controller": 1e-4,
           "integral_antiwindup": 2e-6}


@pytest.fixture(scope="module")
def data():
    rng = np.random.default_rng(12)
    x, ref, p9 = random_inputs(rng, N)
    xi = np.column_stack([rng.choice([-1.0, 1.0], N) * rng.uniform(0.5, 10.0, N),
                          rng.uniform(-2.0, 2.0, N)])
    pd = np.column_stack([p9[:, :2], rng.uniform(0.1, 10.0, (N, 8))])
    pi = np.column_stack([p9, rng.uniform(0.1, 10.0, (N, 2))])
    # applied inputs of the anti-windup rule: about half of each integrator's rows stop
    ua = rng.uniform(-20.0, 20.0, (N, 2))
    return dict(x=x, ref=ref, xi=xi, z=rng.uniform(-1.0, 1.0, (N, 2)), pd=pd, pi=pi, ua=ua)


def args_of(name, data):
    return [data[k] for k in CASES[name][0]]


def outputs(result):
    """Reference and generated results as a tuple of arrays (statuses dropped)."""
    return result if isinstance(result, tuple) else (result,)


@pytest.mark.parametrize("name", list(CASES))
def test_numpy_matches_reference(name, data):
    args = args_of(name, data)
    *ref_out, ref_status = getattr(rc, name)(*args)
    for got, want in zip(outputs(getattr(gen, name)(*args)), ref_out):
        assert_close(got, want, TOL)
    # dynext_init may land on |ubar_s| < UBAR_MIN for a few random rows: statuses must agree.
    np.testing.assert_array_equal(getattr(gen, f"{name}_status")(*args), ref_status)
    assert np.mean(ref_status == 0) > 0.99


@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    out = tmp_path_factory.mktemp("comparison_c")
    found = {}
    for kind, prefix, flags in (("double", "heli3dof_", ()), ("float", "heli3dof_f32_", STRICT_FLOAT)):
        srcs = [CDIR / f"{prefix}{n}.c" for n in CASES]
        lib = build_shared(srcs, out / f"lib{kind}.so", flags)
        for n, (keys, sizes) in CASES.items():
            fn = getattr(lib, prefix + n)
            fn.argtypes = [ctypes.c_void_p] * (len(keys) + (1 if isinstance(sizes, int) else 2))
            fn.restype = ctypes.c_int
            found[kind, n] = fn
    return found


@pytest.mark.parametrize("kind", ["double", "float"])
@pytest.mark.parametrize("name", list(CASES))
def test_c_matches_reference(kind, name, data, libs):
    dtype = np.float64 if kind == "double" else np.float32
    args = [a.astype(dtype) for a in args_of(name, data)]
    got, status = call_c(libs[kind, name], CASES[name][1], *args, dtype=dtype)
    *want, _ = getattr(rc, name)(*[a.astype(np.float64) for a in args])
    for g, w in zip(outputs(got), want):
        assert_close(g, w, TOL if kind == "double" else TOL_F32[name])
    np.testing.assert_array_equal(status, getattr(rc, name)(*args_of(name, data))[-1])


def test_singular_ubar_s_status_and_guard(data, libs):
    """|ubar_s| < UBAR_MIN: status 64, finite output equal to the guarded reference."""
    x, ref, pd = data["x"][:50], data["ref"][:50], data["pd"][:50]
    xi = np.column_stack([np.linspace(-0.009, 0.009, 50), data["xi"][:50, 1]])
    *want, status = rc.dynext_controller(x, xi, ref, pd)
    assert gen.E_UBAR_S == 64 and np.all(status == 64)
    assert np.all(gen.dynext_controller_status(x, xi, ref, pd) == 64)
    for g, w in zip(gen.dynext_controller(x, xi, ref, pd), want):
        assert_close(g, w, 1e-9)           # u_d ~ 1/UBAR_MIN = 100: roundoff * 1e2
    got, c_status = call_c(libs["double", "dynext_controller"], (2, 2), x, xi, ref, pd)
    assert np.all(c_status == 64)
    for g, w in zip(got, want):
        assert_close(g, w, 1e-9)


def test_c_null_and_nonfinite(data, libs):
    fn = libs["double", "dynext_controller"]
    x, xi, ref, pd = (np.ascontiguousarray(data[k][0]) for k in ("x", "xi", "ref", "pd"))
    u = np.full(2, np.nan)
    assert fn(x.ctypes.data, xi.ctypes.data, ref.ctypes.data, pd.ctypes.data, u.ctypes.data, None) == 32
    assert np.all(u == 0.0)                   # the non-NULL output is zeroed
    bad = xi.copy()
    bad[1] = np.inf
    (u, xi_dot), status = call_c(fn, (2, 2), x, bad, ref, pd)
    assert status[0] == 1 and np.all(u == 0.0) and np.all(xi_dot == 0.0)


def test_invalid_gains_are_e_param(data, libs):
    """A nonpositive gain cannot make a Hurwitz error polynomial: E_PARAM from the family's
    params_check and from the Python law; per call the C law leaves it to params_check
    (finite outputs, the status of its per-call checks)."""
    x, xi, ref, z = (data[k][:3] for k in ("x", "xi", "ref", "z"))
    pd, pi = data["pd"][:3].copy(), data["pi"][:3].copy()
    pd[:, 5], pi[:, 10] = 0.0, -1.0                     # a3 = 0, ki_th < 0
    for name, args in (("dynext_controller", (x, xi, ref, pd)), ("integral_controller", (x, z, ref, pi))):
        check = name.split("_")[0] + "_params_check"
        assert np.all(getattr(gen, check)(args[-1]) == 8) and np.all(getattr(rc, check)(args[-1]) == 8)
        *_, want = getattr(rc, name)(*args)
        assert np.all(getattr(gen, f"{name}_status")(*args) == want)
        assert np.all((want & 8) == 0)
        with pytest.raises(ValueError, match="invalid parameter"):
            getattr(gen, name)(*args)
        (u, s_dot), status = call_c(libs["double", name], (2, 2), *args)
        np.testing.assert_array_equal(status, want)
        assert np.all(np.isfinite(u)) and np.all(np.isfinite(s_dot))


def test_python_errors_name_the_argument(data):
    x, ref, pd, pi = data["x"][0], data["ref"][0], data["pd"][0], data["pi"][0]
    with pytest.raises(ValueError, match="'xi' must have shape"):
        gen.dynext_controller(x, [1.0, 2.0, 3.0], ref, pd)
    with pytest.raises(ValueError, match="'z' has a non-finite"):
        gen.integral_controller(x, [0.0, np.nan], ref, pi)
    with pytest.raises(ValueError, match="'p' must have shape"):
        gen.integral_controller(x, [0.0, 0.0], ref, pi[:9])


# ---------------------------------------------------------------- closed loops

def test_dynext_tracks_the_sine_with_the_chosen_poles():
    """The flat-output errors of the closed loop (hand-written plant, generated controller)
    follow exp(A t) e(0) of the companion matrices of (s+1)^4 (yaw) and (s+5)^4 (pitch):
    the law linearizes exactly, with no slow/fast approximation."""
    a, b = LAWS["dynamic extension"][2][:4], LAWS["dynamic extension"][2][4:]
    t, y, _ = track_sine("dynamic extension", t_final=10.0)
    refs = np.array([sine_ref(tk) for tk in t])
    psi, psid, th, thd, phi, phid, u1, u1d = y.T
    eps, s, c = VTOL[0], np.sin(phi), np.cos(phi)
    e_psi = np.column_stack([psi - eps * s, psid - eps * c * phid, -u1 * s,
                             -u1d * s - u1 * c * phid]) - refs[:, :4]
    e_th = np.column_stack([th + eps * c, thd - eps * s * phid, u1 * c - VTOL[1],
                            u1d * c - u1 * s * phid]) - refs[:, 5:9]
    dt = t[1] - t[0]
    assert t[0] == 0 and np.allclose(np.diff(t), dt, rtol=0, atol=1e-12)   # uniform grid
    for err, coeffs in ((e_psi, a), (e_th, b)):
        # exp(A t_k) e(0) as exp(A dt)^k e(0) (roundoff ~1e-13 after 1000 steps of a stable A)
        step, pred = expm(companion(coeffs) * dt), [err[0]]
        for _ in t[1:]:
            pred.append(step @ pred[-1])
        pred = np.array(pred)
        # The residual is RK4's (it drops 16x at half the step): measured max at dt = 0.01
        # 2.5e-8 on e and e', 2.9e-7 and 2.9e-6 on the pitch e'' and e''' (poles at -5 scale
        # the k-th derivative by 5^k). An error in the law (a sign, a missing term) is O(1e-2).
        assert np.all(np.abs(err - pred).max(axis=0) < [1e-6, 1e-6, 1e-5, 1e-5])
    # A real transient (0.3 rad yaw error at t = 0) that decays: (s+1)^4 leaves ~5 % of
    # it at t = 10 s (measured 0.016 rad).
    assert abs(e_psi[0, 0]) > 0.2 and abs(e_psi[-1, 0]) < 0.06 * abs(e_psi[0, 0])


def _settle(law, p, ctrl_states, d_psi, omega2_plant):
    """Closed loop on the plant with Omega2_plant and a yaw disturbance, constant command."""
    ref = np.zeros(10)
    ref[5] = 0.2
    pp = np.array([VTOL[0], omega2_plant])

    def f(t, y):
        x = y[:6]
        if ctrl_states:
            u, zdot = law(x, y[6:], ref, p)
        else:
            u, zdot = law(x, ref, p), np.zeros(0)
        xdot = rn.plant(x, u, pp)
        xdot[1] += d_psi
        return np.concatenate([xdot, zdot])

    _, y = rk4(f, np.zeros(6 + ctrl_states), 0.02, 1250)
    x = y[-1, :6]
    fo = rn.flat_outputs(x, pp)
    return fo[0] - ref[0], fo[2] - ref[5]


def test_integral_law_removes_the_constant_model_error_offset():
    """Plant Omega2 10 % above the controller's and d_psi = 0.02 rad/s^2. The plain law settles
    at the derived offsets eps1^2 (Omega2 - Omega2_plant)/k1 (pitch) and
    Omega2 d_psi k5/(Omega2_plant k3) (yaw); the integral law at zero."""
    om2, d_psi = VTOL[1], 0.02
    om2_plant = 1.1 * om2
    eps1, k1, k2 = 0.2, 1.0, 2.0                          # (s + 5)^2
    k3, k4, k5, k6 = 5.0625, 13.5, 13.5, 6.0              # (s + 1.5)^4
    plain = _settle(gen.controller, np.array([*VTOL, eps1, k1, k2, k3, k4, k5, k6]), 0,
                    d_psi, om2_plant)
    expected = (om2 * d_psi * k5 / (om2_plant * k3), eps1**2 * (om2 - om2_plant) / k1)
    # Settled by t = 25 s: measured relative deviation 5e-8 (yaw), 1e-15 (pitch).
    np.testing.assert_allclose(plain, expected, rtol=1e-5)
    # Integral: (s + 1)^3 in fast time (poles -5), (s + 1.5)^5 for the yaw.
    p_int = np.array([*VTOL, eps1, 3.0, 3.0, 25.3125, 33.75, 22.5, 7.5, 7.59375, 1.0])
    integral = _settle(gen.integral_controller, p_int, 2, d_psi, om2_plant)
    # Plain offsets: pitch -3.9e-2, yaw 4.8e-2 rad. Integral law, measured: yaw 1.1e-8
    # (the (s + 1.5)^5 transient left at t = 25 s), pitch 6e-17.
    assert np.all(np.abs(integral) < 1e-6)
