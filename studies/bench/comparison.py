"""Instructions per call of the compared laws (two-timescale, printed, dynamic extension,
integral action): on x86 by callgrind (studies/bench/callgrind.py on studies/bench/comparison_driver.c,
C double and float, studies/bench/cbuild.py's flags: gcc -O2), on the Cortex-M4F by QEMU
(studies/bench/m4count.py on studies/bench/comparison_m4.c, float, -O2).

``python -m studies.bench.comparison`` prints one line per function; with ``--json FILE`` it also
writes them for ``python -m studies.comparison --cost FILE`` (``make comparison``).
"""
from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from heli3dof import generated
from studies.bench import callgrind, cbuild, m4count
from studies.reference.sampling import random_inputs

DRIVER_C = Path(__file__).with_name("comparison_driver.c")
M4_C = Path(__file__).with_name("comparison_m4.c")
LAWS = ("controller", "printed_controller", "dynext_controller", "integral_controller")
CALLS = 4 * cbuild.TABLE_ROWS
DYNEXT_GAINS = (1.0, 4.0, 6.0, 4.0, 625.0, 500.0, 150.0, 20.0)  # (s+1)^4, (s+5)^4
KI = (1.0, 1.0)


def write_tables(path: Path, rows: int = cbuild.TABLE_ROWS, seed: int = cbuild.SEED) -> None:
    """Random valid rows (studies/reference/sampling.py) and each law's extra inputs:
    xi from dynext_init (a consistent controller state), z uniform in (-1, 1)."""
    rng = np.random.default_rng(seed)
    x, ref, p9 = random_inputs(rng, rows)
    pd = np.column_stack([p9[:, :2], np.tile(DYNEXT_GAINS, (rows, 1))])
    pi = np.column_stack([p9, np.tile(KI, (rows, 1))])
    xi = generated.dynext_init(x, ref, pd)
    z = rng.uniform(-1.0, 1.0, (rows, 2))
    text = [f"/* Written by studies/bench/comparison.py (seed {seed}); do not edit. */\n",
            f"#define BENCH_K {rows}\n"]
    text += [cbuild.c_table(n, a) for n, a in
             (("X", x), ("REF", ref), ("P9", p9), ("PD", pd), ("PI", pi), ("XI", xi), ("Z", z))]
    path.write_text("".join(text))


def build(out_dir: Path) -> Path:
    """Compiles the driver and the generated sources of LAWS (double and float)."""
    out_dir = Path(out_dir)
    write_tables(out_dir / "comparison_tables.h")
    sources = [DRIVER_C, *(cbuild.GEN_C / f"heli3dof{pre}_{law}.c"
                           for pre in ("", "_f32") for law in LAWS)]
    objects = []
    for src in sources:
        obj = out_dir / (src.stem + ".o")
        cbuild.gcc([*cbuild.CFLAGS, f"-I{out_dir}", f"-I{cbuild.GEN_C}", "-c", str(src),
                     "-o", str(obj)])
        objects.append(str(obj))
    exe = out_dir / "comparison_driver"
    cbuild.gcc([*objects, "-o", str(exe), "-lm"])
    return exe


def instructions(laws=LAWS) -> dict[str, float]:
    """``{C function name: instructions per call}`` for the double and float form of each law.

    Raises:
        callgrind.ValgrindMissing, cbuild.BuildError, RuntimeError: No valgrind or gcc.
    """
    callgrind.require_valgrind()
    with tempfile.TemporaryDirectory() as tmp:
        exe = build(Path(tmp))
        names = [f"heli3dof{pre}_{law}" for pre in ("", "_f32") for law in laws]
        return {n: callgrind.count(exe, n, CALLS, Path(tmp)).per_call for n in names}


def m4_instructions(laws=LAWS, timeout: float = 120.0) -> dict[str, m4count.M4Count]:
    """``{float C function name: M4Count}`` (instructions and estimated cycles per call).

    Raises:
        m4count.M4Missing, RuntimeError: No ARM toolchain or QEMU, or a failed run.
    """
    gcc, qemu = m4count.shutil.which("arm-none-eabi-gcc"), m4count.shutil.which("qemu-system-arm")
    if not gcc or not qemu:
        raise m4count.M4Missing("arm-none-eabi-gcc and qemu-system-arm are needed")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        write_tables(out / "comparison_tables.h")
        sources = [M4_C, m4count.STARTUP, *(cbuild.GEN_C / f"heli3dof_f32_{law}.c" for law in laws)]
        objs = []
        for src in sources:
            obj = out / (src.stem + ".arm.o")
            m4count._run([gcc, *m4count.MCU, *cbuild.CFLAGS, "-ffunction-sections",
                          "-fdata-sections", f"-I{out}", f"-I{cbuild.GEN_C}",
                          f"-I{m4count.STARTUP.parent}", "-c", str(src), "-o", str(obj)])
            objs.append(str(obj))
        elf = out / "m4.elf"
        m4count._run([gcc, *m4count.MCU, "-T", str(m4count.LD), "--specs=rdimon.specs",
                      "-nostartfiles", "-Wl,--gc-sections", *objs, "-lm", "-o", str(elf)])
        log = out / "trace.log"
        m4count._run(["timeout", str(timeout), qemu, "-M", "mps2-an386", "-nographic",
                      "-semihosting", "-kernel", str(elf), "-singlestep", "-d", "exec,nochain",
                      "-D", str(log)])
        names = tuple(f"heli3dof_f32_{law}" for law in laws)
        counts = m4count.count(log, m4count.disassembly(elf, gcc.replace("gcc", "objdump")), names)
        return dict(zip(names, counts))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", default=None, metavar="FILE", help="also write the counts as JSON")
    args = ap.parse_args(argv)
    x86, m4 = instructions(), m4_instructions()
    for name, n in x86.items():
        print(f"x86    {name:36s} {n:8.1f}")
    for name, c in m4.items():
        print(f"M4F    {name:36s} {c.instructions:8.1f} instructions, {c.cycles:8.1f} cycles (est.)")
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps({"x86": x86, "m4": {
            n: {"instructions": c.instructions, "cycles": c.cycles} for n, c in m4.items()}}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
