"""heli3dof derivation toolchain: the paper re-derived from the plant Eqs. 1-3."""
