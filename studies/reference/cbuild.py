"""Builds C sources into a shared library with gcc and loads it with ctypes."""
import ctypes
import subprocess
from collections.abc import Sequence
from pathlib import Path

import numpy as np

BASE_FLAGS = ("-std=c99", "-O2", "-shared", "-fPIC", "-Wall", "-Wextra", "-Werror", "-pedantic")
REFERENCE_C = Path(__file__).with_name("ref_controller.c")


class CBuildError(RuntimeError):
    """gcc is missing or failed; the message holds the command and its output."""


#: Flags under which single-precision sources must build warning-free.
STRICT_FLOAT = ("-Wdouble-promotion", "-Wfloat-conversion")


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
    """Builds studies/reference/ref_controller.c into out_dir and declares its signatures.

    Arguments are raw addresses (``c_void_p``), as :func:`call_c` passes them.
    """
    lib = build_shared([REFERENCE_C], Path(out_dir) / "libref_controller.so", extra_flags)
    for name in ("ref_controller", "ref_plant", "ref_f32_controller", "ref_f32_plant"):
        fn = getattr(lib, name)
        fn.argtypes, fn.restype = [ctypes.c_void_p] * 4, ctypes.c_int
    for name in ("ref_params_check", "ref_f32_params_check"):
        fn = getattr(lib, name)
        fn.argtypes, fn.restype = [ctypes.c_void_p], ctypes.c_int
    return lib


def call_c(fn, nout, *inputs, dtype=np.float64):
    """Calls a C function row by row; returns (outputs (N, nout), status (N,)).

    ``nout`` may be a tuple of sizes for a function with several output arrays
    (a stateful controller's ``u`` and state derivative): the outputs are then a
    tuple of arrays. Outputs are pre-filled with NaN so that an output the
    function fails to write is caught.
    """
    sizes = (nout,) if isinstance(nout, int) else tuple(nout)
    rows = [np.atleast_2d(np.asarray(a, dtype=dtype)) for a in inputs]
    n = max(r.shape[0] for r in rows)
    rows = [np.ascontiguousarray(np.broadcast_to(r, (n, r.shape[1]))) for r in rows]
    outs = [np.full((n, k), np.nan, dtype=dtype) for k in sizes]
    status = np.empty(n, dtype=np.int64)
    size = np.dtype(dtype).itemsize
    bases = [(a.ctypes.data, a.shape[1] * size) for a in rows + outs]
    for i in range(n):
        status[i] = fn(*[base + i * stride for base, stride in bases])
    return (outs[0] if isinstance(nout, int) else tuple(outs)), status
