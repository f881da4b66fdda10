"""Builds the callgrind driver (studies/bench/driver.c) with its input table into a directory."""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np

from studies.reference import ref_numpy
from studies.reference.sampling import random_inputs

REPO = Path(__file__).resolve().parents[2]
GEN_C = REPO / "generated" / "c"
REF_C = REPO / "studies" / "reference" / "ref_controller.c"
LEAN_C = Path(__file__).with_name("lean_controller.c")
LEAN_CHECKED_C = Path(__file__).with_name("lean_checked.c")
DRIVER_C = Path(__file__).with_name("driver.c")
SOURCES = ("heli3dof_controller.c", "heli3dof_f32_controller.c", "heli3dof_plant.c",
           "heli3dof_f32_plant.c")
CFLAGS = ("-std=c99", "-O2")
TABLE_ROWS = 64
SEED = 20240611


class BuildError(RuntimeError):
    """gcc is missing or failed; the message holds the command and its output."""


def c_table(name: str, rows: np.ndarray) -> str:
    """Formats a (K, n) array as a C initializer with round-trip precision."""
    body = ",\n".join("{" + ", ".join(f"{v:.17g}" for v in row) + "}" for row in rows)
    return f"static const double {name}[BENCH_K][{rows.shape[1]}] = {{\n{body}}};\n"


def write_tables(path: Path, rows: int = TABLE_ROWS, seed: int = SEED) -> None:
    """Writes bench_tables.h: `rows` random valid (x, ref, p) and u = controller(x, ref, p).

    Args:
        path: Header file to write.
        rows: Table length K (a power of two keeps the driver's index cheap).
        seed: Seed of the NumPy generator passed to `random_inputs`.
    """
    x, ref, p = random_inputs(np.random.default_rng(seed), rows)
    u = ref_numpy.controller(x, ref, p)
    text = [f"/* Written by studies/bench/cbuild.py (seed {seed}); do not edit. */\n",
            f"#define BENCH_K {rows}\n"]
    text += [c_table(n, a) for n, a in (("X", x), ("REF", ref), ("P", p), ("U", u))]
    path.write_text("".join(text))


def build_driver(out_dir: Path, shared: bool = False) -> Path:
    """Compiles driver.c, the generated C files and the hand-written references.

    Every source is its own translation unit, compiled with `gcc -std=c99 -O2`
    and linked without LTO, so each controller is measured as a caller sees it.

    Args:
        out_dir: Directory for bench_tables.h, object files and the executable.
        shared: Put the generated files into a shared library (`-fPIC -shared`,
            loaded from out_dir), as a program using them from a .so sees them.

    Returns:
        Path of the driver executable (`driver`, or `driver_shared`).

    Raises:
        BuildError: If gcc cannot be run or fails.
    """
    out_dir = Path(out_dir)
    write_tables(out_dir / "bench_tables.h")
    includes = [f"-I{d}" for d in (out_dir, GEN_C, REF_C.parent, LEAN_C.parent)]
    generated = [GEN_C / s for s in SOURCES]
    objects, libs = [], []
    for src in [DRIVER_C, REF_C, LEAN_C, LEAN_CHECKED_C] + ([] if shared else generated):
        obj = out_dir / (src.stem + ".o")
        gcc([*CFLAGS, *includes, "-c", str(src), "-o", str(obj)])
        objects.append(str(obj))
    if shared:
        gcc([*CFLAGS, "-fPIC", "-shared", *includes, *map(str, generated), "-o",
              str(out_dir / "libheli3dof_bench.so"), "-lm"])
        libs = [f"-L{out_dir}", "-lheli3dof_bench", f"-Wl,-rpath,{out_dir}"]
    exe = out_dir / ("driver_shared" if shared else "driver")
    gcc([*objects, "-o", str(exe), *libs, "-lm"])
    return exe


def gcc(args: list[str]) -> None:
    """Runs gcc with `args`; raises BuildError with its stderr on failure."""
    cmd = ["gcc", *args]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    except FileNotFoundError as exc:
        raise BuildError("gcc not found") from exc
    if res.returncode != 0:
        raise BuildError(f"gcc failed ({res.returncode}): {' '.join(cmd)}\n{res.stderr}")
