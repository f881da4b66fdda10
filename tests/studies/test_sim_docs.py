"""studies.sim_docs: docs/simulation.md's measured blocks are its results file, rendered."""
from __future__ import annotations

import copy
import shutil
from pathlib import Path

import pytest

from studies import sim_docs
from studies.results import blocks, fill, load, results_path
from studies.sim_render import RENDER, render_blocks

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGE = DOCS / "simulation.md"
MANIFEST = ".heli3dof-manifest-sim-docs"


def _keys(data, depth: int = 2):
    """The key structure of a results file, ``depth`` levels down (values left out)."""
    if not isinstance(data, dict) or depth == 0:
        return None
    return {k: _keys(v, depth - 1) for k, v in data.items()}


def test_committed_blocks_are_rendered_from_the_committed_results():
    """Every figure docs/simulation.md quotes from a run is the results file's (make sim-docs)."""
    have = blocks(PAGE.read_text())
    want = render_blocks(load(results_path(PAGE)))
    assert set(want) == set(RENDER) and set(want) <= set(have)
    for name, body in want.items():
        assert have[name] == body.rstrip(), f"block {name} of {PAGE.name} is not its results'"


def test_the_manifest_claims_only_the_results_file():
    lines = (DOCS / MANIFEST).read_text().splitlines()
    assert lines[0].startswith("# heli3dof manifest: tool sim-docs.")
    assert lines[1:] == ["simulation.results.json"]


def test_blocks_follow_the_results_not_constants():
    """A changed measurement shows in the block that quotes it, formatted as the page does."""
    res = load(results_path(PAGE))
    moved = copy.deepcopy(res)
    moved["printed-printed"]["final_err"][0] = 4.44e-7
    moved["integrators"]["rows"][0]["angle"] = 7.77e-12
    moved["baseline-lab"]["lost_at"] = None
    out = render_blocks(moved)
    assert "# 4.4e-7 rad" not in render_blocks(res)["printed-code"]
    assert out["printed-code"].endswith("rad, 4.4e-7 rad\n```")
    assert "| 1 kHz | 7.8e-12 rad |" in out["integrators"]
    t_final = res["baseline-lab"]["t_final"]
    assert f"not within {t_final:g} s with the lab numbers" in out["baseline"]


def _copy(tmp_path: Path, results: bool = False) -> Path:
    page = tmp_path / PAGE.name
    shutil.copy(PAGE, page)
    shutil.copy(DOCS / MANIFEST, tmp_path / MANIFEST)
    if results:
        shutil.copy(results_path(PAGE), results_path(page))
    return page


def test_smoke_run_writes_the_results_and_fills_only_the_blocks(tmp_path, capsys):
    page = _copy(tmp_path)
    before = page.read_text()
    assert sim_docs.main(["--out", str(page), "--size", "smoke"]) == 0
    after = page.read_text()
    res = load(results_path(page))
    committed = load(results_path(PAGE))
    assert _keys(res) == _keys(committed)
    assert res["size"] == "smoke" and res["sine-lab"]["t_final"] == 0.5
    assert blocks(after) == {k: v.rstrip() for k, v in render_blocks(res).items()}
    assert blocks(after) != blocks(before)
    assert fill(after, blocks(before)) == before          # the prose is untouched
    assert (tmp_path / MANIFEST).read_text() == (DOCS / MANIFEST).read_text()
    # the measurements themselves, against runs and facts made here
    from heli3dof.models import PLANAR_VTOL
    from sim import get_scenario, simulate

    direct = simulate(get_scenario("step", t_final=0.5), PLANAR_VTOL)
    assert res["step-vtol"]["final_err"] == [abs(float(v)) for v in direct.flat_error[-1]]
    assert res["step-vtol"]["max_roll_deg"] == pytest.approx(
        float(abs(direct.x[:, 4]).max()) * 180 / 3.141592653589793, rel=1e-12)
    lost = res["exit-baseline"]                     # the lab baseline is lost at 0.09 s
    assert (lost["lost_at"], lost["status"]) == (0.09, 1) and "at t = 0.09 s" in lost["loss"]
    rk4, held = res["integrators"]["rows"][:2]      # continuous 1 kHz RK4 vs sampled at 1 kHz
    assert rk4["angle"] < 1e-9 < 1e-5 < held["angle"]
    err = capsys.readouterr().err.splitlines()
    assert err[0] == "sim-docs: started" and err[-1].startswith("sim-docs: done in")
    # a line per job: every entry but size, adaptive and run
    assert sum(line.startswith("sim-docs: [") for line in err) == len(res) - 3


def test_render_refills_the_blocks_from_the_results_file(tmp_path):
    page = _copy(tmp_path, results=True)
    page.write_text(fill(PAGE.read_text(), {"results": "| stale |", "printed-code": "x = 1"}))
    assert sim_docs.main(["--out", str(page), "--render"]) == 0
    assert page.read_text() == PAGE.read_text()


@pytest.mark.parametrize("text, message", [
    ("# a page\n\nno markers here\n", "has no measured blocks"),
    ("<!-- results results: x -->\nold\n<!-- /results results -->\n", "lacks the measured block"),
])
def test_a_page_without_the_markers_is_refused_in_one_line(tmp_path, capsys, text, message):
    page = tmp_path / "simulation.md"
    page.write_text(text)
    with pytest.raises(SystemExit) as exc:
        sim_docs.main(["--out", str(page), "--size", "smoke"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0] and err[0].startswith("python -m studies.sim_docs")
    assert page.read_text() == text and not results_path(page).exists()


def test_render_without_a_results_file_is_refused(tmp_path, capsys):
    page = _copy(tmp_path)
    with pytest.raises(SystemExit) as exc:
        sim_docs.main(["--out", str(page), "--render"])
    assert exc.value.code == 2
    assert "run without --render" in capsys.readouterr().err
