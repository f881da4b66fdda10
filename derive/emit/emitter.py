"""Everything under generated/ from one derivation: C, Python, CasADi files, report."""
from __future__ import annotations

from dataclasses import replace

from derive.emit.algorithm import walk
from derive.emit.c_backend import DEFAULT_PREFIX, emit_c
from derive.emit.comparison_specs import (dynext_controller_spec, dynext_init_spec,
                                          integral_controller_spec)
from derive.emit.files import Files
from derive.emit.jacobian_functions import controller_jacobian_spec, plant_jacobian_specs
from derive.emit.thrust_functions import inputs_from_thrusts_spec, thrusts_spec
from derive.emit.functions import (baseline_spec, controller_spec, flat_outputs_spec,
                                   normal_form_spec, plant_spec, printed_controller_spec)
from derive.emit.python_backend import emit_python, serialize_casadi
from derive.emit.render import render_template
from derive.physical import DEFINITIONS, INPUTS, LAB_HELICOPTER, plant_parameters, thrusts
from derive.pipeline import Derivation, NotDerived, timed
from derive.report import build_report
from derive.report_comparison import comparison_context
from derive.symbols import latex, plain_name
from derive.units import unit_or_unknown


def specs_for(d: Derivation):
    """The contract's functions, in header order (the printed law for the paper's plant only),
    then the Jacobians for linearization, the thrust maps and the comparison controllers
    (those that exist for the plant)."""
    specs = [controller_spec(d.controller), plant_spec(d.plant), flat_outputs_spec(d.plant, d.flat_outputs),
             normal_form_spec(d.plant, d.normal_form), baseline_spec(d.plant, d.normal_form)]
    if d.plant.name == "paper":
        specs.append(printed_controller_spec(d.controller))
    specs += plant_jacobian_specs(d.plant) + [controller_jacobian_spec(d.controller)]
    specs += [thrusts_spec(), inputs_from_thrusts_spec()]
    if not isinstance(d.dynext_law, NotDerived):
        specs += [dynext_controller_spec(d.plant, d.dynext_law), dynext_init_spec(d.plant, d.dynext_law)]
    if not isinstance(d.integral_law, NotDerived):
        specs.append(integral_controller_spec(d.controller, d.integral_law))
    return specs


def algorithms_for(specs) -> list:
    """Each function's kernel walked for the printers (derive.emit.algorithm)."""
    return [walk(s.kernel(), s.status_bits) for s in specs]


def report_text(d: Derivation) -> str:
    """generated/DERIVATION.md."""
    return render_template(
        "DERIVATION.md.j2", plant=d.plant.name, entries=build_report(d),
        nf_b=latex(d.normal_form.decoupling), nf_det=latex(d.normal_form.decoupling.det().simplify()),
        zd_eigs=", ".join(latex(v) for v in d.zero_dynamics.eigenvalues), zd_cases=d.zero_dynamics.classification,
        de_b0=latex(d.eps0_extension.decoupling_eps0), de_det=latex(d.eps0_extension.determinant),
        de_rel=d.eps0_extension.relative_degree, de_dim=d.eps0_extension.dimension,
        lglf=[latex(v) for v in d.lie_chain.lglf], rel=d.lie_chain.relative_degree,
        gravity=latex(d.flat_outputs.gravity), gain=[(latex(k), latex(v)) for k, v in d.lie_chain.gain],
        neglected=[replace(n, leading=latex(n.leading)) for n in d.neglected],
        physical=[(latex(k), latex(v)) for k, v in (INPUTS | DEFINITIONS).items()],
        thrusts=[(latex(k), latex(v)) for k, v in thrusts().items()],
        lab=[(latex(k), f"{v:.6g}", unit_or_unknown(str(k))) for k, v in LAB_HELICOPTER.items()],
        p_units=[(n, unit_or_unknown(n)) for n in (plain_name(s) for s in d.controller.p)],
        lab_plant={k: f"{v:.6g}" for k, v in plant_parameters().items()},
        cmp=comparison_context(d))


def emit_all(d: Derivation, prefix: str = DEFAULT_PREFIX, log=None) -> Files:
    """``{path relative to generated/: content}`` for every generated file.

    Args:
        d: The derivation of one plant.
        prefix: Prefix of every C symbol, macro, include guard and header name.
        log: Receives one line per timed step.
    """
    specs = specs_for(d)
    funcs = timed("CasADi SX functions (one translator)", lambda: [s.to_casadi() for s in specs], log)
    algs = timed("SX algorithms walked for the printers",
                 lambda: algorithms_for(specs), log)
    files: Files = {}
    files.update(timed("C double + float (printer)",
                       lambda: emit_c(specs, algs, prefix, d.controller.divisor_name), log))
    defaults = plant_parameters()
    files.update(timed("Python NumPy module",
                       lambda: emit_python(specs, algs, defaults, d.controller.divisor_name, f"{prefix}.h"), log))
    p_names = tuple(plain_name(s) for s in d.controller.p)
    files.update(timed("CasADi serialized functions",
                       lambda: serialize_casadi(funcs, p_names, d.controller.divisor_name), log))
    files["DERIVATION.md"] = timed("derivation report", lambda: report_text(d), log)
    return files
