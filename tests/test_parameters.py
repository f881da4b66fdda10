"""heli3dof.parameters: p by name and from pole locations, NumPy only."""
import subprocess
import sys

import numpy as np
import pytest

import generated
from heli3dof import (DEFAULT_GAINS, LAB, LAB_P, P_NAMES, Gains, gains_from_poles,
                      parameter_vector)


def test_names_follow_the_generated_package():
    assert P_NAMES == generated.P_NAMES == ("epsilon", "Omega2", "eps1", "k1", "k2", "k3",
                                             "k4", "k5", "k6")


def test_lab_set_is_the_documented_plant_with_the_default_gains():
    want = [generated.LAB_HELICOPTER["epsilon"], generated.LAB_HELICOPTER["Omega2"],
            0.2, 1.0, 2.0, 1.0, 4.0, 6.0, 4.0]      # poles -5, -5 and -1 (x4): sim.DEFAULT_GAINS
    np.testing.assert_allclose(LAB_P, want, rtol=1e-15)
    assert not LAB_P.flags.writeable
    assert generated.controller_status(np.zeros(6), np.zeros(10), LAB_P) == 0


def test_named_values_override_and_reorder():
    p = parameter_vector(LAB, k1=2.5, epsilon=-0.1)
    assert p[P_NAMES.index("k1")] == 2.5 and p[0] == -0.1
    np.testing.assert_array_equal(np.delete(p, [0, 3]), np.delete(LAB_P, [0, 3]))
    named = dict(zip(P_NAMES, range(9)))
    np.testing.assert_array_equal(parameter_vector(**named), np.arange(9.0))


def test_a_set_serves_the_roll_stiffness_plant_too():
    names = ("epsilon", "Omega2", "omega2", "eps1", "k1", "k2", "k3", "k4", "k5", "k6")
    p = parameter_vector(LAB, names=names)
    assert p[2] == generated.LAB_HELICOPTER["omega2"] and p[3] == LAB["eps1"]


@pytest.mark.parametrize("call, match", [
    (lambda: parameter_vector(LAB, eps_1=0.3), "not entries of p: eps_1"),
    (lambda: parameter_vector({"epsilon": 0.1}), "p needs values for: Omega2, eps1, k1"),
    (lambda: parameter_vector(LAB, k3=float("nan")), "non-finite parameter value: k3"),
])
def test_bad_names_and_values_are_named(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_gains_place_the_poles():
    fast, slow = (-4.0, -9.0), (-1.0 + 0.5j, -1.0 - 0.5j, -0.7, -1.3)
    g = gains_from_poles(fast, slow, eps1=0.25)
    np.testing.assert_allclose(np.sort(np.roots([1, g["k2"] / g["eps1"], g["k1"] / g["eps1"] ** 2])),
                               np.sort(fast), rtol=1e-12)
    got = np.roots([1, g["k6"], g["k5"], g["k4"], g["k3"]])
    np.testing.assert_allclose(np.sort_complex(got), np.sort_complex(np.array(slow)), rtol=1e-9)
    with pytest.raises(ValueError, match="not in the open left half-plane"):
        gains_from_poles((-1.0, 1.0))


def test_needs_numpy_only():
    """The helpers import without scipy, matplotlib, casadi, sympy (blocked here)."""
    code = ("import sys\n"
            "for m in ('scipy', 'matplotlib', 'casadi', 'sympy', 'control'): sys.modules[m] = None\n"
            "import heli3dof\n"
            "p = heli3dof.parameter_vector(heli3dof.LAB, **heli3dof.gains_from_poles((-8, -8)))\n"
            "print(heli3dof.controller([0] * 6, [0] * 10, p)[0])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    p = parameter_vector(LAB, **gains_from_poles((-8, -8)))
    assert float(out.stdout) == generated.controller(np.zeros(6), np.zeros(10), p)[0]


@pytest.mark.parametrize("named, message", [
    ({"eps1": -0.2}, "eps1 = -0.2 s is outside [0.0001, 10000]"),
    ({"eps1": 2e4}, "eps1 = 20000.0 s is outside"),
    ({"k3": 0.0}, "k3 = 0.0: gains must be in (0, 1e+12]"),
    ({"k6": 2e12, "k1": -1.0}, "k1 = -1.0, k6 = 2000000000000.0: gains must be in"),
])
def test_parameter_vector_refuses_what_the_generated_law_would_call_invalid(named, message):
    # The generated controller's E_PARAM rule, at build time: one line naming each entry.
    with pytest.raises(ValueError) as exc:
        parameter_vector(LAB, **named)
    assert message in str(exc.value) and "\n" not in str(exc.value)
    with pytest.raises(ValueError, match="outside|gains must be"):
        Gains(**{**DEFAULT_GAINS.named(), **named})
