"""The report section on the comparison laws: dynamic extension (Remark 1) and integral action
(with its anti-windup rule)."""
from __future__ import annotations

import sympy as sp

from derive.pipeline import Derivation, NotDerived
from derive.symbols import latex

_NAMES = {"z_{th}": r"z_{\theta}", r"ki_{\psi}": r"k_{I\psi}", "ki_{th}": r"k_{I\theta}",
          "v_{th}": r"v_{\theta}",
          r"u_{s applied}": r"u_{a,s}", r"u_{d applied}": r"u_{a,d}", r"\Omega_{2 plant}": r"\Omega^2_{plant}"}


def _latex(expr: sp.Basic) -> str:
    """LaTeX with the comparison laws' own symbols named."""
    out = latex(expr)
    for plain, tex in _NAMES.items():
        out = out.replace(plain, tex)
    return out


def _dynext(dx) -> dict:
    return {"rel": dx.relative_degree, "chains": [_latex(c[4]) for c in dx.chains],
            "decoupling": _latex(dx.decoupling), "det": _latex(dx.determinant),
            "singular": _latex(dx.singular),
            "w": _latex(dx.inputs[0]), "u_d": _latex(dx.inputs[1]), "u_s": _latex(dx.u_s),
            "v": [_latex(v) for v in dx.v], "polys": [_latex(p) for p in dx.char_polys],
            "init": [_latex(v) for v in dx.init]}


def _integral(ia) -> dict:
    return {"z_dot": [_latex(v) for v in ia.z_dot], "ebar0": _latex(ia.ebar0),
            "v1": _latex(ia.v1), "v2": _latex(ia.v2),
            "fast": _latex(sp.Matrix(ia.fast)), "slow": _latex(sp.Matrix(ia.slow)),
            "polys": [_latex(p) for p in ia.char_polys]}


def _antiwindup(aw) -> dict:
    return {"du_dz": _latex(aw.du_dz), "push": [_latex(v) for v in aw.push]}


def _offsets(off) -> dict:
    return {"phi": _latex(off.phi), "plain": [_latex(v) for v in off.plain],
            "integral": [_latex(v) for v in off.integral], "z": [_latex(v) for v in off.z]}


def comparison_context(d: Derivation) -> dict:
    """Template variables of the DERIVATION.md section "Comparison laws".

    Each part is ``{"missing": reason}`` where the step does not exist for the plant.
    """
    return {key: {"missing": r.reason} if isinstance(r, NotDerived) else fn(r)
            for key, r, fn in (("dx", d.dynext_law, _dynext), ("ia", d.integral_law, _integral),
                               ("off", d.integral_offsets, _offsets),
                               ("aw", d.integral_antiwindup, _antiwindup))}
