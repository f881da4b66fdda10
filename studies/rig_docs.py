"""``python -m studies.rig_docs --rig-law DIR [--full-law DIR] [--out PAGE] [--render]``: rig table.

Runs the paper's law, the law derived for ``quanser_rig`` and the law derived for
``quanser_full`` on the ``quanser_full`` rig model (:mod:`sim.model.rig`), lab
parameters (``derive.mechanics.full_rig_parameters``: lab ``epsilon``, ``Omega2``,
``J_ratio``) with ``nu`` 0 and 0.9 and friction off and on (``c_theta = 0.2``,
``c_psi = 0.1``), for the sine (Figs. 4-6) and step (Figs. 2-3) commands; saves the
rows, the notes on laws not measured, ``derive.mechanics.mechanics_report()`` and the
run record in the results file beside the page (``docs/quanser_rig.results.json``)
and fills the page's ``<!-- results rig-table: ... -->`` and ``<!-- results
mechanics: ... -->`` blocks from that file (:mod:`studies.rig_render`); the prose
around them is left as it is. A law whose folder is not given or holds no emitted
package is skipped, with a note under the table. One progress line per row goes to
stderr. ``--render`` fills the blocks again from the results file without running.
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path
from types import ModuleType

from heli3dof.cli import Parser
from heli3dof.outdir import OutputError
from sim.model.rig import load_law, run
from sim.model.scenarios import get_scenario
from studies.pages import add_force_option, fill_study
from studies.rig_render import RENDERED, render_blocks

NAME = "rig-docs"
PAGE = Path(__file__).resolve().parents[1] / "docs" / "quanser_rig.md"
T_FINAL = 40.0
NUS = (0.0, 0.9)
FRICTION = ((0.0, 0.0), (0.2, 0.1))           # (c_theta, c_psi): off, on
LAWS = (("paper", "paper"), ("rig", "quanser_rig"), ("full", "quanser_full"))


def _load(folder: Path | None, plant: str) -> tuple[ModuleType | None, str | None]:
    """The emitted package of ``folder``, or ``None`` and the note that says why not."""
    if folder is None:
        return None, f"the {plant} law (no folder given)"
    try:
        return load_law(folder), None
    except FileNotFoundError:
        hint = f"python -m derive --plant {plant} --out {folder}"
        return None, f"the {plant} law ({folder} holds no emitted package: {hint})"


def _instructions(folder: Path | None) -> int | None:
    """Instructions after CSE of the controller emitted into ``folder`` (its CasADi file),
    or None where there is none."""
    import casadi as ca

    path = None if folder is None else Path(folder) / "casadi" / "controller.casadi"
    return ca.Function.load(str(path)).n_instructions() if path and path.is_file() else None


def _num(v: float | None) -> float | None:
    return None if v is None or not math.isfinite(v) else float(v)


def measure(rig_dir: Path | None, full_dir: Path | None = None, log=None) -> dict:
    """The rows of the table (flat-output errors over the last 10 s, peak roll, degrees)
    for the three laws, and the notes on the laws not measured."""
    from derive.mechanics import full_rig_parameters

    rig_law, rig_note = _load(rig_dir, "quanser_rig")
    full_law, full_note = _load(full_dir, "quanser_full")
    lab = full_rig_parameters()
    have = {"paper": True, "rig": rig_law is not None, "full": full_law is not None}
    rows = []
    for name in ("sine", "step"):
        scenario = get_scenario(name, t_final=T_FINAL)
        for nu in NUS:
            for c_theta, c_psi in FRICTION:
                start = time.perf_counter()
                res = [run(law, scenario, lab["epsilon"], lab["Omega2"], lab["J_ratio"],
                           rig_law, nu=nu, c_theta=c_theta, c_psi=c_psi, full_law=full_law)
                       if have[law] else None for law, _ in LAWS]
                rows.append({"command": name, "nu": nu, "c_theta": c_theta, "c_psi": c_psi,
                             **{key: [_num(r and getattr(r, attr)) for r in res]
                                for key, attr in (("yaw", "err_psib"), ("pitch", "err_thb"),
                                                  ("roll", "max_phi"))}})
                if log is not None:
                    log(f"studies.rig_docs: {name}, nu = {nu:g}, c = ({c_theta:g}, {c_psi:g}): "
                        f"{time.perf_counter() - start:.1f} s")
    folders = {"paper": PAGE.parents[1] / "generated", "rig": rig_dir, "full": full_dir}
    return {"t_final": T_FINAL,
            "laws": [{"name": label, "measured": have[law],
                      "instructions": _instructions(folders[law])} for law, label in LAWS],
            "rows": rows, "notes": [n for n in (rig_note, full_note) if n]}


def write(args) -> Path:
    """Measures (unless ``--render``), saves the results file, fills the page's blocks
    (:func:`studies.pages.fill_study`, whose OutputError comes before any run)."""
    from derive.mechanics import mechanics_report
    from studies.footer import run_record

    def measured() -> dict:
        start = time.perf_counter()
        data = measure(args.rig_law, args.full_law,
                       log=lambda s: print(s, file=sys.stderr, flush=True))
        data["mechanics"] = mechanics_report()
        command = (f"make {NAME}" if args.out.resolve() == PAGE else
                   f"python -m studies.rig_docs --out {args.out}")
        data["run"] = run_record(command, time.perf_counter() - start)
        return data

    return fill_study(args.out, NAME, RENDERED, measured, render_blocks, args.force, args.render,
                      args.allow_dirty)


def main(argv: list[str] | None = None) -> int:
    """Fill the blocks of ``--out`` from a fresh measurement (or, ``--render``, the saved one)."""
    ap = Parser(prog="python -m studies.rig_docs", description=__doc__)
    ap.add_argument("--rig-law", "--law-dir", dest="rig_law", type=Path,
                    help="folder emitted by python -m derive --plant quanser_rig --out DIR")
    ap.add_argument("--full-law", type=Path,
                    help="folder emitted by python -m derive --plant quanser_full --out DIR")
    ap.add_argument("--out", type=Path, default=PAGE,
                    help="Markdown page with the blocks (its results file goes beside it)")
    ap.add_argument("--render", action="store_true",
                    help="fill the blocks again from the results file, without running")
    add_force_option(ap)
    args = ap.parse_args(argv)
    start = time.perf_counter()
    try:
        write(args)
    except OutputError as exc:
        ap.error(str(exc))
    print(f"studies.rig_docs: wrote the blocks of {args.out} in "
          f"{time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
