"""Output folders (heli3dof/outdir.py, ``python -m derive --out``): a manifest of what was
written; a later run deletes only stale files it wrote; a user's files always stay.

Fast: the module on fake file dicts, and the command line in-process with the derivation
and the emission replaced by fakes (the refusals come before any derivation).
"""
import pytest

import derive.__main__ as derive_cli
from heli3dof.outdir import MANIFEST, OutputDir, OutputError, read_manifest

V1 = {"c/pfx.h": "/* v1 */\n", "c/pfx_controller.c": "int a;\n", "c/old/pfx_gone.c": "int g;\n",
      "casadi/f.casadi": b"\x00\x01", "__init__.py": "X = 1\n"}
V2 = {k: v for k, v in V1.items() if k != "c/old/pfx_gone.c"} | {"c/pfx_new.c": "int n;\n"}
USER = {"main.c": "int main(void) { return 0; }\n", "drivers/uart.c": "void uart(void) {}\n",
        "c/notes.txt": "mine\n"}


def _run(folder, files, force=False, tool="derive"):
    out = OutputDir(folder, force=force, tool=tool)
    out.prepare()
    out.write_files(files)
    return out.finish()


def _plant(folder, files):
    for rel, text in files.items():
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_text(text)


def _tree(folder):
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}


def test_user_files_survive_and_only_stale_listed_files_go(tmp_path):
    out = tmp_path / "fw_src"
    assert _run(out, V1) == []
    assert read_manifest(out) == ("derive", sorted(V1))
    _plant(out, USER)
    assert _run(out, V2) == ["c/old/pfx_gone.c"]
    assert _tree(out) == set(V2) | set(USER) | {MANIFEST}
    assert all((out / k).read_text() == v for k, v in USER.items())
    assert (out / "casadi/f.casadi").read_bytes() == b"\x00\x01"
    assert not (out / "c/old").exists()             # emptied by the deletion: removed
    assert read_manifest(out) == ("derive", sorted(V2))
    lines = (out / MANIFEST).read_text().splitlines()
    assert lines[0].startswith("# heli3dof manifest: tool derive.") and lines[1:] == sorted(V2)


def test_non_empty_folder_without_manifest_is_refused(tmp_path):
    _plant(tmp_path, USER)
    with pytest.raises(OutputError) as exc:
        _run(tmp_path, V1)
    msg = str(exc.value)
    assert "\n" not in msg and str(tmp_path) in msg and "--force" in msg
    assert _tree(tmp_path) == set(USER)             # nothing written, not even a manifest


def test_force_writes_and_keeps_user_files(tmp_path):
    """--force writes into a folder that is not the tool's, never over a user's file of an
    emitted name: that one is refused by name, before anything is written."""
    _plant(tmp_path, USER | {"c/pfx.h": "/* the user's old copy */\n"})
    with pytest.raises(OutputError, match="c/pfx.h exists and was not written by derive"):
        _run(tmp_path, V1, force=True)
    assert (tmp_path / "c/pfx.h").read_text() == "/* the user's old copy */\n"
    assert not (tmp_path / MANIFEST).exists() and not (tmp_path / "c/pfx_controller.c").exists()
    (tmp_path / "c/pfx.h").unlink()                                  # the user moves it away
    assert _run(tmp_path, V1, force=True) == []
    assert all((tmp_path / k).read_text() == v for k, v in USER.items())
    assert read_manifest(tmp_path) == ("derive", sorted(V1))
    assert _run(tmp_path, V2, force=True) == ["c/old/pfx_gone.c"]
    assert _tree(tmp_path) == set(V2) | set(USER) | {MANIFEST}


def test_an_unlisted_file_of_an_emitted_name_is_not_overwritten(tmp_path):
    _run(tmp_path, V1)
    (tmp_path / "c/pfx_new.c").write_text("the user's\n")
    with pytest.raises(OutputError, match="pfx_new.c exists and was not written by derive"):
        _run(tmp_path, V2)
    assert (tmp_path / "c/pfx_new.c").read_text() == "the user's\n"
    assert (tmp_path / "c/old/pfx_gone.c").exists()  # refused before anything was touched


def test_out_that_is_a_file_is_refused(tmp_path):
    target = tmp_path / "main.c"
    target.write_text("int main;\n")
    for force in (False, True):
        with pytest.raises(OutputError, match="is a file, not a folder") as exc:
            _run(target, V1, force=force)
        assert "\n" not in str(exc.value)
    assert target.read_text() == "int main;\n"


def test_a_manifest_never_reaches_outside_or_into_another_tool(tmp_path):
    out, victim = tmp_path / "out", tmp_path / "victim.c"
    victim.write_text("keep\n")
    _run(out, V1)
    text = (out / MANIFEST).read_text()
    (out / MANIFEST).write_text(text + "../victim.c\n" + str(victim) + "\n")
    assert _run(out, V1) == []
    assert victim.read_text() == "keep\n"
    with pytest.raises(OutputError, match="written by derive, not sweep"):
        _run(out, {"results.csv": "a\n"}, tool="sweep")


# --- the command line, in-process, with a fake emission -------------------------------

@pytest.fixture
def cli(monkeypatch):
    """``python -m derive`` whose derivation and emission are fakes (V1, then whatever
    ``cli.files`` is set to)."""
    state = {"files": V1}
    monkeypatch.setattr(derive_cli, "run_derivation", lambda plant, log=None, order=None: object())
    monkeypatch.setattr(derive_cli, "emit_all", lambda d, prefix, log=None, floors=None: state["files"])

    def run(*args):
        return derive_cli.main(list(args))

    run.state = state
    return run


def _exit_2_one_line(capsys, run, *args):
    with pytest.raises(SystemExit) as exc:
        run(*args)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


def test_cli_keeps_user_files_and_deletes_stale_ones(cli, tmp_path, capsys):
    out = tmp_path / "fw_src"
    assert cli("--out", str(out)) == 0
    _plant(out, USER)
    cli.state["files"] = V2
    assert cli("--out", str(out)) == 0
    assert _tree(out) == set(V2) | set(USER) | {MANIFEST}
    assert "deleted 1 it wrote before" in capsys.readouterr().out


def test_cli_refuses_a_foreign_folder_and_a_file(cli, tmp_path, capsys):
    _plant(tmp_path, USER)
    err = _exit_2_one_line(capsys, cli, "--out", str(tmp_path))
    assert err.startswith("python -m derive: error: ") and str(tmp_path) in err and "--force" in err
    assert _tree(tmp_path) == set(USER)
    err = _exit_2_one_line(capsys, cli, "--out", str(tmp_path / "main.c"))
    assert "main.c is a file, not a folder" in err
    err = _exit_2_one_line(capsys, cli, "--check", "--out", str(tmp_path / "main.c"))
    assert "is a file, not a folder" in err
    assert cli("--out", str(tmp_path), "--force") == 0
    assert _tree(tmp_path) == set(V1) | set(USER) | {MANIFEST}


def test_cli_program_name_and_help(monkeypatch, capsys):
    monkeypatch.setattr("sys.argv", ["/venv/bin/heli3dof-derive"])
    with pytest.raises(SystemExit):
        derive_cli.main(["--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert text.startswith("usage: heli3dof-derive ")
    assert "deletes only listed files it no longer emits, never other files" in text
    assert "nothing it did not write is deleted" in text


def test_a_shared_folder_keeps_one_manifest_per_tool(tmp_path):
    # Two studies write into docs/ beside a hand-written page: each deletes only its own.
    (tmp_path / "install.md").write_text("hand-written\n")
    for tool, files in (("robustness", {"robustness.md": "r1"}), ("comparison", {"comparison.md": "c"})):
        out = OutputDir(tmp_path, force=True, tool=tool, shared=True)
        out.prepare()
        out.write_files(files)
        out.finish()
    again = OutputDir(tmp_path, tool="robustness", shared=True)
    again.prepare()                      # its own manifest: no --force needed
    again.write_files({"robustness2.md": "r2"})
    assert again.finish() == ["robustness.md"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        ".heli3dof-manifest-comparison", ".heli3dof-manifest-robustness", "comparison.md",
        "install.md", "robustness2.md"]
    assert read_manifest(tmp_path, ".heli3dof-manifest-comparison") == ("comparison", ["comparison.md"])
    with pytest.raises(OutputError, match="no .heli3dof-manifest-figures"):
        OutputDir(tmp_path, tool="figures", shared=True).prepare()
