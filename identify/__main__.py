"""``python -m identify``: the same as ``heli3dof-identify``."""
import sys

from heli3dof.cli import interruptible
from identify.cli import main

sys.exit(interruptible("python -m identify", main, None, "python -m identify"))
