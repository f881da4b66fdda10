"""Build the wheel, install it in a fresh venv and use it from outside the checkout.

The base install (NumPy only) runs the generated code and refuses the
derivation in one line; the ``[derive]`` extra then emits, the ``[sim]`` extra
simulates, the ``[identify]`` extra derives its regressor and refuses a log of a rig at
rest (one line, exit 2).

``python tests/install/wheel_checks.py WORK`` records every step (command, exit
status, output, seconds) in ``WORK/steps.json`` and stops at the first that
fails; tests/install/test_wheel.py asserts on them. Run in the background while
the rest of the suite runs (tests/install/conftest.py starts it).

The venv is made without pip, and this interpreter's pip installs into it
(``pip --python``) without byte-compiling (``--no-compile``): the same files land
in the same site-packages, at a third of the CPU time of pip's own copy compiling
every module of numpy, scipy and matplotlib (the modules a step imports are
compiled once, by the first step that imports them).
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SOURCES = ("derive", "templates", "generated", "sim", "identify", "heli3dof", "pyproject.toml",
           "README.md")
#: A package of the user's own called ``generated`` (the name clash of docs/install.md, "Names").
USER_PACKAGE = 'WHO = "user"\n'
CALL = ("import numpy as np, generated, heli3dof; "
        "print(generated.WHO if hasattr(generated, 'WHO') else 'ours', heli3dof.generated.__file__); "
        "x = [0.1, -0.2, 0.3, 0.1, 0.2, -0.1]; ref = [0.5, 0.1, 0, 0, 0, 0.2, 0, 0.1, 0, 0]; "
        "print(repr(heli3dof.controller(x, ref, heli3dof.LAB_P).tolist()))")
#: The toolchain's modules (the ``[derive]`` extra): not in the base install.
DERIVE_MODULES = ("sympy", "casadi", "jinja2")
INSTALLED = ("import importlib.util, json; "
             f"print(json.dumps([m for m in {DERIVE_MODULES!r} if importlib.util.find_spec(m)]))")
#: Steps that are meant to fail (a console script without its extra): exit status 2.
EXPECTED_TO_FAIL = ("derive_without_extra", "sim_without_extra", "identify_at_rest")
#: A log of a rig at rest: 10 s at 1 kHz, counts 0, 4 V on each rotor.
REST_LOG = "t,psi_counts,theta_counts,phi_counts,V1,V2\n" + "".join(
    f"{k / 1000!r},0,0,0,4.0,4.0\n" for k in range(10000))


def main(work: Path) -> int:
    """Run the steps; 0 if all passed."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    env.pop("PYTHONDONTWRITEBYTECODE", None)     # the first step to import a module compiles it
    src, wheels, venv, outside = (work / n for n in ("src", "wheels", "venv", "outside"))
    for name in SOURCES:
        (shutil.copytree if (REPO / name).is_dir() else shutil.copy2)(
            REPO / name, src / name, **({"ignore": shutil.ignore_patterns("__pycache__")}
                                        if (REPO / name).is_dir() else {}))
    (outside / "generated").mkdir(parents=True)
    (outside / "generated" / "__init__.py").write_text(USER_PACKAGE)
    bin_ = venv / "bin"
    pip = [sys.executable, "-m", "pip", "--python", str(bin_ / "python"), "install", "--quiet",
           "--no-compile", "--find-links", str(wheels)]
    steps = [
        ("build", [sys.executable, "-m", "build", "--wheel", "--outdir", str(wheels), str(src)], work),
        ("venv", [sys.executable, "-m", "venv", "--without-pip", str(venv)], work),
        ("install", [*pip, "heli3dof"], work),
        ("base_modules", [str(bin_ / "python"), "-c", INSTALLED], work),
        ("import", [str(bin_ / "python"), "-c", CALL], work),
        ("clash", [str(bin_ / "python"), "-c", CALL], outside),
        ("derive_without_extra", [str(bin_ / "heli3dof-derive"), "--out", str(work / "no_extra")],
         work),
        ("install_derive", [*pip, "heli3dof[derive]"], work),
        # a fixed hash seed: make test's drift check and the suite's derivations run with
        # random ones (tests/test_determinism.py)
        ("derive", [str(bin_ / "python"), "-m", "derive", "--out", str(work / "emitted")], work,
         {"PYTHONHASHSEED": "12345"}),
        ("derive_script", [str(bin_ / "heli3dof-derive"), "--help"], work),
        ("derive_version", [str(bin_ / "heli3dof-derive"), "--version"], work),
        # the installed generated/ against a derivation now (its manifest ships with it)
        ("derive_check", [str(bin_ / "heli3dof-derive"), "--check"], work,
         {"PYTHONHASHSEED": "12345"}),
        ("sim_without_extra", [str(bin_ / "heli3dof-sim"), "--help"], work),
        ("install_sim", [*pip, "heli3dof[sim]"], work),
        ("sim", [str(bin_ / "heli3dof-sim"), "simulate", "--scenario", "step", "--t-final", "2",
                 "--track-tol", "10", "--allow-infeasible"], work),  # 2 s of a step: tracked only loosely; its transient needs more than the lab rotors (exit 3)
        ("install_identify", [*pip, "heli3dof[identify]"], work),
        ("identify_version", [str(bin_ / "heli3dof-identify"), "--version"], work),
        ("identify_at_rest", [str(bin_ / "heli3dof-identify"), str(work / "rest.csv"), "--out",
                              str(work / "rest.toml")], work),
    ]
    (work / "rest.csv").write_text(REST_LOG)
    record = []
    for name, cmd, cwd, *extra_env in steps:
        t0 = time.perf_counter()
        r = subprocess.run(cmd, cwd=cwd, env=dict(env, **(extra_env[0] if extra_env else {})),
                           capture_output=True, text=True)
        record.append({"name": name, "cmd": cmd, "rc": r.returncode, "stdout": r.stdout,
                       "stderr": r.stderr, "seconds": round(time.perf_counter() - t0, 2)})
        if r.returncode != 0 and name not in EXPECTED_TO_FAIL:
            break
    partial = work / "steps.json.partial"        # renamed when complete: readers never see half
    partial.write_text(json.dumps(record, indent=1))
    partial.replace(work / "steps.json")
    return 0 if len(record) == len(steps) else 1


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1])))
