"""A progress bar on stderr for long sweeps: redrawn in place on a terminal, one line
per 10% otherwise (logs)."""
from __future__ import annotations

import sys
import time


class Progress:
    """Counts units of work (run-steps) and redraws ``[####....] 45% ETA 12 s`` on stderr."""

    def __init__(self, total: int, label: str = "sweep", enabled: bool = True, width: int = 30):
        self.total, self.label, self.enabled, self.width = max(total, 1), label, enabled, width
        self.done, self.start, self.shown = 0, time.perf_counter(), -1
        self.tty = sys.stderr.isatty()

    def advance(self, units: int) -> None:
        self.done += units
        percent = min(100, int(100 * self.done / self.total))
        if not self.tty:
            percent -= percent % 10
        if self.enabled and percent != self.shown:
            self.shown = percent
            elapsed = time.perf_counter() - self.start
            eta = elapsed * (self.total - self.done) / max(self.done, 1)
            bar = "#" * (percent * self.width // 100)
            head, tail = ("\r", "") if self.tty else ("", "\n")
            sys.stderr.write(f"{head}{self.label}: [{bar:<{self.width}}] {percent:3d}% "
                             f"{elapsed:5.0f} s, ETA {eta:4.0f} s{tail}")
            sys.stderr.flush()

    def close(self) -> None:
        if self.enabled and self.shown >= 0 and self.tty:
            sys.stderr.write("\n")
            sys.stderr.flush()
