"""The emitted float C on an emulated Cortex-M4F, and the same loop on the host.

Runs the firmware targets of firmware/firmware.mk from the repository root and
asserts on the figures they print. The law-independent oracle is
studies/reference/ref_loop.c, the same scenario written by hand around the
hand-written controller: the generated double loop must equal it to print
precision, the float runs must stay within float tolerance of it, and the
tracking errors must reach levels the printed law does not. Skips, with the reason, where the ARM
toolchain, QEMU or the sanitizers are missing; .ci/run installs them and sets
HELI3DOF_REQUIRE_FIRMWARE=1 so that in CI a missing tool fails instead.
"""
import importlib.util
import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GEN = ROOT / os.environ.get("FW_GEN", "generated/c")
BUILD = ROOT / os.environ.get("FW_BUILD", "build/firmware")
_spec = importlib.util.spec_from_file_location("pil_compare", ROOT / "firmware" / "pil_compare.py")
pil_compare = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pil_compare)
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


def make(target, *variables):
    """Runs `make target [VAR=value ...]`; returns (exit code, its summary line "target: ...",
    full output)."""
    r = subprocess.run(["make", "--no-print-directory", target, *variables], cwd=ROOT,
                       capture_output=True, text=True, timeout=600)
    out = r.stdout + r.stderr
    lines = [ln for ln in out.splitlines() if ln.startswith(target + ": ")]
    return r.returncode, (lines[-1] if lines else ""), out


def figure(line, name):
    m = re.search(re.escape(name) + r"=([-+0-9.eE]+)", line)
    assert m, f"{name} missing from: {line}"
    return float(m.group(1))


# Tracking errors of the flat outputs at t = 40 s, measured on this scenario (1 kHz, u held
# over each step): the law leaves e_psib = -5.8e-8 rad in double (the zero-order hold) and
# 2.6e-8 in float, e_thb = -8.1e-10 in double and -2.1e-6 in float (the float offset that
# pil_compare.py explains). The printed law (+2 phi'^2 tan phi) leaves e_psib = 9.8e-7
# (double), 8.2e-7 (float); u_d off by 1 % leaves -5.3e-6. 3e-7 rad separates them.
TOL_E_PSIB = 3e-7
TOL_E_THB = {"double": 1e-8, "float": 1e-5}


# The comparison laws on the same scenario (firmware/loop.c), tracked independently of
# either law: the flat-output errors psib - psib_c, thb - thb_c (Eqs. 11-12 from the sampled
# psi, theta, phi, against the analytic command), largest over the samples of t >= 30 s.
# Measured (double; float): dynext 6.2e-8, 1.0e-7 rad (the hold and the forward-Euler xi);
# 3.7e-6, 8.4e-6 (the float offsets of pil_compare.py through the fourth-order pitch chain).
# integral 1.1e-8, 6.0e-11; 1.1e-6, 8.0e-7. Each bound is 3-10 times the measured figure,
# below what a wrong law leaves in double: u_d off by 1 % gives 9.0e-6 rad in yaw under
# dynext and 1.0e-6 under the integral law (which rejects most of it); u_s off by 1 % gives
# 1.8e-2 rad in pitch under dynext and 1.7e-9 under the integral law.
TRACK_FROM = 30.0
TOL_TRACK = {("dynext", "double"): (3e-7, 1e-6), ("dynext", "float"): (3e-5, 5e-5),
             ("integral", "double"): (1e-7, 5e-10), ("integral", "float"): (1e-5, 1e-5)}
EPSILON = 0.05  # the scenario's epsilon (firmware/loop.c)


def tracking_errors(rows):
    """Largest |psib - psib_c|, |thb - thb_c| over the samples from TRACK_FROM on."""
    e_psib = e_thb = 0.0
    for t, psi, theta, phi, *_ in rows:
        if t >= TRACK_FROM - 1e-9:
            e_psib = max(e_psib, abs(psi - EPSILON * math.sin(phi)
                                     - math.pi / 2 * math.sin(math.pi * t / 20)))
            e_thb = max(e_thb, abs(theta + EPSILON * math.cos(phi)
                                   - math.pi / 9 * (1 + math.sin(math.pi * t / 40))))
    return e_psib, e_thb


def check_comparison_tracking(path, precision):
    """Under each comparison law the printed run is complete, OK and tracks."""
    laws, done, _ = pil_compare.parse(path)
    for law in ("dynext", "integral"):
        rows, final = laws[law]
        assert done and final[2] == 0 and len(rows) == pil_compare.SAMPLES, (law, path)
        e = tracking_errors(rows)
        tol = TOL_TRACK[law, precision]
        assert e[0] < tol[0] and e[1] < tol[1], (law, precision, e, tol)


def check_comparison_laws(out, label, path):
    """The comparison laws' float-vs-double summary lines PASS, and the float run tracks."""
    for law in ("dynext", "integral"):
        (line,) = [ln for ln in out.splitlines() if ln.startswith(f"{label}-{law}: ")]
        assert " PASS " in line, line
    check_comparison_tracking(path, "float")


def check_loop_summary(line):
    """PASS, the per-sample errors under the stated tolerances, tracking converged."""
    assert " PASS " in line, line
    tol_angle, tol_input = re.findall(r"tol=([0-9.e+-]+)", line)
    for name in ("max|dpsi|", "max|dtheta|", "max|dphi|"):
        assert figure(line, name) <= float(tol_angle), line
    for name in ("max|du_s|", "max|du_d|"):
        assert figure(line, name) <= float(tol_input), line
    # Fig. 6: the tracking errors of the float run have converged by t = 40 s.
    assert abs(figure(line, "e_psib")) < TOL_E_PSIB, line
    assert abs(figure(line, "e_thb")) < TOL_E_THB["float"], line


def compare_runs(reference, candidate, *tolerances):
    """pil_compare.py on two printed runs; returns its summary line."""
    r = subprocess.run([sys.executable, str(ROOT / "firmware" / "pil_compare.py"), *tolerances,
                        str(reference), str(candidate)], capture_output=True, text=True)
    assert r.stdout.startswith("pil: "), r.stdout + r.stderr
    return r.stdout.strip()


@pytest.fixture(scope="module")
def reference_run():
    """The hand-written oracle of the loop (studies/reference/ref_loop.c: ref_controller,
    ref_plant, its own commands and RK4), built with gcc and run; the path of its output."""
    need("gcc")
    out = BUILD / "host"
    out.mkdir(parents=True, exist_ok=True)
    ref_dir = ROOT / "studies" / "reference"
    exe = out / "ref_loop"
    subprocess.run(["gcc", "-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", f"-I{ref_dir}",
                    str(ref_dir / "ref_loop.c"), str(ref_dir / "ref_controller.c"), "-lm", "-o",
                    str(exe)], check=True, capture_output=True, text=True)
    path = BUILD / "pil_reference.txt"
    with open(path, "w") as f:
        subprocess.run([str(exe)], check=True, stdout=f)
    return path


def final_errors(path):
    line = [ln for ln in path.read_text().splitlines() if ln.startswith("FINAL ")][-1]
    e_psib, e_thb, status = line.split()[1:]
    assert int(status) == 0, line
    return float(e_psib), float(e_thb)


def check_against_reference(reference_run, candidate):
    """A float run against the hand-written double oracle, with pil_compare.py's float
    tolerances (its argument: float roundoff of one law against double; the oracle equals
    the generated double loop to print precision, below)."""
    check_loop_summary(compare_runs(reference_run, candidate))


def test_host_double_loop_matches_hand_written_reference(reference_run):
    """The generated double loop (firmware/loop.c) against an oracle that shares none of its
    code. Both are double, the same law in a different order: roundoff ~1e-15 per step in a
    stable loop, measured max 1e-15 rad and 0 in u at the 10 printed digits. The tolerances
    (1e-9 rad, 1e-8 in u) are ~1e5 above that and far below the printed law's departure
    (1e-3 rad in psi) or a 1 % error in u_d (2.3e-4 rad)."""
    need("gcc")
    rc, _, out = make(str((BUILD / "host" / "pil_double").relative_to(ROOT)))
    assert rc == 0, out
    double = BUILD / "pil_double_vs_reference.txt"
    with open(double, "w") as f:
        subprocess.run([str(BUILD / "host" / "pil_double")], check=True, stdout=f)
    line = compare_runs(reference_run, double, "--tol-angle", "1e-9", "--tol-input", "1e-8")
    assert " PASS " in line, line
    for path in (double, reference_run):    # both track: the oracle is a working law too
        e_psib, e_thb = final_errors(path)
        assert abs(e_psib) < TOL_E_PSIB and abs(e_thb) < TOL_E_THB["double"], (path.name, e_psib, e_thb)
    check_comparison_tracking(double, "double")  # the comparison laws of the same loop


def test_pil_qemu_matches_host_double_and_hand_written_reference(reference_run):
    need("arm-none-eabi-gcc", "qemu-system-arm", "gcc")
    rc, line, out = make("firmware-pil")
    assert rc == 0 and line, out
    check_loop_summary(line)
    seconds = float(re.search(r"\(qemu ([0-9.]+) s\)", line).group(1))
    assert seconds < 120, line
    arm = (BUILD / "pil_arm.txt").read_text()
    assert arm.split("\nLAW ")[0].count("\nS ") == 401 and "\nDONE" in arm
    check_against_reference(reference_run, BUILD / "pil_arm.txt")
    check_comparison_laws(out, "firmware-pil", BUILD / "pil_arm.txt")


#: the C dialects of the ARM build (FW_STD): ISO C, and GNU C where GCC contracts to FMA
STDS = {"c11": BUILD, "gnu11": BUILD.with_name(BUILD.name + "-gnu11")}


@pytest.mark.parametrize("std", STDS)
def test_size_no_heap_no_double(std):
    need("arm-none-eabi-gcc", "arm-none-eabi-nm")
    build = STDS[std]
    rc, line, out = make("firmware-size", f"FW_STD={std}", f"FW_BUILD={build}")
    assert rc == 0 and line, out
    assert " PASS " in line, line
    assert figure(line, "flash") < FLASH_BUDGET, line
    assert figure(line, "bss") == 0 and figure(line, "data") == 0, line
    assert "heap=none" in line and "double=none" in line, line
    for law in ("dynext", "integral"):  # the comparison controllers, each with the plant
        (cmp_line,) = [ln for ln in out.splitlines() if ln.startswith(f"firmware-size-{law}: ")]
        assert " PASS " in cmp_line and "heap=none" in cmp_line and "double=none" in cmp_line
        assert figure(cmp_line, "flash") < FLASH_BUDGET and figure(cmp_line, "bss") == 0, cmp_line
    # Independently of the report: what the objects leave undefined.
    objs = [build / "arm" / f"heli3dof_f32_{f}.o" for f in ("controller", "plant")]
    undefined = subprocess.run(["arm-none-eabi-nm", "-u", *objs], check=True,
                               capture_output=True, text=True).stdout.split()
    assert not [s for s in undefined if FORBIDDEN.match(s)], undefined
    # FW_STD reached the compiler: only GNU C fuses multiply-adds (in the one-path plant)
    dis = subprocess.run(["arm-none-eabi-objdump", "-d", *objs], check=True,
                         capture_output=True, text=True).stdout
    assert (len(re.findall(r"\svf[mn]+[as]\.f32\s", dis)) > 0) == (std == "gnu11"), std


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
    r = subprocess.run([sys.executable,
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


def test_host_float_loop_under_asan_ubsan(tmp_path, reference_run):
    need("gcc")
    problem = sanitizer_problem(tmp_path)
    if problem:
        unavailable(f"firmware: gcc -fsanitize=address,undefined {problem}")
    rc, line, out = make("firmware-san")
    assert rc == 0 and line, out
    check_loop_summary(line)
    check_against_reference(reference_run, BUILD / "pil_float_san.txt")
    check_comparison_laws(out, "firmware-san", BUILD / "pil_float_san.txt")
    assert "runtime error" not in out and "AddressSanitizer" not in out, out
