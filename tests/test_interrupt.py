"""Ctrl-C ends a command line with one line naming it and exit status 130, no traceback."""
from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SCRIPTS = Path(sys.executable).parent


@pytest.mark.parametrize("argv, prog", [
    ([str(SCRIPTS / "heli3dof-sim"), "simulate", "--scenario", "sine", "--t-final", "600"],
     "heli3dof-sim"),
    ([sys.executable, "-m", "sim", "simulate", "--scenario", "sine", "--t-final", "600"],
     "python -m sim"),
])
def test_ctrl_c_is_one_line_and_exit_130(argv, prog, tmp_path):
    proc = subprocess.Popen(argv, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    time.sleep(4.0)                      # imported and simulating
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == f"{prog}: interrupted"
    assert "Traceback" not in err
