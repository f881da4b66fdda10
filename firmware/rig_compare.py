"""Judge the rig loop's PIL run (firmware/rig_pil.c): the float target against the host
double build, and each against the set-point schedule.

Usage: rig_compare.py DOUBLE.txt TARGET.txt

Checks, each run: its output is complete (DONE, every sample, no overrun, exactly the
two planted faults, each held: the voltages at the fault tick equal the previous tick's;
the NaN set-point with a non-finite status, the roll-encoder glitch as the one implausible
tick, status RIG_E_IMPLAUSIBLE = 256),
the eps1 = 0 vector was refused (status 8) and the lab one accepted, no voltage
outside [-24, 24] V, roll below 60 deg (no loss of control), and the flat outputs
``psib = psi - epsilon sin phi``, ``thb = theta + epsilon cos phi`` of the sampled
plant within ``TRACK_TOL`` of each set-point over the last second before it changes:
the command generator converges to its set-point (a closed-form fact, not the law's
output), so the final values are an oracle. Then the float run against the double
one: largest difference of the sampled angles (psi, theta, phi) and voltages within
``ANGLE_TOL`` and ``VOLT_TOL``. The two closed loops read their own plant's counts:
the float rounding (about 1e-6 rad) moves an angle across a count boundary at a
different tick, and from then on the two runs differ by the loop's response to one
count. Measured: up to 7.8e-5 rad in psi, 1.8e-4 rad in theta, 6.9e-4 rad in phi (the roll
dithers between counts near hover), 0.56 V. The bounds sit above that and below
what a lost count or a float-only fault leaves (0.4 travel count, one roll
count, 1 V).
Prints one line per check and exits 0 when all pass, 1 otherwise.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

EPSILON = 0.007217058501913614          # heli3dof.LAB_P[0]
SCHEDULE = ((14.0, 15.0, 1.0, 0.3), (29.0, 30.0, 0.0, 0.1))   # window, (psib, thb)
TRACK_TOL = (1.5e-3, 1.5e-3)            # two travel counts (yaw), one elevation count
ANGLE_TOL = (3e-4, 3e-4, 1.53e-3)       # rad: psi, theta (0.4 travel count), phi (a count)
VOLT_TOL = 1.0                          # V
IMPLAUSIBLE = 256                       # RIG_E_IMPLAUSIBLE (firmware/rig_loop.h)
V_LIMIT, ROLL_LIMIT = 24.0, math.radians(60.0)
N_SAMPLES = 300


def parse(path: Path) -> dict:
    """The samples (t, psi, theta, phi, V1, V2, psib_c, thb_c) and the tagged lines."""
    run = {"S": [], "tags": {}}
    for line in Path(path).read_text(errors="replace").splitlines():
        head, *rest = line.split()
        if head == "S":
            run["S"].append([float(v) for v in rest])
        elif head in ("REFUSED", "START", "HOLD", "GLITCH", "STACK", "FINAL", "DONE"):
            run["tags"][head] = rest
    return run


def track_errors(samples: list[list[float]]) -> list[tuple[float, float]]:
    """Largest |psib - psib_sp|, |thb - thb_sp| in each window of SCHEDULE."""
    out = []
    for t0, t1, psib_sp, thb_sp in SCHEDULE:
        rows = [r for r in samples if t0 <= r[0] < t1]
        out.append((max(abs(r[1] - EPSILON * math.sin(r[3]) - psib_sp) for r in rows),
                    max(abs(r[2] + EPSILON * math.cos(r[3]) - thb_sp) for r in rows)))
    return out


def check_run(name: str, run: dict) -> list[str]:
    """Failures of one run (empty when it passes)."""
    tags, s = run["tags"], run["S"]
    if "DONE" not in tags or len(s) != N_SAMPLES:
        return [f"{name}: incomplete output ({len(s)} samples, DONE {'DONE' in tags})"]
    bad = []
    ticks, faults, sats, overruns, status, implausible = (int(v) for v in tags["FINAL"])
    if overruns or faults != 2 or implausible != 1 or status & (0x3B | IMPLAUSIBLE):
        bad.append(f"{name}: overruns {overruns}, faults {faults}, implausible {implausible}, "
                   f"status {status}")
    for tag, bit in (("HOLD", 1), ("GLITCH", IMPLAUSIBLE)):
        if tag not in tags:
            bad.append(f"{name}: no {tag} line")
            continue
        held = [float(v) for v in tags[tag][2:]]
        if held[:2] != held[2:]:
            bad.append(f"{name}: voltages not held at the {tag} tick: {held}")
        if not int(tags[tag][1]) & bit:
            bad.append(f"{name}: status {tags[tag][1]} at the {tag} tick lacks bit {bit}")
    if tags["REFUSED"] != ["8"] or tags["START"] != ["0"]:
        bad.append(f"{name}: params_check at start: refused {tags['REFUSED']}, start {tags['START']}")
    if max(abs(v) for r in s for v in r[4:6]) > V_LIMIT or max(abs(r[3]) for r in s) > ROLL_LIMIT:
        bad.append(f"{name}: a voltage beyond {V_LIMIT} V or the roll beyond 60 deg")
    for (e_psi, e_th), win in zip(track_errors(s), SCHEDULE):
        if e_psi > TRACK_TOL[0] or e_th > TRACK_TOL[1]:
            bad.append(f"{name}: tracking error near t = {win[1]} s: {e_psi:.3g}, {e_th:.3g} rad")
    return bad


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print("usage: rig_compare.py DOUBLE.txt TARGET.txt", file=sys.stderr)
        return 2
    runs = {"double": parse(Path(argv[0])), "float": parse(Path(argv[1]))}
    bad = [msg for name, run in runs.items() for msg in check_run(name, run)]
    for name, run in runs.items():
        errs = track_errors(run["S"]) if len(run["S"]) == N_SAMPLES else []
        print(f"rig-pil-track {name}: " + ", ".join(f"t<{w[1]:g} s yaw {e[0]:.3g} pitch {e[1]:.3g}"
                                                    for e, w in zip(errs, SCHEDULE)))
    if not bad:
        d, f = runs["double"]["S"], runs["float"]["S"]
        da = [max(abs(rd[i] - rf[i]) for rd, rf in zip(d, f)) for i in (1, 2, 3)]
        dv = max(abs(a - b) for rd, rf in zip(d, f) for a, b in zip(rd[4:6], rf[4:6]))
        print(f"rig-pil-diff: angles psi {da[0]:.3g} theta {da[1]:.3g} phi {da[2]:.3g} rad (tol {ANGLE_TOL}), voltages {dv:.3g} V "
              f"(tol {VOLT_TOL:g}); stack of a tick {runs['float']['tags']['STACK'][0]} B")
        if any(a > t for a, t in zip(da, ANGLE_TOL)) or dv > VOLT_TOL:
            bad.append("float and double runs differ beyond the tolerance")
    for msg in bad:
        print("rig-pil FAIL " + msg)
    print("rig-pil: " + ("ok" if not bad else f"{len(bad)} failure(s)"))
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
