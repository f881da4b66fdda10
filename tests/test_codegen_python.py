"""Generated NumPy package (generated/__init__.py) against the hand-written reference.

The reference (studies/reference/ref_numpy.py) is written from the paper by hand, with a
different operation order than the CasADi instruction list the package is emitted from,
so agreement to roundoff is evidence that the derivation and the emitter are right.
"""
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import generated as gen
from tests.conftest import REPO
from studies.reference import ref_numpy as rn
from studies.reference.compare import assert_close
from studies.reference.sampling import random_inputs

N = 10_000

# Tolerance of the double-precision comparisons, relative with floor max(1, |ref|).
# Both sides are IEEE double (unit roundoff 1.1e-16) evaluating the same law in a
# different order. The error is roundoff times the condition of the law: inside the
# sampled region (|cos phi| > 0.36, eps1 >= 0.05, gains <= 10, |angles| <= 2 pi) the
# largest amplifications are 1/cos^2 phi <= 7.7 and k/eps1^2 <= 4e3 acting on angle
# differences of size <= 10, i.e. intermediate terms <= ~1e5 times the floor, so
# ~1e5 * 1e-16 = 1e-11 in the very worst cancellation and ~1e-14 typically (measured
# max on these 10^4 rows: controller 3.6e-14, baseline 1.7e-13 (its u_d carries an
# extra 1/eps, |eps| >= 0.05), plant/flat_outputs/normal_form <= 9e-16). 1e-12 is well
# above roundoff and far below any real error (a wrong sign or coefficient gives O(1)).
TOL = 1e-12

# Tolerance when the guards are active (|cos phi| -> COS_PHI_MIN, a -> A_MIN): the law
# then has 1/c_safe^2 <= 1e4 and Om2/a_safe <= 10/1e-2 = 1e3 amplification on top, and
# the generated u_d is arranged over a common denominator c_safe^3 (the reference is
# not), so roundoff can grow to ~1e-16 * 1e4 * 1e3 = 1e-9 (measured: 7.4e-13 on the
# singular batch below, <= 1e-11 over 1e5 random states with arbitrary phi and
# thb_c'' + Om2 down to -7).
TOL_GUARDED = 1e-9


@pytest.fixture(scope="module")
def data():
    """10^4 random states in the valid region, plus inputs u, commands cmd, eps away from 0."""
    rng = np.random.default_rng(20240611)
    x, ref, p = random_inputs(rng, N)
    u = rng.uniform(-20.0, 20.0, (N, 2))
    cmd = rng.uniform(-1.0, 1.0, (N, 6))
    p_eps = p.copy()  # |eps| in (0.05, 0.3): u_d of the baseline divides by eps
    p_eps[:, 0] = rng.choice([-1.0, 1.0], N) * rng.uniform(0.05, 0.3, N)
    return dict(x=x, ref=ref, p=p, u=u, cmd=cmd, p_eps=p_eps)


# name -> (arguments as keys of `data`, output size); argument names as in the package
FUNCS = {
    "controller": ((("x", "x"), ("ref", "ref"), ("p", "p")), 2),
    "plant": ((("x", "x"), ("u", "u"), ("p", "p")), 6),
    "flat_outputs": ((("x", "x"), ("p", "p")), 4),
    "normal_form": ((("x", "x"), ("cmd", "cmd"), ("p", "p_eps")), 6),
    "baseline": ((("x", "x"), ("cmd", "cmd"), ("p", "p_eps")), 2),
}


def args_of(name, data):
    return [data[key] for _, key in FUNCS[name][0]]


# ---------------------------------------------------------------- values at 10^4 states

@pytest.mark.parametrize("name", list(FUNCS))
def test_matches_reference_at_random_states(name, data):
    args = args_of(name, data)
    got = getattr(gen, name)(*args)
    assert got.shape == (N, FUNCS[name][1])
    assert_close(got, getattr(rn, name)(*args), TOL)
    assert np.all(getattr(gen, f"{name}_status")(*args) == gen.OK)


def test_controller_status_is_ok_in_valid_region(data):
    st_gen = gen.controller_status(data["x"], data["ref"], data["p"])
    assert st_gen.shape == (N,) and np.issubdtype(st_gen.dtype, np.integer)
    assert np.all(st_gen == 0)
    assert np.array_equal(st_gen, rn.controller_status(data["x"], data["ref"], data["p"]))


# ---------------------------------------------------------------- shapes and broadcasting

@pytest.mark.parametrize("name", list(FUNCS))
def test_single_vector_and_batched_shapes(name, data):
    fn, (_, m) = getattr(gen, name), FUNCS[name]
    n = 7
    args = [a[:n] for a in args_of(name, data)]
    batch = fn(*args)
    assert batch.shape == (n, m)
    # single vectors (k,) -> (m,), equal to the batch row
    for i in range(n):
        one = fn(*[a[i] for a in args])
        assert one.shape == (m,)
        np.testing.assert_array_equal(one, batch[i])
    # p (9,) broadcast over (N, k) rows == p tiled to (N, 9)
    p0 = args[-1][0]
    bcast = fn(*args[:-1], p0)
    tiled = fn(*args[:-1], np.tile(p0, (n, 1)))
    assert bcast.shape == tiled.shape == (n, m)
    np.testing.assert_array_equal(bcast, tiled)
    assert_close(bcast, getattr(rn, name)(*args[:-1], p0), TOL)
    # lists are accepted like arrays
    np.testing.assert_array_equal(fn(*[a[0].tolist() for a in args]), batch[0])


def test_controller_mixed_single_and_batched_arguments(data):
    x, ref, p = data["x"][:5], data["ref"][:5], data["p"][:5]
    got = gen.controller(x[0], ref, p)  # x (6,) broadcast against (5, 10) and (5, 9)
    assert got.shape == (5, 2)
    assert_close(got, rn.controller(np.tile(x[0], (5, 1)), ref, p), TOL)


# ---------------------------------------------------------------- argument errors

ARG_SIZES = {"x": 6, "ref": 10, "p": 9, "u": 2, "cmd": 6}


def valid_args(name, data, n=None):
    args = args_of(name, data)
    return [a[0].copy() if n is None else a[:n].copy() for a in args]


@pytest.mark.parametrize("name", list(FUNCS))
def test_wrong_shape_raises_naming_the_argument(name, data):
    fn, spec = getattr(gen, name), FUNCS[name][0]
    for i, (arg, _) in enumerate(spec):
        k = ARG_SIZES[arg]
        for bad in (np.zeros(k - 1), np.zeros(k + 1), np.zeros((3, k - 1)), np.zeros((2, 3, k)),
                    np.float64(1.0)):
            args = valid_args(name, data)
            args[i] = bad
            with pytest.raises(ValueError, match=f"'{arg}'"):
                fn(*args)


@pytest.mark.parametrize("name", list(FUNCS))
def test_mismatched_rows_raise_naming_the_argument(name, data):
    fn, spec = getattr(gen, name), FUNCS[name][0]
    for i, (arg, _) in enumerate(spec[1:], start=1):
        args = valid_args(name, data, n=5)
        args[i] = args[i][:4]
        with pytest.raises(ValueError, match=f"'{arg}'"):
            fn(*args)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("name", list(FUNCS))
def test_nonfinite_entry_raises_naming_the_argument(name, bad, data):
    fn, spec = getattr(gen, name), FUNCS[name][0]
    for i, (arg, _) in enumerate(spec):
        for j in (0, ARG_SIZES[arg] - 1):
            args = valid_args(name, data)  # single vectors
            args[i][j] = bad
            with pytest.raises(ValueError, match=f"'{arg}'"):
                fn(*args)
            args = valid_args(name, data, n=4)  # batched, bad entry in row 2
            args[i][2, j] = bad
            with pytest.raises(ValueError, match=f"'{arg}'.*\\(2, {j}\\)"):
                fn(*args)
            status = getattr(gen, f"{name}_status")(*args)
            np.testing.assert_array_equal(status, [0, 0, gen.E_NONFINITE, 0])


@pytest.mark.parametrize("index, value", [(2, 0.0), (2, -0.0), (2, -0.5), (2, 1e-160), (2, 0.99e-4),
                                          (2, 1.01e4), (2, 1e200), (3, 0.0), (5, -1.0), (8, 2e12)])
def test_controller_rejects_parameters_outside_their_range(index, value, data):
    x, ref, p = valid_args("controller", data)
    p[index] = value
    with pytest.raises(ValueError, match=r"eps1\) must be in \[0.0001, 10000\] and the gains"):
        gen.controller(x, ref, p)
    assert gen.params_check(p) == gen.E_PARAM == rn.params_check(p)
    # per call (the C statuses): only eps1 <= 0 is E_PARAM; the rest is params_check's
    per_call = gen.E_PARAM if index == 2 and value <= 0 else rn.controller_status(x, ref, p)
    assert gen.controller_status(x, ref, p) == per_call == rn.controller_status(x, ref, p)
    assert per_call in (gen.OK, gen.E_PARAM, gen.E_OVERFLOW)


def test_rejecting_bad_input_emits_no_numpy_warning(data):
    """Only the documented ValueError reaches the caller, also under -W error."""
    x, ref, p = valid_args("controller", data)
    bad_p, huge_x = p.copy(), x.copy()
    bad_p[2] = 0.0
    huge_x[0] = 1e308
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="eps1"):
            gen.controller(x, ref, bad_p)
        with pytest.raises(ValueError, match="overflow"):
            gen.controller(huge_x, ref, np.r_[p[:5], 10.0, p[6:]])
        xb, cmd, pb = valid_args("baseline", data)
        pb[0] = 0.0
        with pytest.raises(ValueError, match="epsilon"):
            gen.baseline(xb, cmd, pb)


def test_baseline_rejects_eps_zero(data):
    x, cmd, p = valid_args("baseline", data)
    p[0] = 0.0
    with pytest.raises(ValueError, match="epsilon"):
        gen.baseline(x, cmd, p)
    assert gen.baseline_status(x, cmd, p) == gen.E_PARAM


def test_controller_overflow_raises_and_sets_status(data):
    x, ref, p = valid_args("controller", data)
    x[0], p[5] = 1e308, 10.0  # k3 * e3 overflows
    with pytest.raises(ValueError, match="overflow"):
        gen.controller(x, ref, p)
    assert gen.controller_status(x, ref, p) == gen.E_OVERFLOW == rn.controller_status(x, ref, p)


# ---------------------------------------------------------------- singular states

def singular_batch(data):
    """Rows at cos phi = 0 (bit 2), tb2 + Om2 < A_MIN (bit 4) and both (bits 2|4)."""
    x, ref, p = (a[:40].copy() for a in (data["x"], data["ref"], data["p"]))
    x[0:10, 4] = np.pi / 2 * np.array([1, -1] * 5)                     # cos phi ~ 6e-17
    x[10:15, 4] = [np.pi / 2 + 1e-3, np.pi / 2 - 5e-3, -np.pi / 2 + 9.9e-3,  # 0 < |cos| < 1e-2
                   -np.pi / 2 - 2e-3, 3 * np.pi / 2 - 4e-3]
    ref[15:25, 7] = -p[15:25, 1] + np.linspace(-3.0, 0.0099, 10)       # a = tb2 + Om2 < 1e-2
    x[25:35, 4] = np.pi / 2 * np.array([1, -1] * 5)
    ref[25:35, 7] = -p[25:35, 1] - np.linspace(0.0, 5.0, 10)
    expected = np.zeros(40, int)
    expected[0:15], expected[15:25], expected[25:35] = 2, 4, 6
    return x, ref, p, expected


def test_singular_states_use_documented_fallback(data):
    x, ref, p, expected = singular_batch(data)
    assert np.all(np.abs(np.cos(x[expected & 2 > 0, 4])) < gen.COS_PHI_MIN)
    st_gen = gen.controller_status(x, ref, p)
    np.testing.assert_array_equal(st_gen, expected)
    np.testing.assert_array_equal(st_gen, rn.controller_status(x, ref, p))
    u = gen.controller(x, ref, p)  # does not raise: the guards are a documented fallback
    assert np.all(np.isfinite(u))
    assert_close(u, rn.controller(x, ref, p), TOL_GUARDED)


def test_clamp_is_continuous_at_cos_phi_min_and_jumps_where_cos_phi_changes_sign(data):
    """What the docstring says: copysign(COS_PHI_MIN, cos phi) in place of cos phi."""
    x, ref, p = (a[0].copy() for a in (data["x"], data["ref"], data["p"]))
    at = lambda phi: gen.controller(np.r_[x[:4], phi, x[5]], ref, p)  # noqa: E731
    # cos(pi/2) = 6.1e-17 > 0: the law with cos phi = +COS_PHI_MIN; the next double has
    # cos phi = -1.6e-16 < 0: the law with -COS_PHI_MIN. Both as the hand-written law gives.
    below, above = np.pi / 2, np.nextafter(np.pi / 2, 4.0)
    assert np.cos(below) > 0 > np.cos(above)
    u_below, u_above = at(below), at(above)
    assert_close(u_below, rn.law_with_cosine(np.r_[x[:4], below, x[5]], ref, p, gen.COS_PHI_MIN),
                 TOL_GUARDED)
    assert_close(u_above, rn.law_with_cosine(np.r_[x[:4], above, x[5]], ref, p, -gen.COS_PHI_MIN),
                 TOL_GUARDED)
    # the jump: u_s = (v1 + Omega2)/c_safe + epsilon phi'^2 changes the sign of its first term
    eps_phid2 = p[0] * x[5] ** 2
    np.testing.assert_allclose(u_above[0] - eps_phid2, -(u_below[0] - eps_phid2), rtol=1e-12)
    assert abs(u_above[0] - u_below[0]) > 1.0
    # continuous where |cos phi| crosses COS_PHI_MIN: law unclamped just outside, clamped
    # just inside. |du/dphi| <~ |u| / cos^2 phi = 1e4 |u| there, so a step of 1e-10 rad
    # moves u by <~ 1e-6 |u|; a jump (a wrong clamp value) would be O(|u|).
    edge = np.arccos(gen.COS_PHI_MIN)
    outside, inside = at(edge - 1e-10), at(edge + 1e-10)
    assert gen.controller_status(np.r_[x[:4], edge + 1e-10, x[5]], ref, p) & gen.E_COS_PHI
    assert not gen.controller_status(np.r_[x[:4], edge - 1e-10, x[5]], ref, p) & gen.E_COS_PHI
    assert_close(inside, outside, 1e-6)  # measured 1e-8 (relative)
    assert "jumps where cos phi changes sign" in " ".join(gen.__doc__.split())


# ---------------------------------------------------------------- property test

def _floats(lo, hi):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


state = st.tuples(_floats(-2 * np.pi, 2 * np.pi), _floats(-2, 2), _floats(-2 * np.pi, 2 * np.pi),
                  _floats(-2, 2), _floats(-2 * np.pi, 2 * np.pi), _floats(-2, 2))
command = st.tuples(*[_floats(-1, 1)] * 7, _floats(-12, 5), *[_floats(-1, 1)] * 2)
params = st.tuples(_floats(-0.3, 0.3), _floats(0.5, 10), _floats(0.05, 1), *[_floats(0.1, 10)] * 6)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(x=state, ref=command, p=params)
def test_property_controller_finite_and_equal_to_reference(x, ref, p):
    """Any finite state in range (including cos phi ~ 0 and thrust below A_MIN)."""
    x, ref, p = np.array(x), np.array(ref), np.array(p)
    status = gen.controller_status(x, ref, p)
    assert status == rn.controller_status(x, ref, p)
    assert status & ~(gen.E_COS_PHI | gen.E_THRUST) == 0
    u = gen.controller(x, ref, p)
    assert u.shape == (2,) and np.all(np.isfinite(u))
    assert_close(u, rn.controller(x, ref, p), TOL_GUARDED if status else TOL)


# ---------------------------------------------------------------- run-time dependencies

def test_generated_package_imports_neither_casadi_nor_sympy():
    code = ("import sys, numpy as np, generated\n"
            "generated.controller(np.zeros(6), np.r_[np.zeros(7), 1.0, 0, 0], np.r_[0.1, 1, 0.5, np.ones(6)])\n"
            "print(generated.__file__)\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('casadi', 'sympy', 'jinja2', 'derive')))\n")
    res = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True,
                         check=False, timeout=60)
    assert res.returncode == 0, res.stderr
    path, mods = res.stdout.splitlines()
    assert path == str(REPO / "generated" / "__init__.py")
    assert mods == "[]", f"generated pulls in {mods}"


def test_baseline_with_both_parameters_bad_reports_param(data):
    """epsilon = 0 and eps1 <= 0 together: still E_PARAM (bits are OR-ed, never added)."""
    x, cmd, p = valid_args("baseline", data)
    p[0], p[2] = 0.0, -1.0
    assert gen.baseline_status(x, cmd, p) == gen.E_PARAM
    with pytest.raises(ValueError, match="epsilon"):
        gen.baseline(x, cmd, p)


# ---------------------------------------------------------------- LAB_HELICOPTER, CasADi files

def test_lab_helicopter_from_the_table_by_hand():
    """epsilon, Omega2, omega2 of the documented rig, from its table (derive/physical.py)
    with the definitions under Eq. 3 worked by hand:
    l1 = 0.66 m, d = 0.177 m, h = 0.004 m, m_r = 0.575 kg, I_tt = 0.93, I_pp = 0.036 kg m^2,
    kappa = 0.05 rad, g = 9.81 m/s^2, net pitch mass moment M l0 - Mc lc + 2 m_r l1 = 0.04998 kg m."""
    eps = 0.66 * 0.036 / (0.177 * 0.93) * 0.05            # l1 I_pp kappa / (d I_tt) = 7.2171e-3
    omega2_pitch = 9.81 / 0.93 * 0.04998                   # g (net moment) / I_tt = 0.52721
    omega2_roll = 2 * 0.575 * 9.81 * 0.004 / 0.036         # 2 m_r g h / I_pp = 1.2535
    assert gen.LAB_HELICOPTER.keys() == {"epsilon", "Omega2", "omega2"}
    np.testing.assert_allclose([gen.LAB_HELICOPTER[k] for k in ("epsilon", "Omega2", "omega2")],
                               [eps, omega2_pitch, omega2_roll], rtol=1e-12)
    np.testing.assert_allclose([eps, omega2_pitch, omega2_roll], [7.2171e-3, 0.52721, 1.2535], rtol=1e-4)


CASADI_FUNCS = {**FUNCS, "printed_controller": ((("x", "x"), ("ref", "ref"), ("p", "p")), 2)}


#: Valid settings of the estimators (and the lag command) and of the command generator.
VALID_Q = {"estimator": (1e-3, 20.0, 20.0, 20.0, 0.9, 0.1, 5e-3),
           "reference_update": (1e-3, 0.5, 0.5, 0.5, 0.5, -0.48, 0.48)}


def test_every_casadi_file_holds_the_function_it_is_named_after():
    """Name, argument names and sizes of each file's function equal the NumPy package's."""
    import inspect
    casadi = pytest.importorskip("casadi")
    files = sorted((REPO / "generated" / "casadi").glob("*.casadi"))
    assert {f.stem for f in files} >= set(CASADI_FUNCS)
    for path in files:
        f = casadi.Function.load(str(path))
        assert f.name() == path.stem, path.name
        py = getattr(gen, path.stem)
        assert f.name_in() == list(inspect.signature(py).parameters), path.name
        sizes = [f.size1_in(i) * f.size2_in(i) for i in range(f.n_in())]
        # settings q at 1 kHz (0.5 s sample time is outside the command generator's range)
        q = VALID_Q.get(path.stem, VALID_Q["estimator"])
        out = py(*[np.array(q) if a == "q" else np.full(n, 0.5)
                   for a, n in zip(f.name_in(), sizes)])
        parts = out if isinstance(out, tuple) else (out,)
        assert sum(np.size(o) for o in parts) == f.size1_out(0) * f.size2_out(0), path.name


@pytest.mark.parametrize("name", list(CASADI_FUNCS))
def test_casadi_files_are_the_emitted_functions(name, data):
    """generated/casadi/<name>.casadi loads as its README says, has the contract's name,
    inputs and sizes, and computes what the NumPy package computes (roundoff only)."""
    casadi = pytest.importorskip("casadi")
    readme = (REPO / "generated" / "casadi" / "README.md").read_text()
    assert "casadi.Function.load(" in readme
    f = casadi.Function.load(str(REPO / "generated" / "casadi" / f"{name}.casadi"))
    spec, m = CASADI_FUNCS[name]
    assert f.name() == name and f.name_in() == [arg for arg, _ in spec]
    assert f.name_out()[1] == "flags" and f.size1_out(0) == m
    n = 200
    args = [data[key][:n] for _, key in spec]
    out, flags = f.map(n)(*[a.T for a in args])
    assert_close(np.array(out).T, getattr(gen, name)(*args), TOL)
    assert np.all(np.array(flags) == 0)
