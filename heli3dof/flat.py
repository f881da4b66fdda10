"""The paper's plant as a python-control ``FlatSystem`` in the flat outputs of Eqs. 11-12.

``psib = psi - epsilon sin(phi)``, ``thb = theta + epsilon cos(phi)``. With
``ubar_s = u_s - epsilon phi'^2`` (Eq. 17), ``psib'' = -ubar_s sin(phi)`` and
``thb'' = ubar_s cos(phi) - Omega2``: the flag ``(z, z', ..., z'''')`` of both
outputs gives ``phi``, ``ubar_s`` (second derivatives), ``phi'``, ``ubar_s'``
(third) and ``phi'' = u_d``, ``ubar_s''`` (fourth), hence state and input
(:func:`reverse`, exact wherever ``ubar_s > 0``).

The flag needs ``u_s'`` and ``u_s''``, which a state and an input do not
hold: :func:`forward` takes them as 0, and ``u_d' = 0`` (exact at rest and
at the hover points ``fs.point_to_point`` joins; ``reverse(forward(x, u))`` is
``(x, u)`` for every ``x``, ``u``). Both maps live in :mod:`heli3dof.flat_maps` (NumPy
only); this module adds the python-control system.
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
