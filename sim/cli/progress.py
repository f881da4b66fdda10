"""Progress of long work on stderr (never stdout), for the commands and the studies.

:class:`Progress` counts units of work towards a known total and redraws
``label: [####....]  45% 12 s, ETA 15 s`` in place, at most every ``interval``
seconds, when its stream is a terminal. When it is not (CI logs, pipes, tests)
it writes only a start line and an end line with the elapsed time (or nothing
at all with ``lines=False``). :class:`Sections` times the sections of a study: one
line per section with its elapsed time, a bar inside a section whose count is
known, and the total at the end. Every class takes the stream to write to
(default ``sys.stderr``), so tests can inject one.
"""
from __future__ import annotations

import contextlib
import sys
import time
from typing import Callable, Iterator, TextIO


def is_tty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError):  # no isatty, or a closed stream
        return False


def _seconds(s: float) -> str:
    if s < 60.0:
        return f"{s:.1f} s"
    m, s = divmod(int(round(s)), 60)
    return f"{m} min {s:02d} s" if m < 60 else f"{m // 60} h {m % 60:02d} min"


class Progress:
    """Units of work (run-steps, simulated seconds, items) done out of ``total``.

    Args:
        total: Units of the whole job.
        label: First word of every line (the command or section).
        stream: Where to write (default ``sys.stderr``).
        enabled: False: write nothing at all.
        lines: Write the start and end lines (also when the stream is not a terminal).
        start: Text of the start line (``label: start``), written when the first work
            is reported (so that an error before any work stays the only line); None:
            no start line.
        detail: ``detail(done, total)`` -> text shown after the percentage (e.g. the
            simulated time); default nothing.
        interval: Least time between two redraws in s (keeps the overhead negligible).
    """

    def __init__(self, total: float, label: str = "sweep", stream: TextIO | None = None,
                 enabled: bool = True, width: int = 30, lines: bool = True,
                 start: str | None = None, detail: Callable[[float, float], str] | None = None,
                 interval: float = 0.2):
        self.total, self.label, self.enabled, self.width = max(total, 1), label, enabled, width
        self.stream = sys.stderr if stream is None else stream
        self.tty = enabled and is_tty(self.stream)
        self.lines, self.detail, self.interval = enabled and lines, detail, interval
        self.done, self.start, self.shown, self._next = 0, time.perf_counter(), False, 0.0
        self._start_line = f"{label}: {start}\n" if self.lines and start else None

    def _write(self, text: str) -> None:
        self.stream.write(text)
        self.stream.flush()

    def _begin(self) -> None:
        if self._start_line:
            self._write(self._start_line)
            self._start_line = None

    def advance(self, units: float) -> None:
        """``units`` more done."""
        self.done += units
        if self._start_line:
            self._begin()
        if self.tty:
            self._draw()

    def to(self, done: float) -> None:
        """``done`` units done in all (never goes back)."""
        if done > self.done:
            self.done = done
            if self._start_line:
                self._begin()
            if self.tty:
                self._draw()

    def _draw(self, force: bool = False) -> None:
        now = time.perf_counter()
        if now < self._next and not force:
            return
        self._next = now + self.interval
        frac = min(1.0, self.done / self.total)
        elapsed = now - self.start
        bar = "#" * int(frac * self.width)
        parts = [f"{100 * frac:3.0f}%"] + ([self.detail(self.done, self.total)] if self.detail else [])
        parts.append(f"{_seconds(elapsed)} elapsed")
        if frac >= 0.01:  # an ETA from less than 1 % of the work is noise
            parts.append(f"ETA {_seconds(elapsed * (1.0 - frac) / frac)}")
        self._write(f"\r{self.label}: [{bar:<{self.width}}] {parts[0]} {', '.join(parts[1:])}\033[K")
        self.shown = True

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def close(self, end: str | None = "done") -> float:
        """Ends the bar; writes ``label: end in T`` (when ``lines``); returns T in s."""
        elapsed = self.elapsed
        if self.tty and self.shown:
            self._write("\r\033[K")
        if self.lines and end:
            self._begin()
            self._write(f"{self.label}: {end} in {_seconds(elapsed)}\n")
        return elapsed


class _Count:
    """Counts items of a section when there is no bar to draw."""

    def advance(self, units: float = 1) -> None:
        pass

    def to(self, done: float) -> None:
        pass


class Sections:
    """The sections of a long job (a study): a line per section with its elapsed time,
    a bar inside a section whose count is known, the total at the end.

    Use as::

        job = Sections("robustness", total=6)
        with job.section("Monte Carlo", total=200) as bar:
            for ...: ...; bar.advance(1)
        job.close()
    """

    def __init__(self, label: str, total: int | None = None, stream: TextIO | None = None,
                 enabled: bool = True):
        """``total``: the number of sections, when known (lines then read ``[k/total]``)."""
        self.label, self.enabled, self.total = label, enabled, total
        self.stream = sys.stderr if stream is None else stream
        self.start = time.perf_counter()
        self.count = 0
        self._started = False     # the start line waits for the first section: a usage
                                  # error found before any work stays the only line

    def _start(self) -> None:
        """Writes ``label: started`` once, before the first section's output."""
        if not self._started:
            self._started = True
            self.stream.write(f"{self.label}: started\n")
            self.stream.flush()

    def _write(self, text: str) -> None:
        self._start()
        self.stream.write(text)
        self.stream.flush()

    @contextlib.contextmanager
    def section(self, name: str, total: float | None = None) -> Iterator[Progress | _Count]:
        """Times the section ``name``; yields a :class:`Progress` of ``total`` units
        (drawn on a terminal only) or, without a total, a counter that draws nothing."""
        t0 = time.perf_counter()
        if self.enabled:
            self._start()
        bar = (Progress(total, f"{self.label}: {name}", self.stream, self.enabled, lines=False)
               if total else _Count())
        try:
            yield bar
        finally:
            if isinstance(bar, Progress):
                bar.close(None)
            self.done(name, time.perf_counter() - t0)

    def done(self, name: str, seconds: float) -> None:
        """Reports a section timed elsewhere (e.g. in a worker process)."""
        self.count += 1
        if self.enabled:
            k = f"[{self.count}/{self.total}] " if self.total else ""
            self._write(f"{self.label}: {k}{name}: {_seconds(seconds)}\n")

    def close(self) -> float:
        """Writes ``label: done in T`` (T the total elapsed time); returns T in s."""
        elapsed = time.perf_counter() - self.start
        if self.enabled:
            self._write(f"{self.label}: done in {_seconds(elapsed)}\n")
        return elapsed
