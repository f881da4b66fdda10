"""The wrappers check most inputs for NaN/Inf only after the algorithm (when a result is
not finite or a status condition holds); this fuzz test guards that shortcut.

Every input entry of every generated function, in C double, C float and Python (one
state and a batch), gets NaN, +-Inf, a huge, a tiny and a zero value, alone and in
random pairs, on valid rows and on rows where a guard fires or a parameter is invalid.
The oracle checks every entry first: the hand-written C (studies/reference/ref_controller.c)
for the controller and the plant, and the generated ``<name>_status`` (its own eager
NaN/Inf test, independent of the shortcut) for the others.
"""
import ctypes
import re

import numpy as np
import pytest

import generated as gen
from tests.conftest import CDIR
from studies.reference.cbuild import call_c
from studies.reference.sampling import random_inputs

# every emitted function with one output array: name -> (arguments and sizes, output size),
# from the header (the stateful comparison laws, with two outputs, are left to their tests)
_PROTOS = re.findall(r"^int heli3dof_(\w+)\((.*)\);$", (CDIR / "heli3dof.h").read_text(), flags=re.M)
SIGNATURES = {name: ([(n, int(k)) for n, k in re.findall(r"const double (\w+)\[(\d+)\]", args)],
                     int(outs[0]))
              for name, args in _PROTOS
              if len(outs := re.findall(r"(?<!const )double \w+\[(\d+)\]", args)) == 1}
SPECIALS = {np.float64: (np.nan, np.inf, -np.inf, 1e308, -1e308, 5e-324, 0.0),
            np.float32: (np.nan, np.inf, -np.inf, 3e38, -3e38, 1e-45, 0.0)}
PAIRS = 300  # random two-entry injections per base row, function and precision (C)
PY_PAIRS = 60  # the same for Python, called one state at a time (slower per row)
# Rows where a guard fires or a parameter is invalid: (argument, entry, value).
SPECIAL_ROWS = (("x", 4, np.pi / 2), ("ref", 7, -50.0), ("p", 2, 0.0))


def _c_function(lib, prefix, name):
    fn = getattr(lib, prefix + name)
    fn.argtypes, fn.restype = [ctypes.c_void_p] * (len(SIGNATURES[name][0]) + 1), ctypes.c_int
    return fn


def _bases(name, dtype):
    """Valid rows, then one per SPECIAL_ROWS change that applies to the function."""
    rng = np.random.default_rng(5)
    x, ref, p = random_inputs(rng, 3)
    if name in ("normal_form", "baseline"):
        p[:, 0] = 0.2           # Eqs. 4-5 divide by epsilon
    values = {"x": x, "ref": ref, "p": p, "u": rng.uniform(-20, 20, (3, 2)),
              "cmd": rng.uniform(-1, 1, (3, 6)), "physical": np.tile(gen.LAB_PHYSICAL, (3, 1)),
              "F": rng.uniform(0.5, 2.0, (3, 2))}
    names = [n for n, _ in SIGNATURES[name][0]]
    for n, size in SIGNATURES[name][0]:     # any other argument: positive values
        if n not in values or values[n].shape[1] != size:
            values[n] = rng.uniform(0.5, 2.0, (3, size))
    rows = [[values[n][k].copy() for n in names] for k in range(3)]
    for arg, entry, value in SPECIAL_ROWS:
        if arg in names:
            row = [a.copy() for a in rows[0]]
            row[names.index(arg)][entry] = value
            rows.append(row)
    return [[a.astype(dtype) for a in r] for r in rows]


def _cases(name, dtype, pairs=PAIRS):
    """The fuzz batch: (arrays (N, k) per argument) with every injection."""
    rng = np.random.default_rng(17)
    positions = [(a, e) for a, (_, size) in enumerate(SIGNATURES[name][0]) for e in range(size)]
    rows = []
    for base in _bases(name, dtype):
        rows.append(base)
        for a, e in positions:
            for v in SPECIALS[dtype]:
                row = [c.copy() for c in base]
                row[a][e] = v
                rows.append(row)
        for _ in range(pairs):
            row = [c.copy() for c in base]
            for k in rng.choice(len(positions), 2, replace=False):
                a, e = positions[k]
                row[a][e] = SPECIALS[dtype][rng.integers(len(SPECIALS[dtype]))]
            rows.append(row)
    return [np.array(col, dtype=dtype) for col in zip(*rows)]


@pytest.mark.parametrize("prec", ["double", "float"])
@pytest.mark.parametrize("name", list(SIGNATURES))
def test_c_statuses_and_outputs_match_an_eager_check(name, prec, build):
    dtype = np.float64 if prec == "double" else np.float32
    args = _cases(name, dtype)
    lib, pre = (build["dbl"], "heli3dof_") if prec == "double" else (build["flt"], "heli3dof_f32_")
    n_out = SIGNATURES[name][1]
    out, status = call_c(_c_function(lib, pre, name), n_out, *args, dtype=dtype)
    nonfinite = ~np.all(np.hstack([np.isfinite(a) for a in args]), axis=1)
    np.testing.assert_array_equal(status == gen.E_NONFINITE, nonfinite)
    assert nonfinite.sum() > len(status) // 2   # the injections reached C
    # the other bits as the eager generated status (double: the same operations, so
    # every bit; float overflows and rounds the thrusts elsewhere, so the bits computed
    # from its results, 16 and 128, are left out there)
    eager = getattr(gen, name + "_status")(*[a.astype(float) for a in args])
    keep = ~0 if prec == "double" else ~(gen.E_OVERFLOW | gen.E_THRUST_LIMIT)
    np.testing.assert_array_equal(status & keep, eager & keep)
    assert np.all(np.isfinite(out)), "outputs must always be finite"
    zero = (status & (gen.E_NONFINITE | gen.E_PARAM | gen.E_OVERFLOW)) != 0
    assert np.all(out[zero] == 0.0)
    if name in ("controller", "plant"):   # the hand-written C, every entry checked first
        ref = getattr(build["ref"], ("ref_f32_" if prec == "float" else "ref_") + name)
        ref_out, ref_status = call_c(ref, n_out, *args, dtype=dtype)
        both = ((ref_status & gen.E_OVERFLOW) == 0) & ((status & gen.E_OVERFLOW) == 0)
        np.testing.assert_array_equal(status[both], ref_status[both])
        # same law, same guards: equal up to roundoff where no entry is huge (another
        # order of the same operations cancels differently near the overflow limit);
        # float: see TOL_F32 in test_codegen_c.py; guarded rows amplify roundoff ~1e7
        moderate = np.all(np.hstack([np.abs(a) < 1e30 for a in args]), axis=1)
        ok = both & ~zero & moderate
        tol = 1e-6 if prec == "double" else 1e-2
        err = np.abs(out[ok] - ref_out[ok]) / np.maximum(1.0, np.abs(ref_out[ok]))
        assert err.max(initial=0.0) <= tol


def _in_range(p, gains):
    """Rows whose eps1 (p[2]) and ``gains`` entries are inside the contract's ranges."""
    with np.errstate(invalid="ignore"):
        g = p[:, list(gains)]
        return ((p[:, 2] >= gen.EPS1_MIN) & (p[:, 2] <= gen.EPS1_MAX)
                & np.all((g > 0) & (g <= gen.GAIN_MAX), axis=1))


# the range rule each Python function applies on every call (C: its family's params_check)
RANGE_RULE = {"controller": lambda p: _in_range(p, range(3, 9)),
              "printed_controller": lambda p: _in_range(p, range(3, 9)),
              "controller_jacobian_x": lambda p: _in_range(p, range(3, 9)),
              "baseline": lambda p: _in_range(p, (3, 4)),
              "integral_controller": lambda p: _in_range(p, range(3, 11)),
              "integral_antiwindup": lambda p: _in_range(p, range(3, 11)),
              "dynext_controller": lambda p: _in_range(np.c_[p[:, :2], np.ones(len(p)), p[:, 2:]],
                                                       range(3, 11))}


@pytest.mark.parametrize("name", list(SIGNATURES))
def test_python_raises_exactly_where_c_reports_an_error(name, build):
    """One state at a time (the plain-float path) and the whole batch (the chunked path)."""
    args = _cases(name, np.float64, PY_PAIRS)
    n_out = SIGNATURES[name][1]
    c_out, status = call_c(_c_function(build["dbl"], "heli3dof_", name), n_out, *args)
    fn = getattr(gen, name)
    messages = {gen.E_NONFINITE: "non-finite entry", gen.E_PARAM: "invalid parameter"}
    # C checks the range rule once (params_check), Python on every call: a p that fails
    # it is an E_PARAM error to Python (after non-finite entries) whatever C returned
    if name in RANGE_RULE:
        p_bad = ~RANGE_RULE[name](args[-2] if name == "integral_antiwindup" else args[-1])
        status = np.where(p_bad & (status != gen.E_NONFINITE), gen.E_PARAM, status)
    for k in range(len(status)):
        row = [a[k] for a in args]
        if status[k] & (gen.E_NONFINITE | gen.E_PARAM | gen.E_OVERFLOW):
            expected = messages.get(int(status[k]), "overflowed")
            with pytest.raises(ValueError, match=expected):
                fn(*row)
        else:  # same statements, same IEEE operations, same libm: bit for bit
            np.testing.assert_array_equal(np.ravel(fn(*row)), c_out[k])
    valid = (status & (gen.E_NONFINITE | gen.E_PARAM | gen.E_OVERFLOW)) == 0
    batch = fn(*[a[valid] for a in args])
    np.testing.assert_array_equal(batch.reshape(len(batch), -1), c_out[valid])
    first_bad = int(np.flatnonzero(~valid)[0])
    with pytest.raises(ValueError, match=messages.get(int(status[first_bad]), "overflowed")):
        fn(*[np.concatenate([a[valid], a[first_bad:first_bad + 1]]) for a in args])
