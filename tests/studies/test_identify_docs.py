"""docs/identification.md: its blocks are what its results file renders, and the results hold
what the page claims (the rig's values recovered, the 30 s budget of a 60 s log, the
validation far better than the lab model's; on every rig of the table the identified
values fly far closer than the lab values)."""
from __future__ import annotations

from pathlib import Path

from studies.identify_docs import FIGURE, PAGE, RENDERED, TABLE, render_blocks
from studies.identify_rigs import FLY_GOALS, GOALS, RIGS
from studies.results import blocks, load, results_path

TOLERANCE = {"epsilon": 0.15, "Omega2": 0.01, "J_ratio": 0.01, "nu": 0.03, "c_theta": 0.05,
             "c_psi": 0.01, "omega2": 0.01, "a": 0.01, "b": 0.01, "motor_lag": 0.02}


def test_page_block_is_the_results_rendering():
    data = load(results_path(PAGE))
    page, rendered = blocks(PAGE.read_text()), render_blocks(data)
    for name in RENDERED:
        assert page[name] == rendered[name], name
    assert (PAGE.parent / data["figure"]).resolve() == FIGURE and FIGURE.stat().st_size > 0


def test_results_hold_what_the_page_says():
    data = load(results_path(PAGE))
    for name, tol in TOLERANCE.items():
        v, lo, hi = data["fit"][name]
        assert abs(v - data["true"][name]) <= tol * abs(data["true"][name]), name
    assert data["t_log"] == 60.0 and data["seconds"] <= 30.0
    ident, lab = data["validation"]["identified"], data["validation"]["lab"]
    assert all(5 * i < l for i, l in zip(ident, lab))
    assert not data["run"]["source"].endswith("-dirty")


def test_rigs_hold_what_the_page_says():
    """Each rig of the table: its values are those of studies.identify_rigs.RIGS, each
    identified within 3 times its goal (the table shows each error), and the identified
    values fly at least 10 times closer than the lab values in yaw and pitch; the
    identification issue's rig (A) meets every goal."""
    rigs = load(results_path(PAGE))["rigs"]["rigs"]
    assert set(rigs) == set(RIGS)
    for name, r in rigs.items():
        assert r["true"] == {k: RIGS[name][k] for k in r["true"]}
        for k, goal in GOALS.items():
            assert abs(r["identified"][k] / r["true"][k] - 1) <= 3 * goal, (name, k)
        for y in ("psib", "thb"):
            assert 10 * r["flown"]["identified"][y] < r["flown"]["lab"][y], (name, y)
        assert r["seconds"] <= 30.0
    a = rigs["A"]
    assert all(abs(a["identified"][k] / a["true"][k] - 1) <= g for k, g in GOALS.items())
    assert all(a["flown"]["identified"][y] <= g for y, g in FLY_GOALS.items())
