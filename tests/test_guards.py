"""The laws' singular-state guards: their activity per run, and laws emitted without them.

``python -m derive --guard-floor 1e-12 --out DIR`` (once per session, on the session's
derivation) emits the laws with the floors of COS_PHI_MIN, A_MIN and UBAR_MIN at 1e-12;
``--law-dir DIR`` runs them. Where no guard fires they are the generated laws; where one
fires they are not, and the runs report the guards' activity.
"""
import ctypes
import math

import numpy as np
import pytest

from tests.conftest import derived
from heli3dof import generated
from sim.model.folder_laws import folder_laws
from sim.model.laws import EMITTED_LAWS, folder_law, get_law
from sim.run.integrate import run
from sim.run.metrics import GUARDS, Metrics
from sim.run.options import RunOptions

pytestmark = pytest.mark.derivation
FLOOR = 1e-12
LAB = dict(generated.LAB_HELICOPTER)
#: The contract's status bit of each guard (E_COS_PHI, E_THRUST, E_UBAR_S).
BITS = {"guard_cos_phi": 2, "guard_a": 4, "guard_ubar": 64}
P = np.array([LAB["epsilon"], LAB["Omega2"], 0.2, 25.0, 10.0, 1.0, 4.0, 6.0, 4.0])


@pytest.fixture(scope="session")
def unclamped(tmp_path_factory):
    """``python -m derive --guard-floor 1e-12 --out DIR``, in-process on the session's
    derivation of the paper's plant."""
    import derive.__main__ as derive_cli

    out = tmp_path_factory.mktemp("unclamped") / "law"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(derive_cli, "run_derivation", lambda plant, log=None, order=None: derived(plant.name))
        assert derive_cli.main(["--guard-floor", str(FLOOR), "--out", str(out)]) == 0
    return out


def _out(law, *args):
    """The law's outputs (u, and s_dot of a stateful law) side by side, (N, k)."""
    out = law.function(*args)
    return np.concatenate(out, axis=1) if isinstance(out, tuple) else out


def _states(rng, n, phi_deg):
    x = rng.uniform(-0.5, 0.5, (n, 6))
    x[:, 4] = np.radians(phi_deg)
    ref = rng.uniform(-0.3, 0.3, (n, 10))
    return x, ref


def test_the_folder_carries_the_floor_in_every_language(unclamped):
    module = folder_law(str(unclamped)).function.__globals__
    assert module["COS_PHI_MIN"] == module["A_MIN"] == module["UBAR_MIN"] == FLOOR
    for header, prefix in (("heli3dof.h", "HELI3DOF_"), ("heli3dof_f32.h", "HELI3DOF_F32_")):
        text = (unclamped / "c" / header).read_text()
        for name in ("COS_PHI_MIN", "A_MIN", "UBAR_MIN"):
            assert f"#define {prefix}{name} 1e-12" in text.replace("1e-12f", "1e-12"), (header, name)
    assert folder_laws(str(unclamped)) == EMITTED_LAWS


def test_no_guard_fires_same_outputs_where_one_fires_they_differ(unclamped):
    rng = np.random.default_rng(7)
    for name in ("two-timescale", "printed", "integral"):
        ours, free = get_law(name), folder_law(str(unclamped), name)
        extra = (np.array([0.1, -0.2]),) if ours.n_state else ()
        p = np.concatenate([P, [0.5, 0.5]]) if name == "integral" else P
        x, ref = _states(rng, 200, rng.uniform(-89.0, 89.0, 200))
        args = (x, *extra, ref, p)
        assert not np.any(ours.status(*args) & 6)
        np.testing.assert_array_equal(_out(ours, *args), _out(free, *args))
        x, ref = _states(rng, 200, rng.uniform(89.5, 90.5, 200))   # |cos phi| < 1e-2
        args = (x, *extra, ref, p)
        assert np.all(ours.status(*args) & 2) and not np.any(free.status(*args) & 2)
        u, v = _out(ours, *args), _out(free, *args)
        assert np.all(np.any(u != v, axis=1)), name
        x, ref = _states(rng, 50, 30.0)
        ref[:, 7] = 0.005 - LAB["Omega2"]                             # thb_c'' + Omega2 < A_MIN
        args = (x, *extra, ref, p)
        assert np.all(ours.status(*args) == 4) and np.all(free.status(*args) == 0)
        u, v = _out(ours, *args), _out(free, *args)
        assert np.all(np.any(u != v, axis=1)), name


def test_dynext_unclamped_below_ubar_min(unclamped):
    ours, free = get_law("dynext"), folder_law(str(unclamped), "dynext")
    rng = np.random.default_rng(3)
    p = np.concatenate([P[:2], [1.0, 4.0, 6.0, 4.0, 25.0, 20.0, 11.0, 4.0]])
    x, ref = _states(rng, 100, 20.0)
    xi = np.column_stack([rng.uniform(0.3, 1.0, 100), rng.uniform(-1.0, 1.0, 100)])
    assert not np.any(ours.status(x, xi, ref, p) & 64)
    np.testing.assert_array_equal(_out(ours, x, xi, ref, p), _out(free, x, xi, ref, p))
    xi[:, 0] = rng.uniform(-4e-3, 4e-3, 100)                        # |ubar_s| < 1e-2
    assert np.all(ours.status(x, xi, ref, p) & 64) and not np.any(free.status(x, xi, ref, p) & 64)
    assert np.all(np.any(_out(ours, x, xi, ref, p) != _out(free, x, xi, ref, p), axis=1))
    assert ours.ubar_min == 1e-2 and free.ubar_min == FLOOR


def test_the_folders_c_is_unclamped_too(unclamped, tmp_path):
    from studies.reference.cbuild import build_shared

    lib = build_shared([unclamped / "c" / "heli3dof_controller.c"], tmp_path / "libu.so")
    x, ref = _states(np.random.default_rng(1), 1, 89.8)
    u = np.zeros(2)
    dbl = lambda a: np.ascontiguousarray(a, float).ctypes.data_as(ctypes.c_void_p)
    assert lib.heli3dof_controller(dbl(x[0]), dbl(ref[0]), dbl(P), dbl(u)) == 0  # no E_COS_PHI
    np.testing.assert_allclose(u, folder_law(str(unclamped)).function(x[0], ref[0], P),
                               rtol=1e-12)


def test_guard_fractions_count_each_bit_up_to_the_loss():
    m = Metrics(np.zeros((6, 10)), np.zeros((6, 6)), np.tile(P, (3, 1)))
    for t, bits in enumerate(([2, 4, 64], [6, 0, 64], [0, 4, 66], [2, 0, 64])):
        if t == 2:
            m.t_lost[2] = 2.0                 # lost at t = 2: the sample at 2 counts, 3 not
        m.guards(np.array(bits), float(t))
    s = m.summary()
    assert GUARDS == BITS
    np.testing.assert_array_equal(s["guard_cos_phi"], [3 / 4, 0, 1 / 3])
    np.testing.assert_array_equal(s["guard_a"], [1 / 4, 2 / 4, 0])
    np.testing.assert_array_equal(s["guard_ubar"], [0, 0, 1])


def _step(law, phi0_deg, folder=None, t_final=4.0):
    return run(RunOptions(scenario="step", law=law, integrator="rk4", t_final=t_final,
                          x0=(0, 0, 0, 0, math.radians(phi0_deg), 0),
                          law_dir=None if folder is None else str(folder)))


def test_a_step_from_89_7_deg_roll_with_and_without_the_clamps(unclamped):
    for law in ("two-timescale", "integral"):
        ours, free = _step(law, 89.7), _step(law, 89.7, unclamped)
        for r in (ours, free):   # the engine's fractions are the recorded status's
            keep = r.t <= (r.lost_at if r.lost_at is not None else np.inf) + 1e-12
            for key, bit in BITS.items():
                assert r.summary[key] == pytest.approx(np.mean(r.status[keep] & bit != 0))
        assert ours.summary["guard_cos_phi"] > 0.1 and ours.lost_at is not None, law
        assert ours.summary["guard_a"] == ours.summary["guard_ubar"] == 0, law
        assert free.summary["guard_cos_phi"] == 0 and free.lost_at is None, law
        assert free.summary["guard_a"] == free.summary["guard_ubar"] == 0
    ours, free = _step("dynext", 89.7), _step("dynext", 89.7, unclamped)
    assert ours.summary["guard_ubar"] == 1 and ours.lost_at == 0.0      # singular at the start
    assert free.summary["guard_ubar"] == 0 and free.lost_at is None


@pytest.mark.parametrize("law", EMITTED_LAWS)
def test_every_law_of_the_folder_runs_like_the_generated_one_off_the_guards(unclamped, law):
    ours, free = _step(law, 10.0, t_final=1.0), _step(law, 10.0, unclamped, t_final=1.0)
    np.testing.assert_array_equal(ours.x, free.x)
    assert free.law_label == f"{law} law of {unclamped}"


@pytest.mark.parametrize("argv, message", [
    (["--guard-floor", "1e-12"], "--guard-floor needs --out DIR"),
    (["--guard-floor", "1e-12", "--out", "generated"], "--guard-floor needs --out DIR"),
    (["--guard-floor", "0", "--out", "{tmp}/x"], "--guard-floor: needs a positive finite value"),
    (["--guard-floor", "inf", "--out", "{tmp}/x"], "--guard-floor: needs a positive finite value"),
])
def test_guard_floor_usage_errors(argv, message, capsys, tmp_path, monkeypatch):
    import derive.__main__ as derive_cli
    from derive.emit.render import ROOT

    monkeypatch.chdir(ROOT)
    with pytest.raises(SystemExit) as exc:
        derive_cli.main([a.format(tmp=tmp_path) for a in argv])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not (tmp_path / "x").exists()


def test_simulate_prints_and_sweep_writes_the_fractions(unclamped, tmp_path, capsys):
    from sim.cli.main import main

    argv = ["simulate", "--scenario", "step", "--t-final", "3", "--integrator", "rk4",
            "--x0", f"0,0,0,0,{math.radians(89.7)!r},0"]
    assert main(argv) == 1
    share = _step("two-timescale", 89.7, t_final=3.0).summary["guard_cos_phi"]
    assert (f"guards active (share of the samples every 0.01 s up to the loss of control): "
            f"|cos phi| < COS_PHI_MIN {share:.3g}, divisor < A_MIN 0, |ubar_s| < UBAR_MIN 0"
            in capsys.readouterr().out) and share > 0.1
    for folder, lost in ((None, 1), (unclamped, 0)):
        out = tmp_path / ("free" if folder else "clamped")
        argv = ["sweep", "--scenario", "step", "--t-final", "3", "--grid", "phi0_deg=0,89.7",
                "--out", str(out)] + (["--law-dir", str(folder)] if folder else [])
        main(argv)
        lines = (out / "results.csv").read_text().splitlines()
        assert lines[0].endswith(",max_err_thb,tracked,guard_cos_phi,guard_a,guard_ubar")
        a = np.loadtxt(out / "results.csv", delimiter=",", skiprows=1)
        assert a[0, -4] == a[0, -3] == 0 and a[1, 6] == lost        # phi0 = 0: no guard
        assert (a[1, -3] == share) if lost else (a[1, -3] == 0)    # rk4, as simulate's
    capsys.readouterr()
