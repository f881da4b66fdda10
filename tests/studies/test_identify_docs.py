"""docs/identification.md: its block is what its results file renders, and the results hold
what the page claims (the rig's values recovered, the 30 s budget of a 60 s log, the
validation far better than the lab model's)."""
from __future__ import annotations

from pathlib import Path

from studies.identify_docs import FIGURE, PAGE, TABLE, render_blocks
from studies.results import blocks, load, results_path

TOLERANCE = {"epsilon": 0.15, "Omega2": 0.01, "J_ratio": 0.01, "nu": 0.03, "c_theta": 0.05,
             "c_psi": 0.01, "omega2": 0.01, "a": 0.01, "b": 0.01, "motor_lag": 0.02}


def test_page_block_is_the_results_rendering():
    data = load(results_path(PAGE))
    assert blocks(PAGE.read_text())[TABLE] == render_blocks(data)[TABLE]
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
