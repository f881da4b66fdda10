"""quanser_full from the rig's Lagrangian (derive/mechanics.py): the reduction is exact.

The rigid-body model of sympy.physics.mechanics, under the stated assumptions, minus
the contract's quanser_full (typed from its text), minus quanser_rig at nu = 0
without friction and pendulum: all zero in an exact canonical form. The parameters agree
with the lab table of derive/physical.py; the h-terms the reduction drops are sized
(derive/pendulum.py).
"""
from __future__ import annotations

import numpy as np

import pytest
import sympy as sp

import derive.mechanics as mech
from derive.physical import LAB_HELICOPTER, plant_parameters
from derive.symbols import EPS, I_PP, I_TT, J_RATIO, OMEGA2, OMEGA2_ROLL, PHI, THETA

pytestmark = pytest.mark.xdist_group("mechanics")


def test_rigid_body_model_reduces_to_quanser_full():
    assert mech.reduction_residual() == (0, 0, 0)


def test_reduces_to_quanser_rig_at_nu_zero_without_friction():
    assert sp.simplify(mech.PARAMETERS[mech.NU].subs(mech.NO_NU_NO_FRICTION)) == 0
    assert mech.rig_residual() == (0, 0, 0)


def test_roll_travel_coupling_is_an_assumption():
    """With the rigid body's roll-travel coupling kept (and every other reduction made), travel
    and roll accelerations differ from quanser_full at a random point, and so does elevation
    (the cross term's I_phiphi cos(theta) phi' psi')."""
    cant = {sp.cos(mech.KAPPA): 1, sp.sin(mech.KAPPA): mech.KAPPA}
    coupled = [sp.sympify(a).subs(mech.REDUCTION).subs(cant).subs(mech.thrust_of_inputs())
               for a in mech.rigid_body_model(coupling=True)]
    full = [sp.sympify(a).subs(mech.PARAMETERS) for a in mech.quanser_full_field()]
    rng = np.random.default_rng(3)
    symbols = sorted(set().union(*(c.free_symbols for c in coupled)), key=str)   # a fixed order
    point = {s: float(rng.uniform(0.1, 1.0)) for s in symbols}
    res = [float((c - f).subs(point)) for c, f in zip(coupled, full)]
    assert min(abs(r) for r in res) > 1e-3


def test_a_wrong_parameter_expression_is_caught():
    """The canonical form is not blind: nu without the roll inertia leaves a residual."""
    wrong = dict(mech.PARAMETERS)
    wrong[mech.NU] = (mech.I_PSI0 - mech.A_X) / mech.I_PSI0
    reduced = [a.subs(mech.thrust_of_inputs()) for a in mech.reduced_model()]
    full = [sp.sympify(a).subs(wrong) for a in mech.quanser_full_field()]
    assert mech.trig_zero(reduced[0] - full[0]) != 0


def test_lab_parameters():
    p = mech.full_rig_parameters()
    assert set(p) == {"epsilon", "Omega2", "J_ratio", "nu", "c_theta", "c_psi", "omega2"}
    lab = plant_parameters()
    assert p["omega2"] == pytest.approx(lab["omega2"], rel=1e-12)
    assert p["epsilon"] == pytest.approx(lab["epsilon"], rel=1e-12)
    assert p["Omega2"] == pytest.approx(lab["Omega2"], rel=1e-12)
    assert p["J_ratio"] == pytest.approx(1.0, rel=1e-12)          # slender-rod arm
    assert p["nu"] == pytest.approx(1 - LAB_HELICOPTER[I_PP] / LAB_HELICOPTER[I_TT], rel=1e-12)
    assert p["c_theta"] == 0 and p["c_psi"] == 0
    # I_theta of the completed table is the lab table's I_thetatheta
    assert float(mech.I_THETA.subs(mech.LAB_FULL_RIG)) == pytest.approx(LAB_HELICOPTER[I_TT])


def test_parameters_by_name_and_errors():
    p = mech.full_rig_parameters({"A_z": 0.2 + mech.LAB_FULL_RIG[mech.A_Z], "b_theta": 0.186,
                                  "b_psi": 0.113})
    i_theta = float(mech.I_THETA.subs(mech.LAB_FULL_RIG))
    assert p["J_ratio"] == pytest.approx(i_theta / (i_theta + 0.2))
    assert p["c_theta"] == pytest.approx(0.186 / i_theta)
    assert p["c_psi"] == pytest.approx(0.113 / (i_theta + 0.2))
    with pytest.raises(ValueError, match="unknown rig quantity"):
        mech.full_rig_parameters({"I_psipsi": 1.0})
    with pytest.raises(ValueError, match="Omega2"):
        mech.full_rig_parameters({"M_c": 10.0})


def test_against_heli3dof_rig_parameters():
    """heli3dof.rig_parameters (NumPy) gives the same numbers as the SymPy expressions."""
    from heli3dof import rig_parameters

    theirs, ours = rig_parameters().model(), mech.full_rig_parameters()
    common = set(theirs) & set(ours)
    assert {"epsilon", "Omega2", "J_ratio", "nu", "c_theta", "c_psi", "omega2"} <= common
    for k in common:
        assert theirs[k] == pytest.approx(ours[k], rel=1e-9, abs=1e-12), k
    # a rig with a yaw inertia, an arm with axial inertia and friction, by name on both sides
    i_theta = float(mech.I_THETA.subs(mech.LAB_FULL_RIG))
    a_x = float(mech.A_X.subs(mech.LAB_FULL_RIG)) + 0.01
    ours = mech.full_rig_parameters({"A_z": float(mech.A_Z.subs(mech.LAB_FULL_RIG)) + 0.2,
                                     "A_x": a_x, "b_theta": 0.186, "b_psi": 0.113})
    theirs = rig_parameters(I_psipsi=i_theta + 0.2, A_x=a_x, b_theta=0.186, b_psi=0.113).model()
    for k in ("epsilon", "Omega2", "J_ratio", "nu", "c_theta", "c_psi"):
        assert theirs[k] == pytest.approx(ours[k], rel=1e-9, abs=1e-12), k


def test_report_lists_every_assumption():
    text = mech.mechanics_report()
    for name, _ in mech.ASSUMPTIONS:
        assert name in text
    assert "nu      = " in text and "J_ratio = " in text and "LagrangesMethod" in text
    assert f"`nu = {1 - 0.036 / 0.93:.4g}`" in text


def test_the_derivations_quanser_full_is_the_lagrangian_model():
    """derive.model's quanser_full plant (where this tree has it) is the contract's model."""
    import derive.model as model

    make = getattr(model, "quanser_full_plant", None)
    if make is None:
        pytest.skip("derive.model has no quanser_full_plant here")
    plant = make()
    by_name = {str(s): s for s in (mech.NU, mech.C_THETA, mech.C_PSI, OMEGA2_ROLL)}
    rename = {s: by_name[str(s)] for s in plant.params if str(s) in by_name}
    assert [str(s) for s in plant.params] == ["epsilon", "Omega2", "J_ratio", "nu", "c_theta",
                                             "c_psi", "omega2"]
    from derive.symbols import PHI, PSI
    for q, want in zip((PSI, THETA, PHI), mech.quanser_full_field()):
        assert mech.trig_zero(sp.sympify(plant.acc(q)).subs(rename) - want) == 0


def test_the_pendulum_kept_and_a_wrong_one_caught():
    """The kept term is quanser_full's -omega2 sin(phi); a pendulum with the arm's cos(theta)
    (what assumption 1 drops) or without the factor 2 of the two rotors leaves a residual."""
    assert sp.simplify(mech.pendulum_term() + OMEGA2_ROLL.subs(mech.PARAMETERS) * sp.sin(PHI)) == 0
    reduced = [a.subs(mech.thrust_of_inputs()) for a in mech.reduced_model()]
    for wrong in (mech.quanser_full_field(omega2=OMEGA2_ROLL * sp.cos(THETA)),
                  mech.quanser_full_field(omega2=OMEGA2_ROLL / 2)):
        roll = sp.sympify(wrong[2]).subs(mech.PARAMETERS)
        assert mech.trig_zero(reduced[2] - roll) != 0


def test_dropped_pendulum_terms_are_sized():
    """What assumption 1 drops, on the lab sine: finite, below the kept pendulum term in roll,
    and in elevation and roll first order in h carries nearly all of it (the lab h is 4 mm)."""
    from derive.pendulum import dropped_report, dropped_sizes

    rows = dropped_sizes(n=401)
    assert [r.equation for r in rows] == ["psi''", "theta''", "phi''"]
    for r in rows:
        assert 0.0 < r.first_order < np.inf and 0.0 < r.total < np.inf
    for r in rows[1:]:
        assert 0.9 * r.first_order < r.total < 1.1 * r.first_order
    assert rows[2].total < 0.5 * rows[2].kept
    assert "| `theta''` |" in "\n".join(dropped_report())
