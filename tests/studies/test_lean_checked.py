"""studies/bench/lean_checked.c, the benchmark's hand-written limit with every contract check, must
keep the contract: on the fuzz batch of tests/test_lazy_checks.py (NaN, Inf, huge, tiny and
zero at every entry, guard rows, invalid parameters) and at the parameter bounds it returns
the generated controller's status (bit 16, overflow, where both compute finite
inputs in a different order, aside) and its outputs to roundoff."""
import ctypes

import numpy as np
import pytest

from tests.conftest import CDIR, REPO
from studies.reference.cbuild import STRICT_FLOAT, build_shared, call_c
from tests.test_lazy_checks import _cases, _c_function
from tests.test_param_ranges import _values

import generated as gen


@pytest.fixture(scope="module")
def checked(tmp_path_factory):
    out = tmp_path_factory.mktemp("lean_checked")
    lib = build_shared([REPO / "studies" / "bench" / "lean_checked.c"], out / "liblean_checked.so",
                       (f"-I{CDIR}", *STRICT_FLOAT))
    for name in ("lean_checked_controller", "lean_checked_f32_controller"):
        fn = getattr(lib, name)
        fn.argtypes, fn.restype = [ctypes.c_void_p] * 4, ctypes.c_int
    return lib


@pytest.mark.parametrize("prec", ["double", "float"])
def test_lean_checked_keeps_the_contract(prec, checked, build):
    dtype = np.float64 if prec == "double" else np.float32
    x, ref, p = _cases("controller", dtype)
    edges = [(k, v) for k, lo, hi in ((2, gen.EPS1_MIN, gen.EPS1_MAX),
                                      *((k, 0.0, gen.GAIN_MAX) for k in range(3, 9)))
             for v in _values(lo, hi, dtype)]
    pe = np.repeat(p[:1], len(edges), 0)
    for row, (k, v) in enumerate(edges):
        pe[row, k] = v
    x, ref = (np.vstack([a, np.repeat(a[:1], len(edges), 0)]) for a in (x, ref))
    p = np.vstack([p, pe])
    lib, pre = (build["dbl"], "heli3dof_") if prec == "double" else (build["flt"], "heli3dof_f32_")
    g_out, g_status = call_c(_c_function(lib, pre, "controller"), 2, x, ref, p, dtype=dtype)
    fn = checked.lean_checked_controller if prec == "double" else checked.lean_checked_f32_controller
    out, status = call_c(fn, 2, x, ref, p, dtype=dtype)
    # another order of the same operations overflows elsewhere near the limit (1e308 inputs)
    both = ((status | g_status) & gen.E_OVERFLOW) == 0
    np.testing.assert_array_equal(status[both], g_status[both])
    np.testing.assert_array_equal(status & ~gen.E_OVERFLOW, g_status & ~gen.E_OVERFLOW)
    assert len(set(status.tolist())) >= 5          # OK, NONFINITE, PARAM, guards, overflow...
    assert np.all(np.isfinite(out)) and np.all(out[status & 0b11001 != 0] == 0)
    moderate = np.all(np.hstack([np.abs(a) < 1e30 for a in (x, ref, p)]), axis=1) & (status == 0)
    tol = 1e-9 if prec == "double" else 1e-4
    err = np.abs(out[moderate] - g_out[moderate]) / np.maximum(1.0, np.abs(g_out[moderate]))
    assert moderate.sum() > 100 and err.max() <= tol
