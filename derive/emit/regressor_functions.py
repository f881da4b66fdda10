"""The emitted regressor (``PFX_regressor``) of :mod:`derive.regressor` and its module
constants ``REGRESSOR_NG`` and ``REGRESSOR_GROUPS``."""
from __future__ import annotations

from derive.emit.spec import FunctionSpec
from derive.regressor import Regressor


def regressor_spec(reg: Regressor) -> FunctionSpec:
    """``rows = regressor(x, qdd, w)``, ``3 x (G + 1)`` row-major: row k is equation k
    (``psi'', theta'', phi''``) as ``sum_j rows[k, j] g_j = rows[k, G]``."""
    rows, cols = reg.matrix.shape
    labels = ("psi''", "theta''", "phi''")
    return FunctionSpec(
        "regressor", "Identification regressor: the equations of motion linear in the groups",
        reg.arguments, ("rows", tuple(f"rows[{i},{j}]" for i in range(rows) for j in range(cols))),
        (), tuple(reg.matrix), shape=(rows, cols),
        layout=f"coefficient of group j in the equation of {', '.join(labels)} (row i); "
               f"column {cols - 1} is the measured side",
        notes=tuple(f"group {j}: {name}" for j, name in enumerate(reg.names))
        + ("w: the voltages the rotors act on, after the rotor lag (V); u_s = a (w_1 + w_2), "
           "u_d = b (w_1 - w_2)",))


def regressor_constants(reg: Regressor) -> dict:
    """``sizes`` and ``names`` entries for :class:`~derive.emit.config.EmitConstants`."""
    return {"sizes": {"REGRESSOR_NG": len(reg.names)}, "names": {"REGRESSOR_GROUPS": reg.names}}
