"""The controller's model and the physical set of a rig: ``--params``, ``--rig FILE``, ``--model``.

A rig file is TOML (read with :mod:`tomllib`, Python >= 3.11)::

    name = "bench"                          # optional: titles and summaries
    description = "bench rig, short arm"    # optional
    [model]                                 # entries of the law's parameter vector that
    epsilon = 0.01                          # are plant parameters (the law's P_NAMES
    Omega2 = 0.8                            # without the gains): epsilon, Omega2, and
    J_ratio = 0.5                           # e.g. J_ratio for a law emitted for quanser_rig
    [physical]                              # the thrust allocation and its limits
    l1 = 0.5                                # m, pitch axis to rotor
    d = 0.15                                # m, roll axis to rotor
    I_thetatheta = 0.6                      # kg m^2
    I_phiphi = 0.03                         # kg m^2
    F_min = 0.0                             # N, per rotor
    F_max = 3.0                             # N, per rotor
    K_f = 0.1188                            # N/V, F = K_f V (optional: the lab's)
    V_min = -24.0                           # V (optional: the lab's -24 V)
    V_max = 24.0                            # V (optional: the lab's 24 V)
    motor_lag = 0.1667                      # s, the rotor lag (optional: none)
    [fit]                                   # optional, written by heli3dof-identify:
    epsilon = [0.0072, 0.0070, 0.0074]      # value and its 95 % interval

The base is the named set of ``--params`` (lab or vtol): its ``epsilon``, ``Omega2``
and (lab only) the lab physical set ``generated.LAB_PHYSICAL``. The file's entries
replace the base's, and ``--model NAME=VALUE,...`` replaces those. Every problem
raises ValueError with one line naming it (the command line's exit status 2).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from heli3dof import generated
from heli3dof.models import get_params
from heli3dof.rig import MOTOR_DEFAULTS, PHYSICAL_NAMES

PHYSICAL_UNITS = ("m", "m", "kg m^2", "kg m^2", "N", "N", "N/V", "V", "V")
#: Entries of the laws' parameter vectors that are tuning, not plant parameters.
GAIN_NAMES = frozenset({"eps1", "k1", "k2", "k3", "k4", "k5", "k6", "ki_psi", "ki_th",
                        "a0", "a1", "a2", "a3", "b0", "b1", "b2", "b3"})
_BASE_LABELS = {"lab": "lab 3DOF helicopter", "vtol": "planar VTOL numbers"}


@dataclass(frozen=True)
class Rig:
    """The controller's model values and the physical set of one rig.

    Attributes:
        name: Short name (titles, summaries).
        description: One line; default the base set's.
        model: Plant-parameter entries of the law's ``p`` given for this rig, by name.
        physical: ``(l1, d, I_thetatheta, I_phiphi, F_min, F_max, K_f, V_min, V_max)``
            (m, m, kg m^2, kg m^2, N, N, N/V, V, V), or None for a set without a rig (vtol).
        source: The TOML file it was read from, if any.
        motor_lag: The rotor lag of ``[physical]`` (s), or None if the file gives none.
        fit: ``[fit]``: identified values and their 95 % intervals, by name.
    """

    name: str
    description: str
    model: dict = field(default_factory=dict)
    physical: tuple | None = None
    source: str | None = None
    motor_lag: float | None = None
    fit: dict = field(default_factory=dict)


def named_physical(name: str) -> tuple | None:
    """The physical set of a named parameter set: the lab's, or None (vtol, or a set of
    one's own without a rig)."""
    return tuple(float(v) for v in generated.LAB_PHYSICAL) if name == "lab" else None


def base_rig(params: str) -> Rig:
    """The named set (``--params``) as a :class:`Rig`."""
    p = get_params(params)
    return Rig(p.name, _BASE_LABELS.get(params, p.name), p.named(), named_physical(params))


def _finite(where: str, name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{where}: {name} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{where}: {name} must be finite, got {value!r}")
    return float(value)


def load_rig(path: str | Path, base: Rig) -> Rig:
    """Reads a rig file over ``base`` (the ``--params`` set).

    Raises:
        ValueError: A missing or unreadable file, invalid TOML, an unknown key or
            section, a value that is not a finite number, an incomplete
            ``[physical]`` section or ``F_min >= F_max``.
    """
    where = f"--rig {path}"
    try:
        import tomllib  # Python >= 3.11
    except ModuleNotFoundError:  # pragma: no cover - Python 3.10
        raise ValueError(f"{where}: reading a rig file needs Python >= 3.11 (tomllib)") from None
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except FileNotFoundError:
        raise ValueError(f"{where}: no such file") from None
    except IsADirectoryError:
        raise ValueError(f"{where}: is a folder, not a TOML file") from None
    except OSError as exc:
        raise ValueError(f"{where}: cannot read it ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{where}: invalid TOML: {exc}") from None
    except UnicodeDecodeError:
        raise ValueError(f"{where}: invalid TOML: not UTF-8 text") from None
    unknown = sorted(set(data) - {"name", "description", "model", "physical", "fit"})
    if unknown:
        raise ValueError(f"{where}: unknown key(s) {unknown}; a rig file has name, description, "
                         f"[model], [physical] and [fit]")
    for key in ("name", "description"):
        if key in data and not (isinstance(data[key], str) and data[key].strip()):
            raise ValueError(f"{where}: {key} must be a non-empty string, got {data[key]!r}")
    for key in ("model", "physical", "fit"):
        if key in data and not isinstance(data[key], dict):
            raise ValueError(f"{where}: {key} must be a [{key}] section")
    model = {k: _finite(f"{where} [model]", k, v) for k, v in data.get("model", {}).items()}
    physical, lag = base.physical, None
    if "physical" in data:
        sec = dict(data["physical"])
        if "motor_lag" in sec:
            lag = _finite(f"{where} [physical]", "motor_lag", sec.pop("motor_lag"))
            if lag < 0.0:
                raise ValueError(f"{where} [physical]: motor_lag must be a time >= 0 s, got {lag!r}")
        extra = sorted(set(sec) - set(PHYSICAL_NAMES))
        if extra:
            raise ValueError(f"{where} [physical]: unknown name(s) {extra}; it has "
                             f"{list(PHYSICAL_NAMES)} and motor_lag")
        sec = {**MOTOR_DEFAULTS, **sec}
        missing = [n for n in PHYSICAL_NAMES if n not in sec]
        if missing:
            raise ValueError(f"{where} [physical]: missing {missing} (it needs all of "
                             f"{list(PHYSICAL_NAMES[:6])}; {list(MOTOR_DEFAULTS)} are optional)")
        physical = tuple(_finite(f"{where} [physical]", n, sec[n]) for n in PHYSICAL_NAMES)
        check_physical(physical, f"{where} [physical]")
    name = data.get("name", Path(path).stem)
    return Rig(name, data.get("description", name), {**base.model, **model}, physical, str(path),
               lag, _fit(data.get("fit", {}), f"{where} [fit]"))


def _fit(sec: dict, where: str) -> dict:
    """``[fit]``: each entry a number or ``[value, low, high]`` with ``low <= value <= high``."""
    out = {}
    for k, v in sec.items():
        if isinstance(v, list):
            if len(v) != 3:
                raise ValueError(f"{where}: {k} must be [value, low, high], got {v!r}")
            v = tuple(_finite(where, k, e) for e in v)
            if not v[1] <= v[0] <= v[2]:
                raise ValueError(f"{where}: {k}: need low <= value <= high, got {list(v)}")
        else:
            v = _finite(where, k, v)
        out[k] = v
    return out


def check_physical(physical: tuple, where: str) -> None:
    """Raises ValueError unless lengths, inertias and K_f are > 0, F_min < F_max and
    V_min < V_max."""
    for n, v in zip(PHYSICAL_NAMES[:4], physical[:4]):
        if not v > 0.0:
            raise ValueError(f"{where}: {n} must be > 0, got {v!r}")
    if not physical[4] < physical[5]:
        raise ValueError(f"{where}: need F_min < F_max, got {physical[4]!r}, {physical[5]!r}")
    if not physical[6] > 0.0:
        raise ValueError(f"{where}: K_f must be > 0, got {physical[6]!r}")
    if not physical[7] < physical[8]:
        raise ValueError(f"{where}: need V_min < V_max, got {physical[7]!r}, {physical[8]!r}")


def model_values(rig: Rig, names: tuple[str, ...], overrides: dict[str, float],
                 law: str) -> dict[str, float]:
    """The law's plant-parameter entries, in the law's order: the rig's with ``--model``.

    Args:
        rig: The rig (base set or file).
        names: The law's plant-parameter names (its ``P_NAMES`` without the gains).
        overrides: ``--model`` values.
        law: The law, for the messages ("the two-timescale law").

    Raises:
        ValueError: A name the law does not have, or one it needs that nobody gave.
    """
    for what, given in (("--model", overrides), (f"--rig {rig.source} [model]", rig.model)):
        unknown = sorted(set(given) - set(names))
        if unknown:
            raise ValueError(f"{what}: unknown model parameter(s) {unknown}; {law} has "
                             f"{list(names)}")
    values = {**rig.model, **overrides}
    missing = [n for n in names if n not in values]
    if missing:
        raise ValueError(f"{law} needs model parameter(s) {missing}: give them in the "
                         f"[model] section of --rig FILE or with --model NAME=VALUE")
    return {n: values[n] for n in names}
