"""Python backend: each walked SX algorithm twice, as NumPy over chunks of rows and as
plain-float Python for one state (the same statements, so the same IEEE operations).

The emitted package imports neither CasADi nor SymPy; CasADi users get the
same functions serialized next to it (``generated/casadi/*.casadi``).
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import casadi as ca

from derive.emit.algorithm import Algorithm, walk
from derive.emit.config import EmitConstants
from derive.emit.param_check import RANGE_BIT, c_kernel_spec, families, python_kernel_spec
from derive.emit.param_ranges import ParamRange
from derive.emit.printers import numpy_printer, python_scalar_printer, render
from derive.emit.render import render_template
from derive.emit.spec import FunctionSpec
from derive.units import unit_or_unknown


def _rule(ranges: tuple[ParamRange, ...]) -> str | None:
    """The range rule of a chunked kernel as the template's ``_obeys`` reads it: the
    argument (``p``: split_p keeps no other), then (rows of its transposed block, lo,
    lo open, hi) per range."""
    if not ranges:
        return None
    parts = []
    for r in ranges:
        e = r.entries
        rows = f"slice({e[0]}, {e[-1] + 1})" if e == tuple(range(e[0], e[-1] + 1)) else repr(list(e))
        parts.append(f"({rows}, {float(r.lo)!r}, {bool(r.lo_open)!r}, {float(r.hi)!r})")
    return f"({ranges[0].arg}, ({', '.join(parts)},))"


def _kernels(spec: FunctionSpec, alg: Algorithm) -> dict:
    """Both renderings of ``spec`` and the buffer counts of the chunked one.

    Where ``spec`` has a range rule (derive/emit/param_check.py), the plain-float kernel
    sets RANGE_BIT where it fails; the chunked one is the C kernel (the per-call tests
    only) and the rule is tested on each pass's block of ``p``, one min and one max per
    range (:func:`_rule`), not row by row.
    """
    kernel_spec = python_kernel_spec(spec)
    scalar_alg = chunk_alg = alg
    rule = None
    if kernel_spec is not spec:
        scalar_alg = walk(kernel_spec.kernel(), kernel_spec.status_bits)
        c_spec, ranges = c_kernel_spec(spec)
        chunk_alg = walk(c_spec.kernel(), c_spec.status_bits)
        rule = _rule(ranges)
    names = spec.arg_names
    count = {s: 1 + max((i for sp, i in chunk_alg.names if sp == s), default=-1) for s in "wbr"}
    return {"lines": render(chunk_alg, numpy_printer(names)),
            "scalar": render(scalar_alg.single_assignment(), python_scalar_printer(names),
                             inline=True),
            "buffers": (count["w"], count["b"], count["r"]),
            "absorbed": [f"{names[i]}[{j}]" for i, j in scalar_alg.absorbed],
            "absorbed_columns": [tuple(j for i2, j in chunk_alg.absorbed if i2 == i)
                                 for i in range(len(names))],
            "rule": rule}


def emit_python(specs: list[FunctionSpec], algorithms: list[Algorithm], constants: EmitConstants,
                defaults: dict[str, float], header: str = "heli3dof.h") -> dict[str, str]:
    """``generated/__init__.py``: validated API over the rendered kernels.

    Args:
        specs: The emitted functions.
        algorithms: Their walked algorithms (derive.emit.algorithm.walk), same order.
        constants: The contract's constants (status bits, guards, limits, lab values).
        defaults: Plant parameters of the documented lab helicopter (derive.physical).
        header: Name of the double-precision C header emitted beside it.
    """
    fns = [{**spec.describe(), **_kernels(spec, alg)} for spec, alg in zip(specs, algorithms)]
    p_arg = next(a for a in fns[0]["inputs"] if a["name"] == "p")
    checks = [{"name": f.name, "size": f.size, "members": list(f.members),
               "ranges": [(list(r.entries), r.lo, r.lo_open, r.hi) for r in f.ranges]}
              for f in families(specs)]
    text = render_template("python_module.py.j2", functions=fns, header=header,
                           checks=checks, range_bit=RANGE_BIT,
                           p_names=p_arg["entries"], p_labels=p_arg["labels"],
                           p_units={n: unit_or_unknown(n) for n in p_arg["entries"]},
                           divisor=constants.divisor, **constants.printed(repr),
                           defaults={k: repr(v) for k, v in sorted(defaults.items())})
    return {"__init__.py": text}


def _saved(f: ca.Function) -> bytes:
    """What ``f.save`` writes: the file format ``casadi.Function.load`` reads back.

    (``f.serialize()`` gives the string format, which ``Function.load`` rejects.)
    """
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "f.casadi"
        f.save(str(path))
        return path.read_bytes()


#: Example values of the entries of ``p`` in the README's code (the paper's units).
EXAMPLE_P = {"epsilon": 0.05, "Omega2": 1.3, "omega2": 2.0, "J_ratio": 1.0, "eps1": 0.2,
             "k1": 1, "k2": 2, "k3": 1, "k4": 4, "k5": 6, "k6": 4}


def serialize_casadi(functions: list[ca.Function], p_names: tuple[str, ...] = (),
                     divisor: str = "thb_c'' + Omega2") -> dict[str, str | bytes]:
    """CasADi-saved functions, one file each (``casadi.Function.load``), and their index.

    Args:
        functions: The emitted functions.
        p_names: Entries of the controller's ``p`` (the README's example call).
        divisor: The guarded divisor of Eq. 58, in words (documentation).
    """
    files: dict[str, str | bytes] = {f"casadi/{f.name()}.casadi": _saved(f) for f in functions}
    rows = [{"name": f.name(),
             "inputs": ", ".join(f"{f.name_in(i)}[{f.size1_in(i)}]" for i in range(f.n_in())),
             "outputs": ", ".join(f"{f.name_out(i)}[{f.size1_out(i)}]" for i in range(f.n_out()))}
            for f in functions]
    files["casadi/README.md"] = render_template(
        "casadi_README.md.j2", functions=rows, casadi_version=ca.__version__, divisor=divisor,
        p_names=", ".join(p_names), p_example=", ".join(repr(EXAMPLE_P.get(n, 1.0)) for n in p_names))
    return files
