"""The C backend (``--backend c``) against the NumPy engine: the same results rows and
trajectories to 1e-12 on the scenarios, laws and sampling options of the engine's tests;
the float backend's distance from double; the build cache; the refused options."""
from __future__ import annotations

import shutil

import numpy as np
import pytest

from sim.cengine import build, library
from sim.cli.main import main
from sim.run.integrate import run
from sim.run.options import RunOptions
from sim.sweeps.runner import run_sweep

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")
TOL = 1e-12
FLOAT_BOUND = 1e-6  # the float law's state from the double law's (1.0e-8, docs/simulation.md)


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("HELI3DOF_CACHE", str(tmp_path_factory.getbasetemp() / "csim-cache"))


def _rows_equal(a: dict, b: dict) -> None:
    assert a.keys() == b.keys()
    for key in a:
        x, y = np.asarray(a[key]), np.asarray(b[key])
        if x.dtype == bool or key in ("lost_why",):
            assert np.array_equal(x, y), key
        else:
            np.testing.assert_allclose(y, x, rtol=0, atol=TOL, equal_nan=True, err_msg=key)


def _table(**columns) -> dict:
    return {k: np.asarray(v, float) for k, v in columns.items()}


CASES = [  # (options, table): step, sine and smooth step; hold, delay, rate, thrust limits
    (dict(scenario="sine", t_final=1.5), _table(phi0_deg=[-20, 0, 25, 80],
                                                 Omega2_scale=[0.9, 1.0, 1.1, 1.0])),
    (dict(scenario="step", t_final=1.0, hold=True), _table(delay=[0, 1, 3], eps1=[0.1, 0.2, 0.1])),
    (dict(scenario="smooth-step", t_final=1.0, rate=500.0, thrust_limits=(0.0, 1.5)),
     _table(thrust_max=[1.2, 1.5, 3.0], epsilon_scale=[1.0, 1.2, 0.8])),
    (dict(scenario="sine", t_final=1.0, law="dynext"), _table(phi0_deg=[0, 10, 60])),
    (dict(scenario="sine", t_final=1.0, law="integral", hold=True, rate=250.0),
     _table(delay=[0, 2], psi0=[0.0, 0.3])),
    (dict(scenario="step", t_final=1.0, law="integral-aw", thrust_limits=(0.0, 1.2)),
     _table(thrust_max=[1.0, 1.2])),
    (dict(scenario="sine", t_final=0.5, hold=True, noise=(1e-3, 1e-2)), _table(eps1=[0.1, 0.15])),
    # the rig loop: encoders, each estimator, its lag compensation, the rotor lag, volts
    (dict(scenario="sine", t_final=1.0, hold=True, delay=1, sensors="encoders",
          estimator="observer", estimator_settings={"motor_lag": 0.05}, motor_lag=0.05),
     _table(motor_lag=[0.0, 0.05, 0.1], encoder_counts_scale=[1.0, 0.5, 2.0])),
    (dict(scenario="step", t_final=1.0, hold=True, params="lab", estimator="differentiator",
          voltage_limits=(0.0, 12.0)), _table(estimator_f_psi=[5.0, 20.0])),
]


@pytest.mark.parametrize("opts, table", CASES, ids=[
    f"{o['scenario']}-{o.get('law', 'tt')}-{o.get('estimator', 'state')}" for o, _ in CASES])
def test_sweep_rows_match_numpy(opts, table):
    base = RunOptions(integrator="rk4", **opts)
    want = run_sweep(base, table, batch=8)
    got = run_sweep(base.replace(backend="c"), table, batch=8)
    _rows_equal(want, got)


def test_lost_runs_stop_where_numpy_stops():
    """Runs of the printed (wrong-sign) law pass 90 deg of roll, then blow up one after
    the other: frozen runs, and a batch that ends early once every run is frozen."""
    base = RunOptions(scenario="step", integrator="rk4", t_final=5.0, law="printed")
    table = _table(phi0_deg=[60.0, 89.0, 120.0], Omega2_scale=[0.01, 1.0, 3.0])
    want = run_sweep(base, table, batch=3)
    assert want["nonfinite"].all() and len(set(want["t_lost"])) == 3
    _rows_equal(want, run_sweep(base.replace(backend="c"), table, batch=3))


@pytest.mark.parametrize("extra", [dict(), dict(hold=True, delay=2), dict(law="dynext")])
def test_simulate_trajectory_matches_numpy(extra):
    opts = RunOptions(scenario="sine", integrator="rk4", t_final=1.0, **extra)
    a, b = run(opts), run(opts.replace(backend="c"))
    for name in ("x", "u", "xc"):
        np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=0, atol=TOL)
    assert np.array_equal(a.status, b.status)
    _rows_equal({k: np.atleast_1d(v) for k, v in a.summary.items()},
                {k: np.atleast_1d(v) for k, v in b.summary.items()})


def test_float_backend_runs_the_float_law():
    """c-float is near the double run (FLOAT_BOUND) but not equal to it: the law is the
    float code's."""
    opts = RunOptions(scenario="sine", integrator="rk4", t_final=2.0)
    a, f = run(opts.replace(backend="c")), run(opts.replace(backend="c-float"))
    diff = np.max(np.abs(f.x - a.x))
    assert 1e-10 < diff < FLOAT_BOUND


def test_threads_do_not_change_the_rows(monkeypatch):
    base = RunOptions(scenario="sine", integrator="rk4", t_final=0.5, backend="c")
    table = _table(phi0_deg=np.linspace(-30, 30, 7))
    monkeypatch.setenv("HELI3DOF_THREADS", "1")
    one = run_sweep(base, table)
    monkeypatch.setenv("HELI3DOF_THREADS", "3")
    _rows_equal(one, run_sweep(base, table))


def test_cache_key_follows_sources_and_never_writes_generated(tmp_path):
    lib = build.library()
    assert build.GEN_C not in lib.parents and build.cache_root() in lib.parents
    src = tmp_path / "a.c"
    src.write_text("int a;\n")
    cc = shutil.which("gcc")
    key = build._key(cc, [src], [])
    src.write_text("int a = 1;\n")
    assert build._key(cc, [src], []) != key
    assert build._key(cc, [src], ["-DSIM_PFX=qrig"]) != build._key(cc, [src], [])


def test_missing_compiler_is_one_line_exit_2(monkeypatch, capsys):
    monkeypatch.setattr(build.shutil, "which", lambda name: None)
    library.load.cache_clear()
    try:
        with pytest.raises(SystemExit) as exc:
            main(["simulate", "--scenario", "sine", "--integrator", "rk4", "--t-final", "0.1",
                  "--backend", "c"])
    finally:
        library.load.cache_clear()
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "gcc not found" in err[0]


@pytest.mark.parametrize("args, word", [
    (["--law", "lqr-integral", "--integrator", "rk4"], "lqr-integral"),
    (["--integrator", "adaptive"], "--integrator rk4"),
    (["--scenario", "setpoint", "--integrator", "rk4"], "setpoint"),
    (["--integrator", "rk4", "--hold", "--motor-lag", "0.1", "--backend", "c-float"],
     "--motor-lag"),
])
def test_unsupported_options_are_refused(args, word, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--scenario", "sine", "--backend", "c", *args])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and word in err[0]
