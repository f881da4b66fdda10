"""Cycles per tick, flash and stack of the rig loop on the Cortex-M4F (estimated under QEMU).

Usage: python firmware/rig_bench.py [--out FILE.json] [--ticks N]

Builds firmware/rig_pil.c for the mps2-an386 with N ticks (default 40), runs it
under QEMU with one instruction per translation block, every executed block logged
(``-singlestep -d exec,nochain``), and gives each instruction executed between the
two ``rig_mark`` calls around ``rig_tick`` (estimator, command generator,
controller, voltages, libm) its cycles under studies/bench/m4count.py's Cortex-M4
model (zero wait states): an estimate, not silicon. Flash is the Berkeley ``text +
data`` of rig_loop.o, rig_encoder.o and the eight generated float objects it calls; the stack is
the run's ``STACK`` line (painted below the SysTick handler, deepest word the tick
wrote; the 104 B exception frame with FPU context comes on top). Prints one line
and writes the figures as JSON.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from studies.bench import m4count  # noqa: E402

GEN = REPO / "generated" / "c"
FW = REPO / "firmware"
LOOP_FUNCS = ("estimator_init", "estimator_update", "reference_update", "controller",
              "voltages", "inputs_from_voltages", "flat_outputs", "params_check")
BUDGET = 168_000_000 // 1000 // 20   # 5 % of a 168 MHz core at 1 kHz: 8400 cycles


def build(out: Path, ticks: int) -> tuple[Path, list[Path]]:
    """The ARM ELF of the PIL scenario with ``ticks`` ticks, and the loop's objects."""
    import rig_params

    (out / "rig_params.h").write_text(rig_params.header(1000.0))
    srcs = [FW / f for f in ("rig_loop.c", "rig_encoder.c", "rig_pil.c", "rig_timer_arm.c")]
    srcs += [GEN / f"heli3dof_f32_{f}.c" for f in LOOP_FUNCS]
    srcs += [GEN / "heli3dof_plant.c", GEN / "heli3dof_inputs_from_voltages.c"]
    elf = m4count.build_elf(out, srcs, [FW, GEN, out], ("-std=c11", "-O2", f"-DRIG_TICKS={ticks}"))
    loop_objs = [m4count.arm_object(out, s) for s in srcs
                 if s.stem in ("rig_loop", "rig_encoder") or s.stem.startswith("heli3dof_f32_")]
    return elf, loop_objs


def tick_cycles(log: Path, insns: dict) -> list[tuple[int, int]]:
    """(instructions, cycles) of each tick: between the two rig_mark calls around it."""
    ticks = m4count.intervals(log, insns, "rig_mark", {"rig_mark"}, lambda sym: True)[0::2]
    return [(n.instructions, n.cycles) for n in ticks]


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="Cycles, flash and stack of the rig tick.")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--ticks", type=int, default=40)
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        elf, loop_objs = build(out, args.ticks)
        log = out / "trace.log"
        # a run of a few ticks cannot pass the PIL's end-of-run checks: its exit is not ours
        printed = m4count.trace(elf, log, 300.0, ("-icount", "shift=0,sleep=off"), check=False)
        stack = int(next(l.split()[1] for l in printed.splitlines() if l.startswith("STACK")))
        ticks = tick_cycles(log, m4count.disassembly(elf, "arm-none-eabi-objdump"))
        size = subprocess.run(["arm-none-eabi-size", *map(str, loop_objs)], capture_output=True,
                              text=True, check=True).stdout.splitlines()[1:]
    flash = sum(int(r.split()[0]) + int(r.split()[1]) for r in size)
    cyc = [c for _, c in ticks[1:]]            # the first tick starts from rest
    res = {"ticks_counted": len(cyc), "instructions_mean": sum(i for i, _ in ticks[1:]) / len(cyc),
           "cycles_mean": sum(cyc) / len(cyc), "cycles_max": max(cyc), "budget_cycles": BUDGET,
           "share_168MHz_1kHz": max(cyc) / 168_000, "flash_bytes": flash, "stack_bytes": stack,
           "command": "python firmware/rig_bench.py --out firmware/rig-bench.results.json"}
    print(f"rig-bench: {res['cycles_mean']:.0f} cycles a tick (max {res['cycles_max']}, budget "
          f"{BUDGET}: {100 * res['share_168MHz_1kHz']:.2f} % of 168 MHz at 1 kHz), "
          f"{res['instructions_mean']:.0f} instructions, flash {flash} B, stack {stack} B")
    if args.out:
        args.out.write_text(json.dumps(res, indent=1) + "\n")
        if args.out.resolve() == (README.parent / "rig-bench.results.json").resolve():
            write_readme(res)
    return 0 if res["cycles_max"] <= BUDGET else 1


README = Path(__file__).resolve().parent / "README.md"
BLOCK = "rig-bench"


def table(res: dict) -> str:
    """The README's cost table, from a results file of :func:`main`."""
    rows = [("estimated cycles a tick (mean / max)", f"{res['cycles_mean']:.0f} / {res['cycles_max']}"),
            ("instructions a tick", f"{res['instructions_mean']:.0f}"),
            (f"share of a 168 MHz Cortex-M4F at 1 kHz (budget 5 %: {res['budget_cycles']} cycles, "
             "at the largest tick)", f"{100 * res['share_168MHz_1kHz']:.2f} %"),
            ("flash: `rig_loop.o`, `rig_encoder.o` and the 8 float functions it calls (text + data, without libm)",
             f"{res['flash_bytes']} B"),
            ("stack of a tick, below the SysTick handler (plus the 104 B FPU exception frame)",
             f"{res['stack_bytes']} B")]
    return "\n".join(["| figure | value |", "|---|---:|"] + [f"| {a} | {b} |" for a, b in rows])


def write_readme(res: dict, readme: Path = README) -> None:
    """Fill the README's ``rig-bench`` block from ``res``."""
    from studies.results import fill

    readme.write_text(fill(readme.read_text(), {BLOCK: table(res)}))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
