"""Every derived result against an independent hand entry, symbolically and numerically.

Each check is made twice: the residual must simplify to 0, and it must be
below 1e-12 (relative to the size of the terms) at 50 random points, so a
weakness of ``simplify`` can neither hide an error nor fake a pass.
"""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import hand_entries as H
from derive.calculus import is_zero
from derive.model import paper_plant, roll_stiffness_plant
from derive.normal_form import E_SYMS, ETA_SYMS, derive_normal_form
from derive.pipeline import run_derivation
from derive.symbols import EPS, K, OMEGA2, OMEGA2_ROLL, PSI_C, PSIB_C, THB_C, THETA_C, U_S, V2

RNG = np.random.default_rng(2026)


def _sample(sym: sp.Symbol) -> float:
    name = str(sym)
    if name in ("phi", "eta1", "phi_ss"):
        return RNG.uniform(-1.2, 1.2)
    if sym in (OMEGA2,):
        return RNG.uniform(2.0, 10.0)
    if sym == THB_C[2]:
        return RNG.uniform(-1.0, 1.0)          # keeps thb_c'' + Omega^2 > 1
    if sym == EPS:
        return RNG.choice([-1, 1]) * RNG.uniform(0.05, 0.5)
    if sym == OMEGA2_ROLL:
        return RNG.uniform(0.0, 2.0)
    return RNG.uniform(-2.0, 2.0)


def _column(v) -> sp.Matrix:
    return sp.Matrix(list(v)) if isinstance(v, (list, tuple, sp.MatrixBase)) else sp.Matrix([v])


def assert_same(derived, hand) -> None:
    """Residual simplifies to zero and is < 1e-12 (relative) at random points."""
    d, h = _column(derived), _column(hand)
    res = d - h
    assert all(is_zero(r) for r in res), f"symbolic residual: {sp.simplify(res)}"
    syms = sorted(res.free_symbols | d.free_symbols | h.free_symbols, key=str)
    f_res = sp.lambdify(syms, res, "numpy")  # complex: eigenvalues for epsilon < 0
    f_ref = sp.lambdify(syms, h, "numpy")
    for _ in range(50):
        vals = [complex(_sample(s)) for s in syms]
        r = np.abs(np.asarray(f_res(*vals), dtype=complex))
        scale = np.maximum(1.0, np.abs(np.asarray(f_ref(*vals), dtype=complex)))
        assert np.all(r <= 1e-12 * scale), f"numeric residual {r.max():.3e} at {dict(zip(syms, vals))}"


from tests.conftest import derived  # noqa: E402  (one derivation per plant per session)


@pytest.fixture(scope="module", params=["paper", "roll_stiffness"])
def case(request):
    return request.param == "roll_stiffness", derived(request.param)


def test_normal_form(case):
    variant, d = case
    assert_same(d.normal_form.coords[5], H.ETA2_OF_X)                                  # Eq. 4
    assert_same(d.normal_form.u_of_v, (H.U_S_OF_V, H.U_D_OF_V))                         # Eq. 5
    assert_same(d.normal_form.v_of_u, H.V_OF_U)                                        # Eq. 6
    assert_same([d.normal_form.dynamics[e] for e in E_SYMS], (H.E2, H.V1, H.E4, H.V2))  # Eqs. 7-8
    assert_same([d.normal_form.dynamics[e] for e in ETA_SYMS], H.eta_dynamics(variant))  # Eq. 9


def test_normal_form_rejects_epsilon_zero():
    with pytest.raises(ValueError, match="decoupling matrix"):
        derive_normal_form(paper_plant().subs({EPS: 0}))


def test_zero_dynamics(case):
    variant, d = case
    assert_same(d.zero_dynamics.eta1_dd, H.zero_dynamics(variant))                      # Eq. 10
    lam = sp.sqrt(H.gravity(variant) / EPS)
    assert_same(sorted(d.zero_dynamics.eigenvalues, key=str), sorted((lam, -lam), key=str))
    assert d.zero_dynamics.classification[r"\epsilon > 0"].startswith("saddle")
    assert d.zero_dynamics.classification[r"\epsilon < 0"].startswith("center")
    # With roll stiffness the saddle needs Omega^2 > epsilon omega^2: the condition is stated.
    assert ("where" in d.zero_dynamics.classification[r"\epsilon > 0"]) == variant


def test_epsilon_zero_has_no_zero_dynamics(case):
    _, d = case
    assert d.eps0_extension.decoupling_eps0.det() == 0
    assert d.eps0_extension.determinant == U_S
    assert d.eps0_extension.relative_degree == d.eps0_extension.dimension == 8


def test_flat_outputs(case):
    variant, d = case
    assert_same((d.flat_outputs.psib, d.flat_outputs.thb), (H.PSIB_OF_X, H.THB_OF_X))             # Eqs. 11-12
    assert_same((d.flat_outputs.psib_d, d.flat_outputs.thb_d), (H.PSIB_D_OF_X, H.THB_D_OF_X))
    assert_same(d.flat_outputs.ubar_s, H.ubar_of_u(variant))                           # Eq. 13
    assert_same(d.flat_outputs.gravity, H.gravity(variant))
    assert_same(d.flat_outputs.thb_dd, H.UBAR * H.c - H.gravity(variant))              # Eq. 14
    assert_same(d.flat_outputs.psib_dd, -H.UBAR * H.s)                                 # Eq. 15
    assert_same(d.flat_outputs.phi_dd, H.phi_dd(variant))                              # Eq. 16


def test_two_timescale(case):
    variant, d = case
    assert_same(d.two_timescale.ubar_s, H.ubar_of_v1(variant))                          # Eq. 17
    assert_same(d.two_timescale.fast, H.FAST)                                           # Eqs. 21-22
    assert_same(d.two_timescale.psib_dd, H.psib_dd_closed(variant))                     # Eq. 23
    assert_same(d.two_timescale.slow_psib_dd, H.psib_dd_closed(variant).subs({H.EB1: 0, H.EB2: 0}))  # Eq. 25


def test_lie_chain_relative_degree_and_u_d(case):
    variant, d = case
    lf, lglf3, u_d = H.lie_chain(variant)
    assert_same(d.lie_chain.lf, lf)                                                 # Eqs. 25, 27, 28
    assert d.lie_chain.lglf[:3] == [0, 0, 0] and not is_zero(d.lie_chain.lglf[3])
    assert d.lie_chain.relative_degree == 4                                         # Remark 2
    assert_same(d.lie_chain.lglf[3], lglf3)
    assert_same(d.lie_chain.u_d, u_d)                                               # Eq. 29
    s = sp.Symbol("s")
    k3, k4, k5, k6 = K[2:]
    assert sp.expand(d.lie_chain.char_poly - (s**4 + k6 * s**3 + k5 * s**2 + k4 * s + k3)) == 0  # Eq. 31


def test_u_d_is_derived_not_transcribed():
    """The printed Eq. 29 (dots restored) has +2 phi'^2 tan(phi); the derivation must not."""
    from derive.printed import PRINTED
    d = derived("paper")
    printed29 = next(p for p in PRINTED if p.eq == "29").repaired
    assert_same(d.lie_chain.u_d, H.u_d_paper_form())
    assert not is_zero(d.lie_chain.u_d - printed29)
    # The printed law does not linearize: psib'''' = v2 fails by 4 a phi'^2 tan(phi)/cos^2(phi).
    gap = d.lie_chain.psib_4.subs(sp.Symbol("u_d", real=True), printed29) - V2
    assert not is_zero(gap)
    assert_same(gap, -4 * (THB_C[2] + OMEGA2) * H.PHI_D**2 * H.t / H.c**2)


def test_closed_loop_is_linear(case):
    """Eqs. 36-39 for both plants: the same code derives the linear error chain."""
    _, d = case
    k3, k4, k5, k6 = K[2:]
    assert_same(d.closed_loop.dynamics, (H.EB4, H.EB5, H.EB6,
                                -k6 * H.EB6 - k5 * H.EB5 - k4 * H.EB4 - k3 * H.EB3))


def test_state_inverse_lemma_1(case):
    variant, d = case
    phi_h, phid_h = H.inverse(variant)
    inverse, chain = d.closed_loop.inverse, d.lie_chain.z
    assert_same((inverse[chain[2]], inverse[chain[3]]), (phi_h, phid_h))  # Eqs. 48-49
    assert all(r == 0 for r in d.closed_loop.identity_residual)
    # inverse(forward(z)) = z numerically on |phi| < pi/2 (Lemma 1, other direction).
    z, eb = list(d.lie_chain.z), [H.EB3, H.EB4, H.EB5, H.EB6]
    inv = [d.closed_loop.inverse[v] for v in z]
    rest = sorted(set().union(*[e.free_symbols for e in list(d.closed_loop.errors) + inv]) - set(z) - set(eb),
                  key=str)
    fwd = sp.lambdify(z + rest, list(d.closed_loop.errors), "numpy")
    back = sp.lambdify(eb + rest, inv, "numpy")
    for _ in range(50):
        zv, rv = [_sample(v) for v in z], [_sample(v) for v in rest]
        np.testing.assert_allclose(back(*fwd(*zv, *rv), *rv), zv, rtol=1e-12, atol=1e-12)


def test_remark_3(case):
    variant, d = case
    a = THB_C[2] + H.gravity(variant)
    phi_ss = sp.atan(-PSIB_C[2] / a)
    assert_same(d.closed_loop.phi_ss, phi_ss)
    assert_same(d.closed_loop.flat_commands,
                (PSI_C[0] - EPS * sp.sin(phi_ss), THETA_C[0] + EPS * sp.cos(phi_ss)))
    assert_same([e.subs(PSIB_C[2], 0) for e in d.closed_loop.flat_commands], (PSI_C[0], THETA_C[0] + EPS))


def test_changed_plant_emits_working_code():
    """The roll-stiffness plant goes through the same emit step: its generated NumPy
    controller (p has omega2 after Omega2) equals its own closed-form law."""
    import types

    from derive.emit.emitter import algorithms_for, emit_constants, specs_for
    from derive.emit.python_backend import emit_python

    d = derived("roll_stiffness")
    specs = specs_for(d)
    text = emit_python(specs, algorithms_for(specs), emit_constants(), {})["__init__.py"]
    mod = types.ModuleType("variant")
    exec(compile(text, "variant", "exec"), mod.__dict__)
    ctl = d.controller
    u_closed = sp.lambdify([ctl.x, ctl.ref, ctl.p], list(ctl.u()), "numpy")
    for _ in range(20):
        x = [RNG.uniform(-1, 1) for _ in range(6)]
        ref = [RNG.uniform(-1, 1) for _ in range(10)]
        p = [0.05, 2.0, 0.5, 0.3, 1, 2, 1, 4, 6, 4]        # epsilon, Omega2, omega2, eps1, k1..k6
        np.testing.assert_allclose(mod.controller(x, ref, p), u_closed(x, ref, p), rtol=1e-12)
    assert len(d.controller.p) == 10


def test_controller_closed_form():
    d = derived("paper")
    assert_same(d.controller.u(), H.controller_closed_form())                      # Eqs. 55-65


def test_controller_rejects_bad_parameters():
    d = derived("paper")
    p = [0.05, 1.3, 0.1, 1, 2, 1, 4, 6, 4]
    u_s, u_d = d.controller.at_parameters(p)
    assert u_s.free_symbols <= set(d.controller.x) | set(d.controller.ref)
    with pytest.raises(ValueError, match="eps1"):
        d.controller.at_parameters(p[:2] + [0.0] + p[3:])
    with pytest.raises(ValueError, match="9 finite numbers"):
        d.controller.at_parameters(p[:8])


def test_report_verdicts_and_residuals_from_the_derivation():
    """The report data (not only its rendering): verdicts, and the residuals of the paper
    errors against hand-written values."""
    from derive.printed import PRINTED
    from derive.report import DERIVED, build_report
    d = derived("paper")
    verdicts = {e.eq: e.verdict for e in build_report(d)}
    assert {eq for eq, v in verdicts.items() if v == "differs (paper error)"} == \
        {"10", "28", "29", "44", "58"}
    assert {eq for eq, v in verdicts.items() if v == "same after OCR repair"} == \
        {"3", "16", "27", "30", "43", "45", "49", "59"}
    printed = {p.eq: p for p in PRINTED}
    a = THB_C[2] + OMEGA2
    hand = {"28": -4 * a * H.PHI_D**2 * H.s / H.c**3,        # Eq. 28: the flipped sign
            "29": -4 * H.PHI_D**2 * H.t, "44": -4 * H.PHI_D**2 * H.t, "58": -4 * H.PHI_D**2 * H.t}
    for eq, want in hand.items():
        assert_same(DERIVED[eq][1](d) - printed[eq].repaired, want)
    assert_same(d.zero_dynamics.eta1_dd - printed["10"].as_read, (OMEGA2 - 1) * sp.sin(ETA_SYMS[0]) / EPS)
