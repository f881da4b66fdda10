"""Thrust maps of Eq. 3: ``thrusts(u, physical)``, ``inputs_from_thrusts(F, physical)``.

The definitions under Eq. 3: u_s = l1/I_thetatheta (F1 + F2), u_d = d/I_phiphi (F1 - F2).
``physical = (l1, d, I_thetatheta, I_phiphi, F_min, F_max, K_f, V_min, V_max)``: the thrust
maps read the first six entries.
"""
import ctypes

import numpy as np
import pytest

import generated as gen
from tests.conftest import REPO
from studies.reference.cbuild import STRICT_FLOAT, build_shared, call_c
from studies.reference.compare import assert_close

LAB = np.array(gen.LAB_PHYSICAL)
L1, D, ITT, IPP, FMIN, FMAX = LAB[:6]
CDIR = REPO / "generated" / "c"
NAMES = ("thrusts", "inputs_from_thrusts")


def hand_thrusts(u):
    """F1 + F2 = I_thetatheta u_s / l1 and F1 - F2 = I_phiphi u_d / d, solved by hand."""
    total, diff = ITT * u[..., 0] / L1, IPP * u[..., 1] / D
    return np.stack([(total + diff) / 2, (total - diff) / 2], axis=-1)


def test_lab_set_is_the_documented_rig():
    # l1, d, I_thetatheta, I_phiphi of derive/physical.py; push-only rotors, 0.1188 N/V * 24 V;
    # the motor: K_f = 0.1188 N/V and the +-24 V amplifier
    np.testing.assert_array_equal(LAB, [0.66, 0.177, 0.93, 0.036, 0.0, 0.1188 * 24, 0.1188,
                                        -24.0, 24.0])


def test_hand_computed_thrusts_for_the_lab_set():
    # u = (1, 2): F1 + F2 = 0.93/0.66 = 1.4090909..., F1 - F2 = 0.036*2/0.177 = 0.4067797...
    np.testing.assert_allclose(gen.thrusts([1.0, 2.0], LAB), [0.9079352850, 0.5011556240],
                               rtol=1e-9)
    # hover at theta = phi = 0: u_s = Omega2, u_d = 0, each rotor carries half the weight
    # moment: F = g (2 m_r l1 - M_c l_c) / (2 l1) = 9.81 * 0.04998 / 1.32 = 0.371442 N
    hover = gen.thrusts([gen.LAB_HELICOPTER["Omega2"], 0.0], LAB)
    np.testing.assert_allclose(hover, [9.81 * 0.04998 / 1.32] * 2, rtol=1e-12)
    u = np.random.default_rng(5).uniform(-1.0, 3.0, (500, 2))
    inside = np.all((hand_thrusts(u) >= FMIN) & (hand_thrusts(u) <= FMAX), axis=1)
    assert 100 < inside.sum() < 500
    # one division and one multiply-add more than the hand order: a few ulps of F ~ 1
    assert_close(gen.thrusts(u[inside], LAB), hand_thrusts(u[inside]), 1e-15)


def test_round_trips():
    rng = np.random.default_rng(6)
    f = rng.uniform(FMIN, FMAX, (1000, 2))
    u = gen.inputs_from_thrusts(f, LAB)
    assert np.all(gen.inputs_from_thrusts_status(f, LAB) == 0)
    assert_close(gen.thrusts(u, LAB), f, 1e-15)        # thrusts -> u -> thrusts, a few ulps
    # u -> thrusts -> u: an ulp of F (4.4e-16 at F_max) times d/I_phiphi = 4.9 (the difference
    # F1 - F2 cancels): 5e-15 absolute on u_d
    assert_close(gen.inputs_from_thrusts(gen.thrusts(u, LAB), LAB), u, 1e-14)


def test_limit_bit_exactly_when_a_thrust_leaves_the_limits():
    rng = np.random.default_rng(7)
    u = rng.uniform(-8.0, 8.0, (4000, 2))
    raw = hand_thrusts(u)
    outside = np.any((raw < FMIN) | (raw > FMAX), axis=1)
    near = np.any(np.minimum(np.abs(raw - FMIN), np.abs(raw - FMAX)) < 1e-12, axis=1)
    assert 500 < outside.sum() < 3500 and not near.any()
    status = gen.thrusts_status(u, LAB)
    np.testing.assert_array_equal(status, np.where(outside, gen.E_THRUST_LIMIT, 0))
    np.testing.assert_allclose(gen.thrusts(u, LAB), np.clip(raw, FMIN, FMAX), rtol=1e-15, atol=1e-15)
    # at a limit is inside; the next double beyond is outside (inverse: F is not rounded)
    edge = np.array([[FMAX, FMIN], [np.nextafter(FMAX, 9.0), 1.0], [1.0, np.nextafter(FMIN, -1.0)],
                     [-1.0, 9.0]])
    np.testing.assert_array_equal(gen.inputs_from_thrusts_status(edge, LAB), [0, 128, 128, 128])
    assert gen.E_THRUST_LIMIT == 128


def test_invalid_physical_constants_are_named():
    for k, v in ((0, 0.0), (1, -0.1), (2, 0.0), (3, -1.0), (4, 3.0)):   # (4, 3.0): F_min > F_max
        bad = LAB.copy()
        bad[k] = v
        for name in NAMES:
            with pytest.raises(ValueError, match="I_phiphi.*F_min <= F_max"):
                getattr(gen, name)([1.0, 0.5], bad)
            assert getattr(gen, f"{name}_status")([1.0, 0.5], bad) == gen.E_PARAM
    with pytest.raises(ValueError, match="'physical' must have shape"):
        gen.thrusts([1.0, 0.5], LAB[:4])


@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    out = tmp_path_factory.mktemp("thrusts_c")
    built = {"double": (build_shared([CDIR / f"heli3dof_{n}.c" for n in NAMES], out / "libt.so"),
                        "heli3dof_", np.float64),
             "float": (build_shared([CDIR / f"heli3dof_f32_{n}.c" for n in NAMES],
                                    out / "libt_f32.so", STRICT_FLOAT), "heli3dof_f32_", np.float32)}
    for lib, pre, _ in built.values():
        for n in NAMES:
            fn = getattr(lib, pre + n)
            fn.argtypes, fn.restype = [ctypes.c_void_p] * 3, ctypes.c_int
    return built


@pytest.mark.parametrize("prec", ["double", "float"])
def test_c_matches_numpy(prec, libs):
    """Double: the same instructions as NumPy (agreement to roundoff, measured: identical).
    Float: the same five operations in single precision (u = 6e-8 each, inputs rounded
    to float too): measured 2.1e-7, tolerance 1e-6."""
    lib, pre, dt = libs[prec]
    rng = np.random.default_rng(8)
    u = rng.uniform(-8.0, 8.0, (2000, 2)).astype(dt)
    phys = np.tile(LAB, (2000, 1)).astype(dt)
    phys[:5, 0] = [0.0, -1.0, 0.66, np.nan, 0.66]
    phys[4, 4] = 9.0                                   # F_min > F_max
    tol = 1e-15 if prec == "double" else 1e-6
    for name, arg in (("thrusts", u), ("inputs_from_thrusts", np.abs(u) / 4)):
        out, status = call_c(getattr(lib, pre + name), 2, arg, phys, dtype=dt)
        exp_status = gen.__dict__[f"{name}_status"](arg.astype(float), phys.astype(float))
        np.testing.assert_array_equal(status, exp_status, err_msg=name)
        assert list(status[:5]) == [8, 8, exp_status[2], 1, 8]
        assert np.all(out[:2] == 0.0) and np.all(np.isfinite(out))
        ok = status & ~gen.E_THRUST_LIMIT == 0
        assert_close(out[ok], getattr(gen, name)(arg[ok].astype(float), phys[ok].astype(float)), tol)
    null_out = np.full(2, 7.0, dtype=dt)
    assert getattr(lib, pre + "thrusts")(u.ctypes.data, None, null_out.ctypes.data) == gen.E_NULL
    assert np.all(null_out == 0.0)
