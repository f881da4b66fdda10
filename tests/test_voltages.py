"""Motor voltages: ``voltages(u, physical)``, ``inputs_from_voltages(V, physical)``.

``F = K_f V`` per rotor with the thrust map under Eq. 3 (``u_s = l1/I_thetatheta (F1 +
F2)``, ``u_d = d/I_phiphi (F1 - F2)``), solved here by hand; the voltages are clamped to
``[V_min, V_max]`` with status E_THRUST_LIMIT (128); ``V_min < 0`` is reverse thrust.
"""
import numpy as np
import pytest

import generated as gen
from studies.reference.cbuild import call_c
from studies.reference.compare import assert_close
from tests.rig_c import rig_libs

LAB = np.array(gen.LAB_PHYSICAL)
L1, D, ITT, IPP, _, _, KF, VMIN, VMAX = LAB


def hand_voltages(u):
    total, diff = ITT * u[..., 0] / L1, IPP * u[..., 1] / D
    return np.stack([(total + diff) / 2, (total - diff) / 2], axis=-1) / KF


def test_lab_motor():
    assert (KF, VMIN, VMAX) == (0.1188, -24.0, 24.0)
    # hover: u_s = Omega2, u_d = 0: each rotor 9.81 * 0.04998 / 1.32 N, over 0.1188 N/V
    v = gen.voltages([gen.LAB_HELICOPTER["Omega2"], 0.0], LAB)
    np.testing.assert_allclose(v, [9.81 * 0.04998 / 1.32 / 0.1188] * 2, rtol=1e-12)


def test_clamp_status_and_reverse_thrust():
    rng = np.random.default_rng(11)
    u = rng.uniform(-5.0, 5.0, (4000, 2))
    raw = hand_voltages(u)
    outside = np.any((raw < VMIN) | (raw > VMAX), axis=1)
    assert 500 < outside.sum() < 3500 and np.any(raw[~outside] < 0)      # reverse thrust used
    np.testing.assert_array_equal(gen.voltages_status(u, LAB), np.where(outside, 128, 0))
    np.testing.assert_allclose(gen.voltages(u, LAB), np.clip(raw, VMIN, VMAX), rtol=1e-14,
                               atol=1e-14)
    edge = np.array([[VMAX, VMIN], [np.nextafter(VMAX, 99.0), 0.0], [0.0, np.nextafter(VMIN, -99.0)]])
    np.testing.assert_array_equal(gen.inputs_from_voltages_status(edge, LAB), [0, 128, 128])


def test_round_trip():
    rng = np.random.default_rng(12)
    v = rng.uniform(VMIN, VMAX, (1000, 2))
    u = gen.inputs_from_voltages(v, LAB)
    assert_close(u, np.c_[L1 / ITT * KF * (v[:, 0] + v[:, 1]), D / IPP * KF * (v[:, 0] - v[:, 1])],
                 1e-14)
    assert_close(gen.voltages(u, LAB), v, 1e-13)
    # the thrust functions read the same vector: thrusts = K_f V where no limit is hit
    phys = LAB.copy()
    phys[4] = -99.0
    assert_close(gen.thrusts(u, phys), KF * v, 1e-14)


def test_invalid_physical():
    for k, v in ((0, 0.0), (3, -1.0), (6, 0.0), (7, 30.0)):      # (7, 30): V_min > V_max
        bad = LAB.copy()
        bad[k] = v
        for name in ("voltages", "inputs_from_voltages"):
            with pytest.raises(ValueError, match="K_f\\) must be > 0 and V_min <= V_max"):
                getattr(gen, name)([1.0, 0.5], bad)
            assert getattr(gen, f"{name}_status")([1.0, 0.5], bad) == gen.E_PARAM


@pytest.mark.parametrize("prec", ["double", "float"])
def test_c_matches_numpy(prec, tmp_path):
    fns, dt = rig_libs(tmp_path)[prec]
    rng = np.random.default_rng(13)
    u = rng.uniform(-5.0, 5.0, (500, 2))
    phys = np.tile(LAB, (500, 1))
    phys[:3, 6] = [0.0, np.nan, KF]
    phys[2, 7] = 99.0
    # float: the inputs rounded to float (up to 30 V: an ulp is 1.9e-6 V) and the
    # cancellation in V1 - V2 of u_d: measured 1.1e-6
    tol = 1e-15 if prec == "double" else 4e-6
    for name, arg in (("voltages", u), ("inputs_from_voltages", 6 * u)):
        out, status = call_c(fns[name], 2, arg, phys, dtype=dt)
        np.testing.assert_array_equal(status, getattr(gen, f"{name}_status")(arg, phys))
        assert list(status[:3]) == [8, 1, 8] and np.all(out[:3] == 0)
        ok = (status & ~gen.E_THRUST_LIMIT) == 0
        assert_close(out[ok], getattr(gen, name)(arg[ok], phys[ok]), tol)
