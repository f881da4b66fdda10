"""The rig file the fit writes: ``[model]``, ``[physical]`` and ``[fit]`` (TOML).

``[model]`` holds the seven quanser_full parameters; ``[physical]`` the base rig's
lengths, thrust and voltage limits and ``K_f``, with the two inertias set so that the
identified input gains hold (``I_thetatheta = l1 K_f / a``, ``I_phiphi = d K_f / b``:
the logs determine only these ratios), and ``motor_lag``; ``[fit]`` each identified
value with its 95 % interval, ``NAME = [value, low, high]``.
"""
from __future__ import annotations

from pathlib import Path

from heli3dof.rig import PHYSICAL_NAMES
from identify.fit import Fit
from identify.model import MODEL_NAMES, PARAMETERS


def _num(v: float) -> str:
    return repr(float(v))


def physical_of(base: tuple, a: float, b: float, motor_lag: float) -> dict[str, float]:
    """The base physical set with the inertias of the input gains ``a``, ``b``, and
    ``motor_lag``."""
    out = dict(zip(PHYSICAL_NAMES, map(float, base)))
    out["I_thetatheta"] = out["l1"] * out["K_f"] / a
    out["I_phiphi"] = out["d"] * out["K_f"] / b
    out["motor_lag"] = motor_lag
    return out


def rig_text(fit: Fit, base: tuple, name: str, logs: list[str]) -> str:
    """The TOML text."""
    lines = [f'name = "{name}"', f'description = "identified by heli3dof-identify from '
             f'{", ".join(logs)}"', "", "[model]"]
    lines += [f"{n} = {_num(fit.params[PARAMETERS.index(n)])}" for n in MODEL_NAMES]
    lines += ["", "[physical]"]
    a, b = (float(fit.params[PARAMETERS.index(n)]) for n in ("a", "b"))
    lines += [f"{k} = {_num(v)}" for k, v in physical_of(base, a, b, fit.tau).items()]
    lines += ["", "[fit]", "# identified value, low and high ends of its 95 % interval"]
    for n in PARAMETERS + ("motor_lag",):
        v, lo, hi = fit.interval(n)
        lines.append(f"{n} = [{_num(v)}, {_num(lo)}, {_num(hi)}]")
    lines.append(f"condition_number = {_num(fit.condition)}")
    return "\n".join(lines) + "\n"


def write_rig(path: str | Path, text: str) -> None:
    """Writes the file through a temporary beside it (no half-written file)."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    tmp.replace(path)
