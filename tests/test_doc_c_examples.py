"""Every ```c block of the documentation compiles and runs under AddressSanitizer and UBSan.

A block is a fragment: :data:`HARNESS` gives each one what it leaves to its reader (the
declarations before it, the stubs of the board functions it calls, the calls after it)
and whether it is a file (top level) or a body (inside ``main``). A block that reads past
an array (a six-entry ``physical``, say) fails under ASan; a new block without a harness
fails the first test.
"""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

import heli3dof

REPO = Path(__file__).resolve().parents[1]
GEN = REPO / "generated" / "c"
DOCS = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md")), REPO / "firmware" / "README.md"]
BLOCKS = {(doc.relative_to(REPO).as_posix(), i): code for doc in DOCS
          for i, code in enumerate(re.findall(r"^```c\n(.*?)^```", doc.read_text(), re.M | re.S))}

P = "{" + ", ".join(repr(float(v)) for v in heli3dof.LAB_P) + "}"
STATE = ("double x[6] = {0.1, 0.0, 0.05, 0.0, 0.02, 0.0}, ref[10] = {0}, u[2];\n"
         f"double p[9] = {P};\n")
CONTROLLERS = STATE + ("double xi[2] = {1.3, 0.0}, xi_dot[2], z[2] = {0}, z_dot[2], u_applied[2] = {1.3, 0};\n"
                       f"double p_int[11] = {P[:-1]}, 0.5, 0.5}};\n"
                       "double physical[9] = HELI3DOF_LAB_PHYSICAL, F[2], u_a[2];\n")
#: (doc, block) -> (kind, text before the block, text after it, sources it calls); a body's
#: stubs of the functions it calls are in STUBS
HARNESS = {
    ("README.md", 0): ("body", "", "(void)status; (void)u;", ["controller", "params_check"]),
    ("docs/c.md", 0): ("body", STATE, "(void)status;", ["controller", "params_check"]),
    ("docs/c.md", 1): ("body", "double u[2] = {1.3, 0.1};", "(void)status; (void)status_v; (void)F; (void)V;",
                       ["thrusts", "voltages"]),
    ("docs/c.md", 2): ("body", "double y[3] = {0.0, 0.05, 0.0}, setpoint[2] = {1.0, 0.3}, "
                       f"u_prev[2] = {{1.3, 0.0}}, p[9] = {P}, physical[9] = HELI3DOF_LAB_PHYSICAL;",
                       "(void)V;", ["estimator_init", "estimator_update", "reference_update",
                                    "controller", "voltages"]),
    ("docs/c.md", 3): ("body", CONTROLLERS.replace("double p[9]", "double p[10]").replace(
                           f"{P};\n", f"{P[:-1]}, 1.0}};\n", 1), "(void)status; (void)status2; (void)status3;",
                       ["dynext_controller", "integral_controller", "integral_antiwindup"]),
    ("docs/comparison-controllers.md", 0): (
        "body", CONTROLLERS.replace("double p[9] = " + P, "double p[11] = " + P[:-1] + ", 0.5, 0.5}"), "",
        ["integral_controller", "thrusts", "inputs_from_thrusts", "integral_antiwindup"]),
    ("docs/rig-owner.md", 0): (
        "file", "#include <stdint.h>\nstatic int32_t enc_travel(void) { return 100; }\n"
                "static int32_t enc_elevation(void) { return 40; }\nstatic int32_t enc_pitch(void) { return 0; }\n"
                "static void count_saturation(void) {}\nstatic void write_voltages(double a, double b) "
                "{ (void)a; (void)b; }\n",
        "int main(void) {\n    const double lab_p[9] = " + P + ", lab_phys[9] = HELI3DOF_LAB_PHYSICAL;\n"
        "    const double q_e[7] = {0.001, 2.0, 2.0, 2.0, 0.9, 0.1667, 0.005}, q_r[7] = {0.001, 0.2, 0.5, 0.5, 0.3, -0.48, 0.48};\n"
        "    for (int i = 0; i < 9; ++i) { p[i] = lab_p[i]; phys[i] = lab_phys[i]; }\n"
        "    for (int i = 0; i < 7; ++i) qe[i] = q_e[i];\n    for (int i = 0; i < 7; ++i) qr[i] = q_r[i];\n"
        "    const double sp[2] = {1.0, 0.3};\n    if (loop_start() != 0) return 1;\n"
        "    for (int k = 0; k < 100; ++k) tick(sp);\n    return 0;\n}\n",
        ["params_check", "estimator_init", "estimator_update", "reference_update", "controller",
         "lag_command", "flat_outputs", "voltages", "inputs_from_voltages"]),
    ("firmware/README.md", 0): (
        "file", "static void clear_timer_flag(void) {}\n"
                "static void read_state(float x[6]) { for (int i = 0; i < 6; ++i) x[i] = 0.01f * (float)i; }\n"
                "static void read_command(float r[10]) { for (int i = 0; i < 10; ++i) r[i] = 0.0f; }\n"
                "static void enter_safe_mode(void) {}\n"
                "static void set_thrusts(float a, float b) { (void)a; (void)b; }\n",
        "int main(void) {\n    if (!parameters_ok()) return 1;\n    TIM2_IRQHandler();\n    return 0;\n}\n",
        ["f32_controller", "f32_params_check"]),
}


STUBS = {("docs/c.md", 0): "static void refuse_parameters(void) {}"}


def test_every_c_block_has_a_harness():
    assert set(BLOCKS) == set(HARNESS)


@pytest.mark.parametrize("key", sorted(HARNESS), ids=[f"{d}#{i}" for d, i in sorted(HARNESS)])
def test_c_block_compiles_and_runs_under_address_sanitizer(key, tmp_path):
    if shutil.which("gcc") is None:
        pytest.skip("gcc is not installed")
    kind, before, after, funcs = HARNESS[key]
    code = BLOCKS[key]
    includes = [ln for ln in code.splitlines() if ln.startswith("#include")]
    body = "\n".join(ln for ln in code.splitlines() if not ln.startswith("#include"))
    head = ["#include <stdio.h>", '#include "heli3dof.h"', '#include "heli3dof_f32.h"', *includes]
    if kind == "body":
        text = "\n".join([*head, STUBS.get(key, ""), "int main(void) {", before, body, after,
                          "return 0;", "}", ""])
    else:
        text = "\n".join([*head, before, body, after])
    src = tmp_path / "block.c"
    src.write_text(text)
    srcs = [str(GEN / (f"heli3dof_{f}.c")) for f in funcs]
    exe = tmp_path / "block"
    built = subprocess.run(["gcc", "-std=c11", "-g", "-Wall", "-Werror", "-Wno-unused-function",
                            "-Wno-unused-variable", "-Wno-unused-but-set-variable",
                            "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
                            f"-I{GEN}", str(src), *srcs, "-lm", "-o", str(exe)],
                           capture_output=True, text=True)
    assert built.returncode == 0, built.stderr + "\n" + text
    ran = subprocess.run([str(exe)], capture_output=True, text=True)
    assert ran.returncode == 0, ran.stderr
