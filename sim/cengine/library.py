"""The C backend's library loaded with ctypes, and its ``SimRun`` record (sim_engine.h).

Every field is 8 bytes; the arrays it points to are NumPy arrays that the caller keeps
alive (:class:`Run` holds them) while the library uses them.
"""
from __future__ import annotations

import ctypes
from functools import lru_cache

import numpy as np

from sim.cengine.build import library

_D, _L = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_longlong)
SIM_MAX_EST = 16  #: entries of the estimator's state the library keeps (sim_engine.h)
INTS = ("law", "f32", "r", "n", "n_state", "n_p", "n_cmd", "hold", "sub", "buf_len",
        "stop_when_lost", "antiwindup", "threads", "n_pp", "est", "n_q", "n_se", "volts")
DOUBLES = ("h", "ubar_min", "t_tail", "settle_tol", "gain_s", "gain_d")
#: (field, dtype) of the arrays, in the order of sim_engine.h.
ARRAYS = (("commands", float), ("p_law", float), ("p_plant", float), ("rig", float),
          ("thrust_a", float), ("delay", np.int64), ("steps", float), ("q", float),
          ("p_est", float), ("tau", float), ("x", float), ("s", float),
          ("frozen", float), ("buf", float), ("u0", float), ("sd", float), ("ui", float),
          ("ud", float), ("s_est", float),
          ("dead_from", np.int64), ("peak_u", float), ("f_range", float),
          ("peak_phi", float), ("peak_theta", float), ("t_lost", float),
          ("t_singular", float), ("why", np.int64), ("ref_s", float), ("cmd_s", float),
          ("p_flat", float), ("guard_bits", np.int64), ("sq", float), ("last", float),
          ("settle", float), ("tail", float), ("tail_sq", float), ("guard_samples", float),
          ("guard_on", float))


class SimRun(ctypes.Structure):
    _fields_ = ([(n, ctypes.c_longlong) for n in INTS] + [(n, ctypes.c_double) for n in DOUBLES]
                + [(n, _L if t is np.int64 else _D) for n, t in ARRAYS])


def pointer(a: np.ndarray | None):
    """A ctypes pointer to a C-contiguous array of doubles or int64 (NULL for None)."""
    if a is None:
        return None
    assert a.flags.c_contiguous and a.dtype in (np.float64, np.int64)
    return a.ctypes.data_as(_L if a.dtype == np.int64 else _D)


@lru_cache(maxsize=8)
def load(law_dir: str | None = None) -> ctypes.CDLL:
    """The library on the package's generated C or on the law folder's (built if needed,
    see :func:`sim.cengine.build.library`; once per process and folder)."""
    lib = ctypes.CDLL(str(library(law_dir)))
    lib.sim_advance.restype = ctypes.c_longlong
    lib.sim_advance.argtypes = [ctypes.POINTER(SimRun), ctypes.c_longlong, ctypes.c_longlong,
                                _D, _L, ctypes.c_longlong, _D, _D, _D, _D, _L]
    return lib


class Run:
    """A ``SimRun`` and the arrays it points to."""

    def __init__(self, ints: dict[str, int], doubles: dict[str, float],
                 arrays: dict[str, np.ndarray | None], law_dir: str | None = None):
        self.arrays = {n: None if arrays[n] is None else np.ascontiguousarray(arrays[n], t)
                       for n, t in ARRAYS}
        self.c = SimRun(**{n: int(ints[n]) for n in INTS},
                        **{n: float(doubles[n]) for n in DOUBLES},
                        **{n: pointer(a) for n, a in self.arrays.items()})
        self.lib = load(law_dir)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.arrays[name]

    def advance(self, k0: int, k1: int, noise: np.ndarray | None, slot: np.ndarray,
                rec: dict[str, np.ndarray] | None, j0: int = 0) -> int:
        """Steps k0..k1-1 (see sim_advance); -1, or the step at which the batch ended.
        ``slot`` holds each step's sample index (-1: none); ``rec`` is None or the
        arrays x, u, u_written, s, status that the samples of the chunk fill (rows: slot - j0)."""
        rec = rec or dict.fromkeys(("x", "u", "u_written", "s", "status"))
        end = self.lib.sim_advance(ctypes.byref(self.c), k0, k1, pointer(noise), pointer(slot),
                                   j0, pointer(rec["x"]), pointer(rec["u"]),
                                   pointer(rec["u_written"]), pointer(rec["s"]),
                                   pointer(rec["status"]))
        if end == -2:
            raise MemoryError("--backend c: the library could not allocate its stage buffers")
        return end
