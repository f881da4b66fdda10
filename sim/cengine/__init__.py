"""The simulator's C backend: the fixed-step engine on the generated C (``--backend``)."""
