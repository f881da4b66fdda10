"""Judging a flight of the rig loop (firmware/lockstep.py): its figures, what is wrong with it
against its scenario (firmware/scenarios.py), the target against the host, and the table
firmware/README.md renders from the figures."""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from heli3dof import LAB_P  # noqa: E402
from scenarios import E_MEASUREMENT, E_START, STATES, T_FAULT, Scenario  # noqa: E402


@dataclass
class Flight:
    """What a flight gave, one row a tick (the start line is row 0)."""

    t: np.ndarray
    x: np.ndarray
    V: np.ndarray
    state: np.ndarray
    status: np.ndarray
    ref: np.ndarray
    final: list[int] = field(default_factory=list)
    transcript: list[tuple[str, str]] = field(default_factory=list)   # (line, answer)


def flat_errors(f: Flight) -> np.ndarray:
    """(N, 2) flat outputs of the plant minus the command the loop tracked (rad)."""
    eps = LAB_P[0]
    psib = f.x[:, 0] - eps * np.sin(f.x[:, 4])
    thb = f.x[:, 2] + eps * np.cos(f.x[:, 4])
    return np.column_stack([psib - f.ref[:, 0], thb - f.ref[:, 1]])


def figures(f: Flight, nominal: Flight | None, t_fault: float) -> dict:
    """The scenario's figures: largest |V|, longest hold (ticks), time from the fault to
    V = 0 and TRIPPED (s, None if never), largest one-tick voltage step from the fault on
    (and the nominal flight's over the same ticks), largest difference from the nominal
    voltages, final tracking errors (largest over the last second), ticks per state."""
    k0 = int(np.searchsorted(f.t, t_fault))
    steps = np.abs(np.diff(f.V, axis=0))
    tripped = np.flatnonzero((f.state == 3) & np.all(f.V == 0.0, axis=1) & (f.t >= t_fault))
    last = f.t >= f.t[-1] - 1.0
    out = {"max_abs_V": float(np.max(np.abs(f.V))), "longest_hold_ticks": f.final[7],
           "time_to_zero_s": float(f.t[tripped[0]] - t_fault) if tripped.size else None,
           "max_step_V": float(np.max(steps[max(k0 - 1, 0):])),
           "final_err": [float(v) for v in np.max(np.abs(flat_errors(f)[last]), axis=0)],
           "states": {s: int(np.sum(f.state == i)) for i, s in enumerate(STATES)},
           "final": f.final}
    if nominal is not None:
        m = min(len(f.t), len(nominal.t))
        out["nominal_max_step_V"] = float(np.max(np.abs(np.diff(nominal.V[:m], axis=0))[max(k0 - 1, 0):]))
        out["max_diff_from_nominal_V"] = float(np.max(np.abs(f.V[:m] - nominal.V[:m])))
    return out


#: Tracking at the end (largest flat-output error over the last second, rad): two travel
#: counts in yaw, one elevation count in pitch (8192 and 4096 counts a turn).
TRACK_TOL = (2 * 2 * math.pi / 8192, 2 * math.pi / 4096)


def judge(sc: Scenario, f: Flight, nominal: Flight, cfg: dict) -> list[str]:
    """What is wrong with a flight, against its scenario's expectation (empty: nothing).

    Every flight: |V| <= V_max, and once TRIPPED, V = 0 on every later tick. ``run``: no
    ramp, tracking within TRACK_TOL at the end. ``same``: also the nominal voltages
    exactly (the fault never reaches the law). ``trip``: V = 0 and TRIPPED exactly
    ``hold_max_ticks + ramp_ticks - 1`` ticks after the scenario's ``trip_at`` (or its
    first rejected reading from T_FAULT on), the ramp
    linear to 0 from where it started. ``start-refused``: TRIPPED with V = 0 and status
    E_START from the start to the re-arm, then as ``run``."""
    bad = []
    fig = figures(f, nominal, T_FAULT)
    if fig["max_abs_V"] > cfg["v_max"]:
        bad.append(f"|V| reached {fig['max_abs_V']:.3g} V")
    trip = np.flatnonzero(f.state == 3)
    after = trip[trip >= (sc.rearm_tick or 0)]
    if after.size and not (np.all(f.state[after[0]:] == 3) and np.all(f.V[after[0]:] == 0.0)):
        bad.append("V not 0 (or the loop not TRIPPED) on every tick after the trip")
    if sc.expect in ("run", "same", "start-refused"):
        if np.any(f.state[(sc.rearm_tick or 0):] >= 2):
            bad.append("the loop ramped or tripped")
        if any(e > tol for e, tol in zip(fig["final_err"], TRACK_TOL)):
            bad.append(f"tracking errors {fig['final_err']} at the end beyond {TRACK_TOL}")
    if sc.expect == "same" and fig["max_diff_from_nominal_V"] != 0.0:
        bad.append(f"voltages differ from the nominal flight by {fig['max_diff_from_nominal_V']:.3g} V")
    if sc.expect == "trip":
        k0 = round((sc.trip_at or T_FAULT) * cfg["rate_hz"])
        if sc.trip_at is None:
            late = np.flatnonzero((f.status & E_MEASUREMENT) != 0)
            k0 = int(late[late >= k0][0]) if np.any(late >= k0) else k0
        k_zero = k0 + int(cfg["hold_max_ticks"] + cfg["ramp_ticks"]) - 1
        ramp = np.flatnonzero(f.state == 2)
        if not (trip.size and trip[0] == k_zero and np.all(f.V[k_zero] == 0.0)):
            bad.append(f"not TRIPPED with V = 0 at tick {k_zero} (first TRIPPED tick "
                       f"{trip[0] if trip.size else None})")
        elif ramp.size != int(cfg["ramp_ticks"]) - 1 or ramp[0] != k0 + int(cfg["hold_max_ticks"]):
            bad.append(f"the ramp ran {ramp.size} ticks from tick {ramp[0] if ramp.size else None}")
        else:
            v0 = f.V[ramp[0] - 1]
            frac = 1.0 - np.arange(1, ramp.size + 1) / cfg["ramp_ticks"]
            if np.max(np.abs(f.V[ramp] - np.outer(frac, v0))) > 1e-5 * cfg["v_max"]:
                bad.append("the ramp is not linear from the last held voltages to 0")
    if sc.expect == "start-refused":
        k = sc.rearm_tick
        if not (f.status[0] & E_START and np.all(f.state[:k] == 3) and np.all(f.V[:k] == 0.0)):
            bad.append("the bad start was not refused (TRIPPED, V = 0, E_START until re-armed)")
    return bad


#: The target against the host (both float, the same line each tick until their answers
#: differ): newlib's and glibc's sinf/cosf may round apart in the last bit, after which
#: the two closed loops read their own plant's counts. Largest difference of the voltages
#: and of the angles psi, theta, phi.
AGREE_V, AGREE_ANGLE = 0.5, (3e-4, 3e-4, 1.6e-3)


def agree(host: Flight, target: Flight) -> list[str]:
    """What differs between the host's and the target's flight of one scenario."""
    bad = []
    if not np.array_equal(host.state, target.state):
        bad.append(f"states differ at {int(np.argmax(host.state != target.state))} ticks")
    dv = float(np.max(np.abs(host.V - target.V)))
    da = np.max(np.abs(host.x[:, ::2] - target.x[:, ::2]), axis=0)
    if dv > AGREE_V or np.any(da > AGREE_ANGLE):
        bad.append(f"voltages differ by {dv:.3g} V, angles by {da.tolist()} rad")
    return bad


EXPECT = {"run": "flies on", "same": "flies on, voltages identical to the nominal flight",
          "trip": "lands: ramp to 0 V, TRIPPED", "start-refused": "refused, flies after the re-arm"}


def table(results: dict) -> str:
    """firmware/README.md's fault table, from the host's figures of a lockstep run
    (lockstep.py --json): one row a scenario."""
    rows = ["| scenario | fault | outcome | largest abs V (V) | longest hold (ticks) | "
            "V = 0 after (s) | largest step (V) / nominal | yaw, pitch error at the end (rad) |",
            "|---|---|---|---:|---:|---:|---:|---:|"]
    for name, r in results["scenarios"].items():
        h = r["host"]
        zero = "-" if h["time_to_zero_s"] is None else f"{h['time_to_zero_s']:.3f}"
        err = ("landed" if r["expect"] == "trip"
               else f"{h['final_err'][0]:.2g}, {h['final_err'][1]:.2g}")
        rows.append(f"| {name} | {r['what']} | {EXPECT[r['expect']]} | {h['max_abs_V']:.3g} | "
                    f"{h['longest_hold_ticks']} | {zero} | {h['max_step_V']:.3g} / "
                    f"{h.get('nominal_max_step_V', 0.0):.3g} | "
                    f"{err} |")
    return "\n".join(rows)
