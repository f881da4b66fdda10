"""Test setup: make ``studies.reference`` importable whatever the working directory, and the
generated C built once per session (shared by the C cross-checks and the NaN/Inf fuzz test)."""
import ctypes
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:
    sys.path.insert(0, str(REPO))

CDIR = REPO / "generated" / "c"
DOUBLE_SOURCES = sorted(p for p in CDIR.glob("heli3dof_*.c") if not p.name.startswith("heli3dof_f32_"))
FLOAT_SOURCES = sorted(CDIR.glob("heli3dof_f32_*.c"))
# name -> (input sizes, output size)
FUNCS = {"controller": ((6, 10, 9), 2), "plant": ((6, 2, 9), 6), "flat_outputs": ((6, 9), 4),
         "normal_form": ((6, 6, 9), 6), "baseline": ((6, 6, 9), 2)}


_DERIVED: dict[str, object] = {}


def derived(name: str):
    """One derivation per plant per test process (each takes a few seconds)."""
    from derive.model import paper_plant, roll_stiffness_plant
    from derive.pipeline import run_derivation

    if name not in _DERIVED:
        _DERIVED[name] = run_derivation(paper_plant() if name == "paper" else roll_stiffness_plant())
    return _DERIVED[name]


_SIMULATED: dict[tuple, object] = {}


def simulated(*args, **kwargs):
    """``sim.simulate(*args, **kwargs)``, run once per test process for the same arguments
    (a 40 s sine takes seconds; test_sim.py's fixtures and the documentation's example of
    tests/test_readme.py run the same ones). Runs with unhashable arguments are not kept."""
    import inspect

    from sim.run.integrate import simulate        # sim.simulate itself may be this function

    bound = inspect.signature(simulate).bind(*args, **kwargs)
    bound.apply_defaults()
    options = bound.arguments.pop("options", {})
    key = tuple(sorted(bound.arguments.items())) + tuple(sorted(options.items()))
    try:
        hash(key)
    except TypeError:
        return simulate(*args, **kwargs)
    if key not in _SIMULATED:
        _SIMULATED[key] = simulate(*args, **kwargs)
    return _SIMULATED[key]


def _declare(lib, prefix):
    for name, (sizes, _) in FUNCS.items():
        fn = getattr(lib, f"{prefix}{name}")
        fn.argtypes, fn.restype = [ctypes.c_void_p] * (len(sizes) + 1), ctypes.c_int
    return lib


@pytest.fixture(scope="session")
def build(tmp_path_factory):
    """The three shared libraries, loaded: generated double, generated float, reference."""
    from studies.reference.cbuild import STRICT_FLOAT, build_shared, load_reference

    out = tmp_path_factory.mktemp("codegen_c")
    dbl = _declare(build_shared(DOUBLE_SOURCES, out / "libheli3dof.so"), "heli3dof_")
    flt = _declare(build_shared(FLOAT_SOURCES, out / "libheli3dof_f32.so", STRICT_FLOAT),
                   "heli3dof_f32_")
    return dict(dbl=dbl, flt=flt, ref=load_reference(out, STRICT_FLOAT))


#: Test files that need the session's derivations (``derived``: the paper's plant, and the
#: roll-stiffness plant's, about 17 s): under ``pytest -n 2 --dist loadgroup`` (make test)
#: they share one worker, so each plant is derived once; single tests of other files that
#: need one carry ``@pytest.mark.derivation``.
DERIVATION_FILES = {"test_derive.py", "test_derive_comparison.py", "test_prefix.py",
                    "test_determinism.py"}
#: Test files that share simulations (``simulated``): one worker, so each runs once.
SIMULATION_FILES = {"test_sim.py", "test_readme.py"}
#: The longest groups, dispatched first (longest first packs two workers best).
LONGEST_FIRST = ["derivations", "test_derive_full.py", "simulations", "test_derive_rig.py", "test_sim_cli.py",
                 "test_sim_comparison.py"]


def _group(item) -> str:
    if item.path.name in DERIVATION_FILES or item.get_closest_marker("derivation"):
        return "derivations"
    if item.path.name in SIMULATION_FILES:
        return "simulations"
    if item.path.name == "test_firmware.py":
        return "firmware_build"         # they build into the checkout's build/firmware
    return item.path.name               # a file's module-scoped fixtures are set up once


def pytest_collection_modifyitems(config, items):
    """One xdist group per file (``--dist loadgroup`` would otherwise spread a file's tests,
    and set its module-scoped fixtures up, on both workers), the files that share the
    session's derivations in one group, those that share simulations in one; the longest
    groups first, the drift check (test_determinism.py) first of all, tests/install last
    (they wait for the background wheel checks)."""
    def rank(item):
        group = _group(item)
        return ("install" in item.path.parts,
                LONGEST_FIRST.index(group) if group in LONGEST_FIRST else len(LONGEST_FIRST),
                item.path.name != "test_determinism.py")

    items.sort(key=rank)
    for item in items:
        item.add_marker(pytest.mark.xdist_group(_group(item)))


def pytest_configure(config):
    """Start the wheel checks of tests/install in the background (they take about a minute)."""
    from tests.install import background

    background.start(config)


def pytest_unconfigure(config):
    from tests.install import background

    background.stop(config)
