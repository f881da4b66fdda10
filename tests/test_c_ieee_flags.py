"""Generated C refuses the compiler flags that break its IEEE checks, and keeps them otherwise.

Each emitted source finds NaN/Inf inputs with ``v * 0`` (NaN exactly for a
non-finite v) and overflowed results with ``isfinite``. Measured with the
driver below (gcc 12, clang 14): under ``-ffinite-math-only`` (and
``-ffast-math``, ``-Ofast``) a NaN input returns status 0 and a NaN output;
under gcc's ``-fno-signed-zeros`` (also implied by ``-funsafe-math-optimizations``
and effective ``-fassociative-math``) ``v * 0`` folds to 0 and a NaN input is
reported as an overflow. The compilers announce those flags by predefined
macros (``gcc -dM -E -x c /dev/null FLAG``), and every generated file turns
them into an ``#error`` naming the flag. Flags a compiler does not announce
must leave the checks intact, which the driver verifies by running.
"""
import os
import re
import shutil
import subprocess

import pytest

from tests.conftest import REPO

CDIR = REPO / "generated" / "c"
SOURCES = sorted(CDIR.glob("*.c"))
ARM = "arm-none-eabi-gcc"

# flags -> text the #error must contain (the flag the user passed, or the one it implies)
GCC_REFUSED = {
    "-ffast-math": "-ffast-math", "-Ofast": "-Ofast", "-ffinite-math-only": "-ffinite-math-only",
    "-fno-signed-zeros": "-fno-signed-zeros",
    "-fassociative-math -fno-signed-zeros -fno-trapping-math": "-fassociative-math",
    "-funsafe-math-optimizations": "-funsafe-math-optimizations",
}
CLANG_REFUSED = {f: GCC_REFUSED[f] for f in ("-ffast-math", "-Ofast", "-ffinite-math-only")}
# Flags with no predefined macro: the build must work and the checks must still hold.
# gcc ignores -fassociative-math alone ("disabled; other options take precedence").
ACCEPTED = {
    "gcc": ("-fassociative-math", "-freciprocal-math", "-fno-trapping-math"),
    "clang": ("-fno-signed-zeros", "-fassociative-math", "-funsafe-math-optimizations",
              "-freciprocal-math"),
}


def _compiler(cc):
    if shutil.which(cc) is None:
        if os.environ.get("HELI3DOF_REQUIRE_FIRMWARE") == "1":
            pytest.fail(f"{cc} not found (HELI3DOF_REQUIRE_FIRMWARE=1)")
        pytest.skip(f"{cc} not found")
    return cc


@pytest.mark.parametrize("cc, refused", [("gcc", GCC_REFUSED), ("clang", CLANG_REFUSED),
                                         (ARM, GCC_REFUSED)])
def test_every_source_refuses_flags_that_break_its_checks(cc, refused):
    _compiler(cc)
    assert len(SOURCES) >= 12
    for flags, named in refused.items():   # -E: the #error fires in the preprocessor, which
        # -Wfatal-errors then stops (per file: the #error comes before any #include)
        r = subprocess.run([cc, *flags.split(), "-Wfatal-errors", f"-I{CDIR}", "-E", *map(str, SOURCES)],
                           capture_output=True, text=True)
        errors = [ln for ln in r.stderr.splitlines() if re.search(r":\d+:\d+: (fatal )?error: ", ln)]
        assert r.returncode != 0, f"{cc} {flags}: accepted"
        for src in SOURCES:     # exactly one #error per file, naming the file and the flag
            mine = [ln for ln in errors if f"/{src.name}:" in ln]
            assert len(mine) == 1 and named in mine[0] and src.stem + ":" in mine[0], \
                f"{cc} {flags} {src.name}: {mine or r.stderr}"
    r = subprocess.run([cc, f"-I{CDIR}", "-O2", "-E", str(SOURCES[0]), "-o", os.devnull],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr          # and the plain build is not refused


DRIVER = r"""
#include <stdio.h>
#include "heli3dof.h"
#include "heli3dof_f32.h"
int main(void)
{
    volatile double zero = 0.0;
    double ref[10] = {0, 0, 0, 0, 0, 0.35, 0, 0, 0, 0}, u[2];
    double p[9] = {0.05, 1.3, 0.1, 1, 2, 1, 4, 6, 4}, big[9] = {0.05, 1.3, 0.1, 1, 2, 10, 4, 6, 4};
    double xn[6] = {0, 0, 0.3, 0, 0.1, 0}, xi[6] = {0, 0, 0.3, 0, 0.1, 0}, xo[6] = {1e308, 0, 0.3};
    float rf[10] = {0, 0, 0, 0, 0, 0.35f, 0, 0, 0, 0}, uf[2];
    float pf[9] = {0.05f, 1.3f, 0.1f, 1, 2, 1, 4, 6, 4}, bigf[9] = {0.05f, 1.3f, 0.1f, 1, 2, 10, 4, 6, 4};
    float xnf[6] = {0, 0, 0.3f, 0, 0.1f, 0}, xif[6] = {0, 0, 0.3f, 0, 0.1f, 0}, xof[6] = {3e38f, 0, 0.3f};
    xn[0] = zero / zero; xi[1] = 1.0 / zero; xnf[0] = (float)(zero / zero); xif[1] = (float)(1.0 / zero);
    printf("%d %d %d", heli3dof_controller(xn, ref, p, u), heli3dof_controller(xi, ref, p, u),
           heli3dof_controller(xo, ref, big, u));
    printf(" %d %d %d", heli3dof_f32_controller(xnf, rf, pf, uf),
           heli3dof_f32_controller(xif, rf, pf, uf), heli3dof_f32_controller(xof, rf, bigf, uf));
    printf(" %d\n", heli3dof_plant(xn, u, p, xo));
    return 0;
}
"""
# NaN, Inf -> E_NONFINITE (1); huge finite input -> E_OVERFLOW (16); for double and float
EXPECTED = "1 1 16 1 1 16 1"


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_checks_hold_under_flags_that_are_not_refused(cc, tmp_path):
    _compiler(cc)
    drv = tmp_path / "driver.c"
    drv.write_text(DRIVER)
    srcs = [str(CDIR / n) for n in ("heli3dof_controller.c", "heli3dof_f32_controller.c",
                                    "heli3dof_plant.c")]
    for flags in ("",) + ACCEPTED[cc]:
        exe = tmp_path / "driver"
        subprocess.run([cc, "-O2", *flags.split(), f"-I{CDIR}", str(drv), *srcs, "-lm", "-o", str(exe)],
                       check=True, capture_output=True, text=True)
        out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
        assert out.strip() == EXPECTED, f"{cc} -O2 {flags}: statuses {out.strip()}"


FENV_DRIVER = r"""
#include <fenv.h>
#include <math.h>
#include <stdio.h>
#include "heli3dof.h"
#include "heli3dof_f32.h"
/* handled singular cases: the cos guard, the thrust guard, eps1 = 0 and eps1 < 0 */
static const double X[4][6] = {{0, 0, 0.3, 0, 1.5707963267948966, 0}, {0, 0, 0.3, 0, 0.1, 0},
                               {0, 0, 0.3, 0, 0.1, 0}, {0, 0, 0.3, 0, 0.1, 0}};
int main(void)
{
    int k, bad = 0;
    for (k = 0; k < 4; ++k) {
        double ref[10] = {0, 0, 0, 0, 0, 0.35, 0, 0, 0, 0}, u[2], J[12];
        double p[9] = {0.05, 1.3, 0.1, 1, 2, 1, 4, 6, 4};
        float xf[6], rf[10], pf[9], uf[2], Jf[12];
        int i, st[4];
        if (k == 1) ref[7] = -1.3;
        if (k == 2) p[2] = 0.0;
        if (k == 3) p[2] = -0.1;
        for (i = 0; i < 6; ++i) xf[i] = (float)X[k][i];
        for (i = 0; i < 10; ++i) rf[i] = (float)ref[i];
        for (i = 0; i < 9; ++i) pf[i] = (float)p[i];
        feclearexcept(FE_ALL_EXCEPT);
        st[0] = heli3dof_controller(X[k], ref, p, u);
        st[1] = heli3dof_f32_controller(xf, rf, pf, uf);
        st[2] = heli3dof_controller_jacobian_x(X[k], ref, p, J);
        st[3] = heli3dof_f32_controller_jacobian_x(xf, rf, pf, Jf);
        if (fetestexcept(FE_DIVBYZERO | FE_INVALID)) bad |= 1 << k;
        printf("%d %d %d %d ", st[0], st[1], st[2], st[3]);
    }
    printf("%d\n", bad);
    return 0;
}
"""


@pytest.mark.parametrize("flags", [("-std=c99", "-O2"), ("-std=gnu11", "-O3", "-march=native")])
def test_handled_singular_cases_raise_no_divide_by_zero_or_invalid(tmp_path, flags):
    """The guards and eps1 <= 0 are tested before any division by what they guard."""
    _compiler("gcc")
    drv = tmp_path / "fenv.c"
    drv.write_text(FENV_DRIVER)
    srcs = [str(CDIR / f"heli3dof{p}_{n}.c") for p in ("", "_f32")
            for n in ("controller", "controller_jacobian_x")]
    exe = tmp_path / "fenv"
    subprocess.run(["gcc", *flags, "-frounding-math", f"-I{CDIR}", str(drv), *srcs, "-lm", "-o", str(exe)],
                   check=True, capture_output=True, text=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.split()
    assert out[:16] == ["2"] * 4 + ["4"] * 4 + ["8"] * 8, out      # the statuses of the cases
    assert out[16] == "0", f"flags raised in cases (bit k = case k): {out[16]}"


PHYS_DRIVER = r"""
#include <fenv.h>
#include <stdio.h>
#include "heli3dof.h"
#include "heli3dof_f32.h"
int main(void) {
    const double lab[9] = HELI3DOF_LAB_PHYSICAL, u[2] = {1.3, 0.2}, V[2] = {3.0, 3.0};
    const float uf[2] = {1.3f, 0.2f}, Vf[2] = {3.0f, 3.0f};
    int bad = 0;
    for (int k = 0; k < 7; ++k) {                  /* each length, inertia and K_f zero */
        double ph[9], out[2];
        float phf[9], outf[2];
        for (int i = 0; i < 9; ++i) { ph[i] = lab[i]; phf[i] = (float)lab[i]; }
        if (k == 4 || k == 5) continue;            /* F_min, F_max may be 0 */
        ph[k] = 0.0; phf[k] = 0.0f;
        feclearexcept(FE_ALL_EXCEPT);
        /* the voltage functions read all nine entries, the thrust functions six */
        int st = heli3dof_voltages(u, ph, out) & heli3dof_inputs_from_voltages(V, ph, out)
               & heli3dof_f32_voltages(uf, phf, outf) & heli3dof_f32_inputs_from_voltages(Vf, phf, outf);
        if (k < 6)
            st &= heli3dof_thrusts(u, ph, out) & heli3dof_inputs_from_thrusts(V, ph, out)
                & heli3dof_f32_thrusts(uf, phf, outf) & heli3dof_f32_inputs_from_thrusts(Vf, phf, outf);
        if (fetestexcept(FE_DIVBYZERO | FE_INVALID | FE_OVERFLOW)) bad |= 1 << k;
        printf("%d ", st & 8);
    }
    printf("%d\n", bad);
    return 0;
}
"""


def test_a_zero_physical_entry_is_refused_before_any_division(tmp_path):
    """physical with a zero length, inertia or K_f: E_PARAM from every thrust and voltage
    function, in both precisions, and no divide-by-zero flag (the fast path tests the
    parameter condition before its divisions)."""
    _compiler("gcc")
    drv = tmp_path / "phys.c"
    drv.write_text(PHYS_DRIVER)
    srcs = [str(CDIR / f"heli3dof{p}_{n}.c") for p in ("", "_f32")
            for n in ("voltages", "inputs_from_voltages", "thrusts", "inputs_from_thrusts")]
    exe = tmp_path / "phys"
    subprocess.run(["gcc", "-std=c99", "-O2", "-frounding-math", f"-I{CDIR}", str(drv), *srcs,
                    "-lm", "-o", str(exe)], check=True, capture_output=True, text=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.split()
    assert out[:5] == ["8"] * 5, out               # E_PARAM from every function, every case
    assert out[5] == "0", f"flags raised (bit k: physical[k] = 0): {out[5]}"


SETPOINT_DRIVER = r"""
#include <fenv.h>
#include <float.h>
#include <stdio.h>
#include "heli3dof.h"
#include "heli3dof_f32.h"
int main(void) {
    const double q[HELI3DOF_REFERENCE_NQ] = {0.001, 0.2, 0.5, 0.5, 0.3, -0.48, 0.48};
    const float qf[HELI3DOF_F32_REFERENCE_NQ] = {0.001f, 0.2f, 0.5f, 0.5f, 0.3f, -0.48f, 0.48f};
    double ref[10] = {0}, out[10], sp[2] = {DBL_MAX, -DBL_MAX};
    float reff[10] = {0}, outf[10], spf[2] = {FLT_MAX, -FLT_MAX};
    feclearexcept(FE_ALL_EXCEPT);
    int st = heli3dof_reference_update(ref, sp, q, out);
    int stf = heli3dof_f32_reference_update(reff, spf, qf, outf);
    printf("%d %d %d %.17g %.9g\n", st, stf, !!fetestexcept(FE_OVERFLOW | FE_INVALID), out[1],
           (double)outf[1]);
    return 0;
}
"""


def test_the_largest_set_point_overflows_nothing_in_the_command_generator(tmp_path):
    """A set-point of +-DBL_MAX / FLT_MAX: status 0, no overflow flag, the command's rate
    moving towards it (the error is clamped before it is scaled)."""
    _compiler("gcc")
    drv = tmp_path / "sp.c"
    drv.write_text(SETPOINT_DRIVER)
    exe = tmp_path / "sp"
    subprocess.run(["gcc", "-std=c99", "-O2", "-frounding-math", f"-I{CDIR}", str(drv),
                    str(CDIR / "heli3dof_reference_update.c"),
                    str(CDIR / "heli3dof_f32_reference_update.c"), "-lm", "-o", str(exe)],
                   check=True, capture_output=True, text=True)
    st, stf, flag, r1, r1f = subprocess.run([str(exe)], check=True, capture_output=True,
                                            text=True).stdout.split()
    assert (st, stf, flag) == ("0", "0", "0")
    assert float(r1) > 0.0 and float(r1f) > 0.0
