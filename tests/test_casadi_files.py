"""generated/casadi/*.casadi: ``casadi.Function.load`` reads every file, and each agrees
with the NumPy package at 10^3 states (results and status bits)."""
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import generated
from studies.reference.compare import assert_close
from studies.reference.sampling import argument_samples, sample_of

FOLDER = Path(generated.__file__).parent / "casadi"
FILES = sorted(FOLDER.glob("*.casadi"))
N = 1000
SINGULAR = slice(0, 50)      # rows put at |cos phi| < COS_PHI_MIN (flag 2)


@pytest.fixture(scope="module")
def samples() -> dict[tuple[str, int], np.ndarray]:
    """One batch per argument; rows 0..49 at phi = pi/2 - 1e-3 (guarded controller)."""
    out = argument_samples(np.random.default_rng(8), N)
    out[("x", 6)][SINGULAR, 4] = np.pi / 2 - 1e-3
    return out


def test_every_emitted_function_has_a_file():
    names = {f.stem for f in FILES}
    assert {"controller", "plant", "flat_outputs", "normal_form", "baseline"} <= names
    assert names <= set(generated.__all__), names - set(generated.__all__)


def _batch(samples: dict, function: str, name: str, size: int) -> np.ndarray:
    """The sample of an argument (a new argument needs one in argument_samples)."""
    try:
        return sample_of(samples, function, name, size)
    except KeyError:
        raise AssertionError(f"no sample for {name}[{size}]") from None


@pytest.mark.parametrize("path", FILES, ids=[f.stem for f in FILES])
def test_loads_and_matches_numpy(path, samples):
    f = ca.Function.load(str(path))          # the call the README shows
    assert f.name() == path.stem
    args = [_batch(samples, path.stem, f.name_in(i), f.size1_in(i)) for i in range(f.n_in())]
    res, flags = (np.asarray(v) for v in f.map(N)(*[a.T for a in args]))
    m, n = f.size1_out(0), f.size2_out(0)
    got = res.reshape(m, N, n).transpose(1, 0, 2).squeeze(-1 if n == 1 else ())
    want = getattr(generated, path.stem)(*args)
    if isinstance(want, tuple):                  # (u, xi_dot): one stacked result in CasADi
        want = np.hstack(want)
    # The same SX algorithm evaluated twice in double: only libm (sin, cos) rounding
    # and the order of a few operations differ, ~1e-15; 1e-12 leaves room for the
    # amplification through divisions by cos(phi) >= 0.36 and A_MIN-guarded terms.
    assert_close(got, want.reshape(got.shape), 1e-12)
    status = getattr(generated, path.stem + "_status")(*args)
    np.testing.assert_array_equal(flags.ravel().astype(int), status)
    if path.stem in ("controller", "printed_controller"):
        assert np.all(status[SINGULAR] == generated.E_COS_PHI)   # the flag is exercised
