"""Every ```python block of the documentation runs as written (from the checkout root).

``sim.simulate`` is the test process's memoized one (tests/conftest.py ``simulated``): a
block that simulates what tests/test_sim.py simulates (docs/simulation.md, the 40 s lab
sine under both laws) gets that run's result instead of integrating it a second time.
"""
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DOCS = [REPO / "README.md", REPO / "generated" / "casadi" / "README.md",
        *sorted((REPO / "docs").glob("*.md")), REPO / "firmware" / "README.md"]
BLOCKS = [(doc, i, code) for doc in DOCS if doc.exists()
          for i, code in enumerate(re.findall(r"^```python\n(.*?)^```", doc.read_text(), re.M | re.S))]


def test_the_readme_is_short_with_one_example_each_in_python_c_and_the_shell():
    """The README: at most 150 lines; the reference material lives in docs/."""
    text = (REPO / "README.md").read_text()
    assert len(text.splitlines()) <= 150
    assert sum(1 for doc, _, _ in BLOCKS if doc == REPO / "README.md") == 1
    assert len(re.findall(r"^```c\n", text, re.M)) == 1
    assert re.search(r"^```sh\n(?:.*\n)*?heli3dof-", text, re.M)


@pytest.mark.parametrize("doc, index, code", BLOCKS,
                         ids=[f"{d.relative_to(REPO)}#{i}" for d, i, _ in BLOCKS])
def test_block_runs(doc, index, code, monkeypatch):
    if "import control" in code:
        pytest.importorskip("control")
    monkeypatch.chdir(REPO)
    import sim

    from tests.conftest import simulated

    monkeypatch.setattr(sim, "simulate", simulated)
    exec(compile(code, f"{doc.name} block {index}", "exec"), {"__name__": "__readme__"})


def test_the_readme_c_example_compiles_and_computes_what_python_does(tmp_path):
    """The README's C block, as the body of a program, against generated/c/."""
    import shutil
    import subprocess

    import numpy as np

    from generated import controller

    if shutil.which("gcc") is None:
        pytest.skip("gcc is not installed")
    (block,) = re.findall(r"^```c\n(.*?)^```", (REPO / "README.md").read_text(), re.M | re.S)
    lines = block.splitlines()
    head = [ln for ln in lines if ln.startswith("#include")]
    body = [ln for ln in lines if not ln.startswith("#include")]
    program = tmp_path / "example.c"
    program.write_text("\n".join(["#include <stdio.h>", *head, "int main(void) {", *body,
                                  '    printf("%d %.17g %.17g\\n", status, u[0], u[1]);',
                                  "    return 0;", "}", ""]))
    c = REPO / "generated" / "c"
    exe = tmp_path / "example"
    built = subprocess.run(["gcc", "-std=c99", "-Wall", "-Wextra", "-Werror", f"-I{c}", str(program),
                            str(c / "heli3dof_controller.c"), str(c / "heli3dof_params_check.c"),
                            "-o", str(exe), "-lm"],
                           capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    status, *u = subprocess.run([str(exe)], capture_output=True, text=True,
                                check=True).stdout.split()
    def initializer(name, size):
        values = [float(v) for v in re.search(rf"{name}\[{size}\] = \{{(.*?)\}}", block)[1].split(",")]
        return np.array(values + [0.0] * (size - len(values)))

    expected = controller(initializer("x", 6), initializer("ref", 10), initializer("p", 9))
    assert int(status) == 0
    np.testing.assert_allclose(np.array(u, float), expected, rtol=1e-12)


def test_make_help_lists_every_target_the_documentation_names():
    """`make help` (the `## make X:` comments) knows each `make X` of README.md and docs/."""
    import shutil
    import subprocess

    if shutil.which("make") is None:
        pytest.skip("make is not installed")
    listed = {line.split()[1] for line in subprocess.run(
        ["make", "-s", "help"], cwd=REPO, capture_output=True, text=True, check=True).stdout.splitlines()
        if line.startswith("make ")}
    named = {m for doc in (REPO / "README.md", *(REPO / "docs").glob("*.md"))
             for m in re.findall(r"`make ([a-z][a-z-]*)`", doc.read_text())}
    assert {"derive", "test", "docs", "help"} <= listed
    assert named and named - listed == set()
