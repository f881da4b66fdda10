"""Instructions per call of one C function, counted by valgrind's callgrind."""
from __future__ import annotations

import re
import shutil
import subprocess
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

_NAMED = re.compile(r"^c?(ob|fn)=\((\d+)\)(?: (.*))?$")  # ids shared by ob/cob, fn/cfn
_COST = re.compile(r"^[0-9+\-*]\S*\s+(\d+)$")


class ValgrindMissing(RuntimeError):
    """valgrind is not on PATH."""


@dataclass(frozen=True)
class Count:
    """Callgrind instruction counts (Ir) of one function per call.

    Attributes:
        name: C function name (the --toggle-collect target).
        per_call: Instructions per call, inclusive of everything it calls.
        libm_per_call: The part executed inside libm (sin, cos, sincos, ...).
        once: One-time instructions of the first calls (lazy PLT binding),
            excluded from per_call.
    """

    name: str
    per_call: float
    libm_per_call: float
    once: int


def require_valgrind() -> str:
    """Returns the path of valgrind or raises ValgrindMissing with a hint."""
    path = shutil.which("valgrind")
    if path is None:
        raise ValgrindMissing("valgrind not found on PATH: install it (e.g. `apt-get install "
                              "valgrind`) to run the instruction-count benchmark")
    return path


def parse(out_file: Path) -> tuple[int, int]:
    """Reads a callgrind output file (single event Ir).

    Returns:
        (total instructions, instructions whose code lies in a libm object).
    """
    names: dict[tuple[str, str], str] = {}
    self_cost: dict[str, int] = defaultdict(int)
    ob, after_call = "", False
    for line in Path(out_file).read_text().splitlines():
        named = _NAMED.match(line)
        if named:
            kind, ident, name = named.groups()
            if name is not None:
                names[(kind, ident)] = name
            if kind == "ob" and not line.startswith("c"):
                ob = names[(kind, ident)]
            continue
        if line.startswith("calls="):
            after_call = True  # the next cost line is the callee's inclusive cost
            continue
        cost = _COST.match(line)
        if cost:
            if not after_call:
                self_cost[ob] += int(cost.group(1))
            after_call = False
    total = sum(self_cost.values())
    libm = sum(v for k, v in self_cost.items() if Path(k).name.startswith("libm"))
    return total, libm


def _run(exe: Path, name: str, calls: int, out_dir: Path) -> tuple[int, int]:
    """One callgrind run of `exe name calls`; returns parse() of its output."""
    out = out_dir / f"callgrind.{name}.{calls}.out"
    cmd = [require_valgrind(), "--tool=callgrind", f"--callgrind-out-file={out}",
           "--collect-atstart=no", f"--toggle-collect={name}", str(exe), name, str(calls)]
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stderr}")
    return parse(out)


def count(exe: Path, name: str, calls: int, out_dir: Path) -> Count:
    """Counts instructions per call of `name` by differencing `calls` and 2 `calls` runs.

    Collection is on only while `name` (and whatever it calls) runs, so the
    driver, the table setup and process start-up never count. Differencing the
    two runs cancels what happens once (lazy PLT binding of sin/cos on the first
    call); with `calls` a multiple of the table length both runs see every row
    equally often, so the difference is exact.

    Args:
        exe: Driver built by studies.bench.cbuild.build_driver.
        name: Function to count, e.g. "heli3dof_controller".
        calls: Calls of the shorter run.
        out_dir: Directory for the callgrind output files.
    """
    t1, l1 = _run(exe, name, calls, out_dir)
    t2, l2 = _run(exe, name, 2 * calls, out_dir)
    return Count(name, (t2 - t1) / calls, (l2 - l1) / calls, 2 * t1 - t2)
