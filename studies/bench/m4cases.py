"""Input cases of the Cortex-M4F worst-case count (studies/bench/m4worst.py): per function, its
arguments on the lab sine trajectory (nominal) and where each guard fires, an input is
non-finite or the roll angle is finite but absurd.

The nominal rows are states of the closed loop on the paper's sine command (scenario
``sine``, the lab helicopter and default gains, RK4 at 1 kHz with the input held), so
every guard is off there; each other class edits one nominal row.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import heli3dof
from heli3dof import generated as g

#: function -> its input arguments, in the order of the C prototype
ARGS = {"controller": ("x", "ref", "p"), "dynext_controller": ("x", "xi", "ref", "p10"),
        "integral_controller": ("x", "z", "ref", "p11"),
        "integral_antiwindup": ("x", "z", "ref", "p11", "u_applied"),
        "estimator_update": ("s", "y", "u", "p", "qe"),
        "differentiator_update": ("s", "y", "u", "p", "qe"),
        "reference_update": ("ref", "setpoint", "qr"), "voltages": ("u", "phys"),
        "thrusts": ("u", "phys"), "plant": ("x", "u", "p")}
FUNCTIONS = tuple(ARGS)
#: (name, argument, entry, value) of each finite absurd roll angle
ABSURD = (("phi=-1.7e38", -1.7e38), ("phi=1e6", 1e6))
#: roll magnitudes of the sinf/cosf cost sweep (controller, nominal row 0 otherwise)
SWEEP = (0.5, 3.0, 30.0, 100.0, 200.0, 202.0, 1e3, 1e4, 1e5, 1e6, 1e10, 1e20, -1.7e38)
_GUARDS = {  # function -> (class, argument, entry, value or callable of the row)
    "controller": (("guard cos phi", "x", 4, np.pi / 2 - 1e-3), ("guard thrust", "ref", 7, -2.0),
                   ("guard eps1", "p", 2, 0.0)),
    "dynext_controller": (("guard ubar_s", "xi", 0, 0.0),),
    "integral_controller": (("guard cos phi", "x", 4, np.pi / 2 - 1e-3),
                            ("guard thrust", "ref", 7, -2.0), ("guard eps1", "p11", 2, 0.0)),
    "integral_antiwindup": (("guard cos phi", "x", 4, np.pi / 2 - 1e-3),
                            ("guard thrust", "ref", 7, -2.0), ("guard eps1", "p11", 2, 0.0)),
    "voltages": (("guard voltage limit", "u", 0, 50.0),),
    "thrusts": (("guard thrust limit", "u", 0, 50.0),),
}
#: where the roll angle of each function's inputs is (argument, entry)
_ROLL = {"estimator_update": (("s", 4), ("y", 2)), "differentiator_update": (("s", 4), ("y", 2)),
         "reference_update": (), "voltages": (), "thrusts": ()}


@dataclass(frozen=True)
class Case:
    """One call: the function, its class (nominal, guard ..., non-finite, phi=...) and arguments."""

    function: str
    label: str
    args: tuple[np.ndarray, ...]


def nominal_rows(rows: int, t_final: float) -> dict[str, np.ndarray]:
    """``rows`` samples of the closed loop on the sine command from 2 s (after the start from rest) to ``t_final``:
    x, ref, u (as applied) and every other argument of :data:`ARGS`, one row each."""
    from sim.model.law_gains import dynext_gains
    from sim.model.scenarios import get_scenario
    from sim.run.integrate import simulate

    r = simulate(get_scenario("sine", t_final=t_final), integrator="rk4", rate=1000.0, hold=True,
                 dt_out=0.1)
    pick = np.linspace(np.searchsorted(r.t, 2.0), len(r.t) - 1, rows).round().astype(int)
    x, ref, u, p = r.x[pick], r.ref[pick], r.u[pick], np.broadcast_to(r.p, (rows, 9))
    p10 = np.column_stack([p[:, :2], np.tile(dynext_gains(), (rows, 1))])
    p11 = np.column_stack([p, np.tile([0.5, 0.5], (rows, 1))])
    y = x[:, 0::2] + 1e-4                 # a measurement a little off the estimate
    return {"x": x, "ref": ref, "u": u, "p": p, "p10": p10, "p11": p11,
            "xi": g.dynext_init(x, ref, p10), "z": np.full((rows, 2), 1e-3), "u_applied": u * 0.9,
            "s": np.column_stack([x, u, np.ones(rows)]), "y": y,   # x, delivered inputs, known
            "qe": np.tile(heli3dof.estimator_settings(dt=0.001), (rows, 1)),
            "setpoint": ref[:, [0, 5]] + 0.1,
            "qr": np.tile(heli3dof.reference_settings(dt=0.001), (rows, 1)),
            "phys": np.tile(g.LAB_PHYSICAL, (rows, 1))}


def _edit(fn: str, row: dict, label: str, edits) -> Case:
    args = {a: np.array(row[a], dtype=float) for a in ARGS[fn]}
    for arg, i, v in edits:
        args[arg][i] = v
    return Case(fn, label, tuple(args[a] for a in ARGS[fn]))


def cases(rows: int = 16, t_final: float = 40.0, functions=FUNCTIONS) -> list[Case]:
    """Every case of every function: the nominal rows, then each guard, a NaN in the first
    argument, each absurd roll angle alone and with the function's first guard, and (for
    the controller) the roll sweep of :data:`SWEEP`."""
    tab = nominal_rows(rows, t_final)
    out = []
    for fn in functions:
        out += [_edit(fn, {a: v[k] for a, v in tab.items()}, "nominal", ()) for k in range(rows)]
        row0 = {a: v[0] for a, v in tab.items()}
        guards = _GUARDS.get(fn, ())
        out += [_edit(fn, row0, lab, ((a, i, v),)) for lab, a, i, v in guards]
        out.append(_edit(fn, row0, "non-finite", ((ARGS[fn][0], 0, np.nan),)))
        roll = _ROLL.get(fn, (("x", 4),))
        for lab, v in ABSURD if roll else ():
            out.append(_edit(fn, row0, lab, [(a, i, v) for a, i in roll]))
            if guards and guards[0][0] != "guard cos phi":
                out.append(_edit(fn, row0, f"{lab} + {guards[0][0]}",
                                 [(a, i, v) for a, i in roll] + [guards[0][1:]]))
            elif len(guards) > 1:
                out.append(_edit(fn, row0, f"{lab} + {guards[1][0]}",
                                 [(a, i, v) for a, i in roll] + [guards[1][1:]]))
        if fn == "controller":
            out += [_edit(fn, row0, f"sweep phi={v:g}", (("x", 4, v),)) for v in SWEEP]
    return out
