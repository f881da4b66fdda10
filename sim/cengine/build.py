"""Builds the C backend's shared library: the engine (``loop.c``, ``law.c``) and the
generated C it calls, with gcc, into a per-user cache keyed by the sources and flags.

The cache is ``$HELI3DOF_CACHE`` (else ``$XDG_CACHE_HOME/heli3dof``, else
``~/.cache/heli3dof``), folder ``csim-<hash>``: the hash covers the text of every
source and header, the flags and the compiler's version, so an edited source or a
regenerated ``generated/c`` builds a new library and an unchanged one is loaded as it
is. The library is written beside its final name and renamed into place, so two
processes building at once do not see half a file. Nothing is written into
``generated/``.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
GEN_C = HERE.parents[1] / "generated" / "c"
ENGINE = ("loop.c", "metrics.c", "law.c", "trig.c")
LAWS = ("controller", "printed_controller", "baseline", "dynext_controller", "dynext_init",
        "integral_controller", "integral_antiwindup")
DOUBLE_ONLY = ("plant", "thrusts", "inputs_from_thrusts", "flat_outputs")
#: No contraction to fused multiply-add: the loop's arithmetic is the NumPy engine's.
#: trig.h (forced in) routes the double code's sin, cos through one sincos per state.
#: Hidden symbols (but sim_advance): the library's calls are direct, not through its PLT.
CFLAGS = ("-std=c99", "-O3", "-ffp-contract=off", "-fPIC", "-shared", "-pthread",
          "-fvisibility=hidden", "-fno-semantic-interposition", "-flto", "-include", "trig.h")
LIBRARY = "libheli3dof_sim.so"


class BuildError(ValueError):
    """The library cannot be built (one line: no compiler, no generated C, gcc failed)."""


def sources() -> list[Path]:
    """The C files of the library: the engine's, and the generated double and float ones."""
    gen = [f"heli3dof_{n}.c" for n in LAWS + DOUBLE_ONLY] + [f"heli3dof_f32_{n}.c" for n in LAWS]
    return [HERE / n for n in ENGINE] + [GEN_C / n for n in gen]


def headers() -> list[Path]:
    return [HERE / "sim_engine.h", HERE / "trig.h", GEN_C / "heli3dof.h", GEN_C / "heli3dof_f32.h"]


def cache_root() -> Path:
    """The per-user cache folder (see the module docstring)."""
    if os.environ.get("HELI3DOF_CACHE"):
        return Path(os.environ["HELI3DOF_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "heli3dof"


def _compiler() -> str:
    cc = shutil.which("gcc")
    if cc is None:
        raise BuildError("--backend c needs gcc to build the generated C (gcc not found on PATH)")
    return cc


def _key(cc: str, files: list[Path]) -> str:
    digest = hashlib.sha256()
    version = subprocess.run([cc, "-dumpfullversion"], capture_output=True, text=True).stdout
    for part in (cc, version, " ".join(CFLAGS)):
        digest.update(part.encode() + b"\0")
    for f in files:
        digest.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def library() -> Path:
    """The path of the built library, building it when its sources changed.

    Raises:
        BuildError: gcc missing or failing, or the generated C not found.
    """
    cc = _compiler()
    files = sources() + headers()
    missing = [str(f) for f in files if not f.is_file()]
    if missing:
        raise BuildError(f"--backend c: the C sources are not there ({missing[0]}); it runs "
                         f"from a checkout with generated/c")
    folder = cache_root() / f"csim-{_key(cc, files)}"
    lib = folder / LIBRARY
    if lib.is_file():
        return lib
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BuildError(f"--backend c: cannot create the cache folder {folder}: "
                         f"{exc.strerror}") from None
    fd, tmp = tempfile.mkstemp(prefix=".build-", suffix=".so", dir=folder)
    os.close(fd)
    cmd = [cc, *CFLAGS, f"-I{HERE}", f"-I{GEN_C}", *map(str, sources()), "-o", tmp, "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        os.unlink(tmp)
        first = (res.stderr.strip().splitlines() or ["no output"])[0]
        raise BuildError(f"--backend c: gcc failed ({res.returncode}): {first}")
    os.replace(tmp, lib)
    return lib
