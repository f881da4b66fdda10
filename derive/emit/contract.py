"""The contract's constants: status bits and their meaning, singular-state floors, the
parameter range rule's limits. One value each, printed by every backend (passed to
them as derive.emit.config.EmitConstants by the emit entry point).
"""
from __future__ import annotations

from dataclasses import dataclass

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
               "length or inertia <= 0 or F_min > F_max, or an estimator's or command generator's "
               "setting outside its range; returned alone); outputs set to 0",
    "E_OVERFLOW": "the result overflowed; outputs set to 0",
    "E_NULL": "an argument pointer is NULL (returned alone); a non-NULL output is set to 0",
    "E_UBAR_S": "|ubar_s| < UBAR_MIN: the dynamic extension's decoupling matrix is singular; "
                "law evaluated with ubar_s = +-UBAR_MIN",
    "E_THRUST_LIMIT": "a rotor thrust is outside [F_min, F_max] (a motor voltage outside "
                      "[V_min, V_max]); thrusts() (voltages()) returns it clamped",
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


@dataclass(frozen=True)
class Floors:
    """The singular-state floors one emission uses (``python -m derive --guard-floor V``
    sets all three to V; the contract's, and generated/'s, are the defaults).

    Attributes:
        cos_phi: :data:`COS_PHI_MIN`, the floor of ``|cos phi|`` (E_COS_PHI).
        a: :data:`A_MIN`, the floor of the divisor of Eq. 58 (E_THRUST).
        ubar: :data:`UBAR_MIN`, the floor of the dynamic extension's determinant (E_UBAR_S).
    """

    cos_phi: float = COS_PHI_MIN
    a: float = A_MIN
    ubar: float = UBAR_MIN

    @classmethod
    def uniform(cls, value: float) -> "Floors":
        """All three floors set to ``value``.

        Raises:
            ValueError: ``value`` is not a positive finite number (one line).
        """
        if not 0.0 < value < float("inf"):
            raise ValueError(f"--guard-floor: needs a positive finite value, got {value!r}")
        return cls(value, value, value)


#: The contract's floors (generated/ is emitted with these).
DEFAULT_FLOORS = Floors()
#: Valid range of eps1 (s), the fast loop's timescale (Eqs. 18-20): k/eps1^2 and
#: k/eps1 neither overflow nor underflow in float or double for any gain in range, so
#: E_OVERFLOW is reported only when the inputs themselves are huge.
EPS1_MIN, EPS1_MAX = 1e-4, 1e4
#: Gains k1..k6 must lie in (0, GAIN_MAX]: positive coefficients are necessary for the
#: Hurwitz polynomials of Eqs. 21-22 and 31, and k/eps1^2 <= 1e20 stays far from overflow.
GAIN_MAX = 1e12
PARAM_LIMITS = {"EPS1_MIN": EPS1_MIN, "EPS1_MAX": EPS1_MAX, "GAIN_MAX": GAIN_MAX}
