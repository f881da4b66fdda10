"""C backends: double and single precision from one walked algorithm and one printer.

Both get the same jinja2 API wrapper and header. Each function goes to its own
source file so firmware links only what it calls; nothing in it but the API
function has external linkage (no helper goes through a PLT in a shared library).
"""
from __future__ import annotations

import re
from dataclasses import replace

from derive.emit.algorithm import Algorithm, walk
from derive.emit.functions import (A_MIN, COS_PHI_MIN, PARAM_LIMITS, STATUS, UBAR_MIN, FunctionSpec,
                                    status_doc)
from derive.emit.param_ranges import ParamRange, c_range_checks, split_ranges
from derive.emit.printers import c_float_literal, c_printer, flags, name, render
from derive.emit.render import render_template
from derive.physical import lab_physical

#: The default prefix of every emitted C name (the contract's ``heli3dof_controller`` ...).
DEFAULT_PREFIX = "heli3dof"
_C_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def c_configs(prefix: str = DEFAULT_PREFIX) -> dict[str, dict]:
    """The two C configs for one plant: type, symbol prefix, header, guard, macros, literals.

    Every exported symbol, status macro and include guard carries ``prefix``
    (``PFX_controller``, ``PFX_f32_controller``, ``PFX_E_NONFINITE``, ``PFX_H``),
    so that the C of several plants links into one program.

    Raises:
        ValueError: If ``prefix`` is not a C identifier.
    """
    if not _C_IDENTIFIER.fullmatch(prefix):
        raise ValueError(f"prefix {prefix!r} is not a C identifier ([A-Za-z_][A-Za-z0-9_]*)")
    macro = prefix.upper() + "_"
    return {
        "double": {"real": "double", "prefix": prefix + "_", "header": prefix + ".h",
                   "literal": lambda v: repr(float(v)), "guard": macro + "H", "macro": macro},
        "float": {"real": "float", "prefix": prefix + "_f32_", "header": prefix + "_f32.h",
                  "literal": c_float_literal, "guard": macro + "F32_H", "macro": macro},
    }


def _signature(spec: FunctionSpec, cfg: dict) -> dict:
    """Names, sizes and possible status codes the templates need for one function."""
    bits = sorted({b for b, _ in spec.flags})
    names = {v: k for k, v in STATUS.items()}
    statuses = ["E_NULL", "E_NONFINITE"] + [names[b] for b in bits] + ["E_OVERFLOW"]
    return {**spec.describe(), "name": cfg["prefix"] + spec.name,
            "statuses": [cfg["macro"] + s for s in statuses]}


def _kernels(spec: FunctionSpec, alg: Algorithm
             ) -> tuple[Algorithm, Algorithm | None, tuple[ParamRange, ...]]:
    """What both precisions print: the algorithm without the parameter ranges (they leave
    the kernel: derive/emit/param_ranges.py), the fast path's algorithm (None where no guard
    can fire) and the ranges."""
    kernel_spec, ranges = split_ranges(spec)
    if ranges:
        alg = walk(kernel_spec.kernel(), kernel_spec.status_bits)
    fast_spec, falg = kernel_spec.flags_false(), None
    if fast_spec != kernel_spec:
        falg = _renamed(walk(fast_spec.kernel(), fast_spec.status_bits).single_assignment(), "f")
    return alg.single_assignment(), falg, ranges


def _body(spec: FunctionSpec, kernels: tuple, cfg: dict, suffix: str) -> dict:
    """Declarations, statements, the up-front probe and the parameter-range checks of one
    function in one precision.

    ``fast``: where a guard can fire, the statements once more with every status
    condition false (no select on the way), tried first; ``lines`` (with the guards)
    run only when a condition, the probe or a range filter fires.
    """
    alg, falg, ranges = kernels
    macros = {v: cfg["macro"] + k for k, v in STATUS.items()}
    pr = c_printer(spec.arg_names, cfg["literal"], suffix)
    decl = {space: [name(r) for r in alg.names if r[0] == space] for space in "wrb"}
    fast = None
    if falg is not None:
        fast = {"lines": render(falg, pr), "flags": [cond for _, cond in flags(falg)]}
        decl |= {"f" + space: [name(r) for r in falg.names if r[0] == "f" + space]
                 for space in "wrb"}
    return {"lines": render(alg, pr), "decl": decl, "fast": fast,
            "results": [f"res_[{j}]" for j in range(len(spec.result))],
            "flags": [(macros[bit], cond) for bit, cond in flags(alg)],
            # a NaN/Inf entry with a range fails its range filter, so the probe needs it not
            "absorbed": [f"{spec.arg_names[i]}[{j}]" for i, j in alg.absorbed
                         if not any(r.arg == i and j in r.entries for r in ranges)],
            "ranges": ranges and c_range_checks(ranges, spec.arg_names, cfg["real"], cfg["literal"])}


def _renamed(alg: Algorithm, prefix: str) -> Algorithm:
    """``alg`` with every slot name prefixed (``w3`` -> ``fw3``), to sit beside another."""
    def ren(ref):
        return (prefix + ref[0], ref[1]) if ref[0] in ("w", "r", "b") else ref

    stmts = tuple(replace(s, target=ren(s.target), args=tuple(map(ren, s.args)))
                  for s in alg.stmts)
    return replace(alg, stmts=stmts, names=tuple(map(ren, alg.names)))


def emit_c(specs: list[FunctionSpec], algorithms: list[Algorithm],
           prefix: str = DEFAULT_PREFIX, divisor: str = "thb_c'' + Omega2") -> dict[str, str]:
    """All C files: ``{relative path: text}``, every name prefixed with ``prefix``.

    ``divisor`` names the guarded divisor of Eq. 58 in the ``E_THRUST`` documentation.
    """
    files: dict[str, str] = {}
    kernels = [_kernels(s, a) for s, a in zip(specs, algorithms)]
    for kind, cfg in c_configs(prefix).items():
        sigs = [_signature(s, cfg) for s in specs]
        common = {"cfg": cfg, "kind": kind, "status": STATUS, "status_doc": status_doc(divisor),
                  "cos_phi_min": cfg["literal"](COS_PHI_MIN), "a_min": cfg["literal"](A_MIN),
                  "ubar_min": cfg["literal"](UBAR_MIN),
                  "limits": {k: cfg["literal"](v) for k, v in PARAM_LIMITS.items()},
                  "lab_physical": [cfg["literal"](v) for v in lab_physical()]}
        files[f"c/{cfg['header']}"] = render_template("c_header.h.j2", functions=sigs, **common)
        for spec, kern, sig in zip(specs, kernels, sigs):
            body = _body(spec, kern, cfg, "" if kind == "double" else "f")
            files[f"c/{sig['name']}.c"] = render_template(
                "c_function.c.j2", fn=sig, body=body, **common)
    return files
