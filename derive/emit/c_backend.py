"""C backends: double and single precision from one walked algorithm and one printer.

Both get the same jinja2 API wrapper and header. Each function goes to its own
source file so firmware links only what it calls; nothing in it but the API
function has external linkage (no helper goes through a PLT in a shared library).
"""
from __future__ import annotations

import re
import zlib
from dataclasses import replace

from derive.emit.algorithm import Algorithm, walk
from heli3dof.cli import version
from derive.emit.fast_path import conditions_first, fast, shared_calls, without
from derive.emit.config import DEFAULT_PREFIX, CConfig, EmitConstants, c_configs
from derive.emit.spec import FunctionSpec
from derive.emit.param_check import c_kernel_spec, c_rule, families
from derive.emit.printers import c_printer, flags, name, render
from derive.emit.render import render_template


def _signature(spec: FunctionSpec, cfg: CConfig, status: dict[str, int]) -> dict:
    """Names, sizes and possible status codes the templates need for one function."""
    bits = sorted({b for b, _ in c_kernel_spec(spec)[0].flags})   # what a call can return
    names = {v: k for k, v in status.items()}
    statuses = ["E_NULL", "E_NONFINITE"] + [names[b] for b in bits] + ["E_OVERFLOW"]
    return {**spec.describe(), "name": cfg.prefix + spec.name,
            "statuses": [cfg.macro + s for s in statuses]}


def _kernels(spec: FunctionSpec, alg: Algorithm) -> tuple[Algorithm, Algorithm | None]:
    """What both precisions print: the algorithm with the per-call parameter tests instead
    of the range rule (that is the family's params_check: derive/emit/param_check.py) and
    the fast path cut from it (derive/emit/fast_path.py; None where no guard selects)."""
    kernel_spec, ranges = c_kernel_spec(spec)
    if ranges:
        alg = walk(kernel_spec.kernel(), kernel_spec.status_bits)
    alg = alg.single_assignment()
    return alg, fast(alg)


def _body(spec: FunctionSpec, kernels: tuple, cfg: CConfig, status: dict[str, int]) -> dict:
    """Declarations, statements, the up-front probe and the parameter-range checks of one
    function in one precision.

    ``fast``: where a guard can fire, the statements with every status condition false
    (no select on the way), tried first: ``front`` (the conditions and what they need)
    before its one condition test, then the rest. ``lines`` (with the guards) run only
    when a condition or the probe fires; ``passed`` are the fast path's libm calls it
    receives. ``param_front``: the first lines, after which an invalid parameter
    (``E_PARAM``: the outputs are 0) skips the rest of the work.
    """
    alg, falg = kernels
    macros = {v: cfg.macro + k for k, v in status.items()}
    pr = c_printer(spec.arg_names, cfg.literal, cfg.suffix)
    fast_body, passed = None, ()
    if falg is not None:
        passed = shared_calls(falg)
        falg, n_front = conditions_first(_renamed(falg, "f"),
                                         also=tuple(("f" + r[0], r[1]) for r in passed))
        # where the other conditions need a division, the parameter condition goes
        # before it (with the libm calls the general path is passed): a zero length,
        # inertia or gain reaches no division (the front keeps its size: it holds these)
        n_param = 0
        if any(_divides(st) for st in falg.stmts[:n_front]):
            falg, n_param = conditions_first(falg, (8,), also=tuple(
                ("f" + r[0], r[1]) for r in passed))
        bits = [b if n_param else 0 for b, _ in flags(falg)]   # 8: tested first
        lines, conds = _conditions_inline(render(falg, pr), [c for _, c in flags(falg)])
        inlined = [not re.fullmatch(r"\w+", c) for c in conds]
        n_front -= sum(inlined)
        n_param -= sum(i for b, i in zip(bits, inlined) if b == 8)
        used = set(re.findall(r"\w+", "\n".join(lines)))     # the words the lines name
        fast_body = {"param_front": lines[:n_param], "front": lines[n_param:n_front],
                     "lines": lines[n_front:],
                     "param_flags": [c for b, c in zip(bits, conds) if b == 8],
                     "flags": [c for b, c in zip(bits, conds) if b != 8],
                     "passed": [name(("f" + r[0], r[1])) for r in passed],
                     "decl": {space: [name(r) for r in falg.names if r[0] == "f" + space
                                      and name(r) in used]
                              for space in "wrb"}}
        alg = without(alg, passed)
    param = macros.get(8)
    alg, n_param = conditions_first(alg, (8,)) if any(
        s.kind == "flag" and s.target[1] == 8 for s in alg.stmts) else (alg, 0)
    all_flags = [(macros[bit], cond) for bit, cond in flags(alg)]
    return {"lines": render(alg, pr), "param_front": n_param,
            "decl": {space: [name(r) for r in alg.names if r[0] == space] for space in "wrb"},
            "fast": fast_body, "passed": [name(r) for r in passed],
            "results": [f"res_[{j}]" for j in range(len(spec.result))],
            "flags": [f for f in all_flags if not (n_param and f[0] == param)],
            "param": next((c for m, c in all_flags if n_param and m == param), None),
            "absorbed": [f"{spec.arg_names[i]}[{j}]" for i, j in alg.absorbed]}


def _abi(sigs: list[dict], checks: list[dict], status: dict[str, int]) -> int:
    """CRC-32 of every function's name and argument sizes and the status bits."""
    parts = [f"{s['name']}({','.join(str(a['size']) for a in s['inputs'])};"
             f"{','.join(str(o['size']) for o in s['outputs'])})" for s in sigs]
    parts += [f"{c['name']}({c['size']})" for c in checks]
    parts += [f"{k}={v}" for k, v in sorted(status.items())]
    return zlib.crc32("\n".join(parts).encode())


def _divides(st) -> bool:
    """A statement that divides (a reciprocal, or a quotient)."""
    return st.kind == "recip" or (st.kind == "binary" and st.op == "/")


def _conditions_inline(lines: list[str], conds: list[str]) -> tuple[list[str], list[str]]:
    """The fast path's status conditions written into its one test (``fb89 = (a<b);``
    dropped, ``(a<b)`` in the test): a compiler then branches on each comparison instead
    of storing it in a register first (setcc, test: two instructions a condition)."""
    defs = {}
    for line in lines:
        m = re.fullmatch(r"(\w+) = (.*);", line)
        if m and m.group(1) in conds:
            defs[m.group(1)] = m.group(2)
    used = [c for c in defs if any(re.search(rf"\b{c}\b", ln) for ln in lines
                                   if not ln.startswith(c + " = "))]
    defs = {c: e for c, e in defs.items() if c not in used}
    return ([ln for ln in lines if ln.split(" = ")[0] not in defs],
            [defs.get(c, c) for c in conds])


def _renamed(alg: Algorithm, prefix: str) -> Algorithm:
    """``alg`` with every slot name prefixed (``w3`` -> ``fw3``), to sit beside another."""
    def ren(ref):
        return (prefix + ref[0], ref[1]) if ref[0] in ("w", "r", "b") else ref

    stmts = tuple(replace(s, target=ren(s.target), args=tuple(map(ren, s.args)))
                  for s in alg.stmts)
    return replace(alg, stmts=stmts, names=tuple(map(ren, alg.names)))


def emit_c(specs: list[FunctionSpec], algorithms: list[Algorithm], constants: EmitConstants,
           prefix: str = DEFAULT_PREFIX) -> dict[str, str]:
    """All C files: ``{relative path: text}``, every name prefixed with ``prefix``.

    Args:
        specs: The emitted functions.
        algorithms: Their walked algorithms (derive.emit.algorithm.walk), same order.
        constants: The contract's constants (status bits, guards, limits, lab values).
        prefix: Prefix of every C symbol, macro, include guard and header name.
    """
    files: dict[str, str] = {}
    kernels = [_kernels(s, a) for s, a in zip(specs, algorithms)]
    status = dict(constants.status)
    fams = families(specs)
    for cfg in c_configs(prefix):
        sigs = [_signature(s, cfg, status) for s in specs]
        common = {"cfg": cfg, "kind": cfg.kind, **constants.printed(cfg.literal)}
        checks = [{"name": cfg.prefix + f.name, "size": f.size, "members":
                   [cfg.prefix + m for m in f.members], "rule": c_rule(f, cfg.literal)}
                  for f in fams]
        files[f"c/{cfg.header}"] = render_template("c_header.h.j2", functions=sigs,
                                                   checks=checks, version=version(),
                                                   abi=_abi(sigs, checks, status), **common)
        for check in checks:
            files[f"c/{check['name']}.c"] = render_template("c_params_check.c.j2",
                                                            check=check, **common)
        for spec, kern, sig in zip(specs, kernels, sigs):
            body = _body(spec, kern, cfg, status)
            files[f"c/{sig['name']}.c"] = render_template(
                "c_function.c.j2", fn=sig, body=body, **common)
    return files
