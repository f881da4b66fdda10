"""The roll pendulum's terms that ``quanser_full`` drops, and their size on the lab sine.

The rotor assembly's centre of mass hangs ``h`` below the roll axis. Its rigid-body model
(:func:`derive.mechanics.symmetric_model`) carries ``h`` in all three equations; the
reduction keeps the one term of first order in ``h`` that acts with the arm level and at
rest, ``-omega2 sin(phi)`` in ``phi''`` (:func:`derive.mechanics.pendulum_term`), and drops
the rest: the first-order terms (the weight moment's ``cos(theta)`` factor, the inertial
couplings between roll, elevation and travel) and everything of order ``h^2``.

:func:`dropped_sizes` evaluates both along the lab sine (Figs. 4-6: ``psib_c = 90 sin(pi t
/ 20) deg``, ``thb_c = 20 (1 + sin(pi t / 40)) deg``, 0..40 s), the state and inputs taken
from the flat outputs' flags of the paper's model (:func:`heli3dof.flat_maps.reverse`, lab
``epsilon, Omega2``), the rig's quantities from the lab table (:data:`LAB_FULL_RIG`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from derive.mechanics import (LAB_FULL_RIG, full_rig_parameters, pendulum_term, reduced_model,
                              symmetric_model, thrust_of_inputs)
from derive.symbols import H, PHI, PHI_D, PSI_D, THETA, THETA_D, U_D, U_S

EQUATIONS = ("psi''", "theta''", "phi''")


@dataclass(frozen=True)
class DroppedSize:
    """Largest ``|term|`` over the lab sine of what one equation drops (rad/s^2).

    Attributes:
        equation: ``"psi''"``, ``"theta''"`` or ``"phi''"``.
        first_order: The dropped terms of first order in ``h``.
        total: Everything dropped (first order and ``O(h^2)``).
        kept: The kept pendulum term's largest ``|omega2 sin(phi)|`` (the same for each row).
    """

    equation: str
    first_order: float
    total: float
    kept: float


def _lab_sine(n: int) -> tuple[np.ndarray, np.ndarray]:
    """State ``(psi', theta, theta', phi, phi')`` and inputs ``(u_s, u_d)`` along the lab sine."""
    from heli3dof.flat_maps import reverse

    lab = full_rig_parameters()
    t = np.linspace(0.0, 40.0, n)
    w_p, w_t, a_p, a_t = np.pi / 20, np.pi / 40, np.radians(90.0), np.radians(20.0)
    zp = [a_p * w_p**k * np.sin(w_p * t + k * np.pi / 2) for k in range(5)]
    zt = [a_t * w_t**k * np.sin(w_t * t + k * np.pi / 2) for k in range(5)]
    zt[0] = zt[0] + a_t
    x, u = reverse((np.array(zp), np.array(zt)), {"epsilon": lab["epsilon"], "Omega2": lab["Omega2"]})
    return x[[1, 2, 3, 4, 5]], u


def dropped_sizes(n: int = 2001) -> tuple[DroppedSize, ...]:
    """What the reduction drops of the ``h``-terms, per equation, on the lab sine."""
    exact = [a.subs(thrust_of_inputs()) for a in symmetric_model()]
    reduced = [a.subs(thrust_of_inputs()) for a in reduced_model()]
    lab = {k: v for k, v in LAB_FULL_RIG.items() if k != H}
    args = (PSI_D, THETA, THETA_D, PHI, PHI_D, U_S, U_D)
    x, u = _lab_sine(n)

    def peak(expr: sp.Expr) -> float:
        f = sp.lambdify(args, sp.sympify(expr).subs(lab).subs(H, LAB_FULL_RIG[H]), "numpy")
        return float(np.max(np.abs(f(*x, *u) * np.ones(n))))

    kept = peak(pendulum_term())
    out = []
    for name, a, r in zip(EQUATIONS, exact, reduced):
        first = H * sp.diff(a, H).subs(H, 0) + a.subs(H, 0) - r
        out.append(DroppedSize(name, peak(first), peak(a - r), kept))
    return tuple(out)


def dropped_report() -> list[str]:
    """Markdown lines: the table of :func:`dropped_sizes`."""
    rows = dropped_sizes()
    lines = [f"The roll pendulum kept, `omega2 sin(phi)`, reaches {rows[0].kept:.3g} rad/s^2 on the "
             f"lab sine (`h = {LAB_FULL_RIG[H]:g} m`); what assumption 1 drops reaches "
             "(`derive/pendulum.py`, the state and inputs of the paper's model on that sine):", "",
             "| equation | first-order h-terms dropped (rad/s^2) | all dropped (rad/s^2) |",
             "|---|---|---|"]
    lines += [f"| `{r.equation}` | {r.first_order:.3g} | {r.total:.3g} |" for r in rows]
    return lines
