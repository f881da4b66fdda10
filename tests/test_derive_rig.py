"""The lab-rig plant (pitch-dependent gravity and yaw gain) through the derivation.

Hand entries (tests/hand_entries_rig.py) for each generalized step, the errors a
step raises where its assumption fails, and a closed loop of the emitted rig law
on the rig's vector field typed by hand below.
"""
from __future__ import annotations

import dataclasses
import math
import types

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

import hand_entries as H
import hand_entries_rig as R
from derive.closed_loop import derive_closed_loop
from derive.controller import assemble_controller
from derive.emit.functions import controller_spec
from derive.emit.emitter import algorithms_for, emit_constants
from derive.emit.python_backend import emit_python
from derive.flat_outputs import derive_flat_outputs
from derive.lie_chain import GAIN, derive_lie_chain
from derive.model import Plant, paper_plant, quanser_rig_plant
from derive.symbols import EPS, J_RATIO as J, OMEGA2, PHI, PHI_D, PSI_D, U_D, U_S
from derive.two_timescale import derive_two_timescale
from generated import LAB_HELICOPTER
from generated import controller as paper_controller
from heli3dof.models import PlantParams
from sim.model.scenarios import get_scenario
from test_derive import assert_same, derived

EPS_LAB, OMEGA2_LAB = LAB_HELICOPTER["epsilon"], LAB_HELICOPTER["Omega2"]
GAINS = [0.2, 1.0, 2.0, 1.0, 4.0, 6.0, 4.0]          # eps1, k1..k6 (heli3dof.models defaults)


def slow_steps(plant: Plant, order: int | None = None):
    """Eqs. 11-65 without the normal form (the controller needs none of Eqs. 4-10)."""
    kw = {} if order is None else {"order": order}
    fo = derive_flat_outputs(plant, **kw)
    tt = derive_two_timescale(plant, fo, **kw)
    lc = derive_lie_chain(plant, fo, tt)
    return types.SimpleNamespace(flat_outputs=fo, two_timescale=tt, lie_chain=lc,
                                 closed_loop=derive_closed_loop(lc, fo),
                                 controller=assemble_controller(plant, fo, tt, lc))


@pytest.fixture(scope="module")
def rig():
    """``--order 0``: the first-order flat outputs and the epsilon = 0 slow model (the hand
    entries); the default order is tested below (:func:`rig2`)."""
    return slow_steps(quanser_rig_plant(), order=0)


@pytest.fixture(scope="module")
def rig2():
    """The default order (2)."""
    return slow_steps(quanser_rig_plant())


def test_default_order_keeps_the_harmless_terms(rig2):
    """Order 2: the yaw flat output carries the elementary correction
    J eps^2 sin(theta) (sin(2 phi)/4 - phi/2), which leaves u_d at order eps^3; the slow
    model keeps the phi-only order-eps terms as they are and evaluates the thb_c' phi' term
    along the feed-forward roll rate (relative degree 4)."""
    th = sp.Symbol("theta", real=True)
    h2 = J * EPS**2 * sp.sin(th) * (sp.sin(2 * PHI) / 4 - PHI / 2)
    assert_same(rig2.flat_outputs.psib, R.PSIB_OF_X + h2)
    (n,) = rig2.flat_outputs.neglected
    assert n.order == 3 and sp.simplify(n.term.subs(PHI, 0)) == 0          # vanishes at hover
    slow = rig2.two_timescale.slow_psib_dd
    first = sp.diff(slow, EPS).subs(EPS, 0)
    ff = sp.Symbol("phi_ff^{(1)}", real=True)
    assert_same(first.subs(ff, PHI_D), R.SLOW_NEGLECTED_LEADING / EPS)      # all of order eps kept
    assert not slow.has(PHI_D) and rig2.lie_chain.relative_degree == 4
    orders = sorted((n.order, n.how.split()[0]) for n in rig2.two_timescale.neglected)
    assert orders == [(1, "evaluated"), (2, "evaluated"), (3, "dropped")]


def test_flat_outputs_need_the_pitch(rig):
    fo = rig.flat_outputs
    assert_same((fo.psib, fo.thb), (R.PSIB_OF_X, R.THB_OF_X))                  # Eqs. 11-12
    assert_same((rig.flat_outputs.psib_d, rig.flat_outputs.thb_d), (R.PSIB_D_OF_X, R.THB_D_OF_X))
    assert_same(rig.flat_outputs.ubar_s, R.UBAR_OF_U)                                  # Eq. 13
    assert_same(rig.flat_outputs.gravity, R.GRAVITY)
    assert_same(rig.flat_outputs.thb_dd, H.UBAR * H.c - R.GRAVITY)                     # Eq. 14, exact
    (n,) = rig.flat_outputs.neglected                           # the one u_d term left in psib''
    assert n.order == 2 and "psib''" in n.what
    assert_same(n.term, R.FLAT_NEGLECTED)
    assert not rig.flat_outputs.psib_dd.has(U_D)


def test_fast_loop_exact_slow_model_on_the_fast_manifold(rig):
    assert_same(rig.two_timescale.ubar_s, R.UBAR_OF_V1)                                  # Eq. 17
    assert_same(rig.two_timescale.fast, H.FAST)                                          # Eqs. 21-22
    assert_same(rig.two_timescale.slow_psib_dd, R.SLOW_PSIB_DD)                          # Eq. 25, eps = 0
    (n,) = rig.two_timescale.neglected
    assert n.order == 1
    assert_same(n.leading, R.SLOW_NEGLECTED_LEADING)
    assert n.term.subs(EPS, 0) == 0 or sp.simplify(n.term.subs(EPS, 0)) == 0


def test_epsilon_zero_is_exact():
    """At epsilon = 0 no step drops anything: the law is the exact two-timescale law."""
    d0 = slow_steps(quanser_rig_plant().subs({EPS: 0}))
    assert d0.flat_outputs.neglected == () and d0.two_timescale.neglected == ()
    assert_same(d0.two_timescale.slow_psib_dd, R.SLOW_PSIB_DD)


def test_lie_chain_in_the_slow_gain(rig):
    assert_same([e for _, e in rig.lie_chain.gain], R.GAIN)                          # a_c, a_c', a_c''
    lf, lglf3, u_d = R.lie_chain(GAIN)
    assert_same(rig.lie_chain.lf, lf)                                                # Eqs. 25, 27, 28
    assert rig.lie_chain.relative_degree == 4
    assert_same(rig.lie_chain.lglf[3], lglf3)
    assert_same(rig.lie_chain.u_d, u_d)                                              # Eq. 29
    k3, k4, k5, k6 = sp.symbols("k3:7", real=True)
    assert_same(rig.closed_loop.dynamics, (H.EB4, H.EB5, H.EB6,                          # Eqs. 36-39
                                  -k6 * H.EB6 - k5 * H.EB5 - k4 * H.EB4 - k3 * H.EB3))
    assert_same(rig.closed_loop.inverse[PHI], -sp.atan((H.EB5 + H.PSIB_C[2]) / GAIN[0]))  # Eq. 48


def test_controller_closed_form(rig):
    assert_same(rig.controller.u(), R.controller_closed_form())                     # Eqs. 55-65
    assert rig.controller.p[:3] == quanser_rig_plant().params


@pytest.mark.derivation
def test_paper_plant_is_untouched():
    d = derived("paper")
    assert d.flat_outputs.neglected == () and d.two_timescale.neglected == () and d.lie_chain.gain == ()


@pytest.mark.derivation
def test_step_names_the_failed_assumption():
    paper, base = paper_plant(), quanser_rig_plant()
    # Yaw friction: psib'' on the fast manifold depends on psib' = psi' at epsilon = 0; the
    # slow model -a tan(phi) - c psib' keeps relative degree 4 (coefficient -a/cos^2(phi)).
    friction = Plant("friction", paper.q, paper.qd, paper.u,
                     (paper.qdd[0] - sp.Rational(1, 10) * PSI_D,) + paper.qdd[1:], paper.params)
    fr = slow_steps(friction.subs({EPS: 0}))
    assert fr.lie_chain.relative_degree == 4 and fr.two_timescale.general
    assert fr.two_timescale.slow_psib_dd.has(sp.Symbol("psibar_dot", real=True))
    # Roll couples into pitch at order 1: the pitch correction cos(phi) is not small, and the
    # u_d it leaves in psib'' is O(epsilon), not O(epsilon^2): no flat output of this form.
    strong = Plant("strong", base.q, base.qd, base.u,
                   (base.qdd[0], U_S * sp.cos(PHI) + U_D * sp.sin(PHI) - OMEGA2 * sp.cos(base.q[1]),
                    U_D), base.params)
    with pytest.raises(ValueError, match=r"flat outputs \(Eqs. 11-12\).*u_d coefficient of psib''"):
        derive_flat_outputs(strong)
    # A slow model with a phi' term (what the rig's exact reduced model has at order epsilon):
    # u_d appears one derivative early, and the Lie chain says so.
    d = derived("paper")
    early = dataclasses.replace(d.two_timescale, slow_psib_dd=d.two_timescale.slow_psib_dd + PHI_D)
    with pytest.raises(ValueError, match=r"Lie chain \(Eqs. 27-29\).*relative degree 3"):
        derive_lie_chain(d.plant, d.flat_outputs, early)


# --- closed loop on the rig, vector field typed by hand ------------------------------------

def rig_xdot(x, u, eps, om2, j):
    """theta'' = u_s c + eps u_d s - Omega2 cos(theta); psi'' = J cos(theta)(-u_s s + eps u_d c)."""
    c, s, ct = math.cos(x[4]), math.sin(x[4]), math.cos(x[2])
    return [x[1], j * ct * (-u[0] * s + eps * u[1] * c), x[3],
            u[0] * c + eps * u[1] * s - om2 * ct, x[5], u[1]]


def emitted(steps):
    spec = controller_spec(steps.controller)
    mod = types.ModuleType("rig_law")
    text = emit_python([spec], algorithms_for([spec]),
                       emit_constants(steps.controller.divisor_name), {})["__init__.py"]
    exec(compile(text, "rig_law", "exec"), mod.__dict__)
    return mod


@pytest.fixture(scope="module")
def rig_law(rig):
    return emitted(rig)


def test_default_order_law_tracks_the_sine(rig2):
    """The default-order law on the rig, lab sine, lab epsilon: 0.12 deg at --order 0 falls
    to ~7e-6 deg (J = 1) once the phi-only order-eps terms are kept and the phi' ones are
    evaluated along the feed-forward; 1e-3 deg is the goal."""
    law = emitted(rig2).controller
    assert tracking_error(law, "sine", EPS_LAB, 1.0, order=2) < 1e-3
    assert tracking_error(law, "sine", EPS_LAB, 0.5, order=2) < 1e-3


def test_guard_is_on_the_slow_gain(rig_law):
    """Status bit 4 guards a_c = J cos(thb_c) (thb_c'' + Omega2 cos(thb_c)), the divisor of the
    rig's Eq. 58: at a_c = 0 the law is finite and flagged; away from it, unflagged."""
    x = np.array([0.1, 0.0, 0.2, 0.0, 0.1, 0.0])
    p = np.array([EPS_LAB, OMEGA2_LAB, 0.5] + GAINS)
    thb_c = 0.6
    ref = np.array([0.0] * 5 + [thb_c, 0.0, -OMEGA2_LAB * math.cos(thb_c), 0.0, 0.0])
    assert rig_law.controller_status(x, ref, p) == rig_law.E_THRUST
    assert np.all(np.isfinite(rig_law.controller(x, ref, p)))
    ref[7] = 0.0
    assert rig_law.controller_status(x, ref, p) == 0
    assert "where a_c = J_ratio*(Omega2*cos(thb_c) + thb_c'')*cos(thb_c) < A_MIN with A_MIN" in rig_law.__doc__


def tracking_error(law, scenario_name, eps, j, order=0):
    """max |psib - psib_c| (deg, rig flat output) over the last 10 s of 40 s from rest."""
    scen = get_scenario(scenario_name, t_final=40.0)
    plant = PlantParams("rig", eps, OMEGA2_LAB)
    rig_p = law is not paper_controller
    p = np.array([eps, OMEGA2_LAB] + ([j] if rig_p else []) + GAINS)
    sol = solve_ivp(lambda t, x: rig_xdot(x, law(x, scen.reference(t, plant)[0], p), eps,
                                          OMEGA2_LAB, j),
                    (0, 40), np.zeros(6), method="DOP853", t_eval=np.linspace(30, 40, 201),
                    rtol=1e-9, atol=1e-11)
    x, ref = sol.y.T, scen.reference(sol.t, plant)
    psib = x[:, 0] - j * eps * np.cos(x[:, 2]) * np.sin(x[:, 4])
    if order >= 2:                                   # the order-eps^2 correction, typed
        psib = psib + j * eps**2 * np.sin(x[:, 2]) * (np.sin(2 * x[:, 4]) / 4 - x[:, 4] / 2)
    return float(np.max(np.abs(psib - ref[:, 0]))) * 180 / math.pi


def test_rig_law_tracks_on_the_rig(rig_law):
    # Sine, yaw inertia twice the pitch inertia (J = 0.5), lab epsilon. The rig law leaves
    # 0.12 deg (the O(epsilon) terms its slow model drops); 0.5 deg leaves a 4x margin and the
    # paper's law, which assumes constant gravity and unit yaw gain, leaves ~36 deg.
    rig_law = rig_law.controller
    assert tracking_error(rig_law, "sine", EPS_LAB, 0.5) < 0.5
    assert tracking_error(paper_controller, "sine", EPS_LAB, 0.5) > 10.0
    # epsilon = 0: nothing is neglected, tracking is exact up to the integrator (3.5e-8 deg
    # measured at rtol 1e-9); the paper's law leaves ~7 deg there.
    assert tracking_error(rig_law, "sine", 0.0, 1.0) < 1e-5
    # Step (Figs. 2-3): 7e-6 deg left at lab epsilon; the paper's law leaves 6.7 deg.
    assert tracking_error(rig_law, "step", EPS_LAB, 0.5) < 1e-3


def test_comparison_laws_on_the_rig(rig):
    """The integral law derives for the rig (error dynamics one order higher than Eqs. 21-22
    and 36-39, as for the paper); the dynamic extension of the flat outputs and the
    closed-form offsets do not exist for it, and the derivation says why."""
    import hand_entries_laws as L
    from derive.dynamic_extension_law import derive_dynext_law
    from derive.integral_action import derive_integral_law
    from derive.integral_offset import derive_offsets

    plant = quanser_rig_plant()
    # u_d is in the rig's psib'' (the order-1 output's neglected term), with a coefficient
    # that vanishes at hover: no relative degree (2, 4) there, and no extension anywhere
    with pytest.raises(ValueError, match=r"u_d in the derivative 2 of psib, coefficient "
                                         r".*sin\(theta\), zero at hover \(phi = 0\)"):
        derive_dynext_law(plant, rig.flat_outputs)
    ia = derive_integral_law(plant, rig.flat_outputs, rig.two_timescale, rig.lie_chain)
    assert_same(ia.fast, L.INTEGRAL_FAST)
    assert_same(ia.slow[1:], L.INTEGRAL_SLOW)
    with pytest.raises(ValueError, match="not affine"):   # gravity ~ cos(theta)
        derive_offsets(plant, rig.flat_outputs, rig.controller.u(), ia)


def test_zero_dynamics_are_a_saddle_for_positive_epsilon():
    """The rig's zero dynamics have a nonzero trace; their eigenvalues, computed numerically
    at lab values, are real and of opposite sign (eigenvalue product -Omega2 cos(theta_c) /
    epsilon), as the classification says; for epsilon < 0 they share the trace's sign."""
    from derive.normal_form import derive_normal_form
    from derive.zero_dynamics import derive_zero_dynamics

    zd = derive_zero_dynamics(derive_normal_form(quanser_rig_plant()))
    assert zd.classification[r"\epsilon > 0"].startswith("saddle")
    assert zd.classification[r"\epsilon < 0"].startswith("node or focus")
    names = {str(s): s for s in zd.jacobian.free_symbols}
    for eps, th, th_d in ((EPS_LAB, 0.3, 0.1), (EPS_LAB, -0.5, -0.2), (-EPS_LAB, 0.3, 0.1)):
        values = {names[n]: v for n, v in (("epsilon", eps), ("Omega2", 0.53), ("J_ratio", 1.0),
                                            (r"\theta_c^{(0)}", th), (r"\theta_c^{(1)}", th_d))
                  if n in names}
        assert set(values) == set(zd.jacobian.free_symbols)
        lam = np.linalg.eigvals(np.array(zd.jacobian.subs(values), dtype=float))
        assert np.prod(lam).real == pytest.approx(-0.53 * math.cos(th) / eps, rel=1e-9)
        if eps > 0:
            assert np.all(np.isreal(lam)) and lam.real.min() < 0 < lam.real.max()
        else:
            assert np.all(np.sign(lam.real) == np.sign(np.trace(np.array(
                zd.jacobian.subs(values), dtype=float))))
