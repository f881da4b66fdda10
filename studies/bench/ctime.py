"""Wall time per call of two C functions, interleaved in one process (studies/bench/driver.c `time`)."""
from __future__ import annotations

import statistics
import subprocess
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class CTiming:
    """Medians over rounds of ns per call, and the median of the per-round ratios.

    Attributes:
        a: Name of the first function (the generated one).
        b: Name of the second (the lean hand-written one).
        mode: "throughput" (independent calls) or "latency" (each call waits for the last).
        ns_a: Median ns per call of ``a``.
        ns_b: Median ns per call of ``b``.
        ratio: Median over rounds of ns_a / ns_b (each round times both back to back).
    """

    a: str
    b: str
    mode: str
    ns_a: float
    ns_b: float
    ratio: float


def run(exe: Path, a: str, b: str, mode: str, rounds: int = 41, calls: int = 20_000) -> CTiming:
    """Times ``a`` and ``b`` alternately, ``rounds`` rounds of ``calls`` calls each.

    Raises:
        RuntimeError: If the driver fails.
    """
    res = subprocess.run([str(exe), "time", a, b, mode, str(rounds), str(calls)],
                         capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise RuntimeError(f"{exe} time {a} {b} {mode} failed ({res.returncode}): {res.stderr}")
    rows = [tuple(map(float, ln.split()[1:])) for ln in res.stdout.splitlines()]
    return CTiming(a, b, mode, statistics.median(r[0] for r in rows),
                   statistics.median(r[1] for r in rows),
                   statistics.median(r[0] / r[1] for r in rows))
