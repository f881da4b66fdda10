"""Write the settings header of the rig loop's line-protocol programs (rig_replay, the UART
target): the law's ``p``, the physical set, and the estimator's and command generator's
settings at the configured rate, each an initializer of ``rig_real`` values (``RIG_REAL``,
rig_loop.h).

Usage: python firmware/rig_params.py --out FILE.h [--rate HZ]

The values are the package's lab set: ``heli3dof.LAB_P``, ``generated.LAB_PHYSICAL``,
``heli3dof.estimator_settings(dt=1/HZ)`` and ``heli3dof.reference_settings(dt=1/HZ)``.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))


def initializer(values) -> str:
    """``{RIG_REAL(v0), ...}`` with each value's shortest round-trip decimal."""
    return "{" + ", ".join(f"RIG_REAL({float(v)!r})" for v in values) + "}"


def header(rate_hz: float) -> str:
    """The header text for the lab set at ``rate_hz``."""
    import heli3dof
    from heli3dof import generated

    dt = 1.0 / rate_hz
    rows = (("RIG_P_INIT", heli3dof.LAB_P, ", ".join(generated.P_NAMES)),
            ("RIG_PHYS_INIT", generated.LAB_PHYSICAL, "l1, d, I_thetatheta, I_phiphi, F_min, "
             "F_max, K_f, V_min, V_max"),
            ("RIG_QE_INIT", heli3dof.estimator_settings(dt=dt), ", ".join(generated.ESTIMATOR_Q_NAMES)),
            ("RIG_QR_INIT", heli3dof.reference_settings(dt=dt), ", ".join(generated.REFERENCE_Q_NAMES)))
    lines = ["/* Written by firmware/rig_params.py (the package's lab set); do not edit. */",
             "#ifndef RIG_PARAMS_H", "#define RIG_PARAMS_H", ""]
    for name, values, what in rows:
        lines += [f"/* {what} */", f"#define {name} {initializer(values)}"]
    return "\n".join(lines + ["", "#endif", ""])


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="The rig loop's settings header.")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--rate", type=float, default=1000.0)
    args = ap.parse_args(argv)
    args.out.write_text(header(args.rate))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
