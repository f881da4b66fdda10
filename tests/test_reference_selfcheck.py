"""Self-check of the hand-written references: NumPy (ref_numpy) against C (ref_controller.c)."""

import numpy as np
import pytest

from studies.reference import ref_numpy as rn
from studies.reference.cbuild import STRICT_FLOAT, call_c, load_reference
from studies.reference.compare import assert_close
from studies.reference.sampling import random_inputs

N = 10_000


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    return load_reference(tmp_path_factory.mktemp("ref_c"), STRICT_FLOAT)


def test_controller_numpy_matches_c(lib):
    x, ref, p = random_inputs(np.random.default_rng(0), N)
    u_c, st_c = call_c(lib.ref_controller, 2, x, ref, p)
    assert (st_c == 0).all() and (rn.controller_status(x, ref, p) == 0).all()
    assert_close(rn.controller(x, ref, p), u_c, 1e-12)


def test_plant_numpy_matches_c(lib):
    rng = np.random.default_rng(1)
    x, _, p = random_inputs(rng, N)
    u = rng.uniform(-20.0, 20.0, (N, 2))
    xd_c, st_c = call_c(lib.ref_plant, 6, x, u, p)
    assert (st_c == 0).all()
    assert_close(rn.plant(x, u, p), xd_c, 1e-12)


def test_float_versions_track_double(lib):
    x, ref, p = random_inputs(np.random.default_rng(2), 1000)
    u, _ = call_c(lib.ref_controller, 2, x, ref, p)
    u32, st32 = call_c(lib.ref_f32_controller, 2, x, ref, p, dtype=np.float32)
    assert (st32 == 0).all()
    assert_close(u32.astype(float), u, 2e-4)
    xd, _ = call_c(lib.ref_plant, 6, x, u, p)
    xd32, _ = call_c(lib.ref_f32_plant, 6, x, u, p, dtype=np.float32)
    assert_close(xd32.astype(float), xd, 1e-5)


def _case(**changes):
    x, ref, p = (a[0].copy() for a in random_inputs(np.random.default_rng(3), 1))
    for name, (idx, value) in changes.items():
        {"x": x, "ref": ref, "p": p}[name][idx] = value
    return x, ref, p


@pytest.mark.parametrize("case, expected", [
    (_case(x=(2, np.nan)), 1),
    (_case(p=(8, np.inf), x=(4, np.pi / 2)), 1),      # non-finite wins over the guards
    (_case(x=(4, np.pi / 2)), 2),                     # cos phi = 0 -> c_safe
    (_case(ref=(7, -20.0)), 4),                       # tb2 + Om2 < 0 -> a_safe
    (_case(x=(4, -np.pi / 2), ref=(7, -20.0)), 6),
    (_case(p=(2, 0.0)), 8),                           # eps1 = 0
    (_case(p=(2, -0.5), x=(4, np.pi / 2)), 8),
    (_case(ref=(0, 1e308), p=(5, 10.0)), 16),         # k3 e3 overflows
])
def test_status_bits(lib, case, expected):
    u_c, st_c = call_c(lib.ref_controller, 2, *case)
    assert st_c[0] == expected == rn.controller_status(*case)
    u_np = rn.controller(*case)
    assert np.isfinite(u_c).all() and np.isfinite(u_np).all()
    if expected & (1 | 8 | 16):
        assert (u_c == 0).all() and (u_np == 0).all()
    else:
        assert_close(u_np, u_c[0], 1e-12)


def test_controller_hover_equilibrium(lib):
    p = np.array([0.1, 4.0, 0.2, 1, 2, 3, 4, 5, 6])
    ref = np.zeros(10)
    ref[5] = p[0]  # thb = theta + eps cos(0) = eps
    np.testing.assert_allclose(rn.controller(np.zeros(6), ref, p), [4.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(call_c(lib.ref_controller, 2, np.zeros(6), ref, p)[0][0],
                               [4.0, 0.0], atol=1e-15)


def test_controller_hand_values_fix_the_sign_and_the_gain_order(lib):
    """A state where the disputed term 2 phi'^2 tan(phi) and every gain matter, by hand.

    phi = pi/4 (sin = cos = r = 1/sqrt 2, tan = 1), phi' = 1, the rest of x and all of ref 0;
    eps = 0.1, Om2 = 4, eps1 = 0.5, k1..k6 = 1..6:
      thb - thb_c = eps r, thb' = -eps r:  ebar1 = 0.1 r / 0.25 = 0.4 r, ebar2 = -0.1 r / 0.5 = -0.2 r
      v1 = -k2 ebar2 - k1 ebar1 = 0.4 r - 0.4 r = 0        (k1 <-> k2 swapped: -0.6 r)
      u_s = (v1 + Om2) / cos + eps phi'^2 = 4 sqrt 2 + 0.1                   (Eqs. 55-57)
      a = 4; ebar3 = ebar4 = -eps r = -0.1 r; ebar5 = -a tan = -4; ebar6 = -a phi'/cos^2 = -8
      v2 = -k6 ebar6 - k5 ebar5 - k4 ebar4 - k3 ebar3 = 48 + 20 + 0.7 r               (Eq. 59)
      u_d = -2 phi'^2 tan - (cos^2 / a) v2 = -2 - (68 + 0.7 r) / 8 = -10.5 - 0.0875 r (Eq. 58)
    The printed +2 phi'^2 tan(phi) gives u_d = -6.5 - 0.0875 r; k3..k6 reversed, -7 - 0.1375 r.
    """
    import generated as gen
    x = np.array([0.0, 0.0, 0.0, 0.0, np.pi / 4, 1.0])
    p = np.array([0.1, 4.0, 0.5, 1, 2, 3, 4, 5, 6])
    r = np.sqrt(0.5)
    want = [4 * np.sqrt(2) + 0.1, -10.5 - 0.0875 * r]
    for u in (rn.controller(x, np.zeros(10), p), call_c(lib.ref_controller, 2, x, np.zeros(10), p)[0][0],
              gen.controller(x, np.zeros(10), p)):
        np.testing.assert_allclose(u, want, rtol=1e-14)   # a few ulps of roundoff


def test_plant_hand_values(lib):
    p = np.array([0.2, 9.0, 0.5, 1, 1, 1, 1, 1, 1])
    x0 = np.array([0.3, 1.0, -0.4, 2.0, 0.0, -3.0])
    want0 = [1.0, 0.2 * 7.0, 2.0, 5.0 - 9.0, -3.0, 7.0]   # phi = 0: xdot[3] = u_s - Om2
    x90 = x0.copy()
    x90[4] = np.pi / 2
    want90 = [1.0, -5.0, 2.0, 0.2 * 7.0 - 9.0, -3.0, 7.0]  # phi = pi/2: xdot[1] = -u_s
    for x, want in ((x0, want0), (x90, want90)):
        np.testing.assert_allclose(rn.plant(x, [5.0, 7.0], p), want, atol=1e-14)
        xd_c = call_c(lib.ref_plant, 6, x, [5.0, 7.0], p)[0][0]
        np.testing.assert_allclose(xd_c, want, atol=1e-14)
    assert call_c(lib.ref_plant, 6, x0, [np.nan, 0.0], p)[1][0] == 1
