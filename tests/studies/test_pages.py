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


def test_a_study_refuses_a_dirty_checkout_before_it_measures(tmp_path, monkeypatch, capsys):
    """A page names the commit it was measured from: from a checkout with uncommitted
    changes a study stops with one line before measuring a page of the project (nothing
    written), unless --allow-dirty; a page written elsewhere is a trial, not refused."""
    import studies.footer
    from heli3dof.outdir import OutputError
    from studies.identify_docs import main as identify_docs
    from studies.pages import fill_study

    monkeypatch.setattr(studies.footer, "revision", lambda: "abc1234-dirty")
    monkeypatch.setattr(studies.footer, "REPO", tmp_path / "repo")
    (tmp_path / "repo").mkdir()
    page = tmp_path / "repo" / "page.md"
    text = "# t\n<!-- results blk: x -->\nold\n<!-- /results blk -->\n"
    page.write_text(text)
    calls = []

    def measure():
        calls.append(1)
        return {"run": studies.footer.run_record("make t"), "v": 1}

    with pytest.raises(OutputError, match=r"uncommitted changes \(abc1234-dirty\)"):
        fill_study(page, "t", ("blk",), measure, lambda d: {"blk": str(d["v"])}, True)
    assert not calls and page.read_text() == text
    fill_study(page, "t", ("blk",), measure, lambda d: {"blk": str(d["v"])}, True,
               allow_dirty=True)
    assert calls and "\n1\n" in page.read_text()
    other = tmp_path / "repo" / "other.md"
    other.write_text("".join(f"<!-- results {b}: x -->\n<!-- /results {b} -->\n"
                             for b in ("identify-table", "identify-rigs")))
    with pytest.raises(SystemExit) as exc:
        identify_docs(["--out", str(other), "--force"])
    err = capsys.readouterr().err.strip().splitlines()
    assert exc.value.code == 2 and len(err) == 1 and "--allow-dirty" in err[0]
    trial = tmp_path / "trial.md"                     # outside the checkout: a trial
    trial.write_text(text)
    fill_study(trial, "t", ("blk",), measure, lambda d: {"blk": str(d["v"])}, True)


def test_a_page_written_by_a_study_does_not_make_the_checkout_dirty(tmp_path, monkeypatch):
    """The revision a footer names is -dirty when code has uncommitted changes, not when
    only the studies' own outputs (docs/, firmware's pages and results) do: make docs runs
    its studies one after the other from one commit."""
    import subprocess

    import studies.footer

    repo = tmp_path / "repo"
    (repo / "docs").mkdir(parents=True)
    (repo / "code.py").write_text("x = 1\n")
    (repo / "docs" / "page.md").write_text("old\n")
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*git, "init", "-q"], check=True)
    subprocess.run([*git, "add", "."], check=True)
    subprocess.run([*git, "commit", "-qm", "start"], check=True)
    monkeypatch.setattr(studies.footer, "REPO", repo)
    clean = studies.footer.revision()
    assert clean != "?" and not clean.endswith("-dirty")
    (repo / "docs" / "page.md").write_text("new\n")
    assert studies.footer.revision() == clean
    (repo / "code.py").write_text("x = 2\n")
    assert studies.footer.revision() == clean + "-dirty"
