"""Cortex-M4F instructions and estimated cycles per call, counted under QEMU (studies/bench/m4_driver.c).

QEMU runs one instruction per translation block and logs every executed block
(``-singlestep -d exec,nochain``), so the log is the executed instruction
sequence: deterministic, no timer involved. Each instruction gets cycles from
:data:`CYCLES` (the Cortex-M4 and FPv4-SP timings of ARM's technical reference
manuals, zero wait states, a taken branch refilling the pipeline in P = 2 cycles):
an estimate, not a measurement of silicon.
"""
from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from studies.bench import cbuild

MCU = ("-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16")
DRIVER = Path(__file__).with_name("m4_driver.c")
LD = cbuild.REPO / "firmware" / "mps2_an386.ld"
STARTUP = cbuild.REPO / "firmware" / "startup.c"
PHASES = ("heli3dof_f32_controller", "lean_checked_f32_controller", "lean_f32_controller")
P = 2  # pipeline refill of a taken branch (the TRM gives 1-3)
#: cycles by mnemonic (condition and width suffixes stripped); "+n": plus one per register
CYCLES = {"vdiv": 14, "vsqrt": 14, "vmla": 3, "vmls": 3, "vnmla": 3, "vnmls": 3, "vfma": 3,
          "vfms": 3, "vldr": 2, "vstr": 2, "ldr": 2, "ldrb": 2, "ldrh": 2, "ldrsb": 2,
          "ldrsh": 2, "ldrd": 3, "str": 2, "strb": 2, "strh": 2, "strd": 3, "mla": 2, "mls": 2,
          "sdiv": 12, "udiv": 12}
MULTI = {"push", "pop", "vpush", "vpop", "ldm", "ldmia", "stm", "stmia", "stmdb", "vldmia",
         "vstmia", "vstmdb", "vldm", "vstm"}
BRANCH = re.compile(r"^(b|bl|blx|bx|cbz|cbnz)(eq|ne|cs|cc|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|hs|lo)?$")
_TRACE = re.compile(r"^Trace \d+: \S+ \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/[0-9a-f]+\] (\S+)")
_INSN = re.compile(r"^\s*([0-9a-f]+):\s+((?:[0-9a-f]{4} ?)+)\s+(\S+)\s*(.*)$")


class M4Missing(RuntimeError):
    """arm-none-eabi-gcc or qemu-system-arm is not installed."""


@dataclass(frozen=True)
class M4Count:
    """Per call, averaged over the table rows.

    Attributes:
        name: The controller.
        instructions: Executed instructions, inclusive of sinf/cosf.
        cycles: Estimated cycles (the model of :data:`CYCLES`).
        libm: The part of ``instructions`` executed in libm.
    """

    name: str
    instructions: float
    cycles: float
    libm: float


def _cycles(mnemonic: str, operands: str, taken: bool) -> int:
    """Cycles of one executed instruction under the model of :data:`CYCLES`."""
    base = mnemonic.split(".")[0]
    if BRANCH.match(base) is None and (base[:-2] in CYCLES or base[:-2] in MULTI):
        base = base[:-2]                 # a conditional form inside an IT block
    regs = 0
    if base in MULTI:
        for part in re.findall(r"[rsd]\d+(?:-[rsd]\d+)?|lr|pc|sp", operands.split("}")[0]):
            lo, _, hi = part.partition("-")
            regs += int(hi[1:]) - int(lo[1:]) + 1 if hi else 1
        if "pc" in operands:
            return 1 + regs + P
        return 1 + regs
    if BRANCH.match(base):
        return 1 + P if taken else 1
    return CYCLES.get(base, 1)


def disassembly(elf: Path, tool: str) -> dict[int, tuple[str, str, int]]:
    out = subprocess.run([tool, "-d", str(elf)], capture_output=True, text=True, check=True).stdout
    table = {}
    for line in out.splitlines():
        m = _INSN.match(line)
        if m:
            size = len(m.group(2).replace(" ", "")) // 2
            table[int(m.group(1), 16)] = (m.group(3), m.group(4), size)
    return table


def tools() -> tuple[str, str]:
    """Paths of arm-none-eabi-gcc and qemu-system-arm.

    Raises:
        M4Missing: Without the ARM toolchain or QEMU.
    """
    gcc, qemu = shutil.which("arm-none-eabi-gcc"), shutil.which("qemu-system-arm")
    if not gcc or not qemu:
        raise M4Missing("arm-none-eabi-gcc and qemu-system-arm are needed for the Cortex-M4F "
                        "count (apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi "
                        "qemu-system-arm)")
    return gcc, qemu


def arm_object(out_dir: Path, src: Path) -> Path:
    """Where :func:`build_elf` puts the object of ``src``."""
    return out_dir / (src.stem + ".arm.o")


def build_elf(out_dir: Path, sources: list[Path], includes: list[Path],
              flags: tuple[str, ...] = cbuild.CFLAGS) -> Path:
    """``out_dir/m4.elf``: ``sources`` and firmware/startup.c built with :data:`MCU` and
    ``flags`` (default cbuild.CFLAGS), one translation unit each (objects at
    :func:`arm_object`), linked against newlib's libm."""
    gcc, _ = tools()
    objs = []
    for src in [*sources, STARTUP]:
        obj = arm_object(out_dir, src)
        _run([gcc, *MCU, *flags, "-ffunction-sections", "-fdata-sections",
              *(f"-I{d}" for d in includes), f"-I{STARTUP.parent}", "-c", str(src), "-o", str(obj)])
        objs.append(str(obj))
    elf = out_dir / "m4.elf"
    _run([gcc, *MCU, "-T", str(LD), "--specs=rdimon.specs", "-nostartfiles",
          "-Wl,--gc-sections", *objs, "-lm", "-o", str(elf)])
    return elf


def trace(elf: Path, log: Path, timeout: float = 120.0, qemu_args: tuple[str, ...] = (),
          check: bool = True) -> str:
    """Runs ``elf`` under QEMU (with ``qemu_args``, e.g. ``-icount`` for a timer-driven
    program), one instruction per block, every executed block logged to ``log``; returns
    what the program printed. ``check``: a non-zero exit is an error (RuntimeError)."""
    _, qemu = tools()
    res = subprocess.run(["timeout", str(timeout), qemu, "-M", "mps2-an386", "-nographic",
                          "-semihosting", *qemu_args, "-kernel", str(elf), "-singlestep", "-d",
                          "exec,nochain", "-D", str(log)], capture_output=True, text=True,
                         check=False)
    if check and res.returncode != 0:
        raise RuntimeError(f"qemu-system-arm {elf.name} failed ({res.returncode}):\n"
                           f"{res.stderr[-2000:]}")
    return res.stdout


def build_and_count(out_dir: Path, timeout: float = 120.0) -> list[M4Count]:
    """Builds the driver with the generated, the lean-with-checks and the lean float
    controllers and counts each.

    Raises:
        M4Missing: Without the ARM toolchain or QEMU.
        RuntimeError: If a build or the QEMU run fails.
    """
    gcc, _ = tools()
    out_dir = Path(out_dir)
    cbuild.write_tables(out_dir / "bench_tables.h")
    elf = build_elf(out_dir, [DRIVER, cbuild.GEN_C / "heli3dof_f32_controller.c", cbuild.LEAN_C,
                              cbuild.LEAN_CHECKED_C], [out_dir, cbuild.GEN_C, DRIVER.parent])
    log = out_dir / "trace.log"
    trace(elf, log, timeout)
    return count(log, disassembly(elf, gcc.replace("gcc", "objdump")))


@dataclass(frozen=True)
class Interval:
    """What one stretch of a trace between two marks executed.

    Attributes:
        instructions: Executed instructions.
        cycles: Their estimated cycles (the model of :data:`CYCLES`).
        libm: The instructions executed in functions other than ``own``.
        libm_cycles: Their estimated cycles.
    """

    instructions: int
    cycles: int
    libm: int
    libm_cycles: int


def _stretches(log: Path, mark: str) -> tuple[list[tuple[int, str]], list[tuple[int, int]]]:
    """The executed (pc, symbol) sequence of a trace, and the index ranges between
    consecutive calls of ``mark``."""
    trace = [(int(m.group(1), 16), m.group(2)) for m in map(_TRACE.match,
             Path(log).read_text().splitlines()) if m]
    marks = [i for i, (_, sym) in enumerate(trace) if sym == mark
             and (i == 0 or trace[i - 1][1] != mark)]
    return trace, list(zip(marks, marks[1:]))


def intervals(log: Path, insns: dict[int, tuple[str, str, int]], mark: str,
              skip: frozenset[str] | set[str], own) -> list[Interval]:
    """Counts between consecutive calls of ``mark`` in a trace: the instructions of every
    symbol but ``skip`` (the mark and the driver's own code); those outside ``own`` (a
    predicate or a collection of symbol names) count as libm."""
    is_own = own if callable(own) else set(own).__contains__
    trace, stretches = _stretches(log, mark)
    out = []
    for lo, hi in stretches:
        ins = cyc = libm = libm_cyc = 0
        for i in range(lo, hi):
            pc, sym = trace[i]
            if sym in skip:
                continue
            mnem, ops, size = insns[pc]
            c = _cycles(mnem, ops, trace[i + 1][0] != pc + size)
            ins += 1
            cyc += c
            if not is_own(sym):
                libm += 1
                libm_cyc += c
        out.append(Interval(ins, cyc, libm, libm_cyc))
    return out


def profile(log: Path, insns: dict[int, tuple[str, str, int]], mark: str,
            skip: frozenset[str] | set[str]) -> list[dict[str, tuple[int, int, int]]]:
    """Per stretch between consecutive calls of ``mark``: ``{symbol: (instructions,
    cycles, taken branches)}`` of every symbol but ``skip`` (a taken branch: the next
    executed instruction is not the following one; a flash wait-state model charges
    each a prefetch refill)."""
    trace, stretches = _stretches(log, mark)
    out = []
    for lo, hi in stretches:
        part: dict[str, list[int]] = {}
        for i in range(lo, hi):
            pc, sym = trace[i]
            if sym in skip:
                continue
            mnem, ops, size = insns[pc]
            taken = trace[i + 1][0] != pc + size
            row = part.setdefault(sym, [0, 0, 0])
            row[0] += 1
            row[1] += _cycles(mnem, ops, taken)
            row[2] += int(taken)
        out.append({k: (v[0], v[1], v[2]) for k, v in part.items()})
    return out


def count(log: Path, insns: dict[int, tuple[str, str, int]],
          phases: tuple[str, ...] = PHASES) -> list[M4Count]:
    """Per-call counts of each phase of a trace (studies/bench/m4_driver.c's bench_mark splits them;
    ``phases`` names the function called in each, in order)."""
    parts = intervals(log, insns, "bench_mark", {"bench_mark", "bench_run"}, phases)
    if len(parts) != len(phases):
        raise RuntimeError(f"expected {len(phases) + 1} phase marks in {log}, "
                           f"found {len(parts) + 1}")
    rows = cbuild.TABLE_ROWS
    return [M4Count(name, n.instructions / rows, n.cycles / rows, n.libm / rows)
            for name, n in zip(phases, parts)]


def _run(cmd: list[str]) -> None:
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stderr[-2000:]}")
