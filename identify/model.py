"""The model the fit identifies: ``quanser_full`` with its inputs through the voltages.

The regressor and its groups come from ``derive.regressor`` (derived once per process from
``derive.model.quanser_full_plant``, then NumPy functions); :data:`PARAMETERS` are what the
groups are made of, in the order a rig file lists them.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

#: The identified parameters: the rig file's [model] entries, then the input gains per volt.
MODEL_NAMES = ("epsilon", "Omega2", "J_ratio", "nu", "c_theta", "c_psi", "omega2")
PARAMETERS = MODEL_NAMES + ("a", "b")


def nominal(physical, model: dict | None = None) -> dict[str, float]:
    """``PARAMETERS`` by name: the lab rig's model (:func:`heli3dof.rig_parameters`) with the
    entries of ``model``, and the input gains of the physical set, ``a = l1 K_f /
    I_thetatheta``, ``b = d K_f / I_phiphi``."""
    from heli3dof import rig_parameters

    l1, d, i_tt, i_pp, _, _, k_f = (float(v) for v in tuple(physical)[:7])
    return {**rig_parameters().model(), **(model or {}), "a": l1 * k_f / i_tt,
            "b": d * k_f / i_pp}


@dataclass(frozen=True)
class FitModel:
    """NumPy forms of the regressor.

    Attributes:
        names: The groups' names, in the regressor's column order.
        regressor: ``R(x (N,6), qdd (N,3), w (N,2)) -> (N, 3, G + 1)``.
        groups: ``g(P) -> (G,)`` of the parameters in :data:`PARAMETERS` order.
        jacobian: ``dg/dP -> (G, len(PARAMETERS))``.
    """

    names: tuple[str, ...]
    regressor: object
    groups: object
    jacobian: object


@lru_cache(maxsize=1)
def fit_model() -> FitModel:
    """The quanser_full regressor as NumPy functions (a few seconds, once per process)."""
    import sympy as sp

    from derive.model import quanser_full_plant
    from derive.regressor import derive_regressor

    plant = quanser_full_plant()
    reg = derive_regressor(plant)
    by_name = {str(s): s for s in reg.parameters}
    params = [by_name[n] for n in PARAMETERS]
    (_, x), (_, qdd), (_, w) = reg.arguments
    rows, cols = reg.matrix.shape
    f = sp.lambdify([x, qdd, w], list(reg.matrix), "numpy", cse=True)
    g = sp.lambdify([params], list(reg.groups), "numpy")
    jac = sp.lambdify([params], sp.Matrix(reg.groups).jacobian(params), "numpy")

    def regressor(xs: np.ndarray, qdds: np.ndarray, ws: np.ndarray) -> np.ndarray:
        n = len(xs)
        entries = f(xs.T, qdds.T, ws.T)                  # (N,) arrays or scalars, row-major
        out = np.stack([np.broadcast_to(np.asarray(e, float), (n,)) for e in entries], axis=1)
        return out.reshape(n, rows, cols)

    return FitModel(reg.names, regressor, lambda p: np.asarray(g(list(p)), float),
                    lambda p: np.asarray(jac(list(p)), float))
