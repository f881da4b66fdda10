"""The documented units are the right ones: the laws are invariant under a change of time unit.

Each emitted function documents ``name [unit]`` for every entry (docstrings, C
header). Measuring time in a unit ``c`` times smaller multiplies a quantity of
unit ``... s^n`` by ``c^-n``; a physical law must then return its outputs
scaled the same way. With the wrong units (the old header's ``k1..k6``
dimensionless, or ``eps1`` dimensionless) the rescaled inputs give another
result, and the test fails.
"""
import re

import numpy as np
import pytest

import generated
from studies.reference.compare import assert_close
from studies.reference.sampling import argument_samples, sample_of

FUNCTIONS = ["controller", "plant", "flat_outputs", "normal_form", "baseline", "thrusts",
             "inputs_from_thrusts", "dynext_controller", "dynext_init", "integral_controller",
             "integral_antiwindup", "estimator_init", "estimator_update", "differentiator_init",
             "differentiator_update", "reference_update", "voltages", "inputs_from_voltages"]
C = 3.0     # new time unit: 1/3 s


#: Time exponent of each base unit (N = kg m s^-2).
#: The volt is kg m^2 s^-3 A^-1 (the ampere is not rescaled).
BASE = {"s": 1, "N": -2, "rad": 0, "1": 0, "m": 0, "kg": 0, "Hz": -1, "V": -3}


def _time_exponent(unit: str) -> int:
    """n of s^n in a unit: 'rad/s^2' -> -2, 's^-4' -> -4, 'N' -> -2, 'kg m^2' -> 0."""
    num, _, den = unit.partition("/")
    total = 0
    for sign, part in ((1, num), (-1, den)):
        for token in part.split():
            m = re.fullmatch(r"(\w+?)(?:\^(-?\d+))?", token)
            assert m and m.group(1) in BASE, f"unit {unit!r}: unknown token {token!r}"
            total += sign * BASE[m.group(1)] * int(m.group(2) or 1)
    return total


def _exponents(text: str) -> list[int]:
    return [_time_exponent(u) for u in re.findall(r"\[([^\]]+)\]", text)]


def _documented(name: str) -> tuple[dict[str, tuple[int, list[int]]], list[list[int]]]:
    """(size, time exponents) of every argument and the exponents of each output, from the
    docstring (arguments under Args:, outputs under Returns:)."""
    doc = getattr(generated, name).__doc__
    args_part, returns = doc.split("Returns:")[0].split("Args:")[1], doc.split("Returns:")[1]
    args = re.findall(r"^\s+(\w+): \((\d+),\) or \(N, \d+\): (.*)\.$", args_part, re.M)
    outs = re.findall(r"^\s+\w+, \(\d+,\) or \(N, \d+\): (.*)\.$", returns.split("Raises:")[0], re.M)
    return {a: (int(n), _exponents(text)) for a, n, text in args}, [_exponents(o) for o in outs]


@pytest.mark.parametrize("name", FUNCTIONS)
def test_every_entry_has_a_unit(name):
    doc = getattr(generated, name).__doc__
    lines = re.findall(r"^\s+\w+[:,] \(\d+,\) or \(N, \d+\): (.*)\.$", doc, re.M)
    assert len(lines) >= 2                  # the arguments and the result
    for line in lines:
        entries = line.split(", ")
        assert all(re.fullmatch(r"\S+ \[[^\]]+\]", e) for e in entries), line


@pytest.mark.parametrize("name", FUNCTIONS)
def test_change_of_time_unit_scales_outputs_as_documented(name):
    values = argument_samples(np.random.default_rng(3), 200)
    args, outs = _documented(name)
    fn = getattr(generated, name)
    plain = [sample_of(values, name, a, size) for a, (size, _) in args.items()]
    scaled = [sample_of(values, name, a, size) * C ** -np.array(e, float)
              for a, (size, e) in args.items()]
    got, want = fn(*scaled), fn(*plain)
    got, want = (got, want) if len(outs) > 1 else ((got,), (want,))
    # the same algorithm on rescaled inputs: rounding only, amplified by a few divisions
    for g, w, e in zip(got, want, outs):
        assert_close(g, w * C ** -np.array(e, float), 1e-10)


def test_gain_units_are_those_of_the_characteristic_polynomials():
    """k3..k6: s^-4..s^-1 (s^4 + k6 s^3 + k5 s^2 + k4 s + k3); eps1 in s, k1, k2 dimensionless."""
    assert generated.P_UNITS == {"epsilon": "1", "Omega2": "rad/s^2", "eps1": "s", "k1": "1",
                                 "k2": "1", "k3": "s^-4", "k4": "s^-3", "k5": "s^-2",
                                 "k6": "s^-1"}


def test_every_plant_parameter_has_a_unit():
    """Each plant of ``python -m derive --plant`` documents the units of its whole p."""
    from derive.__main__ import PLANTS
    from derive.controller import parameters
    from derive.symbols import plain_name
    from derive.units import unit

    for name, make in PLANTS.items():
        for sym in parameters(make()):
            assert unit(plain_name(sym)), (name, sym)
