"""``heli3dof-sim simulate --log-out``: the run in the log format heli3dof-identify reads.

One row per control tick; the counts are the plant's angles (``--out``, recorded every
tick) rounded to encoder counts, zero at the start; the voltages are the inputs the law
wrote, before the rotor lag: through the lag's exact step they give the delivered inputs
of ``--out`` (``ud_{k+1} = a ud_k + (1 - a) u_k``, ``a = exp(-dt / tau)``), which the
delivered inputs themselves would not.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from heli3dof import generated
from identify.log import read_log
from sim.cli.main import main

RUN = ["simulate", "--scenario", "excitation", "--t-final", "3", "--integrator", "rk4", "--hold",
       "--sensors", "encoders", "--estimator", "observer", "--motor-lag", "0.05"]


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    folder = tmp_path_factory.mktemp("log_out")
    log, out = folder / "log.csv", folder / "run.csv"
    assert main(RUN + ["--log-out", str(log), "--out", str(out)]) == 0
    return read_log(log), np.genfromtxt(out, delimiter=",", names=True)


def test_rows_counts_and_time(logged):
    log, run = logged
    assert len(log.t) == 3001 and np.allclose(log.t, np.arange(3001) * 1e-3, atol=1e-12)
    steps = 2 * math.pi / np.array([8192, 4096, 4096])
    angles = np.stack([run["psi"], run["theta"], run["phi"]], axis=1)
    assert len(angles) == len(log.t)
    np.testing.assert_array_equal(log.counts, np.round(angles / steps) - np.round(angles[0] / steps))


def test_voltages_are_the_written_inputs(logged):
    log, run = logged
    physical = np.asarray(generated.LAB_PHYSICAL, float)
    written = generated.inputs_from_voltages(log.volts, physical)
    delivered = np.stack([run["u_s"], run["u_d"]], axis=1)
    a = math.exp(-1e-3 / 0.05)
    np.testing.assert_allclose(delivered[1:], a * delivered[:-1] + (1 - a) * written[:-1],
                               rtol=0, atol=1e-9)
    assert np.max(np.abs(written - delivered)) > 1e-3       # the lag is there to see


@pytest.mark.parametrize("extra, message", [
    (["--integrator", "adaptive"], "needs sampled control, --integrator rk4 --hold"),
    (["--params", "vtol"], "needs a physical set"),
])
def test_refusals(tmp_path, capsys, extra, message):
    argv = ["simulate", "--scenario", "step", "--t-final", "1", "--integrator", "rk4", "--hold",
            "--log-out", str(tmp_path / "log.csv")]
    if extra[0] == "--integrator":
        argv = ["simulate", "--scenario", "step", "--t-final", "1", "--log-out",
                str(tmp_path / "log.csv")]
    else:
        argv += extra
    with pytest.raises(SystemExit) as exc:
        main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert exc.value.code == 2 and len(err) == 1 and message in err[0], err
    assert not (tmp_path / "log.csv").exists()
