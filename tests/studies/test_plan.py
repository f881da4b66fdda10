"""The studies' batched jobs: designs of a law simulated together, rows as alone."""
import numpy as np

from sim.run.options import RunOptions
from sim.sweeps.runner import design, run_sweep
from studies.comparison import designs as D
from studies.plan import Sweep, measure, sweep_command
from studies.tables import err_cell, limit

STEP = RunOptions(scenario="step", integrator="rk4", rate=100.0, t_final=0.5)


def test_designs_in_one_batch_give_each_row_as_a_sweep_of_its_own():
    # The two-timescale law with its own gains and with the integral law's k1, k2, and the
    # dynamic extension with its p set directly: one job per law, every row as alone.
    tt_ab = D.ablations()[1]
    sweeps = [Sweep("roll", STEP, ("phi0_deg=0,60,89.5",), (D.two_timescale(), tt_ab, D.dynext("own"))),
              Sweep("other", STEP, ("Omega2_scale=0.9",), (D.two_timescale(),))]
    out = measure(sweeps, workers=1)
    table = design(["phi0_deg=0,60,89.5"], [], None, 0)
    alone = run_sweep(STEP.replace(law="two-timescale", **tt_ab.changes), table)
    got = out["roll"]["designs"][tt_ab.label]
    for key in ("max_err_psib", "rms_err_thb", "max_abs_u_s", "max_abs_phi_deg"):
        np.testing.assert_array_equal(np.array(got[key], float), alone[key])
    plain = out["roll"]["designs"]["two-timescale"]["max_abs_u_s"]
    assert plain != got["max_abs_u_s"]  # the gains reached the batch
    dx = out["roll"]["designs"]["dynext (own)"]
    cells = [err_cell(dx, i) for i in range(3)]
    assert cells[2] == "lost at 0 s (singular)"  # |ubar_s| = cos(89.5 deg) Omega2 < 0.01
    assert "lost" not in cells[0]
    assert out["other"]["grid"] == {"Omega2_scale": [0.9]}


def test_the_dynamic_extensions_own_rule_sets_all_four_pitch_poles():
    d = dict(D.dynext("own").p_law)
    b = [d[i] for i in range(6, 10)]  # b0..b3
    np.testing.assert_allclose(np.roots([1.0, *b[::-1]]), -5.0, atol=2e-3)
    i = D.integral("slowest").changes
    k1, k2, ki = i["gains"][0], i["gains"][1], i["ki"][1]
    np.testing.assert_allclose(sorted(np.roots([1.0, k2, k1, ki]).real / 0.2), [-5, -5, -1], atol=1e-4)


def test_limit_walks_from_the_easy_end():
    s = {"grid": {"rate": [1, 5, 10, 50]},
         "designs": {"a": {"tracked": [True, False, True, True], "lost_control": [0, 1, 0, 0]}}}
    assert limit(s, "rate", "a", "down") == 10  # 1 Hz tracks, but 5 Hz does not
    assert limit(s, "rate", "a", "up") == 1


def test_sweep_command():
    s = Sweep("x", STEP.replace(hold=True), ("delay=1",), ())
    assert sweep_command(s) == ("python -m sim sweep --scenario step --integrator rk4 --rate 100 "
                                "--t-final 0.5 --hold --grid delay=1 --law LAW")
