"""generated/ is a pure, deterministic function of derive/ + templates/, and drift is caught.

Each derivation takes seconds, so this file adds none: it reuses the session's
derivation of the paper (whatever SymPy's cache holds by then, under this process's
random hash seed), and its one in-memory emission must equal the committed tree.
This is ``make test``'s drift check (tests/conftest.py runs this file first on its
worker). The command line's check runs in-process on the session's derivation: ``python
-m derive --check`` passes on the committed tree, and on a hand-edited copy (``--out
COPY``) it fails and reports the hand edit and nothing else. The installed wheel's
``python -m derive --out`` (tests/install, its own process, ``PYTHONHASHSEED=12345``)
compares every committed file too. So the committed files are compared across hash
seeds (set/dict order in SymPy) and cache states.
"""
import re
import shutil

import pytest

from derive.__main__ import main as derive_main
from derive.emit.contract import DEFAULT_FLOORS
from derive.emit.emitter import emit_all
from derive.emit.files import diff_files
from heli3dof.outdir import MANIFEST, OutputDir, manifest_text
from tests.conftest import REPO, derived

EDITED = "c/heli3dof_controller.c"
HAND_EDIT = "/* hand edit: must be caught by the drift check */\n"


def _edit(root):
    path = root / EDITED
    path.write_text(path.read_text(encoding="utf-8") + HAND_EDIT, encoding="utf-8", newline="\n")


def _copy_generated(dst):
    shutil.copytree(REPO / "generated", dst, ignore=shutil.ignore_patterns("__pycache__"))
    return dst


@pytest.fixture(scope="session")
def emitted():
    """One in-memory emission {relative path: content} of the session's derivation."""
    return emit_all(derived("paper"))


def _with_manifest(files):
    """The emission and the manifest ``python -m derive`` writes beside it."""
    return {**files, MANIFEST: manifest_text("derive", files)}


def test_in_memory_emission_equals_the_committed_tree(emitted):
    diff = diff_files(_with_manifest(emitted), REPO / "generated")
    assert diff == "", f"in-process output differs from generated/:\n{diff[:4000]}"
    # the emission covers the whole contract
    expected = {"__init__.py", "DERIVATION.md", "c/heli3dof.h", "c/heli3dof_f32.h"} | {
        f"c/heli3dof_{p}{f}.c" for p in ("", "f32_")
        for f in ("controller", "plant", "flat_outputs", "normal_form", "baseline")}
    assert expected <= set(emitted)
    assert all(isinstance(v, str) for k, v in emitted.items() if not k.endswith(".casadi"))


def _sections(diff):
    """Unified diff -> {file named in its '+++ b/generated/...' line: body lines}."""
    out, current = {}, None
    for line in diff.splitlines():
        m = re.match(r"\+\+\+ b/generated/(\S+)", line)
        if m:
            current = m.group(1)
            out[current] = []
        elif current and not line.startswith("--- "):
            out[current].append(line)
    return out


def _assert_reports_only_the_hand_edit(diff):
    assert f"--- a/generated/{EDITED}" in diff.splitlines()
    assert f"+++ b/generated/{EDITED}" in diff.splitlines()
    sections = _sections(diff)
    assert EDITED in sections, diff[:2000]
    body = sections[EDITED]
    removed = [l for l in body if l.startswith("-")]
    added = [l for l in body if l.startswith("+")]
    assert removed == ["-" + HAND_EDIT.rstrip("\n")] and added == [], "\n".join(body)
    assert body[0].startswith("@@ ")


def test_diff_files_reports_a_hand_edit(emitted, tmp_path):
    root = _copy_generated(tmp_path / "generated")
    _edit(root)
    diff = diff_files(_with_manifest(emitted), root)
    _assert_reports_only_the_hand_edit(diff)
    # a stray file is reported too; writing restores every emitted file and keeps the
    # stray one (not in the manifest: not written by derive), which the check still reports
    (root / "c" / "stray.c").write_text("int stray;\n")
    diff = diff_files(_with_manifest(emitted), root)
    assert "--- a/generated/c/stray.c" in diff and "-int stray;" in diff
    out = OutputDir(root)
    out.prepare()
    out.write_files(emitted)
    assert out.finish() == []
    assert (root / "c" / "stray.c").read_text() == "int stray;\n"
    rest = diff_files(_with_manifest(emitted), root)
    assert set(re.findall(r"^[-+]{3} [ab]/generated/(\S+)", rest, flags=re.M)) == {"c/stray.c"}
    assert (root / EDITED).read_text(encoding="utf-8") == emitted[EDITED]


@pytest.fixture
def session_cli(emitted, monkeypatch):
    """``python -m derive`` in-process on the session's derivation and its emission."""
    monkeypatch.setattr("derive.__main__.run_derivation",
                        lambda plant, log=None, order=None: derived(plant.name))
    monkeypatch.setattr("derive.__main__.emit_all", lambda d, prefix, log=None, floors=None: (
        emitted if d is derived("paper") and prefix == "heli3dof" and floors == DEFAULT_FLOORS
        else emit_all(d, prefix, log, floors)))
    return derive_main


def test_check_passes_on_the_committed_tree(emitted, session_cli, capsys):
    """``python -m derive --check`` (generated/ of the checkout): exit 0, nothing written."""
    before = {p: p.stat().st_mtime_ns for p in (REPO / "generated").rglob("*") if p.is_file()}
    code = session_cli(["--check"])
    out = capsys.readouterr().out
    assert code == 0, out[-4000:]
    assert f"is up to date ({len(emitted)} files" in out and "---" not in out
    assert {p: p.stat().st_mtime_ns for p in (REPO / "generated").rglob("*") if p.is_file()} == before


def test_check_fails_with_diff_on_edited_copy(emitted, session_cli, tmp_path, capsys):
    """``python -m derive --check --out COPY`` on a hand-edited copy: exit 1, the edit, "stale"."""
    root = _copy_generated(tmp_path / "generated")
    _edit(root)
    code = session_cli(["--check", "--out", str(root)])
    out = capsys.readouterr().out
    assert code == 1, f"expected exit 1 for a hand-edited generated/, got {code}\n{out}"
    _assert_reports_only_the_hand_edit(out)
    named = set(re.findall(r"^\+\+\+ b/generated/(\S+)", out, flags=re.M))
    assert named == {EDITED}, f"the check reports other files too: {named}"
    assert "stale" in out
    # the edited copy is left as it was: --check writes nothing
    assert (root / EDITED).read_text(encoding="utf-8") == emitted[EDITED] + HAND_EDIT
