"""Generated C (generated/c/) compiled with gcc, against the hand-written C and NumPy references.

The libraries are built once per session (tests/conftest.py): the double library from
heli3dof_*.c (not f32), the float library from heli3dof_f32_*.c with the strict float
warnings, separate objects for the symbol checks, and studies/reference/ref_controller.c.
"""
import ctypes
import re
import subprocess

import numpy as np
import pytest

import generated as gen
from tests.conftest import DOUBLE_SOURCES, FLOAT_SOURCES, FUNCS, REPO
from studies.reference import ref_numpy as rn
from studies.reference.cbuild import BASE_FLAGS, STRICT_FLOAT, call_c
from studies.reference.compare import assert_close, rel_err
from studies.reference.sampling import random_inputs

N = 10_000
CDIR = REPO / "generated" / "c"

OBJ_FLAGS = tuple(f for f in BASE_FLAGS if f != "-shared")  # -std=c99 -O2 -fPIC -Wall ... -c


# Same double tolerance as tests/test_codegen_python.py (see the argument there): relative
# error with floor max(1, |ref|), roundoff 1.1e-16 times a condition <= ~1e4 in the
# sampled region. Measured on these 10^4 rows: controller 2.9e-14 against ref_numpy and
# 1.4e-14 against ref_controller.c, baseline 1.7e-13, the others <= 1e-15; generated C
# and generated Python agree bit for bit (same statements, no FMA under -std=c99).
TOL = 1e-12

# Float tolerance. The float code runs in IEEE single (unit roundoff u = 2^-24 = 6e-8).
# The double reference is evaluated at the same float-rounded inputs, so only the float
# arithmetic is measured. Condition of the law: theta + eps cos phi - thb_c (|theta| up
# to 2 pi) is rounded to ~u * 2 pi = 4e-7 absolute and then multiplied by
# k1 / eps1^2 / |cos phi| <= 10 / 0.05^2 / 0.36 = 1.1e4, so the a-priori worst row can
# lose ~4e-3 absolute (relative to max(1, |u|)), the median row ~u (gain ~1).
# Measured max (relative, floor max(1, |ref|)) over these 10^4 rows; tolerance ~10x:
#   controller   6.7e-6 (median row 1.3e-7; the hand-written float reference: 5.4e-6)
#   plant        9.0e-7    flat_outputs 9.9e-8    normal_form 2.2e-7
#   baseline     3.3e-5 (u_d carries 1/eps and the same k1/eps1^2 gain)
TOL_F32 = {"controller": 2e-4, "plant": 1e-5, "flat_outputs": 1e-6, "normal_form": 2e-6,
           "baseline": 3e-4}


@pytest.fixture(scope="module")
def objects(tmp_path_factory):
    """Every generated source compiled -c separately (float ones with the strict float flags)."""
    out = tmp_path_factory.mktemp("codegen_obj")
    objs = {}
    for src in DOUBLE_SOURCES + FLOAT_SOURCES:
        extra = STRICT_FLOAT if src in FLOAT_SOURCES else ()
        obj = out / (src.stem + ".o")
        cmd = ["gcc", *OBJ_FLAGS, *extra, f"-I{CDIR}", "-c", str(src), "-o", str(obj)]
        res = subprocess.run(cmd, capture_output=True, text=True, check=False)
        objs[src.name] = (obj, res)
    return objs


@pytest.fixture(scope="module")
def data():
    rng = np.random.default_rng(7)
    x, ref, p = random_inputs(rng, N)
    u = rng.uniform(-20.0, 20.0, (N, 2))
    cmd = rng.uniform(-1.0, 1.0, (N, 6))
    p_eps = p.copy()  # |eps| in (0.05, 0.3) for the normal form and the baseline (1/eps)
    p_eps[:, 0] = rng.choice([-1.0, 1.0], N) * rng.uniform(0.05, 0.3, N)
    return {"controller": (x, ref, p), "plant": (x, u, p), "flat_outputs": (x, p),
            "normal_form": (x, cmd, p_eps), "baseline": (x, cmd, p_eps)}


# ---------------------------------------------------------------- compilation

def test_float_sources_compile_warning_free_with_strict_float_flags(objects):
    for src in FLOAT_SOURCES:
        obj, res = objects[src.name]
        assert res.returncode == 0 and res.stderr == "", f"{src.name}:\n{res.stderr}"
        assert obj.stat().st_size > 0


def test_double_sources_compile_warning_free(objects):
    for src in DOUBLE_SOURCES:
        _, res = objects[src.name]
        assert res.returncode == 0 and res.stderr == "", f"{src.name}:\n{res.stderr}"


def _nm(obj, *flags):
    res = subprocess.run(["nm", *flags, str(obj)], capture_output=True, text=True, check=True)
    return [line.split() for line in res.stdout.splitlines() if line.strip()]


FLOAT_MATH = {"sinf", "cosf", "sincosf", "tanf", "fabsf", "fmaxf", "fminf", "copysignf",
              "sqrtf", "powf", "expf", "logf", "atan2f", "floorf", "ceilf"}
DOUBLE_MATH = {"sin", "cos", "sincos", "tan", "fabs", "fmax", "fmin", "copysign", "sqrt", "pow",
               "exp", "log", "atan2", "floor", "ceil"}


def test_float_objects_reference_no_double_math(objects, tmp_path):
    """nm -u: only f-suffixed math; checked on the -O2 objects and at -O0 -fno-builtin,
    where gcc cannot fold fabsf/copysignf into instructions (so every call is visible)."""
    seen = set()
    for src in FLOAT_SOURCES:
        obj, res = objects[src.name]
        assert res.returncode == 0, res.stderr
        plain = tmp_path / (src.stem + "_O0.o")
        subprocess.run(["gcc", *OBJ_FLAGS, *STRICT_FLOAT, "-O0", "-fno-builtin", f"-I{CDIR}", "-c",
                        str(src), "-o", str(plain)], check=True, capture_output=True)
        for o in (obj, plain):
            undefined = {fields[-1] for fields in _nm(o, "-u")}
            assert not undefined & DOUBLE_MATH, f"{o.name} calls double math {undefined & DOUBLE_MATH}"
            if src.stem == "heli3dof_f32_self_test":     # it calls the functions it tests
                undefined = {u for u in undefined if not u.startswith("heli3dof_f32_")}
            assert undefined <= FLOAT_MATH, f"{o.name} references {undefined - FLOAT_MATH}"
            seen |= undefined
    assert {"sinf", "cosf", "fabsf", "copysignf"} <= seen  # the check saw the calls


def test_float_sources_have_no_double_literals_or_types():
    literal = re.compile(r"(?<![\w.])(\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?(?![\w.])")  # no f suffix
    for src in FLOAT_SOURCES:
        code = re.sub(r"/\*.*?\*/", "", src.read_text(), flags=re.S)
        assert not re.search(r"\bdouble\b", code), src.name
        assert not literal.findall(code), f"{src.name}: double literals {literal.findall(code)[:5]}"


def test_objects_have_no_mutable_globals(objects):
    """Re-entrant: no data/bss symbols (only text and read-only data)."""
    for name, (obj, res) in objects.items():
        assert res.returncode == 0, res.stderr
        writable = [f for f in _nm(obj, "--defined-only") if f[-2] in "BbDdCcGgSs"]
        assert not writable, f"{name} defines mutable data {writable}"


def test_header_status_codes_match_python_package():
    py = {"OK": gen.OK, **{k: getattr(gen, k) for k in dir(gen) if k.startswith("E_")}}
    for header in ("heli3dof.h", "heli3dof_f32.h"):
        text = (CDIR / header).read_text()
        codes = dict(re.findall(r"#define\s+HELI3DOF_(OK|E_\w+)\s+(\d+)", text))
        assert {k: int(v) for k, v in codes.items()} == py, header
        consts = dict(re.findall(r"#define\s+HELI3DOF_(?:F32_)?(COS_PHI_MIN|A_MIN|EPS1_MIN|EPS1_MAX|GAIN_MAX)"
                                 r"\s+([0-9.eE+-]+)f?\b", text))
        # against the hand-written contract (studies/reference), not the emitter's own constants
        hand = {k: getattr(rn, k) for k in ("COS_PHI_MIN", "A_MIN", "EPS1_MIN", "EPS1_MAX", "GAIN_MAX")}
        assert {k: float(v) for k, v in consts.items()} == hand, header
        assert {k: getattr(gen, k) for k in hand} == hand
    # and both equal the hand-written contract
    assert (gen.OK, gen.E_NONFINITE, gen.E_COS_PHI, gen.E_THRUST, gen.E_PARAM, gen.E_OVERFLOW) == \
        (rn.OK, rn.E_NONFINITE, rn.E_COS_PHI, rn.E_THRUST, rn.E_PARAM, rn.E_OVERFLOW) == (0, 1, 2, 4, 8, 16)


# ---------------------------------------------------------------- values, double

@pytest.mark.parametrize("name", list(FUNCS))
def test_double_c_matches_references_and_python(name, build, data):
    args = data[name]
    got, status = call_c(getattr(build["dbl"], f"heli3dof_{name}"), FUNCS[name][1], *args)
    assert np.all(status == 0)
    assert_close(got, getattr(rn, name)(*args), TOL)
    assert_close(got, getattr(gen, name)(*args), TOL)
    if name in ("controller", "plant"):  # the hand-written C reference has these two
        ref_out, ref_status = call_c(getattr(build["ref"], f"ref_{name}"), FUNCS[name][1], *args)
        assert np.all(ref_status == 0)
        assert_close(got, ref_out, TOL)


# ---------------------------------------------------------------- values, float

@pytest.mark.parametrize("name", list(FUNCS))
def test_float_c_tracks_double_reference(name, build, data):
    args32 = [a.astype(np.float32) for a in data[name]]
    got, status = call_c(getattr(build["flt"], f"heli3dof_f32_{name}"), FUNCS[name][1], *args32,
                         dtype=np.float32)
    assert got.dtype == np.float32 and np.all(status == 0)
    exact = getattr(rn, name)(*[a.astype(np.float64) for a in args32])  # same inputs, in double
    err = assert_close(got, exact, TOL_F32[name])
    assert err > 1e-9  # it really ran in float (a double evaluation would be ~1e-13)
    if name in ("controller", "plant"):  # no worse than the hand-written float reference
        ref32, _ = call_c(getattr(build["ref"], f"ref_f32_{name}"), FUNCS[name][1], *args32,
                          dtype=np.float32)
        assert err <= 10 * rel_err(ref32, exact).max()


# ---------------------------------------------------------------- status codes and bad inputs

def bad_batch(dtype=np.float64):
    """Rows covering every status code; returns x, ref, p, expected status."""
    huge = 1e308 if dtype == np.float64 else 3e38  # finite, but k3 * e3 overflows
    x0, ref0, p0 = (a[0] for a in random_inputs(np.random.default_rng(11), 1))
    rows, expected = [], []

    def add(status, x=(), ref=(), p=()):
        x1, ref1, p1 = x0.copy(), ref0.copy(), p0.copy()
        for arr, changes in ((x1, x), (ref1, ref), (p1, p)):
            for i, v in changes:
                arr[i] = v
        rows.append((x1, ref1, p1))
        expected.append(status)

    add(0)
    for bad in (np.nan, np.inf, -np.inf):
        for i in range(6):
            add(1, x=[(i, bad)])
        for i in range(10):
            add(1, ref=[(i, bad)])
        for i in range(9):
            add(1, p=[(i, bad)])
    add(1, x=[(4, np.pi / 2)], p=[(2, 0.0), (8, np.nan)])   # non-finite is checked first
    add(2, x=[(4, np.pi / 2)])                              # cos phi = 0
    add(2, x=[(4, -np.pi / 2)])
    add(2, x=[(4, np.pi / 2 + 5e-3)])                       # |cos phi| < COS_PHI_MIN
    add(4, ref=[(7, -p0[1])])                               # tb2 + Om2 = 0 < A_MIN
    add(4, ref=[(7, -p0[1] - 20.0)])
    add(6, x=[(4, -np.pi / 2)], ref=[(7, -p0[1] - 1.0)])
    add(8, p=[(2, 0.0)])                                    # eps1 = 0
    add(8, p=[(2, -0.5)], x=[(4, np.pi / 2)])               # eps1 < 0 wins over the guards
    # outside the range rule (params_check's) but eps1 > 0: the status of the per-call
    # checks and finite outputs. eps1 = 1e-160 makes k1/eps1^2 overflow (16); eps1 = 1e200
    # with theta = 1e300, k1 = 2e100 gives k1/eps1^2 = 0 (finite, status 0)
    tiny, giant, far = (1e-160, 1e200, 1e300) if dtype == np.float64 else (1e-30, 1e30, 1e36)
    add(16, p=[(2, tiny)])
    add(0, p=[(2, giant), (3, 2e100 if dtype == np.float64 else 2e30)], x=[(2, far)])
    add(0, p=[(2, 0.99e-4)])
    add(0, p=[(2, 1.01e4)])
    for k in range(3, 9):                                   # a gain outside (0, 1e12]
        add(0, p=[(k, 0.0)])
        add(0, p=[(k, -1.0)])
        add(0, p=[(k, 2e12)])
    add(0, p=[(2, 1e-4)])                                   # the range ends are valid
    add(0, p=[(2, 1e4), (3, 1e12), (8, 1e12)])
    add(16, x=[(0, huge)], p=[(5, 10.0)])                   # huge finite input overflows
    add(16, ref=[(4, -huge)], p=[(5, 10.0)], x=[(0, huge)])
    add(18, x=[(0, huge), (4, np.pi / 2)], p=[(5, 10.0)])
    x, ref, p = (np.array(a, dtype=dtype) for a in zip(*rows))
    return x, ref, p, np.array(expected)


@pytest.mark.parametrize("prec", ["double", "float"])
def test_controller_status_codes_and_outputs(prec, build):
    dtype = np.float64 if prec == "double" else np.float32
    lib, fn = (build["dbl"], "heli3dof_controller") if prec == "double" else (build["flt"], "heli3dof_f32_controller")
    x, ref, p, expected = bad_batch(dtype)
    u, status = call_c(getattr(lib, fn), 2, x, ref, p, dtype=dtype)
    np.testing.assert_array_equal(status, expected)
    zero = (expected & (gen.E_NONFINITE | gen.E_PARAM | gen.E_OVERFLOW)) != 0
    assert np.all(u[zero] == 0.0), "outputs must be set to 0 for status bits 1, 8, 16"
    assert np.all(np.isfinite(u)), "outputs must always be finite"
    # the hand-written C gives the same status and, where valid, the same fallback values
    ref_fn = "ref_controller" if prec == "double" else "ref_f32_controller"
    u_ref, status_ref = call_c(getattr(build["ref"], ref_fn), 2, x, ref, p, dtype=dtype)
    np.testing.assert_array_equal(status_ref, expected)
    # guarded rows (c_safe = 1e-2, a_safe = 1e-2) amplify roundoff by up to ~1e7 (see
    # TOL_GUARDED in test_codegen_python.py); measured 3.4e-15 (double), 3.6e-6 (float)
    tol = 1e-9 if prec == "double" else 1e-4
    assert_close(u[~zero], u_ref[~zero].astype(float), tol)
    if prec == "double":  # C status == generated Python status, row by row, same batch
        np.testing.assert_array_equal(status, gen.controller_status(x, ref, p))
        np.testing.assert_array_equal(status, rn.controller_status(x, ref, p))
        valid = ~zero & (gen.params_check(p) == gen.OK)      # the Python law raises on the rest
        assert_close(u[valid], gen.controller(x[valid], ref[valid], p[valid]), 1e-9)


@pytest.mark.parametrize("prec", ["double", "float"])
def test_guards_switch_at_their_documented_thresholds(prec, build):
    """Bit 2 exactly where |cos phi| < 1e-2, bit 4 exactly where thb_c'' + Om2 < 1e-2
    (the hand-written values), a relative hair on either side."""
    dtype = np.float64 if prec == "double" else np.float32
    lib, fn = (build["dbl"], "heli3dof_controller") if prec == "double" else (build["flt"], "heli3dof_f32_controller")
    # float: phi rounds by ulp(1.57) = 1.2e-7 (cos by 1.2e-5 of 1e-2), a by ulp(0.5) = 6e-8
    hair = 1e-9 if prec == "double" else 1e-4
    x, ref, p = (np.tile(a[0], (4, 1)) for a in random_inputs(np.random.default_rng(15), 1))
    x[:2, 4] = np.arccos(1e-2 * np.array([1 - hair, 1 + hair]))     # |cos phi| just below, above
    p[:, 1] = 0.5
    ref[2:, 7] = 1e-2 * np.array([1 - hair, 1 + hair]) - 0.5       # a just below, above
    _, status = call_c(getattr(lib, fn), 2, x.astype(dtype), ref.astype(dtype), p.astype(dtype), dtype=dtype)
    np.testing.assert_array_equal(status, [2, 0, 4, 0])


@pytest.mark.parametrize("prec", ["double", "float"])
def test_parameter_range_corners_neither_overflow_nor_flip_sign(prec, build):
    """Near the corners of the valid range (eps1 = 2^-13 or 2^13, every gain 2^-20 or 2^39:
    powers of 2, the same number in float and double), k/eps1^2 lies in [1e-14, 1e20]: no
    overflow, no underflow to 0, the same u as the hand-written reference in double."""
    dtype = np.float64 if prec == "double" else np.float32
    lib, fn = (build["dbl"], "heli3dof_controller") if prec == "double" else (build["flt"], "heli3dof_f32_controller")
    x, ref, p = random_inputs(np.random.default_rng(14), 64)
    corners = np.array(np.meshgrid([2.0**-13, 2.0**13], [2.0**-20, 2.0**39], [2.0**-20, 2.0**39],
                                   indexing="ij")).reshape(3, -1).T
    p[:, 2] = np.resize(corners[:, 0], 64)
    p[:, 3:6] = np.resize(corners[:, 1], 64)[:, None]
    p[:, 6:] = np.resize(corners[:, 2], 64)[:, None]
    x, ref, p = (a.astype(dtype) for a in (x, ref, p))
    u, status = call_c(getattr(lib, fn), 2, x, ref, p, dtype=dtype)
    assert np.all(status == 0)
    exact = rn.controller(*[a.astype(np.float64) for a in (x, ref, p)])
    # the module's tolerances (relative to max(1, |u|), |u| up to ~1e20 here): the same
    # roundoff-times-condition argument; measured 6e-15 (double), 6.3e-6 (float)
    assert_close(u, exact, TOL if prec == "double" else TOL_F32["controller"])
    assert np.all(np.sign(u) == np.sign(exact))


@pytest.mark.parametrize("prec", ["double", "float"])
def test_plant_status_codes_and_outputs(prec, build):
    dtype = np.float64 if prec == "double" else np.float32
    lib, fn = (build["dbl"], "heli3dof_plant") if prec == "double" else (build["flt"], "heli3dof_f32_plant")
    big = 1.7e308 if prec == "double" else 3.4e38
    x0, _, p0 = (a[0] for a in random_inputs(np.random.default_rng(12), 1))
    u0 = np.array([3.0, -1.0])
    rows, expected = [(x0, u0, p0)], [0]
    for arg in range(3):
        for i in range(len(rows[0][arg])):
            for bad in (np.nan, np.inf, -np.inf):
                row = [v.copy() for v in rows[0]]
                row[arg][i] = bad
                rows.append(row), expected.append(1)
    row = [v.copy() for v in rows[0]]
    row[0][4], row[1][:], row[2][1] = 0.0, (big, 0.0), -big  # u_s cos phi - Om2 = 2 big
    rows.append(row), expected.append(16)
    x, u, p = zip(*rows)
    x, u, p = (np.array(a, dtype=dtype) for a in (x, u, p))
    xdot, status = call_c(getattr(lib, fn), 6, x, u, p, dtype=dtype)
    np.testing.assert_array_equal(status, expected)
    assert np.all(xdot[np.array(expected) != 0] == 0.0) and np.all(np.isfinite(xdot))
    if prec == "double":
        np.testing.assert_array_equal(status, gen.plant_status(x, u, p))


@pytest.mark.parametrize("prec", ["double", "float"])
def test_other_functions_reject_nonfinite_and_bad_eps(prec, build):
    dtype = np.float64 if prec == "double" else np.float32
    lib, pre = (build["dbl"], "heli3dof_") if prec == "double" else (build["flt"], "heli3dof_f32_")
    x0, _, p0 = (a[0] for a in random_inputs(np.random.default_rng(13), 1))
    cmd0 = np.linspace(-0.5, 0.5, 6)
    for name, args, eps_zero_status in (("flat_outputs", (x0, p0), 0), ("normal_form", (x0, cmd0, p0), 8),
                                        ("baseline", (x0, cmd0, p0), 8)):
        fn, m = getattr(lib, pre + name), FUNCS[name][1]
        cases, expected = [list(args)], [0]
        for a in range(len(args)):
            for bad in (np.nan, np.inf):
                case = [v.copy() for v in args]
                case[a][-1] = bad
                cases.append(case), expected.append(1)
        case = [v.copy() for v in args]
        case[-1][0] = 0.0  # epsilon = 0
        cases.append(case), expected.append(eps_zero_status)
        batch = [np.array(col, dtype=dtype) for col in zip(*cases)]
        out, status = call_c(fn, m, *batch, dtype=dtype)
        np.testing.assert_array_equal(status, expected, err_msg=name)
        assert np.all(np.isfinite(out)) and np.all(out[np.array(expected) != 0] == 0.0), name
        if prec == "double":
            np.testing.assert_array_equal(status, getattr(gen, f"{name}_status")(*batch), err_msg=name)


@pytest.mark.parametrize("prec", ["dbl", "flt"])
def test_null_argument_gives_status_and_writes_nothing(prec, build):
    """Every function tests its pointers first: NULL anywhere -> HELI3DOF_E_NULL, no crash;
    a valid output array is zeroed (outputs are always finite), a NULL one is not touched."""
    dtype = np.float64 if prec == "dbl" else np.float32
    prefix = "heli3dof_" if prec == "dbl" else "heli3dof_f32_"
    for name, (sizes, nout) in FUNCS.items():
        fn = getattr(build[prec], prefix + name)
        bufs = [np.ones(k, dtype=dtype) for k in sizes]
        out = np.full(nout, 7.0, dtype=dtype)
        ptrs = [b.ctypes.data for b in bufs] + [out.ctypes.data]
        for k in range(len(ptrs)):
            out[:] = 7.0
            args = ptrs[:k] + [None] + ptrs[k + 1:]
            assert fn(*args) == gen.E_NULL == 32, (name, k)
            np.testing.assert_array_equal(out, 7.0 if k == len(sizes) else 0.0)
