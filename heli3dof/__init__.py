"""heli3dof: the two-timescale tracking law of a 3DOF helicopter, derived and generated.

This is the canonical namespace of the installed toolchain:

- ``heli3dof.controller``, ``heli3dof.plant``, ... : the generated NumPy functions
  (the module ``heli3dof.generated``, the same as ``import generated`` unless a
  package of yours shadows that name, see :mod:`heli3dof._home`);
- :func:`parameter_vector`, :func:`gains_from_poles`, :data:`LAB`, :data:`LAB_P`:
  the parameter vector ``p`` by name (:mod:`heli3dof.parameters`, NumPy only);
- :class:`PlantParams`, :class:`Gains`, :func:`design_gains`: the same model as objects,
  the simulator's too (:mod:`heli3dof.models`);
- :func:`rig_parameters`: ``epsilon``, ``Omega2``, ``J_ratio`` and the physical set
  (thrust geometry and limits) of a rig from its masses and lengths (:mod:`heli3dof.rig`);
- :func:`estimator_settings`, :func:`reference_settings`: the settings ``q`` of the
  emitted estimators and command generator by name (:mod:`heli3dof.settings`);
- :mod:`heli3dof.iosys`: the plant and the closed loop as python-control systems
  (extra ``[control]``).

The toolchain: ``heli3dof-derive`` (``python -m derive``), ``heli3dof-sim``
(``python -m sim``, extra ``[sim]``).
"""
from __future__ import annotations

from heli3dof._home import own_package
from heli3dof.models import (DEFAULT_GAINS, LAB_HELICOPTER_DEFAULTS, PLANAR_VTOL, Gains,
                             PlantParams, design_gains, get_params)
from heli3dof.parameters import (LAB, LAB_P, P_NAMES, UNITS, check_ranges, gains_from_poles,
                                 parameter_vector)
from heli3dof.rig import RigParameters, rig_parameters
from heli3dof.settings import estimator_settings, reference_settings

generated = own_package("generated")

__all__ = ["generated", "LAB", "LAB_P", "P_NAMES", "UNITS", "check_ranges", "gains_from_poles",
           "parameter_vector", "DEFAULT_GAINS", "LAB_HELICOPTER_DEFAULTS", "PLANAR_VTOL", "Gains",
           "PlantParams", "design_gains", "get_params", "RigParameters", "rig_parameters",
           "estimator_settings", "reference_settings",
           *generated.__all__]


def __getattr__(name: str):
    """The generated functions and constants: ``heli3dof.controller`` is ``generated.controller``."""
    try:
        return getattr(generated, name)
    except AttributeError:
        raise AttributeError(f"module 'heli3dof' has no attribute {name!r}") from None
