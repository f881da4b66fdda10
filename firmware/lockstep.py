"""Fly the rig loop through its line protocol with the simulator's plant, tick by tick.

Usage: python firmware/lockstep.py --build DIR [--json FILE] [--no-target | --target NAME,...]
                                     [--lines DIR]

DIR holds the programs of ``make firmware-rig``: ``rig_replay`` (the loop on the host, float
law), ``rig_replay_double`` and ``rig_uart.elf`` (the target, run by ``firmware/run-uart``
under QEMU). Each tick the plant's angles become the raw counter registers of the
configuration ``rig_replay --print-config`` prints (counts per revolution, width,
direction, zero at the start with the elevation at its rest angle), a scenario may corrupt
them or the set-point, the line goes to the program, and the voltages of its answer drive
the plant over the tick (``generated.plant``, RK4, the voltages held, through
``generated.inputs_from_voltages``). Every scenario (:data:`SCENARIOS`) runs on the host;
the target runs them too (or those ``--target`` names, or none with ``--no-target``), and must agree with the host
(:func:`agree`). Prints one line a scenario with its figures (:func:`figures`) and writes
them as JSON (``--json firmware/lockstep.results.json`` also renders firmware/README.md's
fault table from it: ``make firmware-rig-faults``); exit 0 when every scenario meets its expectation (:func:`judge`), else 1.
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
from heli3dof import LAB_P, generated  # noqa: E402
from judge import Flight, agree, figures, judge, table  # noqa: E402
from scenarios import SCENARIOS, STATES, T_FAULT, Scenario, setpoint  # noqa: E402


RESULTS = Path(__file__).resolve().parent / "lockstep.results.json"
README = RESULTS.parent / "README.md"
BLOCK = "rig-faults"     # firmware/README.md's block rendered from RESULTS by table()


class Link:
    """A program speaking the line protocol: one line in, one line out."""

    def __init__(self, argv: list[str]):
        self.proc = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     text=True, bufsize=1)
        self.transcript: list[tuple[str, str]] = []    # (line sent, answer)

    def ask(self, line: str) -> str:
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        out = self.proc.stdout.readline()
        if not out:
            raise RuntimeError(f"{self.proc.args[0]} ended without answering {line!r}")
        self.transcript.append((line, out.strip()))
        return out.strip()

    def close(self) -> list[int]:
        """Sends quit; the FINAL counters (ticks holds rejected implausible bad_setpoints
        saturations overruns longest_hold)."""
        final = self.ask("quit").split()
        self.proc.stdin.close()
        self.proc.wait(timeout=30)
        return [int(v) for v in final[1:]]


def config(build: Path) -> dict[str, float]:
    """The loop's configuration, from ``rig_replay --print-config``."""
    out = subprocess.run([str(build / "rig_replay"), "--print-config"], capture_output=True,
                         text=True, check=True).stdout
    return {k: (float(v) if k != "precision" else v) for k, v in (l.split() for l in out.splitlines())}


@dataclass
class Encoders:
    """The plant's angles as raw counter registers: zeroed at the start (``offset``: the
    register values there), ``round(dir (angle - rest) / step)`` counts."""

    cfg: dict
    offset: tuple[int, int, int] = (30000, 30000, 30000)

    def raw(self, x: np.ndarray) -> list[int]:
        out = []
        for i, axis in enumerate(("psi", "theta", "phi")):
            rest = self.cfg["theta_rest"] if axis == "theta" else 0.0
            step = 2.0 * math.pi / self.cfg[f"counts_{axis}"]
            counts = round(self.cfg[f"dir_{axis}"] * (x[2 * i] - rest) / step)
            out.append((self.offset[i] + counts) % (1 << int(self.cfg[f"width_{axis}"])))
        return out


def _rk4(x: np.ndarray, u: np.ndarray, dt: float) -> np.ndarray:
    f = lambda s: generated.plant(s, u, LAB_P)  # noqa: E731
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)


def _lab_step(x: np.ndarray, volts: np.ndarray, dt: float) -> np.ndarray:
    """One tick of the simulator's plant (``generated.plant``, the lab set) under held volts."""
    return _rk4(x, generated.inputs_from_voltages(volts, generated.LAB_PHYSICAL), dt)


def fly(argv: list[str], sc: Scenario, cfg: dict, step=_lab_step, z0=None) -> Flight:
    """One scenario through the program ``argv``; the plant is ``step(z, volts, dt) -> z``
    (the volts in the law's order), ``z`` its state from ``z0`` (the angles and rates
    first; default the lab plant from rest)."""
    dt = 1.0 / cfg["rate_hz"]
    n = round(sc.t_final / dt)
    enc = Encoders(cfg, sc.offset)
    z = np.zeros(6) if z0 is None else np.array(z0, float)
    z[2] += cfg["theta_rest"]
    x = z[:6]
    rows, xs = [], []
    link, fault = Link(argv), sc.fault()
    for k in range(n + 1):
        raw, sp = fault(k, enc.raw(x), (sc.schedule or setpoint)(k))
        if k == 0 and sc.start_raw is not None:
            raw = sc.start_raw(raw)
        if k == sc.rearm_tick:
            line = "rearm " + " ".join(map(str, raw))
        else:
            line = " ".join(map(str, raw)) + f" {sp[0]!r} {sp[1]!r}"
        ans = link.ask(line).split()
        if len(ans) != 6:
            raise RuntimeError(f"{sc.name}: tick {k}: {line!r} answered {' '.join(ans)!r}")
        V = np.array([float(ans[0]), float(ans[1])])
        V_law = V if cfg["motor_front"] == 0 else V[::-1]
        rows.append((k * dt, V[0], V[1], STATES.index(ans[2]), int(ans[3]), float(ans[4]),
                     float(ans[5])))
        xs.append(x.copy())
        if sc.rearm_tick is None or k >= sc.rearm_tick:   # before it, on its stop at rest
            z = step(z, V_law, dt)
            x = z[:6]
    final = link.close()
    a = np.array(rows)
    return Flight(a[:, 0], np.array(xs), a[:, 1:3], a[:, 3].astype(int), a[:, 4].astype(int),
                  a[:, 5:7], final, link.transcript)


def excitation(build: Path, t_final: float, rate: float) -> Scenario:
    """The identification flight: the set-points of the loop's own excitation schedule
    (``rig_replay --print-excitation``, rig_excitation.h), no fault."""
    n = round(t_final * rate) + 1
    out = subprocess.run([str(build / "rig_replay"), "--print-excitation", str(n)],
                         capture_output=True, text=True, check=True).stdout
    sp = np.loadtxt(out.splitlines(), ndmin=2)
    return Scenario("excitation", "the excitation set-point schedule", t_final=t_final,
                    schedule=lambda k: (float(sp[k, 0]), float(sp[k, 1])))


def write_lines(f: Flight, stem: Path) -> None:
    """A flight's lines into ``stem.in`` and the answers into ``stem.out``."""
    stem.parent.mkdir(parents=True, exist_ok=True)
    stem.with_suffix(".in").write_text("".join(q + "\n" for q, _ in f.transcript))
    stem.with_suffix(".out").write_text("".join(a + "\n" for _, a in f.transcript))


def run_all(build: Path, target: set[str], lines: Path | None = None) -> tuple[dict, list[str]]:
    """Every scenario on the host, those named in ``target`` on the target too (nominal
    always with them: the reference of ``same``); the figures and the failures."""
    cfg = config(build)
    programs = {"host": [str(build / "rig_replay")],
                "target": [str(REPO / "firmware" / "run-uart"), str(build / "rig_uart.elf")]}
    if target:
        target = target | {"nominal"}
    results, bad = {"config": cfg, "scenarios": {}}, []
    nominal: dict[str, Flight] = {}
    for sc in SCENARIOS:
        flights = {}
        for where in ("host", "target") if sc.name in target else ("host",):
            f = flights[where] = fly(programs[where], sc, cfg)
            if lines is not None and where == "host":
                write_lines(f, lines / sc.name)
            nominal.setdefault(where, f)
            bad += [f"{where} {sc.name}: {m}" for m in judge(sc, f, nominal[where], cfg)]
        if "target" in flights:
            bad += [f"target {sc.name}: {m}" for m in agree(flights["host"], flights["target"])]
        t0 = 0.0 if sc.expect == "start-refused" else T_FAULT
        results["scenarios"][sc.name] = {"what": sc.what, "expect": sc.expect,
                                         **{w: figures(f, nominal[w], t0) for w, f in flights.items()}}
    return results, bad


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="Fly the rig loop's fault scenarios in lockstep.")
    ap.add_argument("--build", type=Path, required=True, help="the folder of make firmware-rig")
    ap.add_argument("--json", type=Path, help="write the figures here")
    ap.add_argument("--target", help="the scenarios the target flies too (comma-separated; "
                    "default all)")
    ap.add_argument("--no-target", action="store_true", help="the host program only")
    ap.add_argument("--lines", type=Path, help="write each host flight's lines to DIR/NAME.in "
                    "and the answers to DIR/NAME.out (rig_replay < NAME.in replays it)")
    args = ap.parse_args(argv)
    names = {sc.name for sc in SCENARIOS}
    target = set() if args.no_target else set(args.target.split(",")) if args.target else names
    if target - names:
        print(f"lockstep: unknown scenario(s) {sorted(target - names)}; known: {sorted(names)}",
              file=sys.stderr)
        return 2
    results, bad = run_all(args.build, target, args.lines)
    for name, r in results["scenarios"].items():
        h = r["host"]
        print(f"lockstep {name}: max |V| {h['max_abs_V']:.3g} V, longest hold "
              f"{h['longest_hold_ticks']} ticks, V = 0 after {h['time_to_zero_s']} s, largest "
              f"step {h['max_step_V']:.3g} V (nominal {h.get('nominal_max_step_V', 0.0):.3g} V)")
    if args.json:
        args.json.write_text(json.dumps(results, indent=1, allow_nan=False) + "\n")
        if args.json.resolve() == RESULTS.resolve():
            from studies.results import fill

            README.write_text(fill(README.read_text(), {BLOCK: table(results)}))
    for m in bad:
        print("lockstep FAIL " + m)
    print("lockstep: " + ("ok" if not bad else f"{len(bad)} failure(s)"))
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
