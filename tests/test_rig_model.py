"""The independent rig model of the simulator (sim/model/rig.py) against the derivation.

rig_field is typed from the contract's equations; here it is compared, at random
states, inputs and parameters, with quanser_rig of derive/model.py (lambdified), with
quanser_full as written in the contract (derive.mechanics.quanser_full_field) and with
the rig's Lagrangian equations of motion (derive.mechanics.reduced_model, in masses,
lengths, inertias and thrusts); then short closed loops go through sim.model.rig.run
with the rig law of the hand entries (tests/hand_entries_rig.py) loaded by load_law.
"""
from __future__ import annotations

import inspect
import math

import numpy as np
import pytest
import sympy as sp

import derive.mechanics as mech
import hand_entries_rig as R
from derive.model import quanser_rig_plant
from derive.symbols import (EPS, EPS1, F1, F2, J_RATIO, K, OMEGA2, OMEGA2_ROLL, PHI, PHI_D, PSI,
                            PSI_D, PSIB_C, THB_C, THETA, THETA_D, U_D, U_S)
from generated import LAB_HELICOPTER
from sim.model import rig
from sim.model.scenarios import get_scenario

X = (PSI, PSI_D, THETA, THETA_D, PHI, PHI_D)
EPS_LAB, OMEGA2_LAB = LAB_HELICOPTER["epsilon"], LAB_HELICOPTER["Omega2"]
RNG_SEED = 20261217


def _states(n: int, rng: np.random.Generator) -> np.ndarray:
    """Random states: angles over the working range (pitch within +-80 deg), rates up to 2 rad/s."""
    x = rng.uniform(-2.0, 2.0, size=(n, 6))
    x[:, 0] = rng.uniform(-math.pi, math.pi, n)
    x[:, 2] = rng.uniform(-1.4, 1.4, n)
    x[:, 4] = rng.uniform(-1.2, 1.2, n)
    return x


def _field(x, u, *p, **kw):
    return rig.rig_field(np.asarray(x, float), np.asarray(u, float), *p, **kw)


def test_rig_field_is_quanser_rig_of_the_derivation():
    plant = quanser_rig_plant()
    f = sp.lambdify([X, plant.u, plant.params], [plant.f[v] for v in X], "math")
    rng = np.random.default_rng(RNG_SEED)
    for x in _states(200, rng):
        u = rng.uniform([0.0, -3.0], [3.0, 3.0])
        p = (rng.uniform(0.0, 0.3), rng.uniform(0.2, 2.0), rng.uniform(0.3, 2.0))
        np.testing.assert_allclose(_field(x, u, *p), f(x, u, p), rtol=1e-12, atol=1e-12)
        # quanser_full with nu = c_theta = c_psi = 0 given explicitly is the same model
        np.testing.assert_allclose(_field(x, u, *p, nu=0.0, c_theta=0.0, c_psi=0.0), f(x, u, p),
                                   rtol=1e-12, atol=1e-12)


def test_rig_field_is_quanser_full_of_the_contract():
    params = (EPS, OMEGA2, J_RATIO, mech.NU, mech.C_THETA, mech.C_PSI, OMEGA2_ROLL)
    acc = mech.quanser_full_field()
    f = sp.lambdify([X, (U_S, U_D), params], [PSI_D, acc[0], THETA_D, acc[1], PHI_D, acc[2]], "math")
    rng = np.random.default_rng(RNG_SEED + 1)
    for x in _states(200, rng):
        u = rng.uniform([0.0, -3.0], [3.0, 3.0])
        p = (rng.uniform(0.0, 0.3), rng.uniform(0.2, 2.0), rng.uniform(0.3, 2.0),
             rng.uniform(0.0, 0.95), rng.uniform(0.0, 0.5), rng.uniform(0.0, 0.5),
             rng.uniform(0.0, 3.0))
        got = _field(x, u, *p[:3], nu=p[3], c_theta=p[4], c_psi=p[5], roll2=p[6])
        np.testing.assert_allclose(got, f(x, u, p), rtol=1e-12, atol=1e-12)


@pytest.fixture(scope="module")
def lagrangian_field():
    """The rig's Lagrangian EOM under the assumptions, in the physical quantities and thrusts."""
    acc = mech.reduced_model()
    quantities = sorted(set().union(*(sp.sympify(a).free_symbols for a in acc)) - set(X) - {F1, F2},
                        key=str)
    f = sp.lambdify([X, (F1, F2), quantities], [PSI_D, acc[0], THETA_D, acc[1], PHI_D, acc[2]],
                    "math")
    return f, quantities


def test_rig_field_is_the_lagrangian_model(lagrangian_field):
    """Random rigs (masses, lengths, inertias, friction, cant), their parameters by
    derive.mechanics.full_rig_parameters, inputs u_s, u_d from the thrusts by Eq. 3."""
    f, quantities = lagrangian_field
    rng = np.random.default_rng(RNG_SEED + 2)
    for x in _states(100, rng):
        values = {q: float(rng.uniform(0.05, 1.0)) for q in quantities}
        values[mech.A_X] = float(rng.uniform(0.0, 0.05))
        values[mech.KAPPA] = float(rng.uniform(0.0, 0.1))
        rotor_side = values[mech.M] * values[mech.L0] + 2 * values[mech.MR] * values[mech.L1]
        values[mech.LC] = float(rng.uniform(0.0, 0.9)) * rotor_side / values[mech.MC]  # Omega2 > 0
        par = mech.full_rig_parameters(values)
        i_theta = float(mech.I_THETA.subs(values))
        thrust = rng.uniform(0.0, 3.0, 2)
        u = (values[mech.L1] * thrust.sum() / i_theta,
             values[mech.D] * (thrust[0] - thrust[1]) / values[mech.I_PP])
        got = _field(x, u, par["epsilon"], par["Omega2"], par["J_ratio"], nu=par["nu"],
                     c_theta=par["c_theta"], c_psi=par["c_psi"], roll2=par["omega2"])
        np.testing.assert_allclose(got, f(x, thrust, [values[q] for q in quantities]),
                                   rtol=1e-10, atol=1e-12)


def test_flat_outputs():
    rng = np.random.default_rng(RNG_SEED + 3)
    x = _states(50, rng)
    psib, thb = rig.rig_flat_outputs(x, 0.05, 0.7)
    ref = sp.lambdify([X, EPS, J_RATIO], [R.PSIB_OF_X, R.THB_OF_X], "numpy")(x.T, 0.05, 0.7)
    np.testing.assert_allclose(psib, ref[0], rtol=1e-13)
    np.testing.assert_allclose(thb, ref[1], rtol=1e-13)
    # with nu: the u_d ratio of yaw to roll, J eps cos(theta) cos(phi) / (1 - nu sin^2 theta),
    # integrated over roll
    psib_nu, _ = rig.rig_flat_outputs(x, 0.05, 0.7, nu=0.9)
    acc = mech.quanser_full_field()
    ratio = sp.diff(acc[0], U_D) / sp.diff(acc[2], U_D)
    yaw = sp.integrate(ratio.subs(mech.NU, 0.9), PHI)
    want = sp.lambdify([X, EPS, J_RATIO], PSI - yaw, "numpy")(x.T, 0.05, 0.7)
    np.testing.assert_allclose(psib_nu, want, rtol=1e-12, atol=1e-14)


# --- closed loops through sim.model.rig.run -------------------------------------------------

def _hand_law_source() -> str:
    """A NumPy package text with the rig law of the hand entries as ``controller(x, ref, p)``."""
    ref = tuple(PSIB_C[:5]) + tuple(THB_C[:5])
    p = (EPS, OMEGA2, J_RATIO, EPS1) + tuple(K)
    f = sp.lambdify([X, ref, p], list(R.controller_closed_form()), "math", dummify=True)
    return ("from math import *\nimport math\nimport numpy as np\n\n" + inspect.getsource(f)
            + "\n\nP_NAMES = ('epsilon', 'Omega2', 'J_ratio', 'eps1', 'k1', 'k2', 'k3', 'k4', 'k5', "
              "'k6')\n"
            + "\n\ndef controller(x, ref, p):\n"
              "    return np.array(_lambdifygenerated(list(x), list(ref), list(p)), dtype=float)\n")


@pytest.fixture(scope="module")
def rig_law(tmp_path_factory):
    folder = tmp_path_factory.mktemp("rig_law")
    (folder / "__init__.py").write_text(_hand_law_source())
    return rig.load_law(folder)


class _FullFromRig:
    """A stand-in quanser_full package: the rig law, which takes p without nu, c_theta, c_psi,
    omega2 (its P_NAMES put them after the gains, so a p built by position would fail)."""

    P_NAMES = ("epsilon", "Omega2", "J_ratio", "eps1", "k1", "k2", "k3", "k4", "k5", "k6",
               "nu", "c_theta", "c_psi", "omega2")

    def __init__(self, law):
        self.law, self.seen = law, []

    def controller(self, x, ref, p):
        self.seen.append(np.array(p[10:]))
        return self.law.controller(x, ref, p[:10])


def test_rig_law_tracks_on_the_rig_model(rig_law):
    """epsilon = 0, yaw inertia twice the pitch inertia: the rig law makes the flat-output
    errors decay exactly (nothing neglected); the paper's law, which assumes unit yaw gain and
    constant gravity, does not."""
    scen = get_scenario("step", t_final=30.0)
    ours = rig.run("rig", scen, 0.0, OMEGA2_LAB, 0.5, rig_law, window=3.0)
    paper = rig.run("paper", scen, 0.0, OMEGA2_LAB, 0.5, rig_law, window=3.0)
    assert ours.err_psib < 1e-4 and ours.err_thb < 1e-6        # 1.6e-6 and 4e-10 deg measured
    assert paper.err_psib > 3.0 and paper.err_thb > 0.1        # 6.6 and 0.29 deg measured
    assert 5.0 < ours.max_phi < 90.0


def test_full_law_slot_and_the_unmodelled_terms(rig_law):
    """law='full' passes p by the package's P_NAMES; the rig law, which does not know nu and
    friction, tracks worse on the quanser_full rig than on quanser_rig."""
    scen = get_scenario("step", t_final=30.0)
    full = _FullFromRig(rig_law)
    kw = dict(nu=0.9, c_theta=0.2, c_psi=0.1, roll2=0.0)
    a = rig.run("full", scen, 0.0, OMEGA2_LAB, 1.0, full_law=full, window=3.0, **kw)
    b = rig.run("rig", scen, 0.0, OMEGA2_LAB, 1.0, rig_law, window=3.0, **kw)
    clean = rig.run("rig", scen, 0.0, OMEGA2_LAB, 1.0, rig_law, window=3.0)
    np.testing.assert_allclose(full.seen[0], [0.9, 0.2, 0.1, 0.0])
    assert a == b
    assert b.err_psib > 100 * clean.err_psib                   # 0.096 deg against ~1e-6


def test_run_and_load_law_errors(tmp_path, rig_law):
    scen = get_scenario("step", t_final=1.0)
    with pytest.raises(ValueError, match="unknown law 'nope'"):
        rig.run("nope", scen, 0.0, OMEGA2_LAB, 1.0, rig_law)
    with pytest.raises(ValueError, match="needs its emitted package"):
        rig.run("full", scen, 0.0, OMEGA2_LAB, 1.0, rig_law)
    with pytest.raises(ValueError, match="needs its emitted package"):
        rig.run("rig", scen, 0.0, OMEGA2_LAB, 1.0)
    with pytest.raises(FileNotFoundError, match="quanser_full"):
        rig.load_law(tmp_path)

    class Blowup:
        P_NAMES = _FullFromRig.P_NAMES

        @staticmethod
        def controller(x, ref, p):
            return np.array([np.nan, 0.0])

    with pytest.raises(RuntimeError, match="integration failed"):
        rig.run("full", scen, 0.0, OMEGA2_LAB, 1.0, full_law=Blowup())
