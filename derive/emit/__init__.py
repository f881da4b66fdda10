"""Emission: derived SymPy expressions -> CasADi functions -> files in generated/."""
