"""The batched NumPy path at the boundaries of its passes (generated.CHUNK rows each).

A batch of 2 * CHUNK + 1 rows takes three passes, the last of one row. Every row of
every emitted function with one output array must equal the C double function on
that row bit for bit (the same statements, IEEE operations and libm) with the same
status, and the rows around each boundary must equal the function called on that
row alone (the plain-float path). The range rule of ``p``, tested per pass with one
min and one max per range, must raise exactly where the row-wise ``params_check``
finds an invalid row, in whichever pass the row is, and nowhere else.
"""
import ctypes
import re

import numpy as np
import pytest

import generated as gen
from tests.conftest import CDIR
from studies.reference.cbuild import call_c
from studies.reference.sampling import argument_samples, sample_of

CHUNK = gen.CHUNK
N = 2 * CHUNK + 1
EDGES = [0, 1, CHUNK - 2, CHUNK - 1, CHUNK, CHUNK + 1, 2 * CHUNK - 1, 2 * CHUNK]
_PROTOS = re.findall(r"^int heli3dof_(\w+)\((.*)\);$", (CDIR / "heli3dof.h").read_text(), flags=re.M)
INPUTS = {name: [(n, int(k)) for n, k in re.findall(r"const double (\w+)\[(\d+)\]", args)]
          for name, args in _PROTOS}
SIGNATURES = {name: (INPUTS[name], int(outs[0])) for name, args in _PROTOS
              if len(outs := re.findall(r"(?<!const )double \w+\[(\d+)\]", args)) == 1}
# the functions whose p has a range rule: its check and the entries it ranges
RULED = {"controller": (gen.params_check, range(2, 9)),
         "controller_jacobian_x": (gen.params_check, range(2, 9)),
         "integral_controller": (gen.integral_params_check, range(2, 11)),
         "dynext_controller": (gen.dynext_params_check, range(2, 10))}
# on, just inside and just outside the bounds of the rule (EPS1_MIN, EPS1_MAX, GAIN_MAX, 0)
VALUES = (gen.EPS1_MIN, gen.EPS1_MAX, gen.GAIN_MAX, 5e-324, 0.0, -0.0, -1.0,
          np.nextafter(gen.EPS1_MIN, 0.0), np.nextafter(gen.EPS1_MAX, np.inf),
          np.nextafter(gen.GAIN_MAX, np.inf))


def _batch(name):
    """N valid rows; where the law has x and ref, every third row at a guard."""
    samples = argument_samples(np.random.default_rng(11), N)
    args = [sample_of(samples, name, n, k).copy() for n, k in INPUTS[name]]
    names = [n for n, _ in INPUTS[name]]
    if "x" in names and "ref" in names:
        args[names.index("x")][::3, 4] = np.pi / 2       # |cos phi| < COS_PHI_MIN
        args[names.index("ref")][1::3, 7] = -50.0        # thb_c'' + Omega2 < A_MIN
    return args


def _rows(result, rows=N):
    """A function's result as one (rows, m) array (a stateful law's outputs side by side)."""
    parts = result if isinstance(result, tuple) else (result,)
    return np.hstack([np.asarray(a).reshape(rows, -1) for a in parts])


def _c(build, name):
    fn = getattr(build["dbl"], "heli3dof_" + name)
    fn.argtypes = [ctypes.c_void_p] * (len(SIGNATURES[name][0]) + 1)
    fn.restype = ctypes.c_int
    return fn


@pytest.mark.parametrize("name", list(SIGNATURES))
def test_every_row_of_three_passes_is_the_c_row_and_the_row_alone(name, build):
    args = _batch(name)
    fn = getattr(gen, name)
    got = np.asarray(fn(*args)).reshape(N, -1)
    c_out, c_status = call_c(_c(build, name), SIGNATURES[name][1], *args)
    np.testing.assert_array_equal(got, c_out)
    np.testing.assert_array_equal(getattr(gen, name + "_status")(*args), c_status)
    for k in EDGES:
        np.testing.assert_array_equal(np.ravel(fn(*[a[k] for a in args])), got[k])


@pytest.mark.parametrize("name", list(RULED))
def test_range_rule_raises_in_any_pass_exactly_where_params_check_fails(name):
    check, entries = RULED[name]
    args = _batch(name)
    fn, p = getattr(gen, name), args[-1]
    good = _rows(fn(*args))
    raised = 0
    for j in entries:
        for value in VALUES:
            for k in (CHUNK - 1, CHUNK, 2 * CHUNK):
                bad = p.copy()
                bad[k, j] = value
                if check(bad[k]) == gen.E_PARAM:
                    raised += 1
                    with pytest.raises(ValueError, match="invalid parameter"):
                        fn(*args[:-1], bad)
                else:
                    got = _rows(fn(*args[:-1], bad))
                    np.testing.assert_array_equal(np.delete(got, k, 0), np.delete(good, k, 0))
                    alone = fn(*[a[k] for a in args[:-1]], bad[k])
                    np.testing.assert_array_equal(got[k], _rows(alone, rows=1)[0])
    assert raised >= 3 * len(entries) * 3      # at least 0, -0 and -1 for every entry


@pytest.mark.parametrize("name", list(RULED))
def test_nonfinite_p_in_a_later_pass_is_named_before_the_rule(name):
    args = _batch(name)
    for k in (CHUNK, 2 * CHUNK):
        bad = args[-1].copy()
        bad[k, 2] = np.nan
        bad[k - 1, 3] = -1.0                     # and an invalid row just before it
        with pytest.raises(ValueError, match=rf"'p' has a non-finite entry at \(row, index\) \({k}, 2\)"):
            getattr(gen, name)(*args[:-1], bad)
