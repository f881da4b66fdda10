"""studies.rig_docs: the rig page's table and its mechanics section (short runs, no derivation)."""
from __future__ import annotations

from pathlib import Path

import pytest

import studies.rig_docs as rd
from derive.mechanics import mechanics_report
from studies.results import blocks, load, results_path
from studies.rig_render import MECHANICS, TABLE, render_blocks, render_table
from test_rig_model import _FullFromRig, _hand_law_source

PAGE = Path(__file__).resolve().parents[2] / "docs" / "quanser_rig.md"


def _page(path: Path) -> Path:
    head = "<!-- results {0}: rendered from x; do not edit -->\nold\n<!-- /results {0} -->"
    path.write_text(f"top\n{head.format(MECHANICS)}\nmid\n{head.format(TABLE)}\nend\n")
    return path


def test_page_mechanics_section_is_the_report():
    """The page holds what derive.mechanics.mechanics_report() says now (its results file
    is not stale against derive/mechanics.py)."""
    assert blocks(PAGE.read_text())[MECHANICS] == mechanics_report().rstrip()
    assert load(results_path(PAGE))["mechanics"] == mechanics_report()


def test_study_writes_both_blocks_and_skips_a_missing_law(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(rd, "T_FINAL", 2.0)
    monkeypatch.setattr(rd, "NUS", (0.9,))
    monkeypatch.setattr(rd, "FRICTION", ((0.2, 0.1),))
    law = tmp_path / "rig"
    law.mkdir()
    (law / "__init__.py").write_text(_hand_law_source())
    page = _page(tmp_path / "page.md")
    assert rd.main(["--rig-law", str(law), "--full-law", str(tmp_path / "none"),
                    "--out", str(page), "--force"]) == 0
    text = page.read_text()
    assert text.startswith("top\n") and text.endswith(f"<!-- /results {TABLE} -->\nend\n")
    assert "\nold\n" not in text and "\nmid\n" in text
    data = load(results_path(page))
    assert blocks(text) == {k: v.rstrip() for k, v in render_blocks(data).items()}
    assert blocks(text)[MECHANICS] == mechanics_report().rstrip()
    rows = [r for r in text.splitlines() if r.startswith("| sine") or r.startswith("| step")]
    assert len(rows) == 2 and all("n/a" in r and "0.9 | 0.2, 0.1" in r for r in rows)
    assert [law["measured"] for law in data["laws"]] == [True, True, False]
    assert all(row["yaw"][2] is None and row["yaw"][1] > 0 for row in data["rows"])
    from derive.mechanics import full_rig_parameters
    from sim.model.rig import load_law, run
    from sim.model.scenarios import get_scenario

    lab = full_rig_parameters()
    direct = run("rig", get_scenario("step", t_final=2.0), lab["epsilon"], lab["Omega2"],
                 lab["J_ratio"], load_law(law), nu=0.9, c_theta=0.2, c_psi=0.1)
    step = data["rows"][1]
    assert (step["command"], step["nu"], step["c_theta"], step["c_psi"]) == ("step", 0.9, 0.2, 0.1)
    assert [step[k][1] for k in ("yaw", "pitch", "roll")] == \
        [direct.err_psib, direct.err_thb, direct.max_phi]
    assert "Not measured: the quanser_full law" in text
    assert f"Written by `python -m studies.rig_docs --out {page}`" in text
    err = capsys.readouterr().err
    assert err.count("studies.rig_docs: ") == 2


def test_full_law_column_and_errors(tmp_path, monkeypatch):
    monkeypatch.setattr(rd, "T_FINAL", 2.0)
    monkeypatch.setattr(rd, "NUS", (0.0,))
    monkeypatch.setattr(rd, "FRICTION", ((0.0, 0.0),))
    (tmp_path / "__init__.py").write_text(_hand_law_source())
    real_load = rd.load_law
    monkeypatch.setattr(rd, "load_law", lambda folder: _FullFromRig(real_load(tmp_path))
                        if folder.name == "full" else real_load(folder))
    run = {"command": "x", "date": "d", "seconds": 1.0, "machine": "m", "python": "p",
           "extra": [], "source": "s"}
    body = render_table({**rd.measure(tmp_path, tmp_path / "full"), "run": run})
    assert "n/a" not in body and "Not measured" not in body
    assert rd.measure(None, None)["notes"][0] == "the quanser_rig law (no folder given)"
    page = tmp_path / "bare.md"
    page.write_text("no markers\n")
    with pytest.raises(SystemExit) as exc:
        rd.main(["--rig-law", str(tmp_path), "--out", str(page)])
    assert exc.value.code == 2 and page.read_text() == "no markers\n"
