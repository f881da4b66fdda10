"""The emitted float C on an emulated Cortex-M4F, and the same loop on the host.

Runs the firmware targets of firmware/firmware.mk from the repository root and
asserts on the figures they print. Skips, with the reason, where the ARM
toolchain, QEMU or the sanitizers are missing; .ci/run installs them and sets
HELI3DOF_REQUIRE_FIRMWARE=1 so that in CI a missing tool fails instead.
"""
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GEN = ROOT / os.environ.get("FW_GEN", "generated/c")
BUILD = ROOT / os.environ.get("FW_BUILD", "build/firmware")
INSTALL = "apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"
FLASH_BUDGET = 4096

FORBIDDEN = re.compile(
    r"^(malloc|calloc|realloc|free|_malloc_r|_calloc_r|_realloc_r|_free_r|_?sbrk|_sbrk_r"
    r"|__aeabi_d\w+|__aeabi_\w+2d|__\w+df\d"
    r"|sin|cos|tan|atan2?|exp|log|pow|sqrt|fabs|fmax|fmin|copysign|floor|ceil|fmod)$")


def unavailable(reason):
    if os.environ.get("HELI3DOF_REQUIRE_FIRMWARE") == "1":
        pytest.fail(reason + " (HELI3DOF_REQUIRE_FIRMWARE=1)")
    pytest.skip(reason)


def need(*tools):
    missing = [t for t in ("make",) + tools if shutil.which(t) is None]
    if missing:
        unavailable(f"firmware: {', '.join(missing)} not found ({INSTALL})")
    if "arm-none-eabi-gcc" in tools:
        specs = subprocess.run(["arm-none-eabi-gcc", "-print-file-name=rdimon.specs"],
                               capture_output=True, text=True).stdout.strip()
        if not os.path.isabs(specs):
            unavailable(f"firmware: newlib (rdimon.specs) not found ({INSTALL})")
    if not (GEN / "heli3dof_f32.h").exists():
        unavailable(f"firmware: no generated C in {GEN} (run make derive)")


def make(target):
    """Runs `make target`; returns (exit code, its summary line "target: ...", full output)."""
    r = subprocess.run(["make", "--no-print-directory", target], cwd=ROOT,
                       capture_output=True, text=True, timeout=600)
    out = r.stdout + r.stderr
    lines = [ln for ln in out.splitlines() if ln.startswith(target + ": ")]
    return r.returncode, (lines[-1] if lines else ""), out


def figure(line, name):
    m = re.search(re.escape(name) + r"=([-+0-9.eE]+)", line)
    assert m, f"{name} missing from: {line}"
    return float(m.group(1))


def check_loop_summary(line):
    """PASS, the per-sample errors under the stated tolerances, tracking converged."""
    assert " PASS " in line, line
    tol_angle, tol_input = re.findall(r"tol=([0-9.e+-]+)", line)
    for name in ("max|dpsi|", "max|dtheta|", "max|dphi|"):
        assert figure(line, name) <= float(tol_angle), line
    for name in ("max|du_s|", "max|du_d|"):
        assert figure(line, name) <= float(tol_input), line
    # Fig. 6: the tracking errors have converged by t = 40 s.
    assert abs(figure(line, "e_psib")) < 1e-3 and abs(figure(line, "e_thb")) < 1e-3, line


def test_pil_qemu_matches_host_double():
    need("arm-none-eabi-gcc", "qemu-system-arm", "gcc")
    rc, line, out = make("firmware-pil")
    assert rc == 0 and line, out
    check_loop_summary(line)
    seconds = float(re.search(r"\(qemu ([0-9.]+) s\)", line).group(1))
    assert seconds < 120, line
    arm = (BUILD / "pil_arm.txt").read_text()
    assert arm.count("\nS ") == 401 and "\nDONE" in arm


def test_size_no_heap_no_double():
    need("arm-none-eabi-gcc", "arm-none-eabi-nm")
    rc, line, out = make("firmware-size")
    assert rc == 0 and line, out
    assert " PASS " in line, line
    assert figure(line, "flash") < FLASH_BUDGET, line
    assert figure(line, "bss") == 0 and figure(line, "data") == 0, line
    assert "heap=none" in line and "double=none" in line, line
    # Independently of the report: what the objects leave undefined.
    objs = [BUILD / "arm" / f"heli3dof_f32_{f}.o" for f in ("controller", "plant")]
    undefined = subprocess.run(["arm-none-eabi-nm", "-u", *objs], check=True,
                               capture_output=True, text=True).stdout.split()
    assert not [s for s in undefined if FORBIDDEN.match(s)], undefined


def test_size_report_catches_heap_and_double(tmp_path):
    need("arm-none-eabi-gcc", "arm-none-eabi-nm")
    src = tmp_path / "bad.c"
    src.write_text("#include <math.h>\n#include <stdlib.h>\n"
                   "void *grab(unsigned n) { return malloc(n); }\n"
                   "float bad(float x) { return (float)sin(x); }\n")
    obj = tmp_path / "bad.o"
    subprocess.run(["arm-none-eabi-gcc", "-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard",
                    "-mfpu=fpv4-sp-d16", "-O2", "-fstack-usage", "-c", str(src), "-o", str(obj)],
                   check=True, cwd=tmp_path)
    r = subprocess.run(["python3" if shutil.which("python3") else "python",
                        str(ROOT / "firmware" / "size_report.py"), str(obj)],
                       capture_output=True, text=True)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "FAIL" in r.stdout and "malloc" in r.stdout and "__aeabi_f2d" in r.stdout, r.stdout


def sanitizer_problem(tmp_path):
    """None when gcc builds and runs a program with ASan + UBSan, else why not."""
    src = tmp_path / "probe.c"
    src.write_text("int main(void) { return 0; }\n")
    exe = tmp_path / "probe"
    r = subprocess.run(["gcc", "-fsanitize=address,undefined", str(src), "-o", str(exe)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return "cannot build: " + (r.stderr.strip().splitlines() or ["?"])[-1]
    r = subprocess.run([str(exe)], capture_output=True, text=True)
    return None if r.returncode == 0 else "cannot run: " + r.stderr.strip()[-200:]


def test_host_float_loop_under_asan_ubsan(tmp_path):
    need("gcc")
    problem = sanitizer_problem(tmp_path)
    if problem:
        unavailable(f"firmware: gcc -fsanitize=address,undefined {problem}")
    rc, line, out = make("firmware-san")
    assert rc == 0 and line, out
    check_loop_summary(line)
    assert "runtime error" not in out and "AddressSanitizer" not in out, out
