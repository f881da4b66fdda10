"""The rig loop's fault scenarios (firmware/lockstep.py flies them): the set-point schedule,
the faults a scenario applies to the raw counter registers or the set-point, and what each
scenario must show (firmware/judge.py)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

STATES = ("RUN", "HOLD", "RAMP", "TRIPPED")
SETPOINTS = ((1.0, 0.3), (0.0, 0.1))      # before and after T_CHANGE
T_CHANGE, T_FAULT = 4.0, 5.0               # s: the set-point changes; a fault begins
E_MEASUREMENT, E_SETPOINT, E_START, E_TRIPPED = 512, 1024, 4096, 8192


#: A fault: (tick, raw registers, set-point) -> (raw, set-point) the program is sent.
Fault = Callable[[int, list[int], tuple[float, float]], tuple[list[int], tuple[float, float]]]


def _no_fault() -> Fault:
    return lambda k, raw, sp: (raw, sp)


def _window(t0: float, t1: float, change: Callable) -> Callable[[], Fault]:
    """A fault factory: ``change(k, raw, sp, memory)`` applied on ticks in [t0, t1) s, with
    a memory of its own for each flight."""
    k0, k1 = round(t0 * 1000), round(t1 * 1000)

    def make() -> Fault:
        memory: dict = {}
        return lambda k, raw, sp: change(k, list(raw), sp, memory) if k0 <= k < k1 else (raw, sp)
    return make


def _register(axis: int, value: Callable[[int, int, dict], int]) -> Callable:
    def change(k, raw, sp, memory):
        raw[axis] = value(k, raw[axis], memory)
        return raw, sp
    return change


def _setpoint(value: Callable[[tuple[float, float]], tuple[float, float]]) -> Callable:
    return lambda k, raw, sp, memory: (raw, value(sp))


@dataclass(frozen=True)
class Scenario:
    """A flight: its fault, the registers' values at the start (``offset``), a corrupted
    start reading, a re-arm tick, and what it must show (:func:`judge`)."""

    name: str
    what: str
    t_final: float = 8.0
    fault: Callable[[], Fault] = _no_fault
    offset: tuple[int, int, int] = (30000, 30000, 30000)
    start_raw: Callable[[list[int]], list[int]] | None = None
    rearm_tick: int | None = None    # the rig sits at rest until then (on its stop)
    trip_at: float | None = T_FAULT  # expect "trip": when the rejected readings begin (s;
                                     # None: at the first rejected reading after T_FAULT)
    expect: str = "run"          # run | same (as nominal) | trip | start-refused
    schedule: Callable[[int], tuple[float, float]] | None = None  # set-point of each tick
                                                                    # (None: setpoint())


_ONE_TICK = (T_FAULT, T_FAULT + 0.001)
_SP_WINDOW = (T_CHANGE + 0.5, T_CHANGE + 1.5)
SCENARIOS = (
    Scenario("nominal", "no fault"),
    Scenario("wrap", "every register starts within 300 counts of its wrap (travel and elevation "
             "wrap upwards, roll below 0)", offset=(65536 - 300, 65536 - 100, 0), expect="same"),
    Scenario("glitch", "the roll register reads its complement for one tick",
             fault=_window(*_ONE_TICK, _register(2, lambda k, r, m: r ^ 0xFFFF))),
    Scenario("jump", "the travel register jumps by half its range (+32768) for one tick",
             fault=_window(*_ONE_TICK, _register(0, lambda k, r, m: (r + 32768) % 65536))),
    Scenario("stuck", "the elevation register keeps its 5 s value for 2 s (then reads the "
             "elevation again, which has moved)", t_final=8.5,
             fault=_window(T_FAULT, T_FAULT + 2.0, _register(1, lambda k, r, m: m.setdefault("r", r))),
             expect="trip", trip_at=T_FAULT + 2.0),
    Scenario("garbage", "the roll register reads random values from 5 s on",
             fault=_window(T_FAULT, 1e9, _register(
                 2, lambda k, r, m: int(np.random.default_rng(k).integers(0, 1 << 16)))),
             expect="trip"),
    Scenario("drift", "the roll register gains 2 counts a tick from 5 s on (spurious edges; "
             "within the jump limit) until out of range", t_final=8.0,
             fault=_window(T_FAULT, 1e9, _register(
                 2, lambda k, r, m: (r + 2 * (k - round(T_FAULT * 1000))) % 65536)),
             expect="trip", trip_at=None),
    Scenario("setpoint-nan", "the set-point is NaN for 1 s, 0.5 s after it changed",
             fault=_window(*_SP_WINDOW, _setpoint(lambda sp: (math.nan, math.nan))), expect="same"),
    Scenario("setpoint-huge", "the set-point is (3.4e38, -3.4e38) for 1 s, 0.5 s after it changed",
             fault=_window(*_SP_WINDOW, _setpoint(lambda sp: (3.4e38, -3.4e38))), expect="same"),
    Scenario("setpoint-range", "the elevation set-point is 1 rad (beyond thb_max) for 1 s",
             fault=_window(*_SP_WINDOW, _setpoint(lambda sp: (sp[0], 1.0))), expect="same"),
    Scenario("bad-start", "the roll register reads 2^31 + 1 (beyond its 16 bits) at the start; "
             "re-armed on good readings at 0.5 s", t_final=6.0,
             start_raw=lambda raw: [raw[0], raw[1], 2**31 + 1], rearm_tick=500,
             expect="start-refused"),
)


def setpoint(k: int) -> tuple[float, float]:
    return SETPOINTS[0] if k < round(T_CHANGE * 1000) else SETPOINTS[1]
