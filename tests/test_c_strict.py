"""Every emitted C file compiles warning-free under a firmware review's strict flags.

The review's set: Cortex-M4F, hard-float, newlib's headers, ``-Wall -Wextra
-Wdouble-promotion -Wfloat-equal -Wconversion -Werror`` (no double in the float files,
no floating-point equality, no implicit narrowing), with clang (whose newlib
``isfinite`` fallback promotes to double) and with arm-none-eabi-gcc in ISO C and in
GNU C mode (where gcc contracts to fused multiply-add). Skipped where a compiler is
missing; .ci/run installs both.
"""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

C_DIR = Path(__file__).resolve().parents[1] / "generated" / "c"
NEWLIB = Path("/usr/lib/arm-none-eabi/include")
TARGET = ["-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard", "-O2"]
STRICT = ["-Wall", "-Wextra", "-Wdouble-promotion", "-Wfloat-equal", "-Wconversion", "-Werror"]
COMPILERS = {
    "clang-newlib": (["clang", "--target=arm-none-eabi", "-std=c99", "-isystem", str(NEWLIB)],
                     "clang"),
    "gcc-iso": (["arm-none-eabi-gcc", "-std=c99"], "arm-none-eabi-gcc"),
    "gcc-gnu": (["arm-none-eabi-gcc", "-std=gnu11"], "arm-none-eabi-gcc"),
}
FLOAT_FILES = sorted(C_DIR.glob("heli3dof_f32_*.c"))


@pytest.mark.parametrize("compiler", sorted(COMPILERS))
def test_float_files_compile_under_strict_warnings(compiler, tmp_path):
    cmd, tool = COMPILERS[compiler]
    if shutil.which(tool) is None or (compiler == "clang-newlib" and not NEWLIB.is_dir()):
        pytest.skip(f"{tool} (and newlib headers) not installed")
    assert len(FLOAT_FILES) >= 20
    failures = []
    for src in FLOAT_FILES:
        run = subprocess.run([*cmd, *TARGET, *STRICT, "-I", str(C_DIR), "-c", str(src),
                              "-o", str(tmp_path / (src.stem + ".o"))],
                             capture_output=True, text=True, check=False)
        if run.returncode != 0:
            failures.append(f"{src.name}: {run.stderr.strip().splitlines()[0]}")
    assert not failures, "\n".join(failures)
