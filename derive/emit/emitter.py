"""Everything under generated/ from one derivation: C, Python, CasADi files, report."""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

from derive.calculus import is_zero, simplification
from derive.emit.algorithm import walk
from derive.emit.antiwindup_spec import integral_antiwindup_spec
from derive.lab_sizes import sizes
from derive.emit.c_backend import emit_c
from derive.emit.comparison_specs import (dynext_controller_spec, dynext_init_spec, dynext_params,
                                          integral_controller_spec)
from derive.emit.config import DEFAULT_PREFIX, EmitConstants
from derive.emit.files import Files
from derive.emit.contract import DEFAULT_FLOORS, PARAM_LIMITS, STATUS, Floors, status_doc
from derive.emit.functions import (baseline_spec, controller_spec, flat_outputs_spec,
                                   normal_form_spec, plant_spec, printed_controller_spec)
from derive.emit.jacobian_functions import controller_jacobian_spec, plant_jacobian_specs
from derive.emit.self_test import emit as emit_self_test
from derive.emit.python_backend import emit_python, serialize_casadi
from derive.emit.render import render_template
from derive.emit.spec import FunctionSpec
from derive.emit.thrust_functions import inputs_from_thrusts_spec, thrusts_spec
from derive.emit.regressor_functions import regressor_constants, regressor_spec
from derive.emit.rig_functions import rig_constants, rig_specs
from derive.physical import (DEFINITIONS, INPUTS, LAB_HELICOPTER, lab_physical, plant_parameters,
                             thrusts)
from derive.pipeline import Derivation, NotDerived, timed
from derive.report import build_report
from derive.report_comparison import comparison_context
from derive.symbols import latex, plain_name
from derive.units import unit_or_unknown


def emit_constants(divisor: str = "thb_c'' + Omega2", floors: Floors = DEFAULT_FLOORS,
                   regressor=None) -> EmitConstants:
    """The contract's constants for every backend (derive.emit.contract, derive.physical);
    ``divisor`` names the plant's guarded divisor of Eq. 58, ``floors`` the guards' floors,
    ``regressor`` (a :class:`derive.regressor.Regressor`) adds its group names."""
    rig = rig_constants()
    if regressor is not None:
        extra = regressor_constants(regressor)
        rig = {k: {**rig[k], **extra[k]} for k in rig}
    return EmitConstants(status=STATUS, status_doc=status_doc(divisor), cos_phi_min=floors.cos_phi,
                         a_min=floors.a, ubar_min=floors.ubar, param_limits=PARAM_LIMITS,
                         lab_physical=lab_physical(), divisor=divisor, **rig)


def specs_for(d: Derivation, floors: Floors = DEFAULT_FLOORS) -> list[FunctionSpec]:
    """The contract's functions, in header order (the printed law for the paper's plant only),
    then the Jacobians for linearization, the thrust maps, the rig's functions (estimators,
    command generator, voltages) and the comparison controllers (those that exist for
    the plant).

    Each result of ``d`` is read here, once, and each builder gets what it needs; the
    controller's and the plant's functions are built once and the others derived from them.
    The guarded laws use ``floors`` (the controller's Jacobian and the integral law inherit
    the controller's).
    """
    plant, ctl = d.plant, d.controller
    x, p = plant.x, ctl.p                   # the state and the parameter symbols
    control, field = controller_spec(ctl, floors), plant_spec(plant, p)
    specs = [control, field, flat_outputs_spec(x, p, d.flat_outputs),
             normal_form_spec(x, p, d.normal_form), baseline_spec(x, p, d.normal_form)]
    if plant.name == "paper":
        specs.append(printed_controller_spec(ctl, floors))
    specs += plant_jacobian_specs(field) + [controller_jacobian_spec(control)]
    specs += [thrusts_spec(), inputs_from_thrusts_spec()]
    specs += rig_specs(plant, p)
    if not isinstance(d.regressor, NotDerived):
        specs.append(regressor_spec(d.regressor))
    if not isinstance(d.dynext_law, NotDerived):
        p_dx = dynext_params(plant.params)
        specs += [dynext_controller_spec(x, p_dx, d.dynext_law, floors),
                  dynext_init_spec(x, p_dx, d.dynext_law, floors)]
    if not isinstance(d.integral_law, NotDerived):
        integral = integral_controller_spec(control, d.integral_law)
        specs.append(integral)
        if not isinstance(d.integral_antiwindup, NotDerived):
            specs.append(integral_antiwindup_spec(integral, d.integral_antiwindup))
    return specs


def algorithms_for(specs) -> list:
    """Each function's kernel walked for the printers (derive.emit.algorithm)."""
    return [walk(s.kernel(), s.status_bits) for s in specs]


def report_text(d: Derivation, p_names: tuple[str, ...]) -> str:
    """generated/DERIVATION.md: every result of ``d`` (the report is the derivation's)."""
    nf, de, lc = d.normal_form, d.eps0_extension, d.lie_chain
    return render_template(
        "DERIVATION.md.j2", plant=d.plant.name, entries=build_report(d),
        nf_b=latex(nf.decoupling), nf_det=latex(nf.decoupling.det().simplify()),
        zd_eigs=", ".join(latex(v) for v in d.zero_dynamics.eigenvalues),
        zd_cases=d.zero_dynamics.classification,
        de_b0=latex(de.decoupling_eps0), de_det=latex(de.determinant),
        de_rel=de.relative_degree, de_dim=de.dimension,
        lglf=[latex(v) for v in lc.lglf], rel=lc.relative_degree,
        gravity=latex(d.flat_outputs.gravity),
        gain=[] if lc.general else [(latex(k), latex(v)) for k, v in lc.gain],
        general=lc.general, order=d.order,
        slow=latex(d.two_timescale.slow_psib_dd) if sp.count_ops(d.two_timescale.slow_psib_dd) < 400 else "",
        neglected=[dict(step=n.step, what=n.what, order=n.order, how=n.how,
                        leading=latex(n.leading) if sp.count_ops(n.leading) < 400 else
                        r"\text{(large: see derive.neglect records)}",
                        size="" if n.size is None else f"{n.size:.2g}",
                        hover=_vanishes_at_hover(n, d.plant))
                   for n in sizes(d.neglected, d.plant, d.two_timescale.slow_psib_dd)],
        physical=[(latex(k), latex(v)) for k, v in (INPUTS | DEFINITIONS).items()],
        thrusts=[(latex(k), latex(v)) for k, v in thrusts().items()],
        lab=[(latex(k), f"{v:.6g}", unit_or_unknown(str(k))) for k, v in LAB_HELICOPTER.items()],
        p_units=[(n, unit_or_unknown(n)) for n in p_names],
        lab_plant={k: f"{v:.6g}" for k, v in plant_parameters().items()},
        cmp=comparison_context(d), **_regressor_context(d))


def _regressor_context(d: Derivation) -> dict:
    """The report's table of parameter groups (or why there is none)."""
    if isinstance(d.regressor, NotDerived):
        return {"regressor": [], "regressor_missing": d.regressor.reason}
    rows = [(j, name, latex(g), ", ".join(f"`{plain_name(s)}`" for s in sorted(g.free_symbols, key=str)))
            for j, (name, g) in enumerate(zip(d.regressor.names, d.regressor.groups))]
    return {"regressor": rows, "regressor_missing": ""}


def _vanishes_at_hover(n, plant) -> str:
    """Whether a dropped u_d coefficient vanishes at hover (phi = 0): where the relative
    degree of the truncated flat output is not what the truncation suggests."""
    if not n.what.startswith("u_d coefficient"):
        return ""
    return "vanishes at phi = 0 (hover)" if is_zero(n.term.subs(plant.roll, 0)) else ""


def emit_all(d: Derivation, prefix: str = DEFAULT_PREFIX, log=None,
             floors: Floors = DEFAULT_FLOORS) -> Files:
    """``{path relative to generated/: content}`` for every generated file.

    Args:
        d: The derivation of one plant.
        prefix: Prefix of every C symbol, macro, include guard and header name.
        log: Receives one line per timed step.
        floors: The guards' floors (``--guard-floor``); the contract's by default.
    """
    with simplification(d.plant.light):          # as the derivation of that plant did
        return _emit_all(d, prefix, log, floors)


def _emit_all(d: Derivation, prefix: str, log, floors: Floors) -> Files:
    ctl = d.controller
    specs = specs_for(d, floors)
    constants = emit_constants(ctl.divisor_name, floors,
                               None if isinstance(d.regressor, NotDerived) else d.regressor)
    p_names = tuple(plain_name(s) for s in ctl.p)
    funcs = timed("CasADi SX functions (one translator)", lambda: [s.to_casadi() for s in specs], log)
    algs = timed("SX algorithms walked for the printers",
                 lambda: algorithms_for(specs), log)
    files: Files = {}
    files.update(timed("C double + float (printer)",
                       lambda: emit_c(specs, algs, constants, prefix), log))
    files.update(timed("Python NumPy module", lambda: emit_python(
        specs, algs, constants, plant_parameters(), f"{prefix}.h"), log))
    files.update(timed("float self-test vectors", lambda: emit_self_test(
        specs, files["__init__.py"], dict(constants.status), prefix), log))
    files.update(timed("CasADi serialized functions",
                       lambda: serialize_casadi(funcs, p_names, constants.divisor), log))
    files["DERIVATION.md"] = timed("derivation report", lambda: report_text(d, p_names), log)
    return files
