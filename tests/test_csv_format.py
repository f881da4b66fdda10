"""The CSV files of the simulator (simulate --out, sweep's results.csv): each value in its
shortest form that reads back to the same double."""
from __future__ import annotations

import numpy as np

from heli3dof.csvfile import write_csv


def test_values_are_shortest_and_read_back_exactly(tmp_path):
    data = np.array([[0.1, 1e-300, np.nan, 2.5, 1.0], [1 / 3, -0.0, np.inf, 1e22, 0.0]])
    path = write_csv(tmp_path / "a.csv", ("a", "b", "c", "d", "flag"), data, {"flag"})
    lines = path.read_text().splitlines()
    assert lines == ["a,b,c,d,flag", "0.1,1e-300,nan,2.5,1", "0.3333333333333333,-0.0,inf,1e+22,0"]
    back = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(back, data)


def test_a_simulated_run_reads_back_exactly_with_short_times(tmp_path):
    import sim
    from sim.run.export import table, write_run

    r = sim.simulate("step", t_final=0.2)
    path = write_run(r, tmp_path / "run.csv")
    times = [line.split(",")[0] for line in path.read_text().splitlines()[1:4]]
    assert times == ["0.0", "0.01", "0.02"]               # not 0.010000000000000000208
    np.testing.assert_array_equal(np.loadtxt(path, delimiter=",", skiprows=1), table(r))
