"""The functions a rig's firmware needs around the law (DESIGN.md, "On a rig"): the state
estimators, the command generator and the motor-voltage maps, with their module
constants (sizes and entry names of ``s`` and ``q``).
"""
from __future__ import annotations

from derive.emit import estimator_functions as est
from derive.emit import reference_functions as ref
from derive.emit.spec import FunctionSpec, Symbols
from derive.emit.voltage_functions import inputs_from_voltages_spec, voltages_spec
from derive.model import Plant


def rig_specs(plant: Plant, p: Symbols) -> list[FunctionSpec]:
    """Estimators (observer, differentiator), command generator, voltage maps, in header order."""
    return [*est.estimator_specs(plant, p), ref.reference_update_spec(),
            voltages_spec(), inputs_from_voltages_spec()]


def rig_constants() -> dict:
    """``sizes`` (``ESTIMATOR_NS``, ``ESTIMATOR_NQ``, ``REFERENCE_NQ``) and ``names``
    (``ESTIMATOR_Q_NAMES``, ``REFERENCE_Q_NAMES``) for :class:`~derive.emit.config.EmitConstants`."""
    return {"sizes": {"ESTIMATOR_NS": est.NS, "ESTIMATOR_NQ": len(est.Q_NAMES),
                      "REFERENCE_NQ": len(ref.Q_NAMES)},
            "names": {"ESTIMATOR_Q_NAMES": est.Q_NAMES, "REFERENCE_Q_NAMES": ref.Q_NAMES}}
