"""The identification regressor (derive/regressor.py, emitted as ``regressor``).

The oracle: at random states, voltages and parameters, the accelerations of the plant's
own vector field (inputs ``u_s = a (w_1 + w_2)``, ``u_d = b (w_1 - w_2)``) satisfy every
row, ``R[:, :G] g = R[:, G]``, with the groups evaluated from the parameters; a sign or
factor wrong in any column breaks it. quanser_full's groups are written out by hand.
"""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import generated
from derive.model import (Plant, paper_plant, quanser_full_plant, quanser_rig_plant,
                          roll_stiffness_plant)
from derive.regressor import GAIN_A, GAIN_B, QDD, W, derive_regressor
from derive.symbols import OMEGA2, PHI, PHI_D, PSI_D, THETA, THETA_D, U_D, U_S

PLANTS = (paper_plant, roll_stiffness_plant, quanser_rig_plant, quanser_full_plant)


def _check_rows(plant: Plant, n: int = 30, seed: int = 5) -> float:
    """Largest |row residual| at random points with the plant's own accelerations."""
    reg = derive_regressor(plant)
    rng = np.random.default_rng(seed)
    x_syms = plant.x
    worst = 0.0
    for _ in range(n):
        values = {s: float(rng.uniform(-1.0, 1.0)) for s in x_syms + W}
        values.update({p: float(rng.uniform(0.05, 0.9)) for p in reg.parameters})
        u = {U_S: GAIN_A * (W[0] + W[1]), U_D: GAIN_B * (W[0] - W[1])}
        for q, acc in zip(QDD, plant.qdd):
            values[q] = float(sp.sympify(acc).subs(u).subs(values))
        g = np.array([float(e.subs(values)) for e in reg.groups])
        m = np.array(reg.matrix.subs(values), dtype=float)
        worst = max(worst, float(np.max(np.abs(m[:, :-1] @ g - m[:, -1]))))
    return worst


@pytest.mark.parametrize("make", PLANTS, ids=lambda f: f.__name__)
def test_rows_hold_on_the_plants_own_field(make):
    assert _check_rows(make()) < 1e-12


def test_quanser_full_groups():
    reg = derive_regressor(quanser_full_plant())
    assert set(reg.names) == {"a", "b", "b*epsilon", "Omega2", "nu/J_ratio", "c_theta", "nu",
                              "J_ratio*a", "J_ratio*b*epsilon", "c_psi", "omega2"}
    # the measured side is each coordinate's acceleration
    assert [sp.expand(e).coeff(q) for e, q in zip(reg.matrix[:, -1], QDD)] == [1, 1, 1]


def test_a_wrong_column_breaks_the_oracle():
    """The paper's plant with the sign of the gravity column flipped fails the row check."""
    reg = derive_regressor(paper_plant())
    j = reg.names.index("Omega2")
    bad = reg.matrix.copy()
    bad[1, j] = -bad[1, j]
    values = {PSI_D: 0.1, THETA: 0.2, THETA_D: 0.0, PHI: 0.1, PHI_D: 0.0, W[0]: 1.0, W[1]: 1.0,
              GAIN_A: 0.5, GAIN_B: 1.0, OMEGA2: 0.5, reg.parameters[0]: 0.01}
    u = {U_S: GAIN_A * (W[0] + W[1]), U_D: GAIN_B * (W[0] - W[1])}
    for q, acc in zip(QDD, paper_plant().qdd):
        values[q] = float(sp.sympify(acc).subs(u).subs(values))
    g = np.array([float(e.subs(values)) for e in reg.groups])
    for mat, ok in ((reg.matrix, True), (bad, False)):
        m = np.array(mat.subs(values), dtype=float)
        assert (np.max(np.abs(m[:, :-1] @ g - m[:, -1])) < 1e-12) == ok


def test_groups_the_data_cannot_tell_apart():
    """Two parameters that always act together become one group; three whose columns are
    dependent without being proportional are refused."""
    p1, p2, p3 = sp.symbols("p1 p2 p3", real=True)
    base = paper_plant()
    together = Plant("together", base.q, base.qd, base.u,
                     (base.qdd[0], base.qdd[1] - (p1 + 2 * p2) * THETA_D, base.qdd[2]),
                     base.params + (p1, p2))
    reg = derive_regressor(together)
    assert "p1 + 2*p2" in reg.names and "p1" not in reg.names
    dependent = Plant("dependent", base.q, base.qd, base.u,
                      (base.qdd[0], base.qdd[1] - p1 * THETA_D - p2 * PSI_D
                       - p3 * (THETA_D + PSI_D), base.qdd[2]), base.params + (p1, p2, p3))
    with pytest.raises(ValueError, match="not all independent"):
        derive_regressor(dependent)


def test_emitted_regressor_is_the_derivations():
    """generated.regressor (NumPy, batched) gives the SymPy matrix of the paper's plant."""
    reg = derive_regressor(paper_plant())
    assert generated.REGRESSOR_GROUPS == reg.names and generated.REGRESSOR_NG == len(reg.names)
    rng = np.random.default_rng(11)
    x, qdd, w = rng.uniform(-1, 1, (20, 6)), rng.uniform(-1, 1, (20, 3)), rng.uniform(-5, 5, (20, 2))
    got = generated.regressor(x, qdd, w)
    assert got.shape == (20, 3, len(reg.names) + 1)
    f = sp.lambdify([paper_plant().x, QDD, W], reg.matrix, "numpy")
    for k in range(20):
        np.testing.assert_allclose(got[k], np.array(f(x[k], qdd[k], w[k]), float), rtol=1e-13,
                                   atol=1e-13)
