"""The rig loop's firmware (firmware/rig_loop.c): PIL on the emulated Cortex-M4F against the
host double build, judged against the set-point schedule (firmware/rig_compare.py), in ISO C
(-std=c11) and in GNU C (-std=gnu11, where GCC contracts to FMA), one host double run for both."""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import heli3dof
from heli3dof import generated

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "firmware"))
import rig_compare  # noqa: E402

TOOLS = shutil.which("arm-none-eabi-gcc") and shutil.which("qemu-system-arm") and shutil.which("make")
needs_arm = pytest.mark.skipif(not TOOLS, reason="needs arm-none-eabi-gcc, qemu-system-arm, make")


def _array(name: str) -> np.ndarray:
    src = (REPO / "firmware" / "rig_pil.c").read_text()
    body = re.search(rf"{name}\[\d+\] = \{{([^}}]*)\}}", src).group(1)
    return np.array([float(v) for v in body.replace("\n", " ").split(",")])


def test_rig_constants_are_the_packages_lab_set():
    np.testing.assert_array_equal(_array("P_LAB"), heli3dof.LAB_P)
    np.testing.assert_array_equal(_array("QE"), heli3dof.estimator_settings(dt=0.001))
    np.testing.assert_array_equal(_array("QR"), heli3dof.reference_settings(dt=0.001))
    assert rig_compare.EPSILON == heli3dof.LAB_P[0]
    assert "HELI3DOF_LAB_PHYSICAL" in (REPO / "firmware" / "rig_pil.c").read_text()
    assert generated.LAB_PHYSICAL[7:] == (-24.0, 24.0)


@pytest.fixture(scope="module")
def rig_runs(tmp_path_factory):
    if not TOOLS:
        pytest.skip("needs arm-none-eabi-gcc, qemu-system-arm, make")
    build = tmp_path_factory.mktemp("rig")
    res = subprocess.run(["make", "-s", "firmware-rig-pil", f"FW_BUILD={build}",
                          f"FW_PY={sys.executable}"], cwd=REPO, capture_output=True, text=True)
    return res, build / "rig"


@pytest.fixture(scope="module")
def gnu_run(rig_runs, tmp_path_factory):
    """The target built with -std=gnu11, compared with the ISO build's host double run."""
    _, iso = rig_runs
    build = tmp_path_factory.mktemp("rig_gnu")
    res = subprocess.run(["make", "-s", "firmware-rig-pil", f"FW_BUILD={build}", "FW_STD=gnu11",
                          f"RIG_DOUBLE_TXT={iso / 'double.txt'}", f"FW_PY={sys.executable}"],
                         cwd=REPO, capture_output=True, text=True)
    return res, build / "rig"


def _fma_count(elf: Path) -> int:
    dis = subprocess.run(["arm-none-eabi-objdump", "-d", str(elf)], capture_output=True,
                         text=True, check=True).stdout
    return len(re.findall(r"\svf[mn]+[as]\.f32\s", dis))


@needs_arm
def test_rig_pil_float_target_tracks_and_matches_double(rig_runs):
    res, out = rig_runs
    assert res.returncode == 0, res.stdout + res.stderr
    assert "rig-pil: ok" in res.stdout
    for name in ("double.txt", "arm.txt"):
        run = rig_compare.parse(out / name)
        final = run["tags"]["FINAL"]
        assert final[:2] == ["30000", "2"]      # every tick ran, two faults (NaN, glitch)
        assert int(final[3]) == 0 and final[5] == "1"           # no overrun, one implausible
        glitch = run["tags"]["GLITCH"]          # the roll-encoder glitch: held, flagged
        assert glitch[0] == "25000" and int(glitch[1]) == rig_compare.IMPLAUSIBLE
        assert glitch[2:4] == glitch[4:6]


@needs_arm
def test_rig_pil_gnu_c_build_contracts_and_still_matches_double(rig_runs, gnu_run):
    res, out = gnu_run
    assert res.returncode == 0, res.stdout + res.stderr
    assert "rig-pil: ok" in res.stdout
    assert rig_compare.parse(out / "arm.txt")["tags"]["FINAL"][:2] == ["30000", "2"]
    # GNU C is another build: GCC fused multiply-adds where the ISO build has none of its own
    assert _fma_count(out / "rig.elf") > _fma_count(rig_runs[1] / "rig.elf")


@needs_arm
def test_rig_compare_rejects_an_offset_and_a_lost_hold(rig_runs):
    _, out = rig_runs
    good = rig_compare.parse(out / "double.txt")
    assert rig_compare.check_run("double", good) == []
    off = {"S": [[r[0], r[1] + 2e-3, *r[2:]] for r in good["S"]], "tags": good["tags"]}
    assert any("tracking" in m for m in rig_compare.check_run("offset", off))
    hold = dict(good["tags"], HOLD=good["tags"]["HOLD"][:2] + ["0", "0"] + good["tags"]["HOLD"][4:])
    assert any("not held" in m for m in rig_compare.check_run("hold", {"S": good["S"], "tags": hold}))
    g = good["tags"]["GLITCH"]
    passed = dict(good["tags"], GLITCH=[g[0], "0", "1", "1", *g[4:]],       # glitch let through
                  FINAL=good["tags"]["FINAL"][:1] + ["1"] + good["tags"]["FINAL"][2:5] + ["0"])
    bad = rig_compare.check_run("glitch", {"S": good["S"], "tags": passed})
    assert any("not held at the GLITCH" in m for m in bad) and any("implausible 0" in m for m in bad)


def test_readme_cost_table_is_the_results_file():
    """firmware/README.md's cost table is rendered from firmware/rig-bench.results.json."""
    import json
    import sys

    from studies.results import blocks

    sys.path.insert(0, str(REPO / "firmware"))
    import rig_bench

    res = json.loads((REPO / "firmware" / "rig-bench.results.json").read_text())
    assert blocks((REPO / "firmware" / "README.md").read_text())["rig-bench"] == rig_bench.table(res)
