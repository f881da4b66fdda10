"""``python -m sim``: see :mod:`sim.cli.main`."""
import sys

from heli3dof.cli import interruptible
from sim.cli.main import main

sys.exit(interruptible("python -m sim", main))
