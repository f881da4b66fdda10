"""Write the settings header of the rig loop's line-protocol programs (rig_replay, the UART
target): the law's prefix and ``p``, the physical set, and the estimator's and command
generator's settings at the configured rate, each an initializer of ``rig_real`` values
(``RIG_REAL``, rig_loop.h).

Usage: python firmware/rig_params.py --out FILE.h [--rate HZ] [--law-dir DIR] [--rig FILE.toml]
                                    [--reference NAME=VALUE,...]

Without ``--law-dir`` the law is the package's (prefix ``heli3dof``); with it, the one
``heli3dof-derive --out DIR`` emitted (its prefix, its ``P_NAMES``). The values are the
``--rig`` file's (its ``[model]``, ``[physical]`` and ``motor_lag``, which the estimator
predicts through and the voltage path compensates), else the package's lab set; the gains
are the package's (``heli3dof.LAB_P``), ``heli3dof.estimator_settings(dt=1/HZ)`` and
``heli3dof.reference_settings(dt=1/HZ)`` the settings (``--reference`` gives the command
generator's by name: ``f_psib=2,f_thb=2,rate_psib=1,rate_thb=1`` passes the excitation
schedule, rig_excitation.h, nearly as it is). The header defines ``RIG_LAW``,
``RIG_LAW_UP``, ``RIG_NP`` and ``RIG_LAW_HEADER`` unless the build does (the makefile
includes it before every source). Exit 2 with one line for a folder or rig file it
cannot use.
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


def law_of(law_dir: Path | None):
    """``(prefix, P_NAMES)`` of the package's law or of the folder's.

    Raises:
        ValueError: One line: the folder holds no emitted law, or no C of it.
    """
    from heli3dof import generated

    if law_dir is None:
        return "heli3dof", tuple(generated.P_NAMES)
    from sim.model.folder_laws import c_prefix, load_folder_law

    names = tuple(load_folder_law(str(law_dir)).plant_p_names)
    try:
        prefix = c_prefix(law_dir)
    except ValueError as exc:
        raise ValueError(f"--law-dir {law_dir}: {exc}") from None
    if prefix.upper() == "RIG":
        raise ValueError(f"--law-dir {law_dir}: its prefix {prefix} clashes with the loop's own "
                         f"RIG_ names; emit the law with another --prefix")
    return prefix, names


def values(names: tuple[str, ...], rig_file: Path | None):
    """``(p, physical, motor_lag)`` of the rig file (else the lab set) for the law's names.

    Raises:
        ValueError: One line: the rig file's problem, or a model entry the law needs that
            it does not give.
    """
    import heli3dof
    from heli3dof import generated
    from sim.model.rigfile import base_rig, load_rig

    rig = base_rig("lab") if rig_file is None else load_rig(rig_file, base_rig("lab"))
    gains = dict(zip(generated.P_NAMES, heli3dof.LAB_P))
    missing = [n for n in names if n not in rig.model and n not in gains]
    if missing:
        where = rig_file or "the lab set"
        raise ValueError(f"{where}: its [model] gives no {missing}, which the law needs")
    p = [rig.model.get(n, gains.get(n)) for n in names]
    return p, rig.physical, rig.motor_lag or 0.0


def reference_q(dt: float, given: str = "") -> list[float]:
    """The command generator's settings at ``dt``, with ``given`` ("NAME=VALUE,...") over
    the defaults.

    Raises:
        ValueError: One line: an entry that is not NAME=VALUE, an unknown name, or a value
            ``reference_settings`` refuses.
    """
    import argparse

    import heli3dof
    from heli3dof import generated
    from sim.cli.args import model_assignments

    try:
        over = model_assignments(given) if given.strip() else {}
    except argparse.ArgumentTypeError as exc:
        raise ValueError(f"--reference: {exc}") from None
    names = [n for n in generated.REFERENCE_Q_NAMES if n != "dt"]
    unknown = [n for n in over if n not in names]
    if unknown:
        raise ValueError(f"--reference: unknown name(s) {unknown}; it has {names}")
    return list(heli3dof.reference_settings(dt=dt, **over))


def header(rate_hz: float, law_dir: Path | None = None, rig_file: Path | None = None,
           reference: str = "") -> str:
    """The header text for the law and rig at ``rate_hz`` (``reference``: see
    :func:`reference_q`)."""
    import heli3dof
    from heli3dof import generated

    prefix, names = law_of(law_dir)
    p, physical, lag = values(names, rig_file)
    dt = 1.0 / rate_hz
    source = "the package's lab set" if rig_file is None else f"the rig file {rig_file.name}"
    law = "the package's law" if law_dir is None else f"the law of {law_dir.name}"
    rows = (("RIG_P_INIT", p, ", ".join(names)),
            ("RIG_PHYS_INIT", physical, "l1, d, I_thetatheta, I_phiphi, F_min, "
             "F_max, K_f, V_min, V_max"),
            ("RIG_QE_INIT", heli3dof.estimator_settings(dt=dt, motor_lag=lag),
             ", ".join(generated.ESTIMATOR_Q_NAMES)),
            ("RIG_QR_INIT", reference_q(dt, reference), ", ".join(generated.REFERENCE_Q_NAMES)))
    lines = [f"/* Written by firmware/rig_params.py ({law}, {source}); do not edit. */",
             "#ifndef RIG_PARAMS_H", "#define RIG_PARAMS_H", "", "#ifndef RIG_LAW",
             f"#define RIG_LAW {prefix}", f"#define RIG_LAW_UP {prefix.upper()}",
             f"#define RIG_NP {len(names)}", "#ifdef RIG_DOUBLE",
             f'#define RIG_LAW_HEADER "{prefix}.h"', "#else",
             f'#define RIG_LAW_HEADER "{prefix}_f32.h"', "#endif", "#endif", ""]
    for name, vals, what in rows:
        lines += [f"/* {what} */", f"#define {name} {initializer(vals)}"]
    return "\n".join(lines + ["", "#endif", ""])


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="The rig loop's settings header.")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--rate", type=float, default=1000.0)
    ap.add_argument("--law-dir", type=Path, default=None)
    ap.add_argument("--rig", type=Path, default=None)
    ap.add_argument("--reference", default="", metavar="NAME=VALUE,...",
                    help="the command generator's settings (f_psib, f_thb, rate_psib, "
                         "rate_thb, thb_min, thb_max)")
    args = ap.parse_args(argv)
    try:
        text = header(args.rate, args.law_dir, args.rig, args.reference)
    except ValueError as exc:
        print(f"rig_params.py: {exc}", file=sys.stderr)
        return 2
    args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
