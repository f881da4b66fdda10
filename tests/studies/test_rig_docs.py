"""studies.rig_docs: the rig page's table and its mechanics section (short runs, no derivation)."""
from __future__ import annotations

from pathlib import Path

import pytest

import studies.rig_docs as rd
from derive.mechanics import mechanics_report
from test_rig_model import _FullFromRig, _hand_law_source

PAGE = Path(__file__).resolve().parents[2] / "docs" / "quanser_rig.md"


def test_page_mechanics_section_is_the_report():
    """The page holds what derive.mechanics.mechanics_report() says (make rig-docs writes it)."""
    text = PAGE.read_text()
    body = text.split(rd.MECH_BEGIN, 1)[1].split(rd.MECH_END, 1)[0]
    assert body == "\n" + mechanics_report()


def test_study_writes_both_sections_and_skips_a_missing_law(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(rd, "T_FINAL", 2.0)
    monkeypatch.setattr(rd, "NUS", (0.9,))
    monkeypatch.setattr(rd, "FRICTION", ((0.2, 0.1),))
    law = tmp_path / "rig"
    law.mkdir()
    (law / "__init__.py").write_text(_hand_law_source())
    page = tmp_path / "page.md"
    page.write_text(f"top\n{rd.MECH_BEGIN}\nold\n{rd.MECH_END}\nmid\n{rd.BEGIN}\nold\n{rd.END}\nend\n")
    assert rd.main(["--rig-law", str(law), "--full-law", str(tmp_path / "none"),
                    "--out", str(page)]) == 0
    text = page.read_text()
    assert text.startswith("top\n") and text.endswith(f"{rd.END}\nend\n") and "\nold\n" not in text
    assert mechanics_report() in text
    rows = [r for r in text.splitlines() if r.startswith("| sine") or r.startswith("| step")]
    assert len(rows) == 2 and all("n/a" in r and "0.9 | 0.2, 0.1" in r for r in rows)
    assert "Not measured: the quanser_full law" in text and "Written by `make rig-docs`" in text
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
    body = rd.table(tmp_path, tmp_path / "full")
    assert "n/a" not in body and "Not measured" not in body
    assert "Not measured: the quanser_rig law (no folder given)" in rd.table(None, None)
    page = tmp_path / "bare.md"
    page.write_text("no markers\n")
    with pytest.raises(SystemExit):
        rd.main(["--rig-law", str(tmp_path), "--out", str(page)])
