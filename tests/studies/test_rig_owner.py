"""studies.rig_owner: docs/rig-owner.md's measured blocks are its results file, rendered."""
from __future__ import annotations

import copy
import shutil
from pathlib import Path

from studies import rig_owner
from studies.results import blocks, fill, load, results_path

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGE = DOCS / "rig-owner.md"
MANIFEST = ".heli3dof-manifest-rig-owner"


def test_committed_blocks_are_rendered_from_the_committed_results():
    have = blocks(PAGE.read_text())
    want = rig_owner.render_blocks(load(results_path(PAGE)))
    assert set(want) == set(rig_owner.RENDER) and set(want) <= set(have)
    for name, body in want.items():
        assert have[name] == body.rstrip(), f"block {name} of {PAGE.name} is not its results'"


def test_blocks_follow_the_results_and_judge_the_goals():
    res = copy.deepcopy(load(results_path(PAGE)))
    res["sine"]["observer"]["max_err_psib"][0] = 7.8e-4   # above one travel count
    res["sine"]["observer"]["max_err_thb"][1] = 1.4e-3    # below one elevation count
    res["setpoint"]["max_F1"][0] = 3.0
    out = rig_owner.render_blocks(res)
    assert "yaw 7.80e-04 rad against 7.7e-4 (**missed**)" in out["rig-goals"]
    assert "pitch 1.40e-03 rad against 1.5e-3 (met)" in out["rig-goals"]
    assert "| **observer 2 Hz (default)** | 7.80e-04 |" in out["rig-table"]
    assert "outside +-2.85" in out["rig-setpoint"].splitlines()[2]


def test_smoke_run_fills_only_the_blocks_and_render_restores(tmp_path):
    page = tmp_path / PAGE.name
    shutil.copy(PAGE, page)
    shutil.copy(DOCS / MANIFEST, tmp_path / MANIFEST)
    before = page.read_text()
    assert rig_owner.main(["--out", str(page), "--size", "smoke"]) == 0
    res = load(results_path(page))
    assert res["size"] == "smoke" and res["t_sine"] == 0.5
    assert set(res["sine"]) == {"full", "differentiator", "observer"}
    after = page.read_text()
    assert fill(after, blocks(before)) == before  # the prose is untouched
    assert blocks(after) == {k: v.rstrip() for k, v in rig_owner.render_blocks(res).items()}
    # the smoke measurement is the simulator's: the observer row is the sweep's own run
    from sim.run.integrate import run
    from sim.run.options import RunOptions

    alone = run(RunOptions(scenario="sine", integrator="rk4", hold=True, delay=1, t_final=0.5,
                           sensors="encoders", estimator="observer", dt_out=1e-3)).summary
    assert res["sine"]["observer"]["max_err_psib"][0] == float(alone["max_err_psib"])
    shutil.copy(results_path(PAGE), results_path(page))
    assert rig_owner.main(["--out", str(page), "--render"]) == 0
    assert page.read_text() == PAGE.read_text()


def test_each_printed_command_runs_what_its_row_ran():
    """The page's commands, parsed by the simulator's own parser, are the runs of the table:
    the lag of 1/6 s exactly (not a rounded 0.16667), one sample of delay at 1 kHz, the
    row's sensors and estimator, the sine's 40 s; each printed command reproduces its row."""
    from studies.rig_owner import LAG, ROWS, sweep_of

    data = load(results_path(PAGE))
    for (_, sensors, estimator), command in zip(ROWS, data["commands"]):
        opts, table = sweep_of(command)
        assert list(table) == ["motor_lag"] and list(table["motor_lag"]) == [0.0, LAG]
        assert (opts.sensors, opts.estimator, opts.delay, opts.rate, opts.hold) == \
            (sensors, estimator, 1, 1000.0, True)
        assert opts.scenario_obj.t_final == data["t_sine"]


def test_each_bandwidth_row_runs_its_command():
    """The bandwidth sweep's rows: each command sets every axis of its estimator to the
    row's bandwidth, on the C backend, the lag of 1/6 s exactly."""
    from studies.rig_owner import BANDWIDTHS, LAG, sweep_of

    rows = load(results_path(PAGE))["bandwidths"]
    assert [(r["estimator"], r["f"]) for r in rows] == [(e, f) for e, fs in BANDWIDTHS for f in fs]
    for r in rows:
        opts, table = sweep_of(r["command"])
        assert opts.estimator == r["estimator"] and opts.backend == "c"
        assert opts.estimator_settings == {"f_psi": r["f"], "f_theta": r["f"], "f_phi": r["f"]}
        assert list(table["motor_lag"]) == [0.0, LAG]
