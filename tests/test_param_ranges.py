"""Parameters checked once (DESIGN.md, "Parameters are checked once").

Every value just inside and just outside each bound of the range rule, in both
precisions: the family's ``params_check`` (C double, C float, NumPy) must give the
status of the rule as written here from the contract (eps1 in [EPS1_MIN, EPS1_MAX],
each gain in (0, GAIN_MAX], every entry finite), and the family's laws, called with the
same p, must give finite outputs at the status of their per-call checks only: E_PARAM
exactly where eps1 <= 0, E_NONFINITE for a NaN/Inf entry, else the guards and overflow.
"""
import ctypes

import numpy as np
import pytest

import generated as gen
from studies.reference.cbuild import call_c
from studies.reference.sampling import random_inputs

DOCUMENTED = {gen.OK, gen.E_NONFINITE, gen.E_PARAM, gen.E_OVERFLOW, gen.E_COS_PHI,
              gen.E_THRUST, gen.E_COS_PHI | gen.E_THRUST, gen.E_OVERFLOW | gen.E_COS_PHI,
              gen.E_OVERFLOW | gen.E_THRUST, gen.E_UBAR_S, gen.E_UBAR_S | gen.E_OVERFLOW}
# family -> size of p, (entry, lo, hi, lo_open) of its rule, laws (name, output sizes)
FAMILIES = {
    "params_check": (9, [(2, gen.EPS1_MIN, gen.EPS1_MAX, False)]
                     + [(k, 0.0, gen.GAIN_MAX, True) for k in range(3, 9)],
                     [("controller", 2), ("printed_controller", 2), ("controller_jacobian_x", 12)]),
    "integral_params_check": (11, [(2, gen.EPS1_MIN, gen.EPS1_MAX, False)]
                              + [(k, 0.0, gen.GAIN_MAX, True) for k in range(3, 11)],
                              [("integral_controller", (2, 2))]),
    "dynext_params_check": (10, [(k, 0.0, gen.GAIN_MAX, True) for k in range(2, 10)],
                            [("dynext_controller", (2, 2))]),
}


def _around(v, dtype):
    """v and its two neighbours in dtype."""
    v = dtype(v)
    return [np.nextafter(v, dtype(-np.inf)), v, np.nextafter(v, dtype(np.inf))]


def _values(lo, hi, dtype):
    """Each bound with its neighbours, zeros, subnormals, huge and non-finite values."""
    tiny = np.finfo(dtype).smallest_subnormal
    vals = [0.0, -0.0, tiny, -tiny, -1.0, np.finfo(dtype).max, -np.finfo(dtype).max,
            np.nan, np.inf, -np.inf, 1e-30, 1e30 if dtype == np.float32 else 1e200]
    for v in (lo, hi):
        vals += _around(v, dtype)
    with np.errstate(over="ignore"):
        return np.array(vals, dtype=dtype)


def _valid(v, lo, hi, lo_open):
    return bool((v > lo if lo_open else v >= lo) and v <= hi)


def _rows(family, dtype):
    """Base p of the family (valid) and every bound row: (p rows, entry changed, value)."""
    size, rule, _ = FAMILIES[family]
    base = np.array([0.05, 1.3, 0.5, 1, 2, 1, 4, 6, 4, 0.5, 0.3][:size], dtype=dtype)
    if family == "dynext_params_check":
        base = np.array([0.05, 1.3, 1, 4, 6, 4, 1, 4, 6, 4], dtype=dtype)
    rows, expected = [base.copy()], [gen.OK]
    for entry, lo, hi, lo_open in rule:
        for v in _values(lo, hi, dtype):
            row = base.copy()
            row[entry] = v
            rows.append(row)
            expected.append(gen.OK if _valid(v, dtype(lo), dtype(hi), lo_open) else gen.E_PARAM)
    for entry in (0, 1):                                  # entries without a range: finite
        for v in (np.nan, np.inf, -np.inf, np.finfo(dtype).max):
            row = base.copy()
            row[entry] = v
            rows.append(row)
            expected.append(gen.OK if np.isfinite(v) else gen.E_PARAM)
    return np.array(rows), np.array(expected)


def _lib(build, prec):
    return (build["dbl"], "heli3dof_") if prec == "double" else (build["flt"], "heli3dof_f32_")


@pytest.mark.parametrize("prec", ["double", "float"])
@pytest.mark.parametrize("family", list(FAMILIES))
def test_params_check_at_every_bound(family, prec, build):
    dtype = np.float64 if prec == "double" else np.float32
    lib, pre = _lib(build, prec)
    fn = getattr(lib, pre + family)
    fn.argtypes, fn.restype = [ctypes.c_void_p], ctypes.c_int
    p, expected = _rows(family, dtype)
    got = np.array([fn(row.ctypes.data) for row in p])
    np.testing.assert_array_equal(got, expected)
    assert fn(None) == gen.E_NULL
    if prec == "double":
        np.testing.assert_array_equal(getattr(gen, family)(p), expected)
        assert getattr(gen, family)(p[0]) == gen.OK


def _law_args(family, name, n, dtype):
    x, ref, _ = random_inputs(np.random.default_rng(5), 1)
    args = [np.repeat(x, n, 0), np.repeat(ref, n, 0)]
    if name in ("integral_controller", "dynext_controller"):
        state = np.full((n, 2), 0.3)
        if name == "dynext_controller":
            state[:, 0] = 9.0                             # ubar_s away from its guard
        args.insert(1, state)
    return [a.astype(dtype) for a in args]


@pytest.mark.parametrize("prec", ["double", "float"])
@pytest.mark.parametrize("family", list(FAMILIES))
def test_laws_at_every_bound_give_finite_outputs_at_the_per_call_status(family, prec, build):
    dtype = np.float64 if prec == "double" else np.float32
    lib, pre = _lib(build, prec)
    p, in_rule = _rows(family, dtype)
    has_eps1 = family != "dynext_params_check"
    with np.errstate(invalid="ignore"):
        eps1_bad = (~(p[:, 2] > 0) & np.isfinite(p[:, 2])) if has_eps1 else np.zeros(len(p), bool)
    nonfinite = ~np.isfinite(p).all(1)
    for name, nout in FAMILIES[family][2]:
        fn = getattr(lib, pre + name)
        args = _law_args(family, name, len(p), dtype) + [p]
        fn.argtypes, fn.restype = [ctypes.c_void_p] * (len(args) + (1 if isinstance(nout, int) else 2)), ctypes.c_int
        out, status = call_c(fn, nout, *args, dtype=dtype)
        outs = [out] if isinstance(nout, int) else list(out)
        assert all(np.isfinite(o).all() for o in outs), name
        assert set(status.tolist()) <= DOCUMENTED, (name, set(status.tolist()))
        np.testing.assert_array_equal(status == gen.E_NONFINITE, nonfinite, err_msg=name)
        np.testing.assert_array_equal(status == gen.E_PARAM, eps1_bad, err_msg=name)
        assert all(np.all(o[status & (gen.E_PARAM | gen.E_NONFINITE | gen.E_OVERFLOW) != 0] == 0)
                   for o in outs)
        # a p outside the rule that passes the per-call checks: finite outputs, and most
        # such rows give results (status 0), not a rejection
        passing = (in_rule == gen.E_PARAM) & ~nonfinite & ~eps1_bad
        assert passing.sum() > 10 and (status[passing] == gen.OK).mean() > 0.5
        if prec == "double":                              # the NumPy module's C statuses
            np.testing.assert_array_equal(getattr(gen, name + "_status")(*args), status)


def test_a_p_failing_only_the_rule_gives_finite_outputs_at_the_per_call_status(build):
    """Negative gains, eps1 = 1e5 and 1e-6: params_check refuses them; the controller
    returns finite outputs, status 0 (the law as written) or 16 (k1/eps1^2 overflows)."""
    x, ref, p = random_inputs(np.random.default_rng(8), 1)
    rows = []
    for entry, v in ((3, -2.0), (8, -1e3), (2, 1e5), (2, 1e-6), (5, 5e12)):
        q = p[0].copy()
        q[entry] = v
        rows.append(q)
    q = p[0].copy()
    q[2] = 1e-170                                         # 1/eps1^2 overflows: 16
    rows.append(q)
    pp = np.array(rows)
    assert np.all(gen.params_check(pp) == gen.E_PARAM)
    u, status = call_c(build["dbl"].heli3dof_controller, 2, np.repeat(x, len(pp), 0),
                       np.repeat(ref, len(pp), 0), pp)
    np.testing.assert_array_equal(status, [0, 0, 0, 0, 0, gen.E_OVERFLOW])
    assert np.isfinite(u).all() and np.all(u[-1] == 0.0) and np.all(u[:-1] != 0.0)
    from studies.reference import ref_numpy as rn
    np.testing.assert_allclose(u[:-1], rn.controller(np.repeat(x, 5, 0), np.repeat(ref, 5, 0),
                                                     pp[:-1]), rtol=1e-12, atol=1e-12)
