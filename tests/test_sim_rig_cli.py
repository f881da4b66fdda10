"""simulate with your own rig: --rig FILE (TOML), --model, the physical set's thrust
geometry and limits, and feasibility against them by default (exit 3)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from heli3dof import generated
from sim.cli.main import main
from sim.model.rig import load_law
from sim.model.rigfile import base_rig, load_rig
from sim.model.thrust import apply_matrix, thrust_matrix
from sim.run.feasibility import check
from sim.run.options import RunOptions

REPO = Path(__file__).resolve().parents[1]

BENCH = """name = "bench"
description = "bench rig, short arm"
[model]
epsilon = 0.01
Omega2 = 0.8
[physical]
l1 = 0.5
d = 0.15
I_thetatheta = 0.6
I_phiphi = 0.03
F_min = -20.0
F_max = 20.0
"""


@pytest.fixture
def bench(tmp_path):
    path = tmp_path / "bench.toml"
    path.write_text(BENCH)
    return path


def test_rig_file_sets_model_geometry_title_and_summary(bench, tmp_path, capsys, monkeypatch):
    rig = load_rig(bench, base_rig("lab"))
    opts = RunOptions(scenario="sine", t_final=2.0, rig=rig, model={"Omega2": 0.9})
    assert opts.model_values == {"epsilon": 0.01, "Omega2": 0.9}
    c = opts.controller_params
    assert (c.name, c.epsilon, c.Omega2) == ("bench", 0.01, 0.9)
    # Hover on the bench geometry: F1 = F2 = Omega2 I_thth / (2 l1) = 0.9 * 0.6 / 1.0 N.
    f = apply_matrix(thrust_matrix(opts.physical), np.array([[0.9, 0.0]]))[0]
    assert f == pytest.approx([0.54, 0.54], rel=1e-14)
    assert check(opts).thrust.mean() == pytest.approx(0.54, rel=1e-3)
    lab_f = apply_matrix(thrust_matrix("lab"), np.array([[0.9, 0.0]]))[0]
    assert abs(lab_f[0] - 0.54) > 0.05  # the lab geometry would give another number
    titles = []
    import matplotlib.figure
    monkeypatch.setattr(matplotlib.figure.Figure, "suptitle",
                        lambda self, t, **kw: titles.append(t))
    argv = ["simulate", "--scenario", "sine", "--t-final", "2", "--rig", str(bench),
            "--model", "Omega2=0.9", "--plot", str(tmp_path / "run.png"), "--track-tol", "10"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "feasible: the command needs rotor thrusts in [0.5398, 0.54] N, inside the limits [-20.0, 20.0] N" in out
    assert "sine / two-timescale / bench rig, short arm (epsilon = 0.01, Omega2 = 0.9)" in out
    assert f"rig: bench ({bench}): bench rig, short arm" in out
    assert "controller model: epsilon = 0.01, Omega2 = 0.9" in out
    assert "physical set: l1 = 0.5 m, d = 0.15 m, I_thetatheta = 0.6 kg m^2" in out
    assert "lab" not in out
    assert titles == ["sine: two-timescale law, bench rig, short arm (epsilon = 0.01, Omega2 = 0.9)"]


def test_model_override_on_the_lab_set_changes_the_controller(capsys):
    a = RunOptions(scenario="step", t_final=1.0)
    b = a.replace(model={"epsilon": 0.02})
    assert b.controller_params.epsilon == 0.02 and b.controller_params.Omega2 == a.controller_params.Omega2
    assert b.physical == tuple(generated.LAB_PHYSICAL)
    assert main(["simulate", "--scenario", "step", "--t-final", "1", "--model", "epsilon=0.02",
                 "--allow-infeasible", "--track-tol", "10"]) == 0
    out = capsys.readouterr().out
    assert "lab 3DOF helicopter (epsilon = 0.02, Omega2 = 0.527208)" in out


@pytest.mark.parametrize("text, message", [
    ("name = \n", "invalid TOML"),
    ("[model]\nepsilon = nan\n", "[model]: epsilon must be finite"),
    ("[model]\nmass = 2.0\n", "unknown model parameter(s) ['mass']"),
    ("[physical]\nl1 = 0.5\n", "[physical]: missing ['d', 'I_thetatheta'"),
    ("[physical]\nl1 = 0.5\nd = 0.1\nI_thetatheta = 1\nI_phiphi = 1\nF_min = 3\nF_max = 2\n",
     "need F_min < F_max"),
    ("[physical]\nl1 = 0.5\nd = 0.1\nI_thetatheta = 1\nI_phiphi = 1\nF_min = 0\nF_max = 2\n"
     "V_min = 5\nV_max = 5\n", "need V_min < V_max"),
    ("[physical]\nl1 = 0.5\nd = 0.1\nI_thetatheta = 1\nI_phiphi = 1\nF_min = 0\nF_max = 2\n"
     "K_f = 0\n", "K_f must be > 0"),
    ("colour = 'red'\n", "unknown key(s) ['colour']"),
    ("[model]\nepsilon = 'x'\n", "epsilon must be a number"),
    ("[physical]\nmotor_lag = -0.1\n", "motor_lag must be a time >= 0 s"),
    ("[fit]\nepsilon = [0.1, 0.2]\n", "[fit]: epsilon must be [value, low, high]"),
    ("[fit]\nepsilon = [0.1, 0.2, 0.3]\n", "need low <= value <= high"),
    ("fit = 3\n", "fit must be a [fit] section"),
])
def test_bad_rig_file_one_line_exit_2(tmp_path, capsys, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--scenario", "step", "--t-final", "1", "--rig", str(path)])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0] and err[0].startswith("python -m sim simulate: error: "), err


@pytest.mark.parametrize("argv, message", [
    (["--rig", "/nonexistent/rig.toml"], "--rig /nonexistent/rig.toml: no such file"),
    (["--model", "J_ratio=0.5"], "--model: unknown model parameter(s) ['J_ratio']"),
    (["--model", "epsilon=inf"], "values must be finite"),
    (["--model", "epsilon"], "expected NAME=VALUE"),
])
def test_bad_model_options_one_line_exit_2(argv, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--scenario", "step", "--t-final", "1"] + argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err


def test_lab_sine_is_infeasible_for_the_lab_rotors(capsys):
    """The lab sine from rest: the command itself needs 0.37 N per rotor, but the transient
    asks for F1 up to 6.4 N and negative thrust, outside [0, 2.85] N: exit 3 with the
    warning; --allow-infeasible gives the simulation's status; clipping with
    --thrust-limits gives a run whose applied thrusts stay inside."""
    argv = ["simulate", "--scenario", "sine", "--t-final", "3"]
    assert main(argv) == 3
    err = capsys.readouterr().err
    assert ("warning: infeasible run: the run needs rotor thrusts F1 in [-0.4587, 6.4] N, "
            "F2 in [-0.4323, 6.771] N as applied, outside the limits [0, 2.8512] N of the "
            "physical set (lab)") in err
    assert main(argv + ["--allow-infeasible"]) == 4   # 3 s of the sine: not yet tracking
    assert "warning: infeasible run" in capsys.readouterr().err
    assert main(argv + ["--thrust-limits", "0,2.8512"]) in (0, 4)
    assert "infeasible" not in capsys.readouterr().err


def test_command_outside_the_rig_limits_exit_3(bench, tmp_path, capsys):
    # Hover on the bench needs 0.48 N per rotor (Omega2 = 0.8): F_max = 0.4 N cannot hold it.
    low = tmp_path / "low.toml"
    low.write_text(BENCH.replace("F_max = 20.0", "F_max = 0.4"))
    assert main(["simulate", "--scenario", "step", "--t-final", "1", "--rig", str(low)]) == 3
    err = capsys.readouterr().err
    assert "warning: infeasible command: the command needs rotor thrusts F1 in [0.48" in err
    assert "outside the limits [-20, 0.4] N" in err


# --- a law emitted for another plant: --law-dir --------------------------------------------

@pytest.fixture(scope="module")
def rig_law_dir(tmp_path_factory):
    """``python -m derive --plant quanser_rig --prefix qrig --out DIR`` (once per module; not
    ``rig``, whose capitals the firmware loop's own names use)."""
    import subprocess
    import sys

    out = tmp_path_factory.mktemp("rig_law") / "law"
    subprocess.run([sys.executable, "-m", "derive", "--plant", "quanser_rig", "--prefix", "qrig",
                    "--out", str(out)], check=True, capture_output=True, timeout=900)
    return out


def test_law_dir_runs_the_folders_law_on_its_plant_and_tracks(rig_law_dir, tmp_path, capsys,
                                                              monkeypatch):
    rig = tmp_path / "quanser.toml"
    rig.write_text('name = "quanser"\ndescription = "yaw inertia twice the pitch inertia"\n'
                   '[model]\nJ_ratio = 0.5\n')
    titles = []
    import matplotlib.figure
    monkeypatch.setattr(matplotlib.figure.Figure, "suptitle",
                        lambda self, t, **kw: titles.append(t))
    argv = ["simulate", "--scenario", "sine", "--t-final", "40", "--law-dir", str(rig_law_dir),
            "--rig", str(rig), "--plot", str(tmp_path / "run.png"), "--allow-infeasible"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    law = f"two-timescale law of {rig_law_dir}"
    model = "epsilon = 0.00721706, Omega2 = 0.527208, J_ratio = 0.5"
    assert f"sine / {law} / yaw inertia twice the pitch inertia ({model}) / adaptive" in out
    assert f"controller model: {model}" in out
    assert titles == [f"sine: {law}, yaw inertia twice the pitch inertia ({model})"]
    # The rig's own flat output psib = psi - J eps cos(theta) sin(phi) settles: 7.7e-4 rad
    # measured at 40 s (the O(epsilon) terms its slow model drops); the paper's law on this
    # plant leaves tens of degrees (tests/test_derive_rig.py).
    opts = RunOptions(scenario="sine", t_final=40.0, law_dir=str(rig_law_dir),
                      model={"J_ratio": 0.5})
    from sim.run.integrate import run

    r = run(opts)
    assert abs(r.summary["final_err_psib"]) < 2e-3 and abs(r.summary["final_err_thb"]) < 1e-6
    psib = r.x[:, 0] - 0.5 * r.p[0] * np.cos(r.x[:, 2]) * np.sin(r.x[:, 4])
    assert r.flat_error[-1, 0] == pytest.approx(psib[-1] - r.ref[-1, 0], abs=1e-12)
    # The plant is the folder's: J_ratio of the plant changes the run.
    other = run(opts.replace(plant_params={"J_ratio": 0.6}))
    assert other.p_plant[2] == 0.6 and not np.allclose(other.x[:, 0], r.x[:, 0])


@pytest.mark.parametrize("extra, message", [
    ([], "the two-timescale law of {d} needs model parameter(s) ['J_ratio']"),
    (["--model", "J_ratio=0.5", "--law", "dynext"], "--law dynext is not available with it"),
    (["--model", "J_ratio=0.5", "--plant-params", "mass=2"],
     "plant parameter(s) ['mass'] unknown; the plant of {d} has ['epsilon', 'Omega2', 'J_ratio']"),
])
def test_law_dir_usage_errors(rig_law_dir, extra, message, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--scenario", "step", "--t-final", "1", "--law-dir", str(rig_law_dir)]
             + extra)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message.format(d=rig_law_dir) in err[0], err


def test_law_dir_without_an_emitted_law_is_refused(tmp_path, capsys):
    for folder, message in ((tmp_path / "none", "no such folder"),
                            (tmp_path, "holds no emitted law (no __init__.py")):
        with pytest.raises(SystemExit) as exc:
            main(["simulate", "--scenario", "step", "--law-dir", str(folder)])
        assert exc.value.code == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and f"--law-dir {folder}: {message}" in err[0], err
    (tmp_path / "__init__.py").write_text("X = 1\n")
    with pytest.raises(SystemExit):
        main(["simulate", "--scenario", "step", "--law-dir", str(tmp_path)])
    assert "holds no emitted law (its module lacks ['controller'" in capsys.readouterr().err


def test_rig_file_motor_entries_are_optional(tmp_path):
    """A [physical] section of six entries gets the lab's motor (K_f, V_min, V_max); given,
    they are read."""
    from sim.model.rigfile import base_rig, load_rig

    six = "[physical]\nl1 = 0.5\nd = 0.1\nI_thetatheta = 1\nI_phiphi = 1\nF_min = 0\nF_max = 2\n"
    path = tmp_path / "six.toml"
    path.write_text(six)
    assert load_rig(path, base_rig("lab")).physical == (0.5, 0.1, 1.0, 1.0, 0.0, 2.0, 0.1188,
                                                        -24.0, 24.0)
    path.write_text(six + "K_f = 0.2\nV_min = 0\nV_max = 12\n")
    assert load_rig(path, base_rig("lab")).physical[6:] == (0.2, 0.0, 12.0)


def test_rig_file_motor_lag_is_the_runs_unless_given(tmp_path):
    """[physical] motor_lag (heli3dof-identify writes it) is the run's rotor lag; --motor-lag
    replaces it; without either, none."""
    from sim.cli.main import parse

    def parse_simulate(argv):
        return parse(["simulate", *argv])[2]

    six = "[physical]\nl1 = 0.5\nd = 0.1\nI_thetatheta = 1\nI_phiphi = 1\nF_min = 0\nF_max = 2\n"
    path = tmp_path / "lag.toml"
    path.write_text(six + "motor_lag = 0.125\n[fit]\nmotor_lag = [0.125, 0.12, 0.13]\n")
    rig = load_rig(path, base_rig("lab"))
    assert rig.motor_lag == 0.125 and rig.fit["motor_lag"] == (0.125, 0.12, 0.13)
    base = ["--scenario", "step", "--t-final", "1", "--integrator", "rk4", "--hold"]
    assert parse_simulate(base + ["--rig", str(path)]).motor_lag == 0.125
    assert parse_simulate(base + ["--rig", str(path), "--motor-lag", "0.05"]).motor_lag == 0.05
    assert parse_simulate(base).motor_lag == 0.0


def test_excitation_flies_within_the_lab_rotors_and_says_what_it_will_tell(capsys):
    """--scenario excitation: the expected errors and condition number come before the run,
    and the nominal law flies it inside the lab rotors' thrust range (exit 0)."""
    code = main(["simulate", "--scenario", "excitation"])
    out = capsys.readouterr()
    assert code == 0, out.err
    lines = out.out.splitlines()
    first = next(i for i, l in enumerate(lines) if l.startswith("excitation: expected"))
    assert "condition number" in lines[first] and any("group b*epsilon" in l for l in lines)
    assert first < next(i for i, l in enumerate(lines) if l.startswith("excitation / "))
    assert lines[0].startswith("feasible:")


def test_law_dir_runs_with_the_folders_own_estimator(rig_law_dir, monkeypatch):
    """--sensors encoders --estimator observer with --law-dir: the folder's observer, on its
    plant's model (J_ratio = 0.5), gives the law the state; the paper's observer (J_ratio 1,
    planted) predicts the yaw with the wrong inertia ratio and the run tracks far worse."""
    from sim.run import rig_io
    from sim.run.integrate import run

    opts = RunOptions(scenario="sine", t_final=8.0, law_dir=str(rig_law_dir), integrator="rk4",
                      hold=True, delay=1, model={"J_ratio": 0.5}, sensors="encoders",
                      estimator="observer")
    own = run(opts)
    full = run(opts.replace(sensors="ideal", estimator="none"))
    monkeypatch.setattr(rig_io.RigLoop, "sees", _paper_observer(rig_io.RigLoop.sees))
    paper = run(opts)
    # over 6-8 s: psib 0.1452 (own) and 0.1451 rad (full state); thb 9.9e-6 and 5.3e-7
    # rad, against 4.8e-3 rad with the paper's observer
    assert own.summary["max_err_psib"] < 1.01 * full.summary["max_err_psib"]
    assert own.summary["max_err_thb"] < 5e-5 < 1e-3 < paper.summary["max_err_thb"]


def _paper_observer(sees):
    def planted(self, xm, u_prev):
        from heli3dof import generated

        if self.p.shape[1] == 10:              # epsilon, Omega2, J_ratio, eps1, k1..k6
            self.module, self.p = generated, self.p[:, [0, 1, 3, 4, 5, 6, 7, 8, 9]]
        return sees(self, xm, u_prev)
    return planted


def test_law_dir_emitted_with_another_estimator_is_refused(rig_law_dir, tmp_path, capsys):
    """A folder whose estimator has other settings (emitted by an older version) is refused
    for --estimator with one line, not run with a q it does not take."""
    import shutil

    old = tmp_path / "old"
    shutil.copytree(rig_law_dir, old)
    init = old / "__init__.py"
    text = init.read_text()
    start = text.index("\nESTIMATOR_Q_NAMES = ")
    end = text.index("\n", start + 1)
    init.write_text(text[:start] + '\nESTIMATOR_Q_NAMES = ("dt", "f_psi", "f_theta", "f_phi", '
                    '"zeta")' + text[end:])
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "--scenario", "sine", "--t-final", "0.1", "--law-dir", str(old),
              "--model", "J_ratio=0.5", "--integrator", "rk4", "--hold", "--sensors", "encoders",
              "--estimator", "observer"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "its estimator is not this version's" in err[0], err


def test_the_firmware_loop_builds_for_a_law_folder_and_a_rig_file(rig_law_dir, tmp_path):
    """make -C firmware LAW_DIR=DIR RIG=FILE: the loop on the folder's law (its prefix, its
    p by name from the rig file's [model]), the rig file's physical set and rotor lag. The
    double build's answers are those of the folder's own NumPy functions composed as the
    loop's tick is (estimator_update, reference_update, controller, lag_command, voltages),
    tick for tick; the float build flies the same line to within float rounding."""
    import subprocess

    rig = tmp_path / "bench.toml"
    rig.write_text('name = "bench"\n[model]\nJ_ratio = 0.5\nOmega2 = 0.6\n[physical]\nl1 = 0.6\n'
                   'd = 0.17\nI_thetatheta = 0.9\nI_phiphi = 0.035\nF_min = 0.0\nF_max = 3.0\n'
                   'K_f = 0.11\nmotor_lag = 0.1\n')
    build = tmp_path / "fw"
    subprocess.run(["make", "-s", "-C", str(REPO / "firmware"), f"BUILD={build}",
                    f"LAW_DIR={rig_law_dir}", f"RIG={rig}", "rig-replay", "rig-replay-double"],
                   check=True, capture_output=True, timeout=300)
    header = (build / "rig_params.h").read_text()
    assert "#define RIG_LAW qrig\n" in header and "#define RIG_NP 10\n" in header
    sp = (0.05, 0.02)
    lines = "".join(f"0 0 0 {sp[0]!r} {sp[1]!r}\n" for _ in range(301))
    answers = {b: [ln.split() for ln in subprocess.run(
        [str(build / b)], input=lines, capture_output=True, text=True, check=True).stdout.splitlines()]
        for b in ("rig_replay", "rig_replay_double")}
    got = np.array([[float(a[0]), float(a[1])] for a in answers["rig_replay_double"]])
    assert {a[2] for a in answers["rig_replay_double"]} == {"RUN"}
    np.testing.assert_allclose(got, _loop_by_hand(load_law(rig_law_dir), rig, sp, 300),
                               rtol=2e-8, atol=1e-8)
    f32 = np.array([[float(a[0]), float(a[1])] for a in answers["rig_replay"]])
    np.testing.assert_allclose(f32, got, rtol=1e-3, atol=1e-3)


def _loop_by_hand(mod, rig_file, sp, ticks):
    """The voltages of the loop's start and ``ticks`` RUN ticks at zero counts (the rig at
    rest, elevation 0), from the folder's module and the rig file's values."""
    import heli3dof

    rig = load_rig(rig_file, base_rig("lab"))
    gains = dict(zip(("eps1", "k1", "k2", "k3", "k4", "k5", "k6"), heli3dof.LAB_P[2:]))
    p = np.array([rig.model.get(n, gains.get(n)) for n in mod.P_NAMES])
    phys = np.array(rig.physical)
    qe = heli3dof.estimator_settings(dt=1e-3, motor_lag=0.1)
    qr = heli3dof.reference_settings(dt=1e-3)
    y = np.zeros(3)
    s = mod.estimator_init(y, p, qe)
    fo = mod.flat_outputs(np.zeros(6), p)
    ref = np.zeros(10)
    ref[0], ref[5] = fo[0], fo[2]
    V = mod.voltages(np.array([p[1], 0.0]), phys)
    written, out = mod.inputs_from_voltages(V, phys), [V]
    for _ in range(ticks):
        s, xhat = mod.estimator_update(s, y, written, p, qe)
        ref = mod.reference_update(ref, np.array(sp), qr)
        u = mod.lag_command(mod.controller(xhat, ref, p), s, qe)
        V = mod.voltages(u, phys)
        written = mod.inputs_from_voltages(V, phys)
        out.append(V)
    return np.array(out)


def test_the_firmware_loop_refuses_a_law_prefixed_rig(rig_law_dir, tmp_path):
    """A law emitted with --prefix rig would redefine the loop's RIG_ names: one line, exit 2."""
    import shutil
    import subprocess
    import sys

    law = tmp_path / "law"
    shutil.copytree(rig_law_dir, law)
    (law / "c" / "qrig_f32.h").rename(law / "c" / "rig_f32.h")
    res = subprocess.run([sys.executable, str(REPO / "firmware" / "rig_params.py"), "--out",
                          str(tmp_path / "p.h"), "--law-dir", str(law)], capture_output=True,
                         text=True)
    assert res.returncode == 2 and not (tmp_path / "p.h").exists()
    assert res.stderr.count("\n") == 1 and "clashes with the loop's own RIG_ names" in res.stderr


def test_law_dir_runs_on_the_c_backend_as_on_numpy(rig_law_dir, tmp_path, monkeypatch):
    """--backend c with --law-dir: the folder's C (prefix qrig) built into the cache, the
    rig loop (encoders, the folder's observer and lag command, the rotor lag, a plant rig
    whose motor is weaker) in C; the records are the NumPy engine's to 1e-12, and nothing
    is written into the folder."""
    import shutil

    from sim.run.integrate import run

    if shutil.which("gcc") is None:
        pytest.skip("needs gcc")
    monkeypatch.setenv("HELI3DOF_CACHE", str(tmp_path / "cache"))
    plant = tmp_path / "weak.toml"
    plant.write_text('name = "weak"\n[model]\nJ_ratio = 0.55\n[physical]\nl1 = 0.66\nd = 0.177\n'
                     'I_thetatheta = 0.93\nI_phiphi = 0.04\nF_min = 0.0\nF_max = 2.8512\n'
                     'K_f = 0.10692\nmotor_lag = 0.08\n')
    before = sorted(p.name for p in rig_law_dir.rglob("*"))
    opts = RunOptions(scenario="sine", t_final=1.0, law_dir=str(rig_law_dir), integrator="rk4",
                      hold=True, delay=1, model={"J_ratio": 0.5}, sensors="encoders",
                      estimator="observer", estimator_settings={"motor_lag": 0.08},
                      motor_lag=0.08, plant_rig=load_rig(plant, base_rig("lab")), dt_out=1e-3)
    a, c = run(opts), run(opts.replace(backend="c"))
    assert np.max(np.abs(a.u - a.u_written)) > 1e-3      # the lag and the gains act
    for name in ("x", "u", "u_written", "xc"):
        np.testing.assert_allclose(getattr(c, name), getattr(a, name), rtol=0, atol=1e-12,
                                   err_msg=name)
    assert sorted(p.name for p in rig_law_dir.rglob("*")) == before
