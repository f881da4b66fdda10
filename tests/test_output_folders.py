"""Output folders of the simulator and the studies: user files planted beside the outputs
survive every run; a folder or file that is not the tool's is refused in one line (exit
2) unless --force (shared/DESIGN.md, "Output folders")."""
from __future__ import annotations

import pytest

from heli3dof.outdir import OutputError, read_manifest
from sim.cli.main import main
from studies.pages import Page

SWEEP = ["sweep", "--scenario", "step", "--t-final", "0.1", "--grid", "eps1=0.1,0.2"]
SIMULATE = ["simulate", "--scenario", "step", "--t-final", "0.1", "--allow-infeasible",
            "--track-tol", "10"]


def _one_error_line(capsys, *needles):
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and all(n in err[0] for n in needles), err


def test_sweep_keeps_user_files_and_deletes_only_its_own_stale_outputs(tmp_path, capsys):
    out = tmp_path / "sweep_out"
    (out / "drivers").mkdir(parents=True)
    user = {out / "main.c": "int main;\n", out / "drivers" / "uart.c": "/* uart */\n"}
    for path, text in user.items():
        path.write_text(text)
    with pytest.raises(SystemExit) as exc:
        main(SWEEP + ["--out", str(out)])
    assert exc.value.code == 2
    _one_error_line(capsys, "not empty", ".heli3dof-manifest", "--force")
    assert not (out / "results.csv").exists()
    assert main(SWEEP + ["--out", str(out), "--force"]) == 0
    assert read_manifest(out) == ("sweep", ["curves.png", "results.csv"])
    # a second grid: heat map instead of curves; the earlier curves go, nothing else
    assert main(SWEEP + ["--grid", "phi0_deg=0,5", "--out", str(out)]) == 0
    assert "removed" in capsys.readouterr().out
    assert not (out / "curves.png").exists() and (out / "heatmap.png").exists()
    assert all(path.read_text() == text for path, text in user.items())


def test_sweep_refuses_a_file_it_did_not_write_under_one_of_its_names(tmp_path, capsys):
    (tmp_path / "results.csv").write_text("a user's own results\n")
    (tmp_path / ".heli3dof-manifest").write_text(
        "# heli3dof manifest: tool sweep. A later run of it deletes only the files listed here.\n")
    with pytest.raises(SystemExit) as exc:
        main(SWEEP + ["--out", str(tmp_path)])
    assert exc.value.code == 2
    _one_error_line(capsys, "results.csv exists and was not written by sweep")
    assert (tmp_path / "results.csv").read_text() == "a user's own results\n"


def test_simulate_refuses_an_existing_output_file_unless_forced(tmp_path, capsys):
    files = {"--out": tmp_path / "run.csv", "--plot": tmp_path / "run.png"}
    for option, target in files.items():
        target.write_text("precious\n")
        with pytest.raises(SystemExit) as exc:
            main(SIMULATE + [option, str(target)])
        assert exc.value.code == 2
        _one_error_line(capsys, f"{option} {target}: the file exists", "--force")
        assert target.read_text() == "precious\n"
    assert main(SIMULATE + ["--out", str(files["--out"]), "--force"]) == 0
    assert files["--out"].read_text().startswith("t,")


def test_a_study_page_beside_hand_written_pages(tmp_path):
    hand = tmp_path / "install.md"
    hand.write_text("hand-written\n")
    page = tmp_path / "study.md"
    page.write_text("an older page of unknown origin\n")
    with pytest.raises(OutputError, match="no .heli3dof-manifest-study"):
        Page(page, "study").prepare()
    with pytest.raises(OutputError, match="study.md exists and was not written by study"):
        Page(page, "study", force=True).prepare()       # --force never replaces it
    assert page.read_text() == "an older page of unknown origin\n"
    page.unlink()                                       # the user moves it away
    first = Page(page, "study", force=True)
    first.prepare()
    (first.figures / "study_a.png").write_bytes(b"png")
    (first.figures / "gallery.png").write_bytes(b"another study's figure")
    assert first.finish("# Study\n\n![a](figures/study_a.png)\n") == []
    again = Page(page, "study")
    again.prepare()                               # its own manifests now: no --force
    (again.figures / "study_b.png").write_bytes(b"png")
    assert again.finish("![b](figures/study_b.png)\n") == ["study_a.png"]
    assert hand.read_text() == "hand-written\n"
    assert (again.figures / "gallery.png").read_bytes() == b"another study's figure"
    assert read_manifest(tmp_path / "figures", ".heli3dof-manifest-study") == ("study", ["study_b.png"])


@pytest.mark.parametrize("module", ["studies.robustness.__main__", "studies.comparison.__main__"])
def test_a_study_refuses_a_foreign_folder_in_one_line_before_any_work(module, tmp_path, capsys):
    import importlib

    (tmp_path / "notes.md").write_text("mine\n")
    with pytest.raises(SystemExit) as exc:
        importlib.import_module(module).main(["--out", str(tmp_path / "page.md")])
    assert exc.value.code == 2
    _one_error_line(capsys, "not an output folder of", "--force")   # no progress line before it
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.md"]
