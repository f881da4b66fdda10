"""heli3dof.rig_parameters: the definitions under Eq. 3 in NumPy, against the SymPy-derived lab set."""
from __future__ import annotations

import math

import pytest

import heli3dof
from heli3dof import generated
from heli3dof.rig import LAB_TABLE


def test_lab_table_gives_the_derived_lab_set():
    r = heli3dof.rig_parameters()
    for name in ("epsilon", "Omega2", "omega2"):
        assert r.model()[name] == pytest.approx(generated.LAB_HELICOPTER[name], rel=1e-13)
    assert r.J_ratio == 1.0
    assert r.physical == pytest.approx(generated.LAB_PHYSICAL, rel=1e-15)


def test_each_formula_against_sympy():
    """Other numbers through the SymPy definitions of derive/physical.py (so a wrong
    formula, not only a wrong default, fails)."""
    sp = pytest.importorskip("sympy")
    from derive import physical as P
    from derive.symbols import D, G, H, I_PP, I_TT, KAPPA, L0, L1, LC, M, MC, MR

    v = dict(l1=0.5, d=0.2, h=0.01, m_r=0.4, I_thetatheta=0.7, I_phiphi=0.05, M=0.8, l0=0.03,
             M_c=1.2, l_c=0.25, g=9.8, kappa=0.08)
    sym = {L1: v["l1"], D: v["d"], H: v["h"], MR: v["m_r"], I_TT: v["I_thetatheta"],
           I_PP: v["I_phiphi"], M: v["M"], L0: v["l0"], MC: v["M_c"], LC: v["l_c"], G: v["g"],
           KAPPA: v["kappa"]}
    want = P.plant_parameters(sym)
    got = heli3dof.rig_parameters(**v, F_min=0.1, F_max=4.0, I_psipsi=1.4)
    for name in ("epsilon", "Omega2", "omega2"):
        assert got.model()[name] == pytest.approx(want[name], rel=1e-13), name
    assert got.J_ratio == pytest.approx(0.5, rel=1e-15)
    assert got.physical == (0.5, 0.2, 0.7, 0.05, 0.1, 4.0, 0.1188, -24.0, 24.0)
    assert sp is not None


@pytest.mark.parametrize("kw, text", [
    ({"d": 0.0}, "d must be > 0"),
    ({"kappa": math.nan}, "kappa must be a finite number"),
    ({"F_min": 3.0, "F_max": 2.0}, "F_min < F_max"),
    ({"V_min": 3.0, "V_max": 2.0}, "V_min < V_max"),
    ({"K_f": 0.0}, "K_f must be > 0"),
    ({"M_c": 10.0}, "Omega2 = "),
    ({"I_psipsi": -1.0}, "I_psipsi must be > 0"),
])
def test_bad_values_say_which(kw, text):
    with pytest.raises(ValueError, match=text):
        heli3dof.rig_parameters(**kw)


def test_lab_table_is_derive_physical():
    from derive import physical as P
    from derive.symbols import (D, F_MAX, F_MIN, G, H, I_PP, I_TT, KAPPA, L0, L1, LC, M, MC,
                                MR)

    sym = {"l1": L1, "d": D, "h": H, "m_r": MR, "I_thetatheta": I_TT, "I_phiphi": I_PP, "M": M,
           "l0": L0, "M_c": MC, "l_c": LC, "g": G, "kappa": KAPPA, "F_min": F_MIN, "F_max": F_MAX,
           "K_f": P.K_F, "V_min": P.V_MIN, "V_max": P.V_MAX}
    assert set(sym) == set(LAB_TABLE) and len(P.LAB_HELICOPTER) == len(LAB_TABLE)
    for name, s in sym.items():
        assert LAB_TABLE[name] == pytest.approx(float(P.LAB_HELICOPTER[s]), rel=1e-15), name
