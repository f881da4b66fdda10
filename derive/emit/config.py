"""What the backends are given: one small frozen config per C precision, and the contract's
constants, built once by the emit entry point (derive.emit.emitter) and passed in.

No backend imports a contract constant itself: every language prints the values of the
one :class:`EmitConstants` it is handed.
"""
from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from derive.emit.printers import c_float_literal

#: The default prefix of every emitted C name (the contract's ``heli3dof_controller`` ...).
DEFAULT_PREFIX = "heli3dof"
_C_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


@dataclass(frozen=True)
class EmitConstants:
    """The contract's constants, the same in every emitted language.

    Attributes:
        status: Status bit of each name (``E_COS_PHI`` -> 2, ...).
        status_doc: One line per status name, ``E_THRUST`` naming the plant's divisor.
        cos_phi_min: Floor of ``|cos phi|`` in Eqs. 56-58.
        a_min: Floor of the divisor of Eq. 58.
        ubar_min: Floor of ``|ubar_s|`` in the dynamic extension.
        param_limits: ``EPS1_MIN``, ``EPS1_MAX``, ``GAIN_MAX`` of the range rule.
        lab_physical: ``physical`` of the documented lab helicopter (thrust maps).
        divisor: The guarded divisor of Eq. 58, in words (documentation).
        sizes: Sizes of the rig functions' vectors (``ESTIMATOR_NS`` ...), module constants.
        names: Entry names of their settings (``ESTIMATOR_Q_NAMES`` ...), module constants.
    """

    status: Mapping[str, int]
    status_doc: Mapping[str, str]
    cos_phi_min: float
    a_min: float
    ubar_min: float
    param_limits: Mapping[str, float]
    lab_physical: tuple[float, ...]
    divisor: str
    sizes: Mapping[str, int] = field(default_factory=dict)
    names: Mapping[str, tuple[str, ...]] = field(default_factory=dict)

    def printed(self, literal: Callable[[float], str]) -> dict:
        """Template context: the numeric constants as literals of one language."""
        return {"status": self.status, "status_doc": self.status_doc,
                "cos_phi_min": literal(self.cos_phi_min), "a_min": literal(self.a_min),
                "ubar_min": literal(self.ubar_min),
                "limits": {k: literal(v) for k, v in self.param_limits.items()},
                "lab_physical": [literal(v) for v in self.lab_physical],
                "sizes": self.sizes, "names": self.names}


@dataclass(frozen=True)
class CConfig:
    """One C precision.

    Attributes:
        kind: ``double`` or ``float``.
        real: The C type.
        prefix: Prefix of every exported symbol (``heli3dof_``, ``heli3dof_f32_``).
        header: File name of the header (``heli3dof.h``).
        guard: Include guard (``HELI3DOF_H``).
        macro: Prefix of the status and limit macros (``HELI3DOF_``).
        literal: C literal of a constant in this precision.
        suffix: libm suffix (``""`` or ``"f"``: ``sinf``).
    """

    kind: str
    real: str
    prefix: str
    header: str
    guard: str
    macro: str
    literal: Callable[[float], str]
    suffix: str


def _double_literal(value: float) -> str:
    return repr(float(value))


def c_configs(prefix: str = DEFAULT_PREFIX) -> tuple[CConfig, CConfig]:
    """The double and the float config for one plant's ``prefix``.

    Every exported symbol, status macro and include guard carries ``prefix``
    (``PFX_controller``, ``PFX_f32_controller``, ``PFX_E_NONFINITE``, ``PFX_H``),
    so that the C of several plants links into one program.

    Raises:
        ValueError: If ``prefix`` is not a C identifier.
    """
    if not _C_IDENTIFIER.fullmatch(prefix):
        raise ValueError(f"prefix {prefix!r} is not a C identifier ([A-Za-z_][A-Za-z0-9_]*)")
    macro = prefix.upper() + "_"
    return (CConfig("double", "double", prefix + "_", prefix + ".h", macro + "H", macro,
                    _double_literal, ""),
            CConfig("float", "float", prefix + "_f32_", prefix + "_f32.h", macro + "F32_H", macro,
                    c_float_literal, "f"))
