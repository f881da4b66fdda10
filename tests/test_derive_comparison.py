"""The comparison laws (dynamic extension, integral action) against hand entries, for both plants.

Same double check as tests/test_derive.py (symbolic residual zero, and below
1e-12 at random points); the derivations are the session-cached ones.
"""
from __future__ import annotations

import pytest
import sympy as sp

import hand_entries_laws as L
from derive.dynamic_extension_law import A_GAINS, B_GAINS, E_PSI, E_TH
from derive.lie_chain import S_VAR
from test_derive import assert_same, derived


@pytest.fixture(scope="module", params=["paper", "roll_stiffness"])
def case(request):
    return request.param == "roll_stiffness", derived(request.param)


def test_dynext_chain_decoupling_and_determinant(case):
    variant, d = case
    psib, thb = L.dynext_chains(variant)
    assert d.dynext_law.relative_degree == (4, 4)
    assert_same(d.dynext_law.chains[0][2:], psib)
    assert_same(d.dynext_law.chains[1][2:], thb)
    assert_same(d.dynext_law.decoupling, L.DECOUPLING)
    assert_same(d.dynext_law.determinant, L.XI1)                   # ubar_s
    assert d.dynext_law.singular == sp.Eq(L.XI1, 0)


def test_dynext_law(case):
    variant, d = case
    assert_same(d.dynext_law.inputs, L.dynext_inputs(variant))
    assert_same(d.dynext_law.u_s, L.dynext_u_s(variant))
    assert_same(d.dynext_law.init, L.dynext_init(variant))
    assert d.dynext_law.xi_dot[0] == L.XI2


def test_dynext_error_dynamics_are_linear_of_order_4(case):
    _, d = case
    a, b = A_GAINS, B_GAINS
    assert d.dynext_law.dynamics == (E_PSI[1], E_PSI[2], E_PSI[3], -sum(g * e for g, e in zip(a, E_PSI)),
                             E_TH[1], E_TH[2], E_TH[3], -sum(g * e for g, e in zip(b, E_TH)))
    s = S_VAR
    assert sp.expand(d.dynext_law.char_polys[0] - (s**4 + a[3] * s**3 + a[2] * s**2 + a[1] * s + a[0])) == 0


def test_integral_error_dynamics_one_order_higher(case):
    _, d = case
    assert_same(d.integral_law.fast, L.INTEGRAL_FAST)
    assert_same(d.integral_law.slow[1:], L.INTEGRAL_SLOW)
    assert d.integral_law.slow[0] == L.EB3                            # z_psi' = ebar3
    polys = d.integral_law.char_polys
    assert sp.degree(polys[0], S_VAR) == 3 and sp.degree(polys[1], S_VAR) == 5


def test_constant_model_error_offsets(case):
    """Plain law: the Omega2-mismatch pitch offset eps1^2 (Omega2 - Omega2_plant)/k1 and a yaw
    offset from d_psi; integral law: none, with finite integrator states."""
    variant, d = case
    phi, plain, z = L.offsets(variant)
    assert_same(d.integral_offsets.phi, phi)
    assert_same(d.integral_offsets.plain, plain)
    assert d.integral_offsets.integral == (0, 0)
    assert_same(d.integral_offsets.z, z)


def test_roll_stiffness_plant_emits_working_comparison_laws():
    """The roll-stiffness plant's emitted NumPy (p: epsilon, Omega2, omega2, then gains):
    with its dynext u and w = xi_dot[1] the hand-typed chains give psib'''' = v_psi and
    thb'''' = v_th; its integral law is the plain law plus the hand-derived integral terms."""
    import types

    import numpy as np

    from derive.emit.emitter import algorithms_for, emit_constants, specs_for
    from derive.emit.python_backend import emit_python
    from derive.symbols import EPS, OMEGA2, OMEGA2_ROLL, PHI, PHI_D, PSI, PSI_D, THETA, THETA_D

    d = derived("roll_stiffness")
    specs = specs_for(d)
    mod = types.ModuleType("variant")
    exec(compile(emit_python(specs, algorithms_for(specs), emit_constants(), {})["__init__.py"], "variant",
                 "exec"), mod.__dict__)
    psib, thb = L.dynext_chains(True)
    args = [PSI, PSI_D, THETA, THETA_D, PHI, PHI_D, L.XI1, L.XI2, L.W, L.UD, EPS, OMEGA2, OMEGA2_ROLL]
    chains = sp.lambdify(args, psib + thb)
    rng = np.random.default_rng(3)
    for _ in range(20):
        x, ref = rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 10)
        xi = [rng.uniform(1, 5), rng.uniform(-1, 1)]
        phys = [0.05, 2.0, rng.uniform(0, 2)]
        a, b = rng.uniform(0.5, 5, 4), rng.uniform(0.5, 5, 4)
        u, xi_dot = mod.dynext_controller(x, xi, ref, [*phys, *a, *b])
        assert xi_dot[0] == xi[1]
        p2, p3, p4, t2, t3, t4 = chains(*x, *xi, xi_dot[1], u[1], *phys)
        s, c = np.sin(x[4]), np.cos(x[4])
        e_psi = [x[0] - phys[0] * s, x[1] - phys[0] * c * x[5], p2, p3] - ref[:4]
        e_th = [x[2] + phys[0] * c, x[3] - phys[0] * s * x[5], t2, t3] - ref[5:9]
        np.testing.assert_allclose([p4, t4], [ref[4] - a @ e_psi, ref[9] - b @ e_th], atol=1e-11)
        np.testing.assert_allclose(u[0], xi[0] + phys[0] * (x[5]**2 + phys[2] * c), rtol=1e-13)
        # Integral law: u_s gains -ki_th z_th / (eps1^3 cos phi), u_d gains
        # cos^2(phi) ki_psi z_psi / (thb_c'' + G), G = Omega2 - epsilon omega2 (Eqs. 56, 58).
        p9 = [*phys, 0.5, 1, 2, 1, 4, 6, 4]
        z, ki = rng.uniform(-1, 1, 2), rng.uniform(0.5, 2, 2)
        u_i, z_dot = mod.integral_controller(x, z, ref, [*p9, *ki])
        gap = (-ki[1] * z[1] / (0.5**3 * c), c**2 * ki[0] * z[0] / (ref[7] + phys[1] - phys[0] * phys[2]))
        np.testing.assert_allclose(u_i - mod.controller(x, ref, p9), gap, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(z_dot, [e_psi[0], e_th[0]], atol=1e-14)
