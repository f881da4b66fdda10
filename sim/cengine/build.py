"""Builds the C backend's shared library: the engine (``loop.c``, ``law.c``, ``rig.c``)
and the generated C it calls, with gcc, into a per-user cache keyed by the sources and flags.

The generated C is the package's (``generated/c``, prefix ``heli3dof``) or that of a law
folder emitted with ``python -m derive --out DIR`` (``DIR/c``, its prefix read from its
``<prefix>_f32.h``): the engine is compiled with ``-DSIM_PFX=<prefix>``, and with
``-DSIM_NO_<LAW>`` for each comparison law the folder does not emit.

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
ENGINE = ("loop.c", "metrics.c", "law.c", "rig.c", "trig.c")
#: The laws' functions (double and float), and the macro that leaves a missing one out.
LAWS = {"controller": None, "baseline": None, "printed_controller": "SIM_NO_PRINTED",
        "dynext_controller": "SIM_NO_DYNEXT", "dynext_init": "SIM_NO_DYNEXT",
        "integral_controller": "SIM_NO_INTEGRAL", "integral_antiwindup": "SIM_NO_INTEGRAL"}
DOUBLE_ONLY = ("plant", "thrusts", "inputs_from_thrusts", "voltages", "inputs_from_voltages",
               "flat_outputs", "estimator_init", "estimator_update", "differentiator_init",
               "differentiator_update", "lag_command")
#: No contraction to fused multiply-add: the loop's arithmetic is the NumPy engine's.
#: trig.h (forced in) routes the double code's sin, cos through one sincos per state.
#: Hidden symbols (but sim_advance): the library's calls are direct, not through its PLT.
CFLAGS = ("-std=c99", "-O3", "-ffp-contract=off", "-fPIC", "-shared", "-pthread",
          "-fvisibility=hidden", "-fno-semantic-interposition", "-flto", "-include", "trig.h")
LIBRARY = "libheli3dof_sim.so"


class BuildError(ValueError):
    """The library cannot be built (one line: no compiler, no generated C, gcc failed)."""


class Generated:
    """The generated C a library is built on: its folder and prefix, and which laws it has."""

    def __init__(self, folder: str | Path | None = None):
        if folder is None:
            self.c, self.prefix = GEN_C, "heli3dof"
        else:
            from sim.model.folder_laws import c_prefix

            self.c = Path(folder) / "c"
            try:
                self.prefix = c_prefix(folder)
            except ValueError as exc:
                raise BuildError(f"--backend c: {exc}") from None
        self.missing = sorted({m for n, m in LAWS.items()
                               if m is not None and not (self.c / f"{self.prefix}_{n}.c").is_file()})

    def sources(self) -> list[Path]:
        """The C files of the library: the engine's, and the generated double and float ones."""
        laws = [n for n, m in LAWS.items() if m not in self.missing]
        gen = [f"{self.prefix}_{n}.c" for n in laws + list(DOUBLE_ONLY)]
        gen += [f"{self.prefix}_f32_{n}.c" for n in laws]
        return [HERE / n for n in ENGINE] + [self.c / n for n in gen]

    def headers(self) -> list[Path]:
        return [HERE / "sim_engine.h", HERE / "trig.h", self.c / f"{self.prefix}.h",
                self.c / f"{self.prefix}_f32.h"]

    def defines(self) -> list[str]:
        return [f"-DSIM_PFX={self.prefix}", f'-DSIM_HEADER="{self.prefix}.h"',
                f'-DSIM_HEADER_F32="{self.prefix}_f32.h"'] + [f"-D{m}" for m in self.missing]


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


def _key(cc: str, files: list[Path], flags: list[str]) -> str:
    digest = hashlib.sha256()
    version = subprocess.run([cc, "-dumpfullversion"], capture_output=True, text=True).stdout
    for part in (cc, version, " ".join(CFLAGS + tuple(flags))):
        digest.update(part.encode() + b"\0")
    for f in files:
        digest.update(f.name.encode() + b"\0" + f.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def library(law_dir: str | Path | None = None) -> Path:
    """The path of the built library on the package's generated C, or on the C of the law
    folder ``law_dir``; built when its sources changed.

    Raises:
        BuildError: gcc missing or failing, or the generated C not found.
    """
    cc = _compiler()
    gen = Generated(law_dir)
    files = gen.sources() + gen.headers()
    missing = [str(f) for f in files if not f.is_file()]
    if missing:
        where = "from a checkout with generated/c" if law_dir is None else \
            f"with a folder emitted by this version (heli3dof-derive --out {law_dir})"
        raise BuildError(f"--backend c: the C sources are not there ({missing[0]}); it runs "
                         f"{where}")
    folder = cache_root() / f"csim-{_key(cc, files, gen.defines())}"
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
    cmd = [cc, *CFLAGS, *gen.defines(), f"-I{HERE}", f"-I{gen.c}", *map(str, gen.sources()),
           "-o", tmp, "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        os.unlink(tmp)
        first = (res.stderr.strip().splitlines() or ["no output"])[0]
        raise BuildError(f"--backend c: gcc failed ({res.returncode}): {first}")
    os.replace(tmp, lib)
    return lib
