"""The command line's failure modes: one line, the documented exit status, the program
name as invoked; negative comma lists; exit 4; results.csv's tracking columns; progress
on stderr only.

Runs are short (at most 4 s of simulated time at 100-200 Hz).
"""
from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from heli3dof.extras import sim_main
from heli3dof.models import LAB_HELICOPTER_DEFAULTS as LAB
from sim.cli.main import _parser, main
from sim.cli.progress import Progress, Sections
from sim.model.thrust import apply_matrix, thrust_matrix

SHORT = ["--scenario", "step", "--t-final", "0.2"]


class Terminal(io.StringIO):
    """A stream that says it is a terminal (the progress bar is drawn)."""

    def isatty(self) -> bool:
        return True


def _usage_error(capsys, argv, prog_call=main) -> str:
    """Runs argv, expects exit status 2 and exactly one line on stderr; returns it."""
    with pytest.raises(SystemExit) as exc:
        prog_call(argv)
    assert exc.value.code == 2
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def _hover() -> float:
    return float(apply_matrix(thrust_matrix("lab"), np.array([[LAB.Omega2, 0.0]]))[0, 0])


# --- usage errors: one line, exit 2 -------------------------------------------------------

def test_sweep_out_existing_file_is_a_usage_error(tmp_path, capsys):
    f = tmp_path / "results"
    f.write_text("")
    line = _usage_error(capsys, ["sweep", *SHORT, "--grid", "eps1=0.1", "--out", str(f)])
    assert line == f"python -m sim sweep: error: --out {f}: a file of that name exists (a folder is needed)"


def test_sweep_out_below_a_file_or_a_missing_folder(tmp_path, capsys):
    (tmp_path / "f").write_text("")
    line = _usage_error(capsys, ["sweep", *SHORT, "--grid", "eps1=0.1", "--out",
                                 str(tmp_path / "f" / "sub")])
    assert line.endswith(f"{tmp_path / 'f'} is a file, not a folder")
    line = _usage_error(capsys, ["sweep", *SHORT, "--grid", "eps1=0.1", "--out",
                                 str(tmp_path / "no" / "sub")])
    assert line.endswith(f"the folder {tmp_path / 'no'} does not exist")


@pytest.mark.parametrize("option, name, message", [
    ("--out", "missing/run.csv", "the folder {d}/missing does not exist"),
    ("--plot", "missing/run.png", "the folder {d}/missing does not exist"),
    ("--out", "file/run.csv", "{d}/file is a file, not a folder"),
    ("--out", "folder.csv", "{d}/folder.csv: is a folder, not a file"),
])
def test_simulate_output_paths_checked_before_running(tmp_path, capsys, option, name, message):
    (tmp_path / "file").write_text("")
    (tmp_path / "folder.csv").mkdir()
    line = _usage_error(capsys, ["simulate", *SHORT, option, str(tmp_path / name)])
    assert line.startswith(f"python -m sim simulate: error: {option} {tmp_path / name}")
    assert line.endswith(message.format(d=tmp_path)), line


def test_unwritable_folder_is_a_usage_error(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(os, "access", lambda *a, **k: False)  # root may write anywhere
    line = _usage_error(capsys, ["sweep", *SHORT, "--grid", "eps1=0.1", "--out", str(tmp_path / "o")])
    assert line.endswith(f"cannot write into {tmp_path} (permission denied)")


def test_write_failure_after_the_run_is_one_line(tmp_path, capsys, monkeypatch):
    import sim.cli.simulate as simulate

    def refuse(r, path):
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr(simulate, "write_run", refuse)
    line = _usage_error(capsys, ["simulate", *SHORT, "--out", str(tmp_path / "r.csv")])
    assert line == (f"python -m sim simulate: error: --out {tmp_path / 'r.csv'}: cannot write: "
                    "Permission denied")


def test_unexpected_exception_is_one_line_exit_2(capsys, monkeypatch):
    import sim.cli.simulate as simulate

    def broken(*a, **k):
        raise RuntimeError("boom\nsecond line")

    monkeypatch.setattr(simulate, "run", broken)
    monkeypatch.delenv("HELI3DOF_TRACEBACK", raising=False)
    line = _usage_error(capsys, ["simulate", *SHORT])
    assert line == ("python -m sim simulate: error: unexpected RuntimeError: boom second line "
                    "(HELI3DOF_TRACEBACK=1 shows the traceback)")


def test_bad_value_is_one_line(capsys):
    line = _usage_error(capsys, ["simulate", *SHORT, "--track-tol", "0"])
    assert line == "python -m sim simulate: error: argument --track-tol: must be a positive number, got '0'"


# --- program names ----------------------------------------------------------------------

def test_program_name_as_invoked(capsys, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["/venv/bin/heli3dof-sim", "simulate"])
    line = _usage_error(capsys, ["simulate", *SHORT, "--x0", "1,2"], sim_main)
    assert line.startswith("heli3dof-sim simulate: error: argument --x0: expected 6 values")
    monkeypatch.setattr(sys, "argv", ["/venv/bin/heli3dof-sim", "sweep"])
    line = _usage_error(capsys, ["sweep", *SHORT], main)
    assert line.startswith("heli3dof-sim sweep: error: nothing to sweep")
    monkeypatch.setattr(sys, "argv", ["/repo/sim/__main__.py"])
    line = _usage_error(capsys, ["simulate", *SHORT, "--x0", "1,2"])
    assert line.startswith("python -m sim simulate: error: argument --x0")


def test_both_real_invocations_name_themselves(tmp_path):
    f = tmp_path / "exists"
    f.write_text("")
    argv = ["sweep", *SHORT, "--grid", "eps1=0.1", "--out", str(f)]
    script = Path(sys.executable).with_name("heli3dof-sim")
    calls = [([sys.executable, "-m", "sim"], "python -m sim")]
    if script.exists():
        calls.append(([str(script)], "heli3dof-sim"))
    for cmd, prog in calls:
        r = subprocess.run(cmd + argv, capture_output=True, text=True, check=False)
        assert r.returncode == 2 and r.stdout == "", r.stderr
        assert r.stderr.splitlines() == [
            f"{prog} sweep: error: --out {f}: a file of that name exists (a folder is needed)"]


# --- negative comma lists ---------------------------------------------------------------

@pytest.mark.parametrize("argv, key, value", [
    (["--poles", "-5,-5,-1,-1,-1,-1"], "poles", (-5, -5, -1, -1, -1, -1)),
    (["--poles=-5,-5,-1,-1,-1,-1"], "poles", (-5, -5, -1, -1, -1, -1)),
    (["--poles", "-5+1j,-5-1j,-1,-1,-1,-1"], "poles", (-5 + 1j, -5 - 1j, -1, -1, -1, -1)),
    (["--x0", "-0.1,0,0,0,0,0"], "x0", (-0.1, 0, 0, 0, 0, 0)),
    (["--x0", "-.1,0,0,0,-1e-3,0"], "x0", (-0.1, 0, 0, 0, -1e-3, 0)),
    (["--gains", "-1,2,3,4,5,6"], "gains", (-1, 2, 3, 4, 5, 6)),
    (["--ki", "-0.5,-0.5"], "ki", (-0.5, -0.5)),
    (["--noise", "-1,0"], "noise", (-1, 0)),
    (["--thrust-limits", "-1,2"], "thrust_limits", (-1, 2)),
])
def test_negative_comma_lists_are_values(argv, key, value):
    args = _parser().parse_args(["simulate", "--scenario", "step", *argv])
    assert getattr(args, key) == value


def test_negative_poles_run(capsys):
    assert main(["simulate", *SHORT, "--poles", "-5,-5,-1,-1,-1,-1", "--track-tol", "10",
                 "--allow-infeasible"]) == 0


# --- exit 1 and 4, results.csv ----------------------------------------------------------

def test_tiny_track_tol_exits_4_with_one_line(capsys):
    argv = ["simulate", "--scenario", "step", "--params", "vtol", "--t-final", "1",
            "--integrator", "rk4", "--rate", "200"]
    assert main(argv + ["--track-tol", "1e-12"]) == 4
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("not tracking: |") and "after t = 0.75 s" in err[0]
    assert err[0].endswith("above --track-tol 1e-12 rad"), err
    assert main(argv + ["--track-tol", "10"]) == 0
    assert capsys.readouterr().err == ""


def test_pitch_loss_exits_1_saying_when(capsys):
    # Rotors limited to half the hover thrust: no roll at all, the pitch falls through
    # -90 deg at 3.46 s: loss of control (1 takes precedence over the infeasibility, 3).
    argv = ["simulate", "--scenario", "step", "--integrator", "rk4", "--rate", "100",
            "--t-final", "4", "--thrust-limits", f"0,{0.5 * _hover()}"]
    assert main(argv) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith("warning: infeasible command")
    assert err[1:] == ["loss of control: |theta| reached 90 deg at t = 3.46 s"]


def test_results_csv_tracking_columns_and_pitch_loss(tmp_path, capsys):
    hover = _hover()
    argv = ["sweep", "--scenario", "step", "--rate", "100", "--t-final", "4",
            "--grid", f"thrust_max={0.5 * hover},{3 * hover}", "--track-tol", "3", "--out",
            str(tmp_path / "sw")]
    assert main(argv) == 0
    lines = (tmp_path / "sw" / "results.csv").read_text().splitlines()
    cols = lines[0].split(",")
    assert cols == ["thrust_max", "final_err_psib", "final_err_thb", "rms_err_psib",
                    "rms_err_thb", "max_abs_phi_deg", "lost_control", "max_err_psib",
                    "max_err_thb", "tracked", "guard_cos_phi", "guard_a", "guard_ubar"]
    a = np.loadtxt(tmp_path / "sw" / "results.csv", delimiter=",", skiprows=1)
    row = dict(zip(cols, a.T))
    # Half hover thrust: the pitch falls past 90 deg with phi at 0: lost, not tracked.
    assert row["max_abs_phi_deg"][0] < 1.0
    assert row["lost_control"][0] == 1 and row["tracked"][0] == 0
    assert row["max_err_thb"][0] > 1.0
    # 3 x hover: kept control, within 3 rad over the last quarter: tracked (by that tolerance).
    assert row["lost_control"][1] == 0 and row["tracked"][1] == 1
    assert 0 < row["max_err_psib"][1] <= 3.0
    assert lines[1].split(",")[9] == "0" and lines[2].split(",")[9] == "1"  # integers
    # Roll stays small (no guard fires); half hover thrust floors no divisor either.
    assert np.all(a[:, 10:] == 0)
    out, err = capsys.readouterr()
    assert "tracked to 3 rad over the last quarter: 1 of 2" in out


# --- progress ---------------------------------------------------------------------------

def test_sweep_progress_start_and_end_lines_on_stderr_only(tmp_path, capsys):
    assert main(["sweep", *SHORT, "--rate", "200", "--grid", "eps1=0.1,0.2"]) == 0
    out, err = capsys.readouterr()
    assert err.splitlines() == [err.splitlines()[0], err.splitlines()[1]]
    assert err.splitlines()[0] == "sweep: 2 runs in 1 batch"
    assert err.splitlines()[1].startswith("sweep: done in ")
    assert "sweep:" not in out and "\r" not in out


def test_sweep_progress_bar_on_a_terminal(capsys):
    import argparse

    from sim.cli.sweep import sweep_command
    from sim.run.options import RunOptions

    args = argparse.Namespace(grid=["eps1=0.1,0.2,0.3"], vary=[], runs=None, batch=2,
                              dask=None, workers=1, out=None, track_tol=1e-2)
    term = Terminal()
    opts = RunOptions(scenario="step", integrator="rk4", rate=1000.0, t_final=1.0)
    assert sweep_command(opts, args, None, stream=term) == 0
    text = term.getvalue()
    assert text.startswith("sweep: 3 runs in 2 batches\n")
    assert "\rsweep: [" in text and "batch 1/2" in text and "runs done" in text
    assert text.endswith("\n") and text.rsplit("\r\033[K", 1)[1].startswith("sweep: done in")
    assert "sweep" not in capsys.readouterr().out.replace("3 runs of step", "")


def test_simulate_progress_in_simulated_time(capsys):
    from sim.cli.simulate import simulate_command
    from sim.run.options import RunOptions

    for integrator in ("rk4", "adaptive"):
        term = Terminal()
        opts = RunOptions(scenario="step", integrator=integrator, t_final=1.0)
        assert simulate_command(opts, None, None, track_tol=10.0, allow_infeasible=True,
                                stream=term) == 0
        text = term.getvalue()
        assert text.startswith("\rsimulate: [") and " / 1 s" in text, text
        assert text.endswith("\r\033[K")  # the bar is wiped: the summary stands alone
        out = capsys.readouterr().out
        assert "simulate:" not in out and "\r" not in out and "error (rad)" in out
    # Not a terminal (logs, tests): simulate writes no progress at all.
    plain = io.StringIO()
    assert simulate_command(RunOptions(scenario="step", integrator="rk4", t_final=0.2), None,
                            None, track_tol=10.0, allow_infeasible=True, stream=plain) == 0
    assert plain.getvalue() == ""


def test_progress_and_sections_write_to_the_injected_stream():
    log = io.StringIO()
    p = Progress(10, "job", log, start="10 items")
    assert log.getvalue() == ""  # the start line waits for the first work
    for _ in range(10):
        p.advance(1)
    p.close()
    lines = log.getvalue().splitlines()
    assert lines[0] == "job: 10 items" and lines[1].startswith("job: done in ") and len(lines) == 2
    term = Terminal()
    p = Progress(4, "job", term, interval=0.0)
    p.advance(2)
    assert "\rjob: [###############               ]  50% " in term.getvalue()
    p.close()
    log = io.StringIO()
    job = Sections("study", total=2, stream=log)
    with job.section("first", total=3) as bar:
        bar.advance(3)
    with job.section("second"):
        pass
    job.done("third (elsewhere)", 61.0)
    job.close()
    lines = log.getvalue().splitlines()
    assert lines[0] == "study: started"
    assert lines[1].startswith("study: [1/2] first: ") and lines[1].endswith(" s")
    assert lines[2].startswith("study: [2/2] second: ")
    assert lines[3] == "study: [3/2] third (elsewhere): 1 min 01 s"
    assert lines[4].startswith("study: done in ")
    assert "\r" not in log.getvalue()  # no bar off a terminal
