"""docs/quanser_rig.md and docs/bench-results.md are their results files, rendered.

A figure edited by hand in either page, or a renderer changed without the study run
again, makes the committed page differ from what its renderer makes of the committed
results file (``make rig-docs``, ``make bench`` write both).
"""
from __future__ import annotations

import copy
import json
import shutil
from pathlib import Path

import pytest

import studies.rig_docs as rd
from studies.bench import __main__ as bench
from studies.bench import page as bench_page
from studies.bench.goals import goal_lines
from studies.bench.report import CHECKED, LEAN, PAIRS
from studies.results import blocks, fill, load, results_path
from studies.rig_render import MECHANICS, RENDERED, TABLE, render_blocks

DOCS = Path(__file__).resolve().parents[2] / "docs"
RIG, BENCH = DOCS / "quanser_rig.md", DOCS / "bench-results.md"


def _rig_stale(text: str, data: dict) -> list[str]:
    """The blocks of a rig page that are not what ``data`` renders (or are missing)."""
    have = blocks(text)
    return [n for n, body in render_blocks(data).items() if have.get(n) != body.rstrip()]


def _strict(path: Path) -> dict:
    """A results file read as plain JSON: NaN or Infinity in it is an error."""
    def refuse(name):
        raise ValueError(f"{path.name} holds {name}")
    return json.loads(path.read_text(), parse_constant=refuse)


def test_rig_page_blocks_are_its_results_rendered():
    data = _strict(results_path(RIG))
    assert set(blocks(RIG.read_text())) == set(RENDERED)
    assert _rig_stale(RIG.read_text(), data) == []
    assert len(data["rows"]) == 8 and all(len(r["yaw"]) == len(data["laws"]) for r in data["rows"])


def test_full_law_is_the_most_accurate_on_every_row():
    """What the page says of the table: the quanser_full law's yaw and pitch errors are the
    smallest of the three on every row (equal, to 5 %, to quanser_rig's on its own model)."""
    data = _strict(results_path(RIG))
    full = [law["name"] for law in data["laws"]].index("quanser_full")
    for r in data["rows"]:
        for key in ("yaw", "pitch"):
            others = [v for i, v in enumerate(r[key]) if i != full]
            assert r[key][full] <= 1.05 * min(others), (r, key)


def test_rig_page_law_sizes_are_the_emitted_ones():
    """The paper's size on the page is the committed controller's (a stale page fails);
    every law measured has its size, the full law the largest."""
    data = _strict(results_path(RIG))
    sizes = {law["name"]: law["instructions"] for law in data["laws"]}
    assert sizes["paper"] == rd._instructions(DOCS.parent / "generated")
    assert None not in sizes.values() and sizes["paper"] < sizes["quanser_rig"] < sizes["quanser_full"]
    assert f"paper {sizes['paper']}, quanser_rig {sizes['quanser_rig']}" in RIG.read_text()


def test_bench_page_is_its_results_rendered():
    data = _strict(results_path(BENCH))
    assert BENCH.read_text() == bench_page.document(data)
    names = {n for _, g, r in PAIRS for n in (g, r)} | set(LEAN.values()) | set(CHECKED.values())
    assert names <= set(data["counts"]) and data["run"]["command"] == "make bench"
    assert set(blocks(BENCH.read_text())) == {"settings", "goals", "c-counts", "c-times", "m4", "python",
                                               "run"}


def test_a_figure_edited_by_hand_is_found():
    """One figure changed in each page (a digit of a table cell) no longer matches."""
    rig, data = RIG.read_text(), load(results_path(RIG))
    row = next(ln for ln in rig.splitlines() if ln.startswith("| sine | 0 | 0, 0 |"))
    cell = row.split(" | ")[3]
    edited = rig.replace(row, row.replace(cell, "9" + cell, 1))
    assert edited != rig and _rig_stale(edited, data) == [TABLE]
    text = BENCH.read_text()
    per = f"{load(results_path(BENCH))['counts']['heli3dof_controller']['per_call']:.1f}"
    edited = text.replace(f"| {per} |", f"| {float(per) + 0.1:.1f} |", 1)
    assert edited != text and edited != bench_page.document(load(results_path(BENCH)))


def test_pages_follow_the_results_not_constants():
    rig = copy.deepcopy(load(results_path(RIG)))
    rig["rows"][0]["yaw"][0] = 1.234
    rig["rows"][0]["roll"][1] = None
    rig["laws"][2]["measured"] = False               # a law not measured: n/a, not a number
    body = render_blocks(rig)[TABLE]
    assert "| sine | 0 | 0, 0 | 1.2 / " in body and " / non-finite / n/a deg |" in body
    data = copy.deepcopy(load(results_path(BENCH)))
    data["counts"]["heli3dof_controller"]["per_call"] = 2 * data["counts"]["ref_controller"][
        "per_call"]
    ok, line = bench_page.verdict(data)
    assert not ok and line.startswith("FAIL: double controller generated/hand-written = 2.000")
    assert "| **2.000** |" in bench_page.document(data)


def _copy(tmp_path: Path, page: Path, tool: str) -> Path:
    out = tmp_path / page.name
    for f in (page, results_path(page), DOCS / f".heli3dof-manifest-{tool}"):
        shutil.copy(f, tmp_path / f.name)
    return out


def test_rig_render_refills_the_page_from_its_results(tmp_path):
    page = _copy(tmp_path, RIG, "rig-docs")
    page.write_text(fill(RIG.read_text(), {TABLE: "| stale |", MECHANICS: "stale"}))
    assert rd.main(["--out", str(page), "--render"]) == 0
    assert page.read_text() == RIG.read_text()
    assert results_path(page).read_text() == results_path(RIG).read_text()


def test_bench_render_rewrites_the_page_from_its_results(tmp_path):
    page = _copy(tmp_path, BENCH, "bench")
    page.write_text("stale\n")
    status = 0 if bench_page.verdict(load(results_path(BENCH)))[0] else 1
    assert bench.main(["--out", str(page), "--render"]) == status
    assert page.read_text() == BENCH.read_text()
    assert (tmp_path / ".heli3dof-manifest-bench").read_text() == \
        (DOCS / ".heli3dof-manifest-bench").read_text()


@pytest.mark.parametrize("page, tool", [(RIG, "rig-docs"), (BENCH, "bench")])
def test_render_without_its_results_is_refused_in_one_line(tmp_path, capsys, page, tool):
    out = _copy(tmp_path, page, tool)
    results_path(out).write_text('{"run": {}}\n')
    before = out.read_text()
    main = rd.main if tool == "rig-docs" else bench.main
    try:
        status = main(["--out", str(out), "--render"])
    except SystemExit as exc:
        status = exc.code
    assert status == 2 and out.read_text() == before
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "run without --render" in err[0]


def _goal(data: dict, name: str) -> str:
    """The goals row named ``name`` as the page renders it from ``data``."""
    rows = [r for r in goal_lines(data) if r.startswith(f"| {name} |")]
    assert len(rows) == 1, name
    return rows[0]


def test_goals_compare_each_ratio_with_its_limit_and_reference():
    data = copy.deepcopy(load(results_path(BENCH)))
    lean = data["counts"]["lean_f32_controller"]["per_call"]
    data["counts"]["heli3dof_f32_controller"]["per_call"] = 1.149 * lean
    data["counts"]["lean_checked_f32_controller"]["per_call"] = 1.2 * lean
    assert _goal(data, "x86 instructions, float controller") == \
        "| x86 instructions, float controller | 1.15 | **1.149** | PASS | 1.200 |"
    data["counts"]["heli3dof_f32_controller"]["per_call"] = 1.151 * lean
    assert "| **1.151** | FAIL |" in _goal(data, "x86 instructions, float controller")
    batch = data["python"][1]
    batch["generated"] = 0.31 * batch["reference"]
    assert "| 0.3 | **0.310** | FAIL | - |" in _goal(data, "Python, batch of 10^6 rows")
    for r in data["m4"]:
        r["cycles"] = {"heli3dof_f32_controller": 109.0, "lean_f32_controller": 100.0}.get(
            r["name"], r["cycles"])
    assert "| 1.1 | **1.090** | PASS |" in _goal(data, "Cortex-M4F estimated cycles, float controller")
    data["m4"] = {"skipped": "no QEMU"}
    assert "| - | (skipped) |" in _goal(data, "Cortex-M4F estimated cycles, float controller")
