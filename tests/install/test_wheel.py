"""The wheel, installed in a fresh venv and used from a folder outside the checkout.

Steps and their output come from tests/install/wheel_checks.py (run in the
background, see background.py): the base install (NumPy only) and the
derivation's one-line refusal there, the generated package, with the
``[derive]`` extra ``python -m derive --out``
with the templates shipped as package data, both console scripts, the ``[sim]``
extra, and the name clash with a user's own ``generated`` package.
"""
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from generated import controller
from tests.install.background import ENV
from tests.install.wheel_checks import EXPECTED_TO_FAIL

REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.install


@pytest.fixture(scope="module")
def steps():
    """The background run's record (tests/install/background.py), waited for up to 20 min."""
    work = Path(os.environ[ENV])
    done = work / "steps.json"
    deadline = time.monotonic() + 1200
    while not done.exists():
        assert time.monotonic() < deadline, f"the wheel checks in {work} did not finish in 20 min"
        time.sleep(0.5)
    record = {s["name"]: s for s in json.loads(done.read_text())}
    failed = [s for s in record.values() if s["rc"] != 0 and s["name"] not in EXPECTED_TO_FAIL]
    assert not failed, "\n".join(f"{s['name']}: {' '.join(s['cmd'])}\n{s['stderr'][-2000:]}"
                                 for s in failed)
    return record, work


def _u(step) -> np.ndarray:
    return np.array(json.loads(step["stdout"].splitlines()[1]))   # repr of a list of floats


def test_base_install_is_numpy_only(steps):
    """`pip install heli3dof`: no sympy, casadi, jinja2; the generated code runs without them."""
    record, _ = steps
    assert json.loads(record["base_modules"]["stdout"]) == []
    assert record["import"]["rc"] == 0


def test_derive_without_its_extra_says_which(steps):
    """`heli3dof-derive --out DIR` in the base install: one line naming the extra, exit 2."""
    record, work = steps
    missing = record["derive_without_extra"]
    assert missing["rc"] == 2
    assert missing["stderr"].strip().splitlines() == [
        "heli3dof-derive: the derivation and code generation (derive, heli3dof-derive) needs "
        "sympy, casadi, jinja2: pip install 'heli3dof[derive]'"]
    assert missing["stdout"] == ""
    assert not (work / "no_extra").exists()


def test_generated_package_from_outside(steps):
    record, _ = steps
    who, path = record["import"]["stdout"].split()[:2]
    assert who == "ours" and "site-packages" in path
    x = [0.1, -0.2, 0.3, 0.1, 0.2, -0.1]
    ref = [0.5, 0.1, 0, 0, 0, 0.2, 0, 0.1, 0, 0]
    from heli3dof import LAB_P
    np.testing.assert_array_equal(_u(record["import"]), controller(x, ref, LAB_P))


def test_user_package_named_generated_does_not_break_heli3dof(steps):
    """`import generated` gives the user's package; heli3dof still has its own."""
    record, _ = steps
    who, path = record["clash"]["stdout"].split()[:2]
    assert who == "user" and "site-packages" in path
    np.testing.assert_array_equal(_u(record["clash"]), _u(record["import"]))


def test_installed_derivation_emits_what_the_checkout_has(steps):
    """With the `[derive]` extra, templates shipped as package data: byte-identical output to generated/."""
    _, work = steps
    emitted = {p.relative_to(work / "emitted").as_posix(): p.read_bytes()
               for p in (work / "emitted").rglob("*") if p.is_file()}
    ours = {p.relative_to(REPO / "generated").as_posix(): p.read_bytes()
            for p in (REPO / "generated").rglob("*")
            if p.is_file() and "__pycache__" not in p.parts}
    assert sorted(emitted) == sorted(ours)
    assert [k for k in ours if emitted[k] != ours[k]] == []


def test_console_scripts(steps):
    record, _ = steps
    assert "--prefix" in record["derive_script"]["stdout"]
    from heli3dof.cli import version

    assert record["derive_version"]["stdout"].strip() == f"heli3dof-derive {version()}"
    assert record["identify_version"]["stdout"].strip() == f"heli3dof-identify {version()}"


def test_installed_identify_refuses_a_rig_at_rest(steps):
    """The installed heli3dof-identify derives its regressor and refuses a log that moves
    nothing: one line, exit 2, no rig file."""
    record, work = steps
    step = record["identify_at_rest"]
    assert step["rc"] == 2, step["stderr"]
    lines = step["stderr"].strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("heli3dof-identify: not excited enough")
    assert not (work / "rest.toml").exists()


def test_installed_copy_passes_its_own_drift_check(steps):
    """`heli3dof-derive --check` on an installed copy: its manifest is in the wheel, and
    what it derives now is what it holds (exit 0)."""
    record, _ = steps
    check = record["derive_check"]
    assert check["rc"] == 0, check["stdout"][-2000:] + check["stderr"][-2000:]
    missing = record["sim_without_extra"]
    assert missing["rc"] == 2
    assert missing["stderr"].strip().splitlines() == [
        "heli3dof-sim: the closed-loop simulation and its figures (sim, heli3dof-sim) needs "
        "scipy, matplotlib: pip install 'heli3dof[sim]'"]
    # the installed simulation prints what the checkout's prints (all but the wall time)
    here = subprocess.run([sys.executable, "-m", "sim", *record["sim"]["cmd"][1:]], cwd=REPO,
                          capture_output=True, text=True, check=True).stdout
    def no_wall(text):  # the feasibility line comes first, then the summary with the wall time
        return [re.sub(r", [0-9.]+ s wall", "", line) for line in text.splitlines()]

    assert no_wall(record["sim"]["stdout"]) == no_wall(here)
    assert len(here.splitlines()) > 3

