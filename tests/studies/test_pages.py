"""The measured pages cannot go stale: each is rendered from its committed results file.

For each study: the committed page equals what the study's renderer makes of the
committed results file (an edited figure, or a renderer changed without running
``make docs``, fails here); every measured block sits between markers; and the study,
run at reduced size (seconds), still writes its page, results file and figures with
the same sections, designs and metrics as the committed file.
"""
from __future__ import annotations

import importlib
from pathlib import Path

import pytest

from studies.footer import footer_lines
from studies.results import blocks, load, results_path

REPO = Path(__file__).resolve().parents[2]
STUDIES = {"robustness": "studies.robustness", "comparison": "studies.comparison"}


def _render(name: str, data: dict) -> str:
    report = importlib.import_module(STUDIES[name] + ".report")
    return report.render(data, footer_lines(data["run"]))


@pytest.mark.parametrize("name", STUDIES)
def test_the_page_is_its_results_file_rendered(name):
    page = REPO / "docs" / f"{name}.md"
    data = load(results_path(page))
    assert data["size"] == "full"
    rendered = _render(name, data)
    committed = page.read_text()
    assert blocks(committed) == blocks(rendered)  # the measured blocks first: a clearer diff
    assert committed == rendered


@pytest.mark.parametrize("name", STUDIES)
def test_the_study_still_writes_its_files_at_reduced_size(name, tmp_path):
    """Run at ``--size smoke``: page, results file and figures, shaped like the committed ones."""
    main = importlib.import_module(STUDIES[name] + ".__main__").main
    out = tmp_path / f"{name}.md"
    assert main(["--size", "smoke", "--out", str(out)]) == 0
    small, full = load(results_path(out)), load(results_path(REPO / "docs" / f"{name}.md"))
    assert small["size"] == "smoke"
    assert list(small["sweeps"]) == list(full["sweeps"])
    for sweep, s in small["sweeps"].items():
        f = full["sweeps"][sweep]
        assert list(s["grid"]) == list(f["grid"]), sweep
        have = [lb for lb in f["designs"] if "no clamp" not in lb]  # needs --unclamped
        assert [lb for lb in s["designs"] if "no clamp" not in lb] == have, sweep
        for lb in have:
            assert sorted(s["designs"][lb]) == sorted(f["designs"][lb]), (sweep, lb)
    text = out.read_text()
    assert text == _render(name, small)
    for figure in (tmp_path / "figures").glob("*.png"):
        assert figure.stat().st_size > 10_000
    assert main(["--render", "--out", str(out)]) == 0  # the page again from the file alone
    assert out.read_text() == text
    assert load(results_path(out)) == small  # kept: a run that only reads it
