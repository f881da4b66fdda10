"""The published-type rig ``quanser_full`` (travel inertia falling with the pitch, viscous
friction, roll pendulum): its emitted law, C and NumPy, in closed loop on the rig's equations typed below.

The controller and flat outputs are derived once for the module, emitted into a folder
(NumPy module and C with prefix ``full``) and loaded as sim/model/rig.py's ``load_law``
does; the plant is integrated with DOP853 at rtol 1e-10 from the equations of DESIGN.md
typed here, independently of the derivation, with the C law in the loop (the NumPy law
is checked against it)::

    theta'' = u_s cos(phi) + eps u_d sin(phi) - Omega2 cos(theta)
              - (nu / J) sin(theta) cos(theta) psi'^2 - c_theta theta'
    psi''   = [J cos(theta) (-u_s sin(phi) + eps u_d cos(phi))
               + 2 nu sin(theta) cos(theta) theta' psi' - c_psi psi'] / (1 - nu sin^2 theta)
    phi''   = u_d - omega2 sin(phi)

``p`` is built by the module's ``P_NAMES``.
"""
from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from derive.controller import assemble_controller
from derive.emit.c_backend import emit_c
from derive.emit.emitter import algorithms_for, emit_constants
from derive.emit.functions import controller_spec, flat_outputs_spec
from derive.emit.python_backend import emit_python
from derive.flat_outputs import derive_flat_outputs
from derive.lie_chain import derive_lie_chain
from derive.model import quanser_full_plant
from derive.two_timescale import derive_two_timescale
from generated import LAB_HELICOPTER
from heli3dof.models import PlantParams
from sim.model.rig import load_law
from sim.model.scenarios import get_scenario
from studies.reference.cbuild import STRICT_FLOAT, build_shared

EPS_LAB, OMEGA2_LAB = LAB_HELICOPTER["epsilon"], LAB_HELICOPTER["Omega2"]
GAINS = [0.2, 1.0, 2.0, 1.0, 4.0, 6.0, 4.0]          # eps1, k1..k6
J, NU, C_TH, C_PSI, ROLL2 = 1.0, 0.9, 0.2, 0.1, 1.25
#: The emitted controller's size (instructions after CSE; about 6 800 today, 25 000+ before
#: the slow model was brought to one quotient per order of epsilon).
MAX_INSTRUCTIONS = 8000


@pytest.fixture(scope="module")
def emitted(tmp_path_factory):
    """The controller and flat outputs of quanser_full (default order), emitted into a folder:
    ``(folder, NumPy module, C controller, instructions of the controller kernel)``."""
    plant = quanser_full_plant()
    fo = derive_flat_outputs(plant)
    tt = derive_two_timescale(plant, fo)
    ctl = assemble_controller(plant, fo, tt, derive_lie_chain(plant, fo, tt))
    specs = [controller_spec(ctl), flat_outputs_spec(plant.x, ctl.p, fo)]
    algs = algorithms_for(specs)
    constants = emit_constants(ctl.divisor_name)
    folder = tmp_path_factory.mktemp("quanser_full")
    files = {**emit_python(specs, algs, constants, {}, "full.h"), **emit_c(specs, algs, constants, "full")}
    for name, text in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)
    c = folder / "c"
    lib = build_shared([c / "full_controller.c"], folder / "libfull.so",
                       ("-std=c99", "-Wall", "-Wextra", "-Werror"))
    build_shared([c / "full_f32_controller.c"], folder / "libfull_f32.so",
                 ("-std=c99", "-Wall", "-Wextra", "-Werror", *STRICT_FLOAT))
    fn = lib.full_controller
    fn.argtypes, fn.restype = [ctypes.c_void_p] * 4, ctypes.c_int
    return folder, load_law(folder), fn, specs[0].kernel().n_instructions()


def c_law(fn):
    """``u = law(x, ref, p)`` through the C controller (status 0 required)."""
    def law(x, ref, p):
        x, ref, p = (np.ascontiguousarray(a, dtype=np.float64) for a in (x, ref, p))
        u = np.zeros(2)
        status = fn(x.ctypes.data, ref.ctypes.data, p.ctypes.data, u.ctypes.data)
        assert status == 0, status
        return u
    return law


def p_of(module, eps, nu, c_th, c_psi, roll2):
    """``p`` by the module's ``P_NAMES``."""
    values = dict(epsilon=eps, Omega2=OMEGA2_LAB, J_ratio=J, nu=nu, c_theta=c_th, c_psi=c_psi,
                  omega2=roll2, **dict(zip(("eps1", "k1", "k2", "k3", "k4", "k5", "k6"), GAINS)))
    return np.array([values[n] for n in module.P_NAMES])


def full_xdot(x, u, eps, om2, j, nu, c_th, c_psi, roll2):
    """The rig's vector field, typed from the equations in the module docstring."""
    _, psi_d, th, th_d, ph, ph_d = x
    us, ud = u
    c, s, ct, st = math.cos(ph), math.sin(ph), math.cos(th), math.sin(th)
    psi_dd = (j * ct * (-us * s + eps * ud * c) + 2 * nu * st * ct * th_d * psi_d
              - c_psi * psi_d) / (1 - nu * st**2)
    th_dd = us * c + eps * ud * s - om2 * ct - nu / j * st * ct * psi_d**2 - c_th * th_d
    return [psi_d, psi_dd, th_d, th_dd, ph_d, ud - roll2 * s]


def start_on_reference(ref_fn, om2, j, nu, c_th, c_psi):
    """epsilon = 0: the state on the command (psi, theta on psib_c, thb_c) and the roll that
    gives psi'' = psib_c'' with theta'' = thb_c'' (typed from the equations above)."""
    def roll(t):
        r = ref_fn(t)
        psi_d, th, th_d = r[1], r[5], r[6]
        st, ct = math.sin(th), math.cos(th)
        us_c = r[7] + om2 * ct + nu / j * st * ct * psi_d**2 + c_th * th_d     # u_s cos(phi)
        num = 2 * nu * st * ct * th_d * psi_d - c_psi * psi_d - (1 - nu * st**2) * r[2]
        return math.atan(num / (j * ct * us_c))
    h = 1e-5
    r = ref_fn(0.0)
    return np.array([r[0], r[1], r[5], r[6], roll(0.0), (roll(h) - roll(-h)) / (2 * h)])


def run(emitted, eps, nu, c_th, c_psi, roll2, from_reference):
    """Max |psib - psib_c|, |thb - thb_c| (rad): over the run, or over its last 10 s of 40 s."""
    _, module, fn, _ = emitted
    law = c_law(fn)
    scen = get_scenario("sine", t_final=40.0)
    pp = PlantParams("rig", eps, OMEGA2_LAB)
    ref_fn = lambda t: scen.reference(t, pp)[0]  # noqa: E731
    p = p_of(module, eps, nu, c_th, c_psi, roll2)
    x0 = start_on_reference(ref_fn, OMEGA2_LAB, J, nu, c_th, c_psi) if from_reference else np.zeros(6)
    t_eval = np.linspace(0, 40, 801) if from_reference else np.linspace(30, 40, 401)
    sol = solve_ivp(lambda t, x: full_xdot(x, law(x, ref_fn(t), p), eps, OMEGA2_LAB,
                                           J, nu, c_th, c_psi, roll2),
                    (0, 40), x0, method="DOP853", t_eval=t_eval, rtol=1e-10, atol=1e-12)
    assert sol.success
    ref = scen.reference(sol.t, pp)
    psib = np.array([module.flat_outputs(x, p)[0] for x in sol.y.T])
    thb = sol.y[2] + eps * np.cos(sol.y[4])                          # typed: theta + eps cos(phi)
    return float(np.max(np.abs(psib - ref[:, 0]))), float(np.max(np.abs(thb - ref[:, 5])))


def test_law_is_small_and_c_matches_numpy(emitted):
    """The controller stays within a firmware's budget; the C gives the NumPy module's law."""
    _, module, fn, instructions = emitted
    assert instructions <= MAX_INSTRUCTIONS, instructions
    rng = np.random.default_rng(3)
    p = p_of(module, EPS_LAB, NU, C_TH, C_PSI, ROLL2)
    for _ in range(5):
        x = rng.uniform(-0.4, 0.4, 6)
        ref = np.concatenate([rng.uniform(-0.3, 0.3, 5), [0.3], rng.uniform(-0.1, 0.1, 4)])
        np.testing.assert_allclose(c_law(fn)(x, ref, p), module.controller(x, ref, p),
                                   rtol=1e-12, atol=1e-12)


def test_exact_at_epsilon_zero_with_friction_travel_inertia_and_pendulum(emitted):
    """epsilon = 0: nothing is dropped; from the reference, the flat outputs stay on their
    commands to the integrator's tolerance over the whole run."""
    e_psi, e_th = run(emitted, 0.0, NU, C_TH, C_PSI, ROLL2, from_reference=True)
    assert e_psi < 1e-8 and e_th < 1e-8, (e_psi, e_th)


def test_lab_epsilon_tracks_the_sine(emitted):
    """Lab epsilon, from rest: yaw error at most 1e-5 rad over the last 10 s of 40 s."""
    e_psi, e_th = run(emitted, EPS_LAB, NU, C_TH, C_PSI, ROLL2, from_reference=False)
    assert e_psi < 1e-5 and e_th < 1e-8, (e_psi, e_th)
