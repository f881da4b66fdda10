"""heli3dof-identify: a rig's model parameters from its own logs (encoder counts and voltages).

The log format is the one ``heli3dof-sim simulate --log-out``, the firmware's line protocol
and a real rig write (:mod:`identify.log`). The rows (:mod:`identify.rows`) smooth and
differentiate the angles (:mod:`identify.signals`) and evaluate the regressor that
``derive.regressor`` derives from ``quanser_full`` (:mod:`identify.model`); the fit
(:mod:`identify.fit`) searches the
rotor lag, solves a weighted least-squares problem for the parameter groups and recovers
the parameters with 95 % intervals; :mod:`identify.validate` checks the result on a
held-out part of the log and :mod:`identify.rigfile` writes the rig file ``--rig`` takes.
"""
