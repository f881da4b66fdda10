"""The emitted functions: contract names, argument orders, guards and status flags.

Each :class:`FunctionSpec` is built from derivation results only and turned
into a CasADi function ``name(inputs...) -> (result, flags)`` by the one
translator. ``flags`` carries the law-specific status bits; the backends add
the non-finite checks around it.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import casadi as ca
import sympy as sp

from derive.controller import A_SAFE, C_SAFE, Controller
from derive.emit.translate import CopySign, to_casadi
from derive.model import Plant
from derive.normal_form import NormalForm
from derive.printed import PRINTED_U_D
from derive.flat_outputs import FlatOutputs
from derive.symbols import EPS, EPS1, K, PSI_C, THB_C, THETA_C, U_D, V1, V2, plain_name
from derive.units import labelled

#: Status bits, shared by every backend (C macros HELI3DOF_E_*, Python constants).
STATUS = {"OK": 0, "E_NONFINITE": 1, "E_COS_PHI": 2, "E_THRUST": 4, "E_PARAM": 8,
          "E_OVERFLOW": 16, "E_NULL": 32, "E_UBAR_S": 64, "E_THRUST_LIMIT": 128}
STATUS_DOC = {
    "OK": "valid result",
    "E_NONFINITE": "an input is NaN or Inf (returned alone); outputs set to 0",
    "E_COS_PHI": "|cos phi| < COS_PHI_MIN; law evaluated with cos phi replaced by "
                 "copysign(COS_PHI_MIN, cos phi) (the output jumps where cos phi changes sign)",
    "E_THRUST": "thb_c'' + Omega2 < A_MIN; law evaluated with A_MIN",
    "E_PARAM": "parameter outside its valid range (eps1 outside [EPS1_MIN, EPS1_MAX], a gain "
               "k outside (0, GAIN_MAX], epsilon = 0 where Eqs. 4-5 need it, or a physical "
               "length or inertia <= 0 or F_min > F_max; returned alone); outputs set to 0",
    "E_OVERFLOW": "the result overflowed; outputs set to 0",
    "E_NULL": "an argument pointer is NULL (returned alone); a non-NULL output is set to 0",
    "E_UBAR_S": "|ubar_s| < UBAR_MIN: the dynamic extension's decoupling matrix is singular; "
                "law evaluated with ubar_s = +-UBAR_MIN",
    "E_THRUST_LIMIT": "a rotor thrust is outside [F_min, F_max]; thrusts() returns it clamped",
}


def status_doc(divisor: str) -> dict[str, str]:
    """:data:`STATUS_DOC` with ``E_THRUST`` naming the plant's guarded divisor of Eq. 58."""
    return {**STATUS_DOC, "E_THRUST": f"{divisor} < A_MIN; law evaluated with A_MIN"}


#: |cos(phi)| below this is singular for Eqs. 56-58: the law uses +-COS_PHI_MIN instead.
COS_PHI_MIN = 1e-2
#: thb_c'' + Omega^2 below this (rad/s^2) is singular for Eq. 58: the law uses A_MIN instead.
A_MIN = 1e-2
#: |ubar_s| below this (rad/s^2) is singular for the dynamic extension: its law uses +-UBAR_MIN.
UBAR_MIN = 1e-2
#: Valid range of eps1 (s), the fast loop's timescale (Eqs. 18-20): k/eps1^2 and
#: k/eps1 neither overflow nor underflow in float or double for any gain in range, so
#: E_OVERFLOW is reported only when the inputs themselves are huge.
EPS1_MIN, EPS1_MAX = 1e-4, 1e4
#: Gains k1..k6 must lie in (0, GAIN_MAX]: positive coefficients are necessary for the
#: Hurwitz polynomials of Eqs. 21-22 and 31, and k/eps1^2 <= 1e20 stays far from overflow.
GAIN_MAX = 1e12
PARAM_LIMITS = {"EPS1_MIN": EPS1_MIN, "EPS1_MAX": EPS1_MAX, "GAIN_MAX": GAIN_MAX}
CMD = PSI_C[:3] + THETA_C[:3]       # original-output command (psi_c, psi_c', psi_c'', theta_c, ...)
Symbols = tuple[sp.Symbol, ...]


@dataclass(frozen=True)
class FunctionSpec:
    """One emitted function.

    Attributes:
        name: Contract name without prefix (``controller`` -> ``heli3dof_controller``).
        summary: One line for docstrings and the header, citing the paper.
        inputs: ``(argument name, symbols)`` in call order.
        output: ``(argument name, entry names)``.
        extra_outputs: Further outputs, same form (a controller's state derivative);
            ``result`` lists the entries of all outputs in order.
        steps: Ordered ``(symbol, expression)`` assignments.
        result: Output expressions in terms of inputs and step symbols.
        flags: ``(status bit, condition)`` pairs: the bit is set where the condition holds.
        param_rule: What ``E_PARAM`` means for this function (error messages, docs).
        shape: Matrix shape of a flattened (row-major) output; NumPy returns it reshaped.
        layout: Entry ``(i, j)`` of a matrix output, for the docs (``d u_i / d x_j``).
        notes: Extra documentation lines (e.g. which error polynomial a gain belongs to).
    """

    name: str
    summary: str
    inputs: tuple[tuple[str, tuple[sp.Symbol, ...]], ...]
    output: tuple[str, tuple[str, ...]]
    steps: tuple[tuple[sp.Symbol, sp.Expr], ...]
    result: tuple[sp.Expr, ...]
    flags: tuple[tuple[int, sp.Basic], ...] = ()
    param_rule: str = ""
    shape: tuple[int, ...] = ()
    layout: str = ""
    extra_outputs: tuple[tuple[str, tuple[str, ...]], ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def arg_names(self) -> list[str]:
        """Argument names in call order."""
        return [n for n, _ in self.inputs]

    def describe(self) -> dict:
        """Names, sizes and entry names of the arguments: what every backend's template needs."""
        outs, offset = [], 0
        for name, entries in (self.output,) + self.extra_outputs:
            outs.append({"name": name, "size": len(entries), "entries": list(entries),
                         "labels": labelled(list(entries)), "offset": offset})
            offset += len(entries)
        return {"name": self.name, "summary": self.summary, "param_rule": self.param_rule,
                "inputs": [{"name": n, "size": len(s), "entries": [plain_name(v) for v in s],
                            "labels": labelled([plain_name(v) for v in s])}
                           for n, s in self.inputs],
                "output": {"name": self.output[0], "size": len(self.output[1]),
                           "entries": list(self.output[1]), "labels": labelled(list(self.output[1])),
                           "shape": list(self.shape), "layout": self.layout},
                "outputs": outs, "n_result": len(self.result), "notes": list(self.notes)}

    @property
    def status_bits(self) -> tuple[int, ...]:
        """The law-specific status bits this function can set, ascending."""
        return tuple(sorted({b for b, _ in self.flags}))

    def flags_false(self) -> FunctionSpec:
        """The same function where every status condition is false: each guard's
        ``Piecewise`` reduces to its unguarded branch (the C wrappers' fast path)."""
        off = {c: sp.false for _, c in self.flags}
        return replace(self, steps=tuple((s, e.xreplace(off)) for s, e in self.steps),
                       result=tuple(e.xreplace(off) for e in self.result))

    def _symbolic(self) -> tuple[list[ca.SX], ca.SX, list[ca.SX]]:
        """Input symbols, result and one 0/1 condition per status bit (its conditions OR-ed)."""
        args = [ca.SX.sym(n, len(s)) for n, s in self.inputs]
        env = {sym: a[i] for (_, syms), a in zip(self.inputs, args) for i, sym in enumerate(syms)}
        memo: dict = {}
        for sym, expr in self.steps:
            env[sym] = to_casadi(expr, env, memo)
        res = ca.vertcat(*[to_casadi(e, env, memo) for e in self.result])
        conds = [to_casadi(sp.Or(*[c for b, c in self.flags if b == bit]), env, memo)
                 for bit in self.status_bits]
        return args, res, conds

    def to_casadi(self) -> ca.Function:
        """``name(inputs...) -> (result, flags)`` as a CasADi SX function with CSE."""
        args, res, conds = self._symbolic()
        flags = ca.SX(0)
        for bit, cond in zip(self.status_bits, conds):
            flags = flags + bit * cond
        return ca.Function(self.name, args, [res, flags],
                           [n for n, _ in self.inputs],
                           ["_".join(n for n, _ in (self.output,) + self.extra_outputs), "flags"],
                           {"cse": True})

    def kernel(self) -> ca.Function:
        """``name(inputs...) -> (result, condition of each status bit)``: what the emitted
        code evaluates (the wrappers turn the conditions into integer status bits)."""
        args, res, conds = self._symbolic()
        return ca.Function(self.name, args, [res, *conds], [n for n, _ in self.inputs],
                           [self.output[0], *(f"bit{b}" for b in self.status_bits)], {"cse": True})


def _entry(p: tuple[sp.Symbol, ...], sym: sp.Symbol) -> str:
    """``p[i] (name)``: where ``sym`` sits in this plant's ``p`` (messages, docs)."""
    return f"p[{p.index(sym)}] ({plain_name(sym)})"


def parameter_range_flags(gains: tuple[sp.Symbol, ...]) -> tuple[tuple[int, sp.Basic], ...]:
    """``E_PARAM`` conditions: ``eps1`` outside [EPS1_MIN, EPS1_MAX], a gain outside (0, GAIN_MAX]."""
    bad = [sp.Lt(EPS1, EPS1_MIN), sp.Lt(EPS1_MAX, EPS1)]
    bad += [c for k in gains for c in (sp.Le(k, 0), sp.Lt(GAIN_MAX, k))]
    return tuple((STATUS["E_PARAM"], c) for c in bad)


def range_rule(p: tuple[sp.Symbol, ...], gains: tuple[sp.Symbol, ...] = K) -> str:
    """What E_PARAM means for a law with parameter vector ``p`` (error messages, docstrings)."""
    names = f"the gains {gains[0]}..{gains[-1]}" if len(gains) > 2 else ", ".join(map(str, gains))
    return (f"p[{p.index(EPS1)}] (eps1) must be in [{EPS1_MIN:g}, {EPS1_MAX:g}] and "
            f"{names} in (0, {GAIN_MAX:g}]")


def controller_spec(ctl: Controller) -> FunctionSpec:
    """Eqs. 55-65 with the singular-state guard (see :data:`COS_PHI_MIN`, :data:`A_MIN`)."""
    c, a = sp.cos(ctl.x[4]), ctl.slow_gain
    guard = ((C_SAFE, sp.Piecewise((CopySign(COS_PHI_MIN, c), sp.Abs(c) < COS_PHI_MIN), (c, True))),
             (A_SAFE, sp.Piecewise((A_MIN, a < A_MIN), (a, True))))
    return FunctionSpec(
        "controller", "Two-timescale tracking law u = (u_s, u_d) of Eqs. 55-65",
        (("x", ctl.x), ("ref", ctl.ref), ("p", ctl.p)), ("u", ("u_s", "u_d")),
        guard + ctl.guarded_steps(), ctl.outputs,
        ((STATUS["E_COS_PHI"], sp.Abs(c) < COS_PHI_MIN), (STATUS["E_THRUST"], a < A_MIN),
         *parameter_range_flags(K)), range_rule(ctl.p))


def printed_controller_spec(ctl: Controller) -> FunctionSpec:
    """The controller with Eq. 58 exactly as printed (``+2 phi'^2 tan(phi)``): a reference
    that shows the printed law's residual, with the same guard and statuses."""
    steps = tuple((sym, PRINTED_U_D if sym == U_D else expr) for sym, expr in ctl.steps)
    return replace(controller_spec(replace(ctl, steps=steps)), name="printed_controller",
                   summary="Eq. 58 exactly as printed (wrong sign of 2 phi'^2 tan phi; "
                           "reference only, does not linearize)")


def plant_spec(plant: Plant, p: Symbols) -> FunctionSpec:
    """Eqs. 1-3 as ``x' = f(x, u)``; ``p`` is the controller's parameter vector."""
    f = plant.f
    return FunctionSpec("plant", "Plant vector field x' = f(x, u) of Eqs. 1-3",
                        (("x", plant.x), ("u", plant.u), ("p", p)),
                        ("xdot", tuple(f"d_{s}" for s in plant.x)), (), tuple(f[s] for s in plant.x))


def flat_outputs_spec(x: Symbols, p: Symbols, fo: FlatOutputs) -> FunctionSpec:
    """Eqs. 11-12 and their time derivatives, of the state ``x`` and parameters ``p``."""
    return FunctionSpec("flat_outputs", "Flat outputs (psib, psib', thb, thb') of Eqs. 11-12",
                        (("x", x), ("p", p)), ("y", ("psib", "psib_dot", "thb", "thb_dot")),
                        (), (fo.psib, fo.psib_d, fo.thb, fo.thb_d))


def normal_form_spec(x: Symbols, p: Symbols, nf: NormalForm) -> FunctionSpec:
    """Eq. 4, defined for epsilon != 0."""
    return FunctionSpec("normal_form", "Normal-form coordinates (e1..e4, eta1, eta2) of Eq. 4",
                        (("x", x), ("cmd", CMD), ("p", p)),
                        ("z", ("e1", "e2", "e3", "e4", "eta1", "eta2")), (), nf.coords,
                        ((STATUS["E_PARAM"], sp.Eq(EPS, 0)),), f"{_entry(p, EPS)} must be nonzero")


def baseline_spec(x: Symbols, p: Symbols, nf: NormalForm) -> FunctionSpec:
    """Eq. 5 with PD outer loops (the nonminimum-phase baseline, unstable roll for eps > 0)."""
    k1, k2 = K[0], K[1]
    e = nf.coords
    pd = ((V1, -k1 / EPS1**2 * e[0] - k2 / EPS1 * e[1]), (V2, -k1 / EPS1**2 * e[2] - k2 / EPS1 * e[3]))
    return FunctionSpec("baseline", "Exact input-output linearization of (psi, theta), Eq. 5",
                        (("x", x), ("cmd", CMD), ("p", p)), ("u", ("u_s", "u_d")), pd, nf.u_of_v,
                        ((STATUS["E_PARAM"], sp.Eq(EPS, 0)), *parameter_range_flags(K[:2])),
                        f"{_entry(p, EPS)} must be nonzero, " + range_rule(p, K[:2]))
