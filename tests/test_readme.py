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


def test_the_readme_has_python_examples():
    assert sum(1 for doc, _, _ in BLOCKS if doc.name == "README.md" and doc.parent == REPO) >= 3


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
