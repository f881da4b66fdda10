"""The measurement noise the simulator adds has the amplitude the options ask for.

A law that records what it is shown, on a plant that does not move from x = 0,
sees the noise alone: its standard deviation must be ``--noise SA,SR`` on the
angles and on the rates (a halved or swapped amplitude fails), zero-mean, with a
stream of its own per run.
"""
import dataclasses

import numpy as np

from sim.run.engine import run_batch
from sim.run.options import RunOptions, build

SA, SR = 2e-3, 3e-2


def _seen(rate=200.0, t_final=20.0, runs=3):
    opts = RunOptions(scenario="step", integrator="rk4", rate=rate, hold=True, noise=(SA, SR),
                      seed=5, t_final=t_final)
    law, commands, batch, metrics = build(opts, {}, runs, seeds=5 + np.arange(runs))
    seen = []

    def record(x, c, p):
        seen.append(np.array(x))
        return np.zeros((len(x), 2))

    still = dataclasses.replace(law, function=record, status=lambda x, c, p: np.zeros(len(x), int),
                                plant=lambda x, u, p: np.zeros_like(x),
                                plant_status=lambda x, u, p: np.zeros(len(x), int))
    run_batch(still, commands, batch, metrics, t_final, rate, True)
    return np.stack(seen)  # (samples, runs, 6)


def test_the_law_sees_noise_of_the_requested_amplitude():
    y = _seen()
    n = y.shape[0] * y.shape[1]
    assert n >= 12_000
    std = y.reshape(-1, 6).std(axis=0)
    want = np.array([SA, SR, SA, SR, SA, SR])
    np.testing.assert_allclose(std, want, rtol=0.03)  # 3 % is about 5 standard errors here
    assert np.all(np.abs(y.reshape(-1, 6).mean(axis=0)) < 4 * want / np.sqrt(n))


def test_each_run_draws_its_own_stream():
    y = _seen(t_final=2.0)
    assert not np.allclose(y[:, 0], y[:, 1])
    corr = np.corrcoef(y[:, 0, 0], y[:, 1, 0])[0, 1]
    assert abs(corr) < 0.2
