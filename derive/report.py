"""The derivation report: each derived result beside the printed equation, with a verdict.

Verdicts: ``same`` (the residual against the printed equation simplifies to
zero), ``same after OCR repair`` (the scan is garbled, the repaired reading
agrees), ``differs (paper error)`` (a residual survives the repair; the note
says why the derived form is right), ``differs (other plant)`` (the derivation is
of another plant than Eqs. 1-3), ``definition`` / ``restatement``.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

from derive.calculus import at_angle, is_zero, simplify
from derive.graph import tree_size
from derive.normal_form import E_SYMS, ETA_SYMS
from derive.pipeline import Derivation
from derive.printed import PRINTED, Printed
from derive.symbols import PHI, latex

Getter = Callable[[Derivation], sp.Basic]
#: Verdict of a residual that comes from the plant, not from the paper.
OTHER_PLANT = "differs (other plant)"


#: Eq. label -> (left-hand side in LaTeX, derived result).
DERIVED: dict[str, tuple[str, Getter]] = {
    "1": (r"\ddot\theta", lambda d: d.plant.acc(d.plant.outputs[1])),
    "2": (r"\ddot\psi", lambda d: d.plant.acc(d.plant.outputs[0])),
    "3": (r"\ddot\phi", lambda d: d.plant.acc(d.plant.roll)),
    "4": (r"(e_1, e_2, e_3, e_4, \eta_1, \eta_2)", lambda d: sp.Matrix(d.normal_form.coords)),
    "5": (r"(u_s, u_d)", lambda d: sp.Matrix(d.normal_form.u_of_v)),
    "6": (r"(v_1, v_2)", lambda d: sp.Matrix(d.normal_form.v_of_u)),
    "7-8": (r"(\dot e_1, \dot e_2, \dot e_3, \dot e_4)",
            lambda d: sp.Matrix([d.normal_form.dynamics[e] for e in E_SYMS])),
    "9a": (r"\dot\eta_1", lambda d: d.normal_form.dynamics[ETA_SYMS[0]]),
    "9b": (r"\dot\eta_2", lambda d: d.normal_form.dynamics[ETA_SYMS[1]]),
    "10": (r"\ddot\eta_1", lambda d: d.zero_dynamics.eta1_dd),
    "11": (r"\bar\psi", lambda d: d.flat_outputs.psib),
    "12": (r"\bar\theta", lambda d: d.flat_outputs.thb),
    "13": (r"\bar u_s", lambda d: d.flat_outputs.ubar_s),
    "14": (r"\ddot{\bar\theta}", lambda d: d.flat_outputs.thb_dd),
    "15": (r"\ddot{\bar\psi}", lambda d: d.flat_outputs.psib_dd),
    "16": (r"\ddot\phi", lambda d: d.flat_outputs.phi_dd),
    "17": (r"\bar u_s", lambda d: d.two_timescale.ubar_s),
    "18-20": (r"v_1", lambda d: d.two_timescale.v1),
    "21-22": (r"(\varepsilon_1\dot{\bar e}_1, \varepsilon_1\dot{\bar e}_2)",
              lambda d: sp.Matrix(d.two_timescale.fast)),
    "23": (r"\ddot{\bar\psi}", lambda d: d.two_timescale.psib_dd),
    "25": (r"\ddot{\bar\psi}", lambda d: d.two_timescale.slow_psib_dd),
    "24, 26": (r"\ddot\phi", lambda d: d.two_timescale.phi_dd),
    "27": (r"\dddot{\bar\psi} = L_f^3 h", lambda d: d.lie_chain.lf[3]),
    "28": (r"\bar\psi^{(4)} = L_f^4 h + L_g L_f^3 h\, u_d", lambda d: d.lie_chain.psib_4),
    "29": (r"u_d", lambda d: d.lie_chain.u_d),
    "30": (r"v_2", lambda d: d.lie_chain.v2),
    "31": (r"\det(sI - A_{cl})", lambda d: d.lie_chain.char_poly),
    "32-35": (r"(\bar e_3, \ldots, \bar e_6)", lambda d: sp.Matrix(d.closed_loop.errors)),
    "36-39": (r"(\dot{\bar e}_3, \ldots, \dot{\bar e}_6)", lambda d: sp.Matrix(d.closed_loop.dynamics)),
    "40-41": (r"(\bar e_3, \bar e_4)", lambda d: sp.Matrix(d.closed_loop.errors[:2])),
    "42": (r"\bar e_5", lambda d: d.closed_loop.errors[2]),
    "43": (r"\bar e_6", lambda d: d.closed_loop.errors[3]),
    "44": (r"u_d", lambda d: d.lie_chain.u_d),
    "45": (r"v_2", lambda d: d.lie_chain.v2),
    "46-47": (r"(\bar\psi, \dot{\bar\psi})",
              lambda d: sp.Matrix([d.closed_loop.inverse[z] for z in d.lie_chain.z[:2]])),
    "48": (r"\phi", lambda d: d.closed_loop.inverse[d.lie_chain.z[2]]),
    "49": (r"\dot\phi", lambda d: d.closed_loop.inverse[d.lie_chain.z[3]]),
    "R3": (r"\phi_{ss}", lambda d: d.closed_loop.phi_ss),
    "50-54": (r"\text{plant and flat outputs}",
              lambda d: sp.Matrix([d.flat_outputs.psib, d.flat_outputs.thb])),
    "55": (r"u_s", lambda d: d.flat_outputs.u_s_of_ubar),
    "56": (r"\bar u_s", lambda d: d.two_timescale.ubar_s),
    "57": (r"v_1", lambda d: d.two_timescale.v1_ebar),
    "58": (r"u_d", lambda d: d.lie_chain.u_d),
    "59": (r"v_2", lambda d: d.lie_chain.v2),
    "60-65": (r"(\bar e_1, \bar e_2)", lambda d: sp.Matrix(d.two_timescale.ebar)),
    "66-71": (r"(\varepsilon_1\dot{\bar e}_1, \varepsilon_1\dot{\bar e}_2)",
              lambda d: sp.Matrix(d.two_timescale.fast)),
}


@dataclass(frozen=True)
class Entry:
    """One row of the report."""

    eq: str
    lhs: str
    derived: str
    printed: str
    verdict: str
    residual: str
    note: str


def _residual(derived: sp.Basic, printed: sp.Basic, d: Derivation, eq: str) -> sp.Basic:
    res = sp.Matrix(derived) - sp.Matrix(printed) if isinstance(derived, sp.MatrixBase) \
        else derived - printed
    if eq == "49":      # printed in terms of phi: evaluate at the derived Eq. 48
        res = at_angle(res, PHI, sp.tan(d.closed_loop.inverse[d.lie_chain.z[2]]))
    return res


def _zero(res: sp.Basic) -> bool:
    return all(is_zero(r) for r in (res if isinstance(res, sp.MatrixBase) else [res]))


def compare(p: Printed, d: Derivation) -> Entry:
    """Compare one printed equation with its derived counterpart.

    For a plant other than the paper's, a residual is the plant's difference, not
    a paper error: the verdict says so and the residual is not printed.
    """
    lhs, get = DERIVED[p.eq]
    try:
        derived = get(d)
    except KeyError:                    # the state inverse of a general slow model
        return Entry(p.eq, lhs, r"\text{implicit}", p.latex, "not derived (implicit for this plant)",
                     "", "the slow model is not -a tan(phi): Eq. 48 has no closed form")
    if derived is sp.nan or (isinstance(derived, sp.MatrixBase) and derived.has(sp.nan)):
        return Entry(p.eq, lhs, r"\text{implicit}", p.latex, "not derived (implicit for this plant)",
                     "", "the slow model is not -a tan(phi): no closed form")
    residual, res = "", None
    if p.same_as:
        verdict = "restatement"
    elif p.as_read is not None and _zero(_residual(derived, p.as_read, d, p.eq)):
        verdict = "same"
    elif p.repaired is not None:
        res = _residual(derived, p.repaired, d, p.eq)
        verdict = "same after OCR repair" if _zero(res) else "differs (paper error)"
        res = None if _zero(res) else res
    elif p.as_read is not None:
        res = _residual(derived, p.as_read, d, p.eq)
        verdict = "differs (paper error)"
    else:
        verdict = "definition" if "definition" in p.note or "design" in p.note else "input"
    note = p.note
    if res is not None and d.plant.name != "paper":
        verdict = OTHER_PLANT
        note = "this plant differs from the paper's Eqs. 1-3" + (f"; on the paper's plant: {note}"
                                                                 if note else "")
    elif res is not None:
        residual = latex(simplify(res))
    return Entry(p.eq, lhs, _shown(derived), p.latex, verdict, residual, note)


#: Derived results larger than this (tree nodes) are not printed in the report.
MAX_PRINTED = 20000


def _shown(derived: sp.Basic) -> str:
    """LaTeX of ``derived``, or a note of its size where it is too large to print (the Lie
    chain of a light plant: a graph of few distinct subexpressions, a huge tree)."""
    parts = derived if isinstance(derived, sp.MatrixBase) else [derived]
    size = sum(tree_size(sp.sympify(e)) for e in parts)
    if size <= MAX_PRINTED:
        return latex(derived)
    return rf"\text{{(large: {size:.2g} nodes as a tree; see the emitted code)}}"


def build_report(d: Derivation) -> list[Entry]:
    """All rows, in paper order."""
    return [compare(p, d) for p in PRINTED]

