"""The C parameter-range test (derive/emit/param_ranges.py): an integer filter on the fast
path, the exact rule after it. Every value near a bound or a window edge must give the
status of the rule written here from the contract (eps1 in [EPS1_MIN, EPS1_MAX], each
gain in (0, GAIN_MAX], in the precision's own constants), and a valid row that only the
filter flags (a gain of 6e11, a tiny gain) must give the result of the exact path.
"""
import ctypes

import numpy as np
import pytest

import generated as gen
from studies.reference.cbuild import call_c
from studies.reference.sampling import random_inputs

# function -> p entries with the gain range (eps1 is p[2] in each)
GAINS = {"controller": range(3, 9), "printed_controller": range(3, 9),
         "controller_jacobian_x": range(3, 9), "baseline": (3, 4)}
N_OUT = {"controller": 2, "printed_controller": 2, "controller_jacobian_x": 12, "baseline": 2}


def _around(v, dtype):
    """v and its two neighbours in dtype."""
    v = dtype(v)
    return [np.nextafter(v, dtype(-np.inf)), v, np.nextafter(v, dtype(np.inf))]


def _values(lo, hi, dtype):
    """Bounds, the filter's window edges (whole binades: eps1 [2^-13, 2^13), the gains
    [2^-985, 2^39) in double and [2^-89, 2^39) in float), zeros, subnormals, huge values,
    each with its neighbours."""
    tiny = np.finfo(dtype).smallest_subnormal
    vals = [0.0, -0.0, tiny, -tiny, 2 * tiny, 1e-30, -1.0, np.finfo(dtype).max, 6e11]
    gain_low = 2.0**-985 if dtype == np.float64 else 2.0**-89
    for v in (lo, hi, 2.0**-13, 2.0**13, 2.0**39, gain_low, np.finfo(dtype).tiny):
        vals += _around(v, dtype)
    return np.array(vals, dtype=dtype)


def _valid(v, lo, hi, lo_open, dtype):
    v, lo, hi = dtype(v), dtype(lo), dtype(hi)
    return (v > lo if lo_open else v >= lo) and v <= hi


@pytest.mark.parametrize("prec", ["double", "float"])
@pytest.mark.parametrize("name", list(GAINS))
def test_every_value_near_a_bound_gets_the_exact_status(name, prec, build):
    dtype = np.float64 if prec == "double" else np.float32
    lib, pre = (build["dbl"], "heli3dof_") if prec == "double" else (build["flt"], "heli3dof_f32_")
    fn = getattr(lib, pre + name)
    x, ref, p = random_inputs(np.random.default_rng(3), 1)
    cmd = np.array([[0.1, 0.0, 0.0, 0.05, 0.0, 0.0]])
    args = (x, cmd if name == "baseline" else ref)
    if name == "baseline":
        p[0, 0] = 0.2                           # Eq. 5 divides by epsilon
    fn.argtypes, fn.restype = [ctypes.c_void_p] * (len(args) + 2), ctypes.c_int
    rules = [(2, gen.EPS1_MIN, gen.EPS1_MAX, False)] + [(k, 0.0, gen.GAIN_MAX, True)
                                                         for k in GAINS[name]]
    rows, expected = [], []
    for entry, lo, hi, lo_open in rules:
        for v in _values(lo, hi, dtype):
            row = p[0].astype(dtype).copy()
            row[entry] = v
            rows.append(row)
            expected.append(0 if _valid(v, lo, hi, lo_open, dtype) else gen.E_PARAM)
    pp = np.array(rows)
    out, status = call_c(fn, N_OUT[name], *[np.repeat(a, len(pp), 0) for a in args], pp, dtype=dtype)
    np.testing.assert_array_equal(status & gen.E_PARAM, expected)
    assert np.all(out[status == gen.E_PARAM] == 0)
    ok = status & (gen.E_PARAM | gen.E_NONFINITE | gen.E_OVERFLOW) == 0
    assert ok.sum() > len(ok) // 3
    if prec == "double":   # the rows only the filter flags: the exact path's result, bit for bit
        py = getattr(gen, name)
        for k in np.flatnonzero(ok):
            np.testing.assert_array_equal(np.ravel(py(args[0][0], args[1][0], pp[k])), out[k])
