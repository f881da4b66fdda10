"""The paper's plant as a python-control ``FlatSystem`` in the flat outputs of Eqs. 11-12.

The flags' maps, :func:`forward` (state and input to the flags of ``psib, thb``) and
:func:`reverse` (back), are those of :mod:`heli3dof.flat_maps` (NumPy only, with what they
assume); this module adds the python-control system.
"""
from __future__ import annotations

from typing import Mapping

from heli3dof.flat_maps import forward, reverse  # noqa: F401  (the flags, NumPy only)
from heli3dof.iosys import INPUTS, PLANT_PARAMS, STATES, plant_system

import control.flatsys as fs  # noqa: E402  (heli3dof.iosys checked the extra)

#: Flat outputs of Eqs. 11-12 (the flags' rows).
FLAT_OUTPUTS = ("psib", "thb")


def flat_system(params: Mapping[str, float] | None = None,
                name: str = "flat_plant") -> fs.FlatSystem:
    """The plant (:func:`heli3dof.iosys.plant_system`'s dynamics) with flat outputs
    ``psib, thb``, for ``control.flatsys.point_to_point`` and ``solve_flat_ocp``.

    Args:
        params: ``epsilon``, ``Omega2`` (default: the lab helicopter).
        name: System name.
    """
    plant = plant_system(params)
    return fs.flatsys(forward, reverse, updfcn=plant.updfcn, outfcn=plant.outfcn,
                      inputs=list(INPUTS), outputs=list(STATES), states=list(STATES),
                      params={k: plant.params[k] for k in PLANT_PARAMS}, name=name)
