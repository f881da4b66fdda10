"""Wall-clock timings of the generated NumPy controller against the hand-written one."""
from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from heli3dof import generated
from studies.reference import ref_numpy
from studies.reference.sampling import random_inputs

Controller = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]
SEED = 20240611


@dataclass(frozen=True)
class Timing:
    """Median wall times (seconds) of one case, generated vs hand-written.

    Attributes:
        case: Human-readable case, e.g. "single call (6,),(10,),(9,)".
        generated: Median time of generated.controller.
        reference: Median time of studies.reference.ref_numpy.controller.
        repeats: Number of timed repetitions behind each median.
    """

    case: str
    generated: float
    reference: float
    repeats: int

    @property
    def ratio(self) -> float:
        """generated / reference (below 1: the generated module is faster)."""
        return self.generated / self.reference


def _median_interleaved(fns: tuple[Controller, Controller], args: tuple, repeats: int,
                        warmup: int = 3) -> tuple[float, float]:
    """Median seconds per call of each function, alternating calls to share the noise."""
    times: tuple[list[float], list[float]] = ([], [])
    for i in range(warmup + repeats):
        for fn, acc in zip(fns, times):
            t0 = time.perf_counter_ns()
            fn(*args)
            t1 = time.perf_counter_ns()
            if i >= warmup:
                acc.append((t1 - t0) * 1e-9)
    return statistics.median(times[0]), statistics.median(times[1])


def run(single_calls: int = 2000, batch_rows: int = 1_000_000, batch_repeats: int = 3,
        seed: int = SEED) -> list[Timing]:
    """Times one state and a batch of `batch_rows` states for both implementations.

    Args:
        single_calls: Timed calls with inputs of shape (6,), (10,), (9,).
        batch_rows: Rows N of the batch; x (N, 6), ref (N, 10), p (N, 9).
        batch_repeats: Timed batch evaluations (median reported).
        seed: Seed of the random valid inputs (studies/reference/sampling.py).

    Returns:
        The single-call and the batch timing.

    Raises:
        AssertionError: If the two implementations disagree on the inputs.
    """
    fns = (generated.controller, ref_numpy.controller)
    x, ref, p = random_inputs(np.random.default_rng(seed), batch_rows)
    one = (x[0].copy(), ref[0].copy(), p[0].copy())
    for args in (one, (x, ref, p)):
        a, b = (fn(*args) for fn in fns)
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9)
    g1, r1 = _median_interleaved(fns, one, single_calls, warmup=50)
    gn, rn = _median_interleaved(fns, (x, ref, p), batch_repeats, warmup=1)
    return [Timing("single call, shapes (6,), (10,), (9,)", g1, r1, single_calls),
            Timing(f"batch of {batch_rows:,} states, (N, 6), (N, 10), (N, 9)", gn, rn,
                   batch_repeats)]
