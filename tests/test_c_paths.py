"""The fast and the general path of every generated function with a fast path agree bit
for bit (statuses and outputs), also when the compiler contracts to fused multiply-add.

Each library is built twice: as shipped, and with ``-DHELI3DOF_TEST_GENERAL_PATH=1``
(every call goes through the general path). Both are built with ``-std=c99 -O2`` and
with ``-std=gnu11 -O3 -march=native -ffp-contract=fast`` (GNU C contracts by default;
the generated files turn contraction off). The fuzz set mixes nominal rows, rows at the
guards, huge and tiny magnitudes, invalid ``eps1`` and the rows of issue 21 (the
Jacobian's ``du_dx[10]`` and a float overflow that contraction used to hide).
"""
import ctypes
import re
import shutil
import subprocess

import numpy as np
import pytest

import generated as gen

from tests.conftest import CDIR

FAST_FUNCTIONS = sorted(p.stem.removeprefix("heli3dof_") for p in CDIR.glob("heli3dof_*.c")
                        if "_general_(" in p.read_text() and "_f32_" not in p.name)
_PROTO = re.compile(r"^int heli3dof_(\w+)\((.*)\);$", re.M)
BUILDS = {"c99": ("-std=c99", "-O2"),
          "gnu-fma": ("-std=gnu11", "-O3", "-march=native", "-ffp-contract=fast")}
N = 100_000
_h = float.fromhex
ISSUE_ROWS = {"x": [(0, 0, 0, 0, 0.1, 2), (0, 0, 0, 0, _h("-0x1.190766p-1"), 1)], "ref": [0, 0],
              "p": [(0.1, 1, 0.1, 1, 2, 1, 4, 6, 4),
                    (_h("-0x1.e17b84p+122"), 1, _h("0x1.004afcp-2"), _h("0x1.0b1066p+1"),
                     0.5, 1, 1, 1, 1)]}


def _signatures(real):
    header = (CDIR / ("heli3dof.h" if real == "double" else "heli3dof_f32.h")).read_text()
    out = {}
    for name, args in _PROTO.findall(header.replace("heli3dof_f32_", "heli3dof_")):
        if name in FAST_FUNCTIONS:
            out[name] = [(c == "const ", n, int(k)) for c, n, k in
                         re.findall(rf"(const )?{real} (\w+)\[(\d+)\]", args)]
    return out


def _batch_source(real, prefix, sigs):
    lines = [f'#include "{prefix[:-1]}.h"' if real == "double" else '#include "heli3dof_f32.h"']
    for name, args in sigs.items():
        params = ", ".join(f"{'const ' if c else ''}{real} *{n}" for c, n, _ in args)
        call = ", ".join(f"{n} + k * {size}" for _, n, size in args)
        lines.append(f"void batch_{name}(long n, {params}, int *st)\n{{\n  long k;\n"
                     f"  for (k = 0; k < n; ++k) st[k] = {prefix}{name}({call});\n}}")
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def libs(tmp_path_factory):
    if shutil.which("gcc") is None:
        pytest.skip("gcc not found")
    tmp = tmp_path_factory.mktemp("paths")
    out = {}
    for real, prefix in (("double", "heli3dof_"), ("float", "heli3dof_f32_")):
        sigs = _signatures(real)
        drv = tmp / f"batch_{real}.c"
        drv.write_text(_batch_source(real, prefix, sigs))
        srcs = [str(CDIR / f"{prefix}{n}.c") for n in sigs] + [str(drv)]
        for build, flags in BUILDS.items():
            for path, define in (("fast", []), ("general", ["-DHELI3DOF_TEST_GENERAL_PATH=1"])):
                so = tmp / f"{real}_{build}_{path}.so"
                subprocess.run(["gcc", *flags, "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC",
                                *define, f"-I{CDIR}", *srcs, "-lm", "-o", str(so)],
                               check=True, capture_output=True, text=True)
                out[real, build, path] = (ctypes.CDLL(str(so)), sigs)
    return out


def _fuzz(args, dtype, rng):
    """N rows per argument: nominal values, values at the guards, wild magnitudes."""
    arrays = []
    for is_input, name, size in args:
        if not is_input:
            arrays.append(np.zeros((N, size), dtype))
            continue
        a = rng.uniform(-3, 3, (N, size))
        wild = rng.random((N, size)) < 0.08
        hi = 300 if dtype == np.float64 else 36
        a[wild] = np.copysign(10.0 ** rng.uniform(-6, hi, wild.sum()), rng.uniform(-1, 1, wild.sum()))
        if name == "physical":     # the lab set, a wild entry in 8 % of the rows
            a = np.where(wild, a, np.tile(gen.LAB_PHYSICAL, (N, 1)))
        if name == "x":
            a[rng.random(N) < 0.05, 4] = np.pi / 2 + rng.uniform(-0.02, 0.02)  # the cos guard
        if name == "p":
            a[:, 2] = np.where(rng.random(N) < 0.05, rng.choice([0.0, -0.1]), np.abs(a[:, 2]))
        if name in ISSUE_ROWS:
            a[:2] = 0
            for i, row in enumerate(ISSUE_ROWS[name]):
                a[i, :min(size, np.size(row))] = np.ravel(row)[:size]
        arrays.append(a.astype(dtype))
    return arrays


def _run(lib, sigs, name, arrays):
    outs = [np.zeros_like(a) for a, (c, _, _) in zip(arrays, sigs[name]) if not c]
    it = iter(outs)
    ptrs = [a.ctypes.data if c else next(it).ctypes.data for a, (c, _, _) in zip(arrays, sigs[name])]
    st = np.zeros(N, np.intc)
    fn = getattr(lib, f"batch_{name}")
    fn.argtypes, fn.restype = [ctypes.c_long] + [ctypes.c_void_p] * (len(ptrs) + 1), None
    fn(N, *ptrs, st.ctypes.data)
    return st, outs


@pytest.mark.parametrize("build", sorted(BUILDS))
@pytest.mark.parametrize("real", ["double", "float"])
@pytest.mark.parametrize("name", FAST_FUNCTIONS)
def test_fast_and_general_paths_agree_bit_for_bit(libs, name, real, build):
    dtype = np.float64 if real == "double" else np.float32
    fast, sigs = libs[real, build, "fast"]
    general, _ = libs[real, build, "general"]
    arrays = _fuzz(sigs[name], dtype, np.random.default_rng(21))
    st_f, out_f = _run(fast, sigs, name, arrays)
    st_g, out_g = _run(general, sigs, name, arrays)
    assert (st_f == 0).mean() > 0.2 and (st_f != 0).any()      # both paths exercised
    bad = np.flatnonzero(st_f != st_g)
    assert bad.size == 0, f"{name} {real} {build}: status fast {st_f[bad[:3]]} general {st_g[bad[:3]]} at rows {bad[:3]}"
    for of, og in zip(out_f, out_g):
        diff = np.flatnonzero((of.view(np.uint8).reshape(N, -1) != og.view(np.uint8).reshape(N, -1)).any(1))
        assert diff.size == 0, f"{name} {real} {build}: outputs differ at rows {diff[:3]}: {of[diff[0]]} vs {og[diff[0]]}"


@pytest.mark.parametrize("real", ["double", "float"])
def test_contraction_leaves_results_unchanged(libs, real):
    """The GNU C build with FMA hardware and -ffp-contract=fast gives the ISO C results."""
    dtype = np.float64 if real == "double" else np.float32
    for name in FAST_FUNCTIONS:
        a, sigs = libs[real, "c99", "fast"]
        b, _ = libs[real, "gnu-fma", "fast"]
        arrays = _fuzz(sigs[name], dtype, np.random.default_rng(5))
        (sa, oa), (sb, ob) = _run(a, sigs, name, arrays), _run(b, sigs, name, arrays)
        assert (sa == sb).all(), name
        for x, y in zip(oa, ob):
            assert np.array_equal(x.view(np.uint8), y.view(np.uint8)), name
