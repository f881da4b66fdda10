"""Costs of the rig tick on the Cortex-M4F per build (-O0, -Os, -O2), counted under QEMU.

Usage: python firmware/rig_bench.py [--out FILE.json] [--ticks N] [--opt -O2,...]

For each optimization level, builds firmware/rig_pil.c (the loop closed on the target,
its plant in software double) for the mps2-an386 with N ticks (default 40), runs it under
QEMU with one instruction per translation block, every executed block logged
(``-singlestep -d exec,nochain``), and gives each instruction executed between the two
``rig_mark`` calls around ``rig_tick`` its cycles under studies/bench/m4count.py's
Cortex-M4 model: an estimate, not silicon. "With wait states" adds WAIT_STATES cycles for
each taken branch (the flash of an STM32F4 at 168 MHz has 5 wait states; the prefetch
buffer hides sequential fetches, a branch refills it; the instruction cache, which
would hide most of that, is not modelled). Per function: the cycles a tick spends in it
(its general path and static helpers included; libm apart) and its frame from
``-fstack-usage``. Flash is the Berkeley ``text + data`` of rig_loop.o, rig_encoder.o and
the eight generated float objects it calls; the stack is the run's ``STACK`` line (painted
below the SysTick handler, deepest word the tick wrote; the 104 B exception frame with FPU
context comes on top). Prints one line a build and writes the figures as JSON (and, for
firmware/rig-bench.results.json, firmware/README.md's tables). Exit 1 when a build breaks
its budget (:data:`BUDGETS`).
"""
from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

FW = Path(__file__).resolve().parent
REPO = FW.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(FW))
from studies.bench import m4count  # noqa: E402

GEN = REPO / "generated" / "c"
LOOP_FUNCS = ("estimator_init", "estimator_update", "reference_update", "controller",
              "voltages", "inputs_from_voltages", "lag_command", "flat_outputs", "params_check")
OPTS = ("-O0", "-Os", "-O2")
WAIT_STATES = 5
TICK = 168_000                      # cycles of a 1 ms tick at 168 MHz
#: Per build: the largest share of a tick (with wait states) and stack (B) it may take.
BUDGETS = {"-O0": (0.10, 1024), "-Os": (0.05, 1024), "-O2": (0.05, 1024)}


def build(out: Path, ticks: int, opt: str) -> tuple[Path, list[Path]]:
    """The ARM ELF of the cost scenario with ``ticks`` ticks at ``opt``, and the loop's
    objects (each with its ``.su`` file beside it)."""
    import rig_params

    (out / "rig_params.h").write_text(rig_params.header(1000.0))
    srcs = [FW / f for f in ("rig_loop.c", "rig_encoder.c", "rig_pil.c", "rig_timer_arm.c")]
    srcs += [GEN / f"heli3dof_f32_{f}.c" for f in LOOP_FUNCS]
    srcs += [GEN / "heli3dof_plant.c", GEN / "heli3dof_inputs_from_voltages.c"]
    elf = m4count.build_elf(out, srcs, [FW, GEN, out],
                            ("-std=c11", opt, "-fstack-usage", f"-DRIG_TICKS={ticks}"))
    loop_objs = [m4count.arm_object(out, s) for s in srcs
                 if s.stem in ("rig_loop", "rig_encoder") or s.stem.startswith("heli3dof_f32_")]
    return elf, loop_objs


def function(sym: str, loop_syms: set[str]) -> str:
    """The row a symbol's cycles go to: the generated function (its general path too), the
    generated files' bit helpers, the rig loop and encoder layer (``loop_syms``: the
    symbols of rig_loop.o and rig_encoder.o, static helpers too), or libm."""
    m = re.fullmatch(r"heli3dof_f32_(\w+?)(_general_)?", sym)
    if m:
        return m.group(1)
    if sym in ("nonzero_", "finite_"):
        return "nonzero_, finite_"
    return "rig_loop, rig_encoder" if sym in loop_syms else "libm"


def symbols(objs: list[Path]) -> set[str]:
    """The functions defined in ``objs`` (static ones too)."""
    out = subprocess.run(["arm-none-eabi-nm", "--defined-only", *map(str, objs)],
                         capture_output=True, text=True, check=True).stdout
    return {l.split()[2] for l in out.splitlines() if len(l.split()) == 3 and l.split()[1] in "tT"}


def frames(objs: list[Path], loop_syms: set[str]) -> dict[str, int]:
    """The largest ``-fstack-usage`` frame of each row's functions (B)."""
    out: dict[str, int] = {}
    for obj in objs:
        for line in obj.with_suffix(".su").read_text().splitlines():
            sym, size = line.split("\t")[0].rsplit(":", 1)[1], int(line.split("\t")[1])
            row = function(sym, loop_syms)
            out[row] = max(out.get(row, 0), size)
    return out


def run(opt: str, ticks: int) -> dict:
    """The figures of one build."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        elf, loop_objs = build(out, ticks, opt)
        log = out / "trace.log"
        # a run of a few ticks cannot pass the PIL's end-of-run checks: its exit is not ours
        printed = m4count.trace(elf, log, 600.0, ("-icount", "shift=0,sleep=off"), check=False)
        stack = int(next(l.split()[1] for l in printed.splitlines() if l.startswith("STACK")))
        parts = m4count.profile(log, m4count.disassembly(elf, "arm-none-eabi-objdump"),
                                "rig_mark", {"rig_mark"})[0::2][1:]   # the first starts at rest
        size = subprocess.run(["arm-none-eabi-size", *map(str, loop_objs)], capture_output=True,
                              text=True, check=True).stdout.splitlines()[1:]
        loop_syms = symbols([o for o in loop_objs if o.name.split(".")[0] in ("rig_loop", "rig_encoder")])
        frame = frames(loop_objs, loop_syms)
    tot = [tuple(sum(v[j] for v in p.values()) for j in range(3)) for p in parts]
    ws = [c + WAIT_STATES * t for _, c, t in tot]
    rows: dict[str, float] = {}
    for p in parts:
        for sym, (_, c, _) in p.items():
            row = function(sym, loop_syms)
            rows[row] = rows.get(row, 0.0) + c / len(parts)
    return {"ticks_counted": len(parts), "instructions_mean": sum(i for i, _, _ in tot) / len(tot),
            "cycles_mean": sum(c for _, c, _ in tot) / len(tot), "cycles_max": max(c for _, c, _ in tot),
            "cycles_ws_max": max(ws), "share_ws": max(ws) / TICK,
            "flash_bytes": sum(int(r.split()[0]) + int(r.split()[1]) for r in size),
            "stack_bytes": stack,
            "functions": {k: {"cycles": round(rows.get(k, 0.0), 1), "frame_bytes": frame.get(k)}
                          for k in sorted(set(rows) | set(frame))}}


def over_budget(res: dict) -> list[str]:
    bad = []
    for opt, r in res["builds"].items():
        share, stack = BUDGETS[opt]
        if r["share_ws"] > share or r["stack_bytes"] > stack:
            bad.append(f"rig-bench {opt}: {100 * r['share_ws']:.1f} % of a tick with wait "
                       f"states, stack {r['stack_bytes']} B (budget {100 * share:g} %, {stack} B)")
    return bad


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="Cycles, flash and stack of the rig tick per build.")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--ticks", type=int, default=40)
    ap.add_argument("--opt", default=",".join(OPTS))
    args = ap.parse_args(argv)
    res = {"builds": {opt: run(opt, args.ticks) for opt in args.opt.split(",")},
           "wait_states": WAIT_STATES, "tick_cycles": TICK,
           "command": "python firmware/rig_bench.py --out firmware/rig-bench.results.json"}
    for opt, r in res["builds"].items():
        print(f"rig-bench {opt}: {r['cycles_mean']:.0f} cycles a tick (max {r['cycles_max']}, "
              f"{r['cycles_ws_max']} with wait states: {100 * r['share_ws']:.2f} % of 168 MHz at "
              f"1 kHz), {r['instructions_mean']:.0f} instructions, flash {r['flash_bytes']} B, "
              f"stack {r['stack_bytes']} B")
    if args.out:
        args.out.write_text(json.dumps(res, indent=1) + "\n")
        if args.out.resolve() == (FW / "rig-bench.results.json").resolve():
            from rig_bench_table import write_readme

            write_readme(res)
    bad = over_budget(res)
    for m in bad:
        print(m)
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
