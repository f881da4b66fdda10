"""No spurious overflow: the gains apply before the powers of 1/eps1 (k1/eps1^2 is one
factor), so the generated law is finite wherever the textbook evaluation is (issue 21's
cases: theta' = DBL_MAX in double, epsilon = -1e37 in float)."""
import numpy as np
import pytest

from studies.reference import ref_numpy as rn
from studies.reference.cbuild import call_c
from studies.reference.sampling import random_inputs

DBL_MAX = np.finfo(np.float64).max


def test_theta_dot_at_dbl_max_is_finite_where_the_textbook_law_is(build):
    x = np.array([[0.0, 0.0, 0.0, DBL_MAX, 0.0, 0.0]])
    p = np.array([[0.05, 1.3, 0.5, 1.0, 0.1, 1.0, 1.0, 1.0, 1.0]])   # k2/eps1 = 0.2
    u, status = call_c(build["dbl"].heli3dof_controller, 2, x, np.zeros((1, 10)), p)
    assert status[0] == 0                  # (theta' / eps1) * k2 overflowed: 2 * DBL_MAX
    assert u[0, 0] == pytest.approx(-0.2 * DBL_MAX, rel=1e-15)


def test_epsilon_minus_1e37_in_float_is_finite_where_the_textbook_law_is(build):
    x = np.zeros((1, 6), dtype=np.float32)
    p = np.array([[-1e37, 1.0, 0.1, 0.01, 1.0, 1.0, 1.0, 1.0, 1.0]], dtype=np.float32)
    u, status = call_c(build["flt"].heli3dof_f32_controller, 2, x, np.zeros((1, 10), np.float32),
                       p, dtype=np.float32)
    assert status[0] == 0                  # (e1 / eps1^2) = 1e39 overflowed before k1 = 0.01
    assert float(u[0, 0]) == pytest.approx(-0.01 / 0.01 * float(np.float32(-1e37)), rel=1e-6)


@pytest.mark.parametrize("prec", ["double", "float"])
def test_random_rows_overflow_only_where_the_hand_written_textbook_law_does(prec, build):
    """theta' = DBL_MAX (double) or epsilon = -1e37 (float) over random rows: where the
    hand-written reference (textbook order) is finite, so is the generated law."""
    dtype = np.float64 if prec == "double" else np.float32
    x, ref, p = random_inputs(np.random.default_rng(21), 3000)
    if prec == "double":
        x[:, 3] = DBL_MAX * np.where(np.arange(3000) % 2, 1.0, -1.0)
        p[:, 4] /= 1.0 + 1e3 * (np.arange(3000) % 3 == 0)     # some k2/eps1 well below 1
    else:
        p[:, 0] = -1e37
        x[:, 5] = 0.0                                          # eps phi'^2 stays finite
        p[:, 3] *= np.where(np.arange(3000) % 2, 1e-3, 1.0)    # some k1/eps1^2 below 3
    args = [a.astype(dtype) for a in (x, ref, p)]
    lib = build["dbl"] if prec == "double" else build["flt"]
    name = "heli3dof_controller" if prec == "double" else "heli3dof_f32_controller"
    ref_name = "ref_controller" if prec == "double" else "ref_f32_controller"
    _, status = call_c(getattr(lib, name), 2, *args, dtype=dtype)
    _, status_ref = call_c(getattr(build["ref"], ref_name), 2, *args, dtype=dtype)
    textbook_finite = (status_ref & rn.E_OVERFLOW) == 0
    assert textbook_finite.sum() > 300
    np.testing.assert_array_equal(status[textbook_finite] & rn.E_OVERFLOW, 0)
