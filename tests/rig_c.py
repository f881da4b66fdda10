"""The rig functions' C (double and float) built as shared libraries for the cross-checks
of tests/test_estimator.py, test_reference.py and test_voltages.py."""
import ctypes

import numpy as np

from studies.reference.cbuild import STRICT_FLOAT, build_shared
from tests.conftest import CDIR

#: name -> number of pointer arguments (inputs and outputs).
RIG_FUNCS = {"estimator_init": 4, "estimator_update": 7, "differentiator_init": 4,
             "differentiator_update": 7, "reference_update": 4, "voltages": 3,
             "inputs_from_voltages": 3, "lag_command": 4}


def rig_libs(out) -> dict[str, tuple[dict, type]]:
    """``{"double": ({name: C function}, np.float64), "float": (..., np.float32)}``."""
    built = {}
    for prec, pre, flags, dt in (("double", "heli3dof_", (), np.float64),
                                 ("float", "heli3dof_f32_", STRICT_FLOAT, np.float32)):
        lib = build_shared([CDIR / f"{pre}{n}.c" for n in RIG_FUNCS], out / f"librig_{prec}.so",
                           ("-Werror", *flags))
        fns = {}
        for name, n in RIG_FUNCS.items():
            fn = getattr(lib, pre + name)
            fn.argtypes, fn.restype = [ctypes.c_void_p] * n, ctypes.c_int
            fns[name] = fn
        built[prec] = (fns, dt)
    return built


def ptr(a: np.ndarray):
    """The data pointer of a contiguous array."""
    return a.ctypes.data
