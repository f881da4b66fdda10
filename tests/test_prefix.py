"""One prefix per plant: the C of two plants links into one program (``--prefix``)."""
import importlib.util
import subprocess
from pathlib import Path

import numpy as np
import pytest

from derive.__main__ import main as derive_main
from generated import controller as paper_controller
from tests.conftest import derived

REPO = Path(__file__).resolve().parents[1]

MAIN_C = r"""
#include <stdio.h>
#include "heli3dof.h"
#include "heli3dof_f32.h"
#include "rs.h"
#include "rs_f32.h"
int main(void) {
  const double x[6] = {0.1, -0.2, 0.3, 0.1, 0.2, -0.1};
  const double ref[10] = {0.5, 0.1, 0.0, 0.0, 0.0, 0.2, 0.0, 0.1, 0.0, 0.0};
  const double p9[9] = {0.05, 1.3, 0.5, 1, 2, 1, 4, 6, 4};
  const double p10[10] = {0.05, 1.3, 2.0, 0.5, 1, 2, 1, 4, 6, 4};
  float xf[6], rf[10], pf[10], uf[2];
  double u[2];
  int i, s;
  s = heli3dof_controller(x, ref, p9, u);
  printf("%d %.17g %.17g\n", s, u[0], u[1]);
  s = rs_controller(x, ref, p10, u);
  printf("%d %.17g %.17g\n", s, u[0], u[1]);
  for (i = 0; i < 6; ++i) xf[i] = (float) x[i];
  for (i = 0; i < 10; ++i) { rf[i] = (float) ref[i]; pf[i] = (float) p10[i]; }
  s = rs_f32_controller(xf, rf, pf, uf);
  printf("%d %.9g %.9g %d\n", s, uf[0], uf[1], RS_E_NONFINITE + HELI3DOF_E_NONFINITE);
  pf[4] = -1.0f;
  printf("%d %d %d\n", heli3dof_params_check(p9), rs_params_check(p10), rs_f32_params_check(pf));
  return 0;
}
"""


def _python_module(folder: Path):
    """The NumPy module emitted next to the C (``DIR/__init__.py``)."""
    spec = importlib.util.spec_from_file_location("rs_generated", folder / "__init__.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def rs_dir(tmp_path_factory) -> Path:
    """``python -m derive --plant roll_stiffness --prefix rs --out DIR`` (the command line as
    users call it), with the session's derivation of that plant instead of a second one."""
    out = tmp_path_factory.mktemp("rs")
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr("derive.__main__.run_derivation", lambda plant, log=None, order=None: derived(plant.name))
        assert derive_main(["--plant", "roll_stiffness", "--prefix", "rs", "--out", str(out)]) == 0
    return out


def test_every_name_carries_the_prefix(rs_dir):
    """Headers, sources, include guards and macros: nothing of the default prefix is left."""
    c = rs_dir / "c"
    assert sorted(p.name for p in c.glob("*.h")) == ["rs.h", "rs_f32.h"]
    assert all(p.name.startswith(("rs_", "rs.")) for p in c.iterdir())
    for path in c.iterdir():
        text = path.read_text()
        assert "heli3dof_" not in text and "HELI3DOF" not in text, path.name
    assert "#ifndef RS_H" in (c / "rs.h").read_text()
    assert "#ifndef RS_F32_H" in (c / "rs_f32.h").read_text()


def test_two_plants_link_into_one_program(rs_dir, tmp_path):
    """Both plants' controllers (and the float one) in one binary, each giving its own law."""
    main = tmp_path / "main.c"
    main.write_text(MAIN_C)
    gen = REPO / "generated" / "c"
    srcs = [gen / "heli3dof_controller.c", gen / "heli3dof_f32_controller.c",
            rs_dir / "c" / "rs_controller.c", rs_dir / "c" / "rs_f32_controller.c",
            gen / "heli3dof_params_check.c", rs_dir / "c" / "rs_params_check.c",
            rs_dir / "c" / "rs_f32_params_check.c"]
    exe = tmp_path / "two_plants"
    subprocess.run(["gcc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", f"-I{gen}",
                    f"-I{rs_dir / 'c'}", str(main), *map(str, srcs), "-o", str(exe), "-lm"],
                   check=True, capture_output=True, text=True)
    lines = [ln.split() for ln in subprocess.run([str(exe)], check=True, capture_output=True,
                                                 text=True).stdout.splitlines()]
    x = np.array([0.1, -0.2, 0.3, 0.1, 0.2, -0.1])
    ref = np.array([0.5, 0.1, 0.0, 0.0, 0.0, 0.2, 0.0, 0.1, 0.0, 0.0])
    u_paper = paper_controller(x, ref, [0.05, 1.3, 0.5, 1, 2, 1, 4, 6, 4])
    assert lines[0][0] == "0" and lines[1][0] == "0" and lines[2][0] == "0"
    np.testing.assert_allclose([float(v) for v in lines[0][1:]], u_paper, rtol=1e-14)
    u_rs = np.array([float(v) for v in lines[1][1:]])
    np.testing.assert_allclose(u_rs, _python_module(rs_dir).controller(
        x, ref, [0.05, 1.3, 2.0, 0.5, 1, 2, 1, 4, 6, 4]), rtol=1e-14)
    assert np.max(np.abs(u_rs - u_paper)) > 1e-2          # a different plant, a different law
    # float vs double of the same plant: relative 1e-5 covers float rounding through ~100 ops
    np.testing.assert_allclose([float(v) for v in lines[2][1:3]], u_rs, rtol=1e-5)
    assert lines[2][3] == "2"
    assert lines[3] == ["0", "0", "8"]                    # each plant's params_check, k1 < 0


def test_prefix_must_be_a_c_identifier(capsys):
    with pytest.raises(SystemExit) as exc:
        derive_main(["--prefix", "9bad-name", "--out", "/tmp/unused"])
    assert exc.value.code == 2
    assert "not a C identifier" in capsys.readouterr().err


def test_variant_documents_its_own_parameter_vector(rs_dir):
    """The roll-stiffness p has 10 entries (omega2 third): docstring, messages, header say so."""
    mod = _python_module(rs_dir)
    assert "    p (10): epsilon [1], Omega2 [rad/s^2], omega2 [rad/s^2], eps1 [s], k1 [1]" in mod.__doc__
    assert "c/rs.h" in mod.__doc__ and "heli3dof.h" not in mod.__doc__
    assert mod.P_NAMES[:4] == ("epsilon", "Omega2", "omega2", "eps1")
    x, ref = np.zeros(6), np.zeros(10)
    with pytest.raises(ValueError, match=r"p\[3\] \(eps1\) must be in"):
        mod.controller(x, ref, [0.05, 1.3, 2.0, -0.5, 1, 2, 1, 4, 6, 4])
    with pytest.raises(ValueError, match=r"p\[0\] \(epsilon\) must be nonzero, p\[3\] \(eps1\)"):
        mod.baseline(x, np.zeros(6), [0.0, 1.3, 2.0, 0.5, 1, 2, 1, 4, 6, 4])
    header = (rs_dir / "c" / "rs.h").read_text()
    assert " *   p[10]    epsilon [1], Omega2 [rad/s^2], omega2 [rad/s^2], eps1 [s]," in header
