"""Builds C sources into a shared library with gcc and loads it with ctypes."""
import ctypes
import subprocess
from collections.abc import Sequence
from pathlib import Path

BASE_FLAGS = ("-std=c99", "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror", "-pedantic")
REFERENCE_C = Path(__file__).with_name("ref_controller.c")


class CBuildError(RuntimeError):
    """gcc is missing or failed; the message holds the command and its output."""


def build_shared(sources: list[Path], out: Path, extra_flags: Sequence[str] = ()) -> ctypes.CDLL:
    """Compiles `sources` into the shared library `out` and loads it.

    Args:
        sources: C source files (their directories are added to the include path).
        out: Path of the shared library to write, e.g. tmp_path / "libref.so".
        extra_flags: Additional gcc flags, appended after the base flags.

    Returns:
        The loaded library.

    Raises:
        CBuildError: If gcc cannot be run or reports an error.
    """
    includes = sorted({f"-I{Path(s).resolve().parent}" for s in sources})
    cmd = ["gcc", *BASE_FLAGS, *extra_flags, *includes, *map(str, sources), "-o", str(out), "-lm"]
    try:
        res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    except FileNotFoundError as exc:
        raise CBuildError(f"gcc not found, cannot build {out.name}") from exc
    if res.returncode != 0:
        raise CBuildError(f"gcc failed ({res.returncode}): {' '.join(cmd)}\n{res.stderr}")
    return ctypes.CDLL(str(out))


def load_reference(out_dir: Path, extra_flags: Sequence[str] = ()) -> ctypes.CDLL:
    """Builds tests/reference/ref_controller.c into out_dir and declares its signatures."""
    lib = build_shared([REFERENCE_C], Path(out_dir) / "libref_controller.so", extra_flags)
    dbl, flt = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_float)
    for name, ptr in (("ref_controller", dbl), ("ref_plant", dbl),
                      ("ref_f32_controller", flt), ("ref_f32_plant", flt)):
        fn = getattr(lib, name)
        fn.argtypes, fn.restype = [ptr] * 4, ctypes.c_int
    return lib
