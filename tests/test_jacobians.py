"""Jacobians for linearization: plant A = df/dx, B = df/du, controller du/dx.

Oracles: the plant's Jacobians written by hand from Eqs. 1-3; the hand-typed law of
tests/hand_entries.py differentiated in closed form by SymPy (substitute, then
differentiate: an independent path from the emitted chain rule over the steps);
central finite differences of the emitted plant and controller; the compiled C
(double and float) against the NumPy package.
"""
import ctypes

import numpy as np
import pytest
import sympy as sp

import generated as gen
from derive.controller import REF, parameters
from derive.model import paper_plant
from tests import hand_entries as H
from tests.conftest import REPO
from studies.reference.cbuild import STRICT_FLOAT, build_shared, call_c
from studies.reference.compare import assert_close, rel_err
from studies.reference.sampling import random_inputs

N = 2000
NAMES = ("plant_jacobian_x", "plant_jacobian_u", "controller_jacobian_x")
SIZES = {"plant_jacobian_x": (3, 36), "plant_jacobian_u": (3, 12), "controller_jacobian_x": (3, 12)}
CDIR = REPO / "generated" / "c"


@pytest.fixture(scope="module")
def data():
    rng = np.random.default_rng(808)
    x, ref, p = random_inputs(rng, N)
    return dict(x=x, ref=ref, p=p, u=rng.uniform(-20.0, 20.0, (N, 2)))


@pytest.fixture(scope="module")
def closed_du_dx():
    """d/dx of the hand-typed law (Eqs. 55-65, unguarded), lambdified."""
    plant = paper_plant()
    jac = sp.Matrix(H.controller_closed_form()).jacobian(plant.x)
    f = sp.lambdify([plant.x, REF, parameters(plant)], jac, "numpy", cse=True)
    return lambda x, ref, p: np.array([f(*row) for row in zip(x, ref, p)], dtype=float)


def hand_plant_jacobians(x, u, p):
    """A and B of Eqs. 1-3 worked out by hand: psi'' = -u_s sin + eps u_d cos,
    theta'' = u_s cos + eps u_d sin - Omega2, phi'' = u_d."""
    n = len(x)
    s, c = np.sin(x[:, 4]), np.cos(x[:, 4])
    us, ud, eps = u[:, 0], u[:, 1], p[:, 0]
    a, b = np.zeros((n, 6, 6)), np.zeros((n, 6, 2))
    a[:, 0, 1] = a[:, 2, 3] = a[:, 4, 5] = 1.0
    a[:, 1, 4] = -us * c - eps * ud * s
    a[:, 3, 4] = -us * s + eps * ud * c
    b[:, 1] = np.stack([-s, eps * c], axis=1)
    b[:, 3] = np.stack([c, eps * s], axis=1)
    b[:, 5, 1] = 1.0
    return a, b


def central_difference(fn, x, args, h):
    """(N, m, 6): (fn(x + h e_j) - fn(x - h e_j)) / 2h for each state entry j."""
    cols = []
    for j in range(6):
        e = np.zeros(6)
        e[j] = h
        cols.append((fn(x + e, *args) - fn(x - e, *args)) / (2 * h))
    return np.stack(cols, axis=-1)


def test_plant_jacobians_equal_hand_entries(data):
    x, u, p = data["x"], data["u"], data["p"]
    a, b = hand_plant_jacobians(x, u, p)
    got_a, got_b = gen.plant_jacobian_x(x, u, p), gen.plant_jacobian_u(x, u, p)
    assert got_a.shape == (N, 6, 6) and got_b.shape == (N, 6, 2)
    # the same formulas: roundoff <= 1.1e-16 (|u_s| + |u_d| ~ 40); measured: identical bits
    assert_close(got_a, a, 1e-14)
    assert_close(got_b, b, 1e-15)
    assert gen.plant_jacobian_x(x[0], u[0], p[0]).shape == (6, 6)   # one vector: one matrix


def test_controller_jacobian_equals_closed_form(data, closed_du_dx):
    x, ref, p = data["x"], data["ref"], data["p"]
    got = gen.controller_jacobian_x(x, ref, p)
    assert got.shape == (N, 2, 6)
    # Same roundoff argument as TOL in test_codegen_python.py, one derivative more:
    # entries up to ~6e4 from k/eps1^2 <= 4e3 and 1/cos^2 <= 7.7; measured 2.4e-14 (the
    # printed law's Jacobian, the first wrong answer, differs by O(1)).
    assert_close(got, closed_du_dx(x, ref, p), 1e-11)
    assert np.all(gen.controller_jacobian_x_status(x, ref, p) == 0)


def test_jacobians_match_central_differences(data):
    """Central differences, error h^2/6 |f'''| (truncation) + eps |f| / h (roundoff).
    Controller, h = 1e-5: |u| <= 2.4e4 in this sample gives roundoff <= 1.1e-16 * 2.4e4
    / 1e-5 = 2.6e-7; the truncation measured at h = 1e-4 is 6e-7, so |u'''| ~ 400 and at
    h = 1e-5 it is ~6e-9. Measured max 1.1e-7 (relative, floor 1); tolerance 1e-6. Plant,
    h = 1e-5: |f|, |f'''| <= 40 give roundoff 4.4e-10, truncation 7e-10; measured
    3.2e-10, tolerance 1e-8. A wrong
    entry (sign, missing chain term) is off by O(1)."""
    x, ref, p, u = data["x"], data["ref"], data["p"], data["u"]
    fd_a = central_difference(gen.plant, x, (u, p), 1e-5)
    assert_close(gen.plant_jacobian_x(x, u, p), fd_a, 1e-8)
    fd_b = np.stack([(gen.plant(x, u + e, p) - gen.plant(x, u - e, p)) / 2e-5
                     for e in np.eye(2) * 1e-5], axis=-1)
    assert_close(gen.plant_jacobian_u(x, u, p), fd_b, 1e-8)
    fd_k = central_difference(gen.controller, x, (ref, p), 1e-5)
    assert_close(gen.controller_jacobian_x(x, ref, p), fd_k, 1e-6)


@pytest.mark.parametrize("eps", [gen.LAB_HELICOPTER["epsilon"], 0.2, -0.2])
def test_closed_loop_linearization_at_hover_has_the_designed_poles(eps):
    """At hover the law linearizes the flat-output errors exactly, so A + B du/dx has the
    poles the gains place: fast loop s^2 + k2 s + k1 = (s+1)(s+2) scaled by 1/eps1 = 5
    (-5, -10), slow loop (s+1)(s+2)(s+3)(s+4) (k3..k6 = 24, 50, 35, 10), for either sign of
    epsilon. Distinct, well separated roots: eigenvalue error ~ roundoff times the
    eigenvector condition (~1.1e3 here); measured 5.5e-13, tolerance 1e-9."""
    p = np.array([eps, gen.LAB_HELICOPTER["Omega2"], 0.2, 2, 3, 24, 50, 35, 10])
    x = np.zeros(6)
    psib, _, thb, _ = gen.flat_outputs(x, p)
    ref = np.array([psib, 0, 0, 0, 0, thb, 0, 0, 0, 0])
    u = gen.controller(x, ref, p)
    np.testing.assert_allclose(u, [p[1], 0.0], atol=1e-15)
    a_cl = gen.plant_jacobian_x(x, u, p) + gen.plant_jacobian_u(x, u, p) @ gen.controller_jacobian_x(x, ref, p)
    poles = np.sort_complex(np.linalg.eigvals(a_cl))
    np.testing.assert_allclose(poles, [-10, -5, -4, -3, -2, -1], atol=1e-9)


def test_controller_jacobian_inside_the_guard(data, closed_du_dx):
    """|cos phi| < COS_PHI_MIN: the law holds cos phi at +-COS_PHI_MIN, so the Jacobian is
    that of the clamped law (no cos phi derivative in Eqs. 56, 58-65), flagged E_COS_PHI.
    phi = +-pi/2 + 3e-3 keeps the h = 1e-5 stencil inside the clamped band (half width
    ~1e-2 rad). Guarded terms carry 1/c_safe^3 ~ 1e6: |u| up to 4.7e5 here, roundoff
    eps |u| / h <= 5e-6 absolute; measured 8.2e-8 relative, tolerance 1e-5. The
    unguarded derivative (true cos phi) is off by a factor: relative error ~1 on every row."""
    x, ref, p = (a[:200].copy() for a in (data["x"], data["ref"], data["p"]))
    x[:, 4] = np.where(np.arange(200) % 2, np.pi / 2, -np.pi / 2) + 3e-3
    got = gen.controller_jacobian_x(x, ref, p)
    assert np.all(gen.controller_jacobian_x_status(x, ref, p) == gen.E_COS_PHI)
    assert_close(got, central_difference(gen.controller, x, (ref, p), 1e-5), 1e-5)
    unguarded = closed_du_dx(x, ref, p)
    assert rel_err(got, unguarded).max(axis=(1, 2)).min() > 0.5


# ---------------------------------------------------------------- compiled C

@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    out = tmp_path_factory.mktemp("jacobians_c")
    dbl = build_shared([CDIR / f"heli3dof_{n}.c" for n in NAMES], out / "libjac.so")
    flt = build_shared([CDIR / f"heli3dof_f32_{n}.c" for n in NAMES], out / "libjac_f32.so",
                       STRICT_FLOAT)
    for lib, pre in ((dbl, "heli3dof_"), (flt, "heli3dof_f32_")):
        for n in NAMES:
            fn = getattr(lib, pre + n)
            fn.argtypes, fn.restype = [ctypes.c_void_p] * 4, ctypes.c_int
    return {"double": (dbl, "heli3dof_", np.float64), "float": (flt, "heli3dof_f32_", np.float32)}


def _args(name, data):
    second = data["ref"] if name.startswith("controller") else data["u"]
    return data["x"], second, data["p"]


@pytest.mark.parametrize("name", NAMES)
def test_c_matches_numpy(name, libs, data):
    """Double: the same instruction list as NumPy, agreement to roundoff (1e-12 as in
    test_codegen_c.py). Float: inputs rounded to float, compared with NumPy at the same
    inputs; the controller's condition is ~1e4 (k1/eps1^2/cos phi, see TOL_F32 in
    test_codegen_c.py) times one derivative: measured 1.0e-5, tolerance 1e-4; plant
    4.8e-7 (entries ~40 times u), tolerance 5e-6."""
    args = _args(name, data)
    ref = getattr(gen, name)(*args).reshape(N, -1)
    lib, pre, _ = libs["double"]
    got, status = call_c(getattr(lib, pre + name), SIZES[name][1], *args)
    assert np.all(status == 0)
    assert_close(got, ref, 1e-12)
    lib, pre, f32 = libs["float"]
    args32 = [a.astype(f32) for a in args]
    got32, status = call_c(getattr(lib, pre + name), SIZES[name][1], *args32, dtype=f32)
    exact = getattr(gen, name)(*[a.astype(float) for a in args32]).reshape(N, -1)
    assert np.all(status == 0)
    err = assert_close(got32, exact, 1e-4 if name.startswith("controller") else 5e-6)
    assert err > 1e-9   # it ran in float


@pytest.mark.parametrize("prec", ["double", "float"])
def test_c_statuses(prec, libs, data):
    """NaN -> 1 (zeros), NULL -> 32, guard rows -> 2 and 4, eps1 = 0 -> 8; C == NumPy status."""
    lib, pre, dt = libs[prec]
    x, ref, p, u = (data[k][:6].copy() for k in ("x", "ref", "p", "u"))
    x[1, 2] = np.nan
    x[2, 4] = np.pi / 2
    ref[3, 7] = -p[3, 1]
    p[4, 2] = 0.0
    expected = [0, 1, 2, 4, 8, 0]
    fn = getattr(lib, pre + "controller_jacobian_x")
    out, status = call_c(fn, 12, x, ref, p, dtype=dt)
    np.testing.assert_array_equal(status, expected)
    assert np.all(np.isfinite(out)) and np.all(out[[1, 4]] == 0.0)
    if prec == "double":
        np.testing.assert_array_equal(status, gen.controller_jacobian_x_status(x, ref, p))
    a_out, a_status = call_c(getattr(lib, pre + "plant_jacobian_x"), 36, x, u, p, dtype=dt)
    np.testing.assert_array_equal(a_status, [0, 1, 0, 0, 0, 0])
    buf = np.ones(36, dtype=dt)
    assert fn(None, buf.ctypes.data, buf.ctypes.data, buf.ctypes.data) == gen.E_NULL
