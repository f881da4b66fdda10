"""``python -m studies.rig_docs --rig-law DIR [--full-law DIR] --out docs/quanser_rig.md``: the rig table.

Runs the paper's law, the law derived for ``quanser_rig`` and the law derived for
``quanser_full`` on the ``quanser_full`` rig model (:mod:`sim.model.rig`), lab
parameters (``derive.mechanics.full_rig_parameters``: lab ``epsilon``, ``Omega2``,
``J_ratio``) with ``nu`` 0 and 0.9 and friction off and on (``c_theta = 0.2``,
``c_psi = 0.1``), for the sine (Figs. 4-6) and step (Figs. 2-3) commands, and writes
the table between the ``<!-- rig-table -->`` markers of the page, and
``derive.mechanics.mechanics_report()`` between its ``<!-- mechanics -->`` markers. A law whose folder
is not given or holds no emitted package is skipped, with a note under the table.
One progress line per row goes to stderr.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path
from types import ModuleType

from derive.mechanics import full_rig_parameters, mechanics_report

from heli3dof.cli import Parser
from studies.footer import footer
from sim.model.rig import load_law, run
from sim.model.scenarios import get_scenario

BEGIN, END = "<!-- rig-table:begin -->", "<!-- rig-table:end -->"
MECH_BEGIN, MECH_END = "<!-- mechanics:begin -->", "<!-- mechanics:end -->"
T_FINAL = 40.0
NUS = (0.0, 0.9)
FRICTION = ((0.0, 0.0), (0.2, 0.1))           # (c_theta, c_psi): off, on
LAWS = (("paper", "paper's law"), ("rig", "quanser_rig law"), ("full", "quanser_full law"))


def _load(folder: Path | None, plant: str) -> tuple[ModuleType | None, str | None]:
    """The emitted package of ``folder``, or ``None`` and the note that says why not."""
    if folder is None:
        return None, f"the {plant} law (no folder given)"
    try:
        return load_law(folder), None
    except FileNotFoundError:
        return None, (f"the {plant} law ({folder} holds no emitted package: "
                      f"python -m derive --plant {plant} --out {folder})")


def _cell(values: list[float | None], fmt: str) -> str:
    return " / ".join("n/a" if v is None else format(v, fmt) for v in values)


def table(rig_dir: Path | None, full_dir: Path | None = None, log=None) -> str:
    """The Markdown table: flat-output errors (last 10 s of 40 s) and peak roll, three laws."""
    rig_law, rig_note = _load(rig_dir, "quanser_rig")
    full_law, full_note = _load(full_dir, "quanser_full")
    lab = full_rig_parameters()
    eps, om2, j = lab["epsilon"], lab["Omega2"], lab["J_ratio"]
    have = {"paper": True, "rig": rig_law is not None, "full": full_law is not None}
    names = " / ".join(label.split(" ")[0].replace("'s", "") for _, label in LAWS)
    rows = [f"| command | nu | c_theta, c_psi | yaw error, {names} | pitch error, {names} "
            f"| peak roll, {names} |",
            "|---|---:|---:|---:|---:|---:|"]
    for name in ("sine", "step"):
        scenario = get_scenario(name, t_final=T_FINAL)
        for nu in NUS:
            for c_theta, c_psi in FRICTION:
                start = time.perf_counter()
                res = [run(law, scenario, eps, om2, j, rig_law, nu=nu, c_theta=c_theta,
                           c_psi=c_psi, full_law=full_law) if have[law] else None
                       for law, _ in LAWS]
                yaw = [r and r.err_psib for r in res]
                pitch = [r and r.err_thb for r in res]
                roll = [r and r.max_phi for r in res]
                rows.append(f"| {name} | {nu:g} | {c_theta:g}, {c_psi:g} | {_cell(yaw, '.2g')} deg "
                            f"| {_cell(pitch, '.2g')} deg | {_cell(roll, '.1f')} deg |")
                if log is not None:
                    log(f"studies.rig_docs: {name}, nu = {nu:g}, c = ({c_theta:g}, {c_psi:g}): "
                        f"{time.perf_counter() - start:.1f} s")
    notes = [n for n in (rig_note, full_note) if n]
    return "\n".join(rows + ([""] + [f"Not measured: {n}." for n in notes] if notes else []))


def _between(text: str, begin: str, end: str, body: str) -> str:
    head, rest = text.split(begin, 1)
    return f"{head}{begin}\n{body}{end}{rest.split(end, 1)[1]}"


def main(argv: list[str] | None = None) -> int:
    """Replace the table of ``--out`` (between its markers) with a fresh measurement."""
    ap = Parser(prog="python -m studies.rig_docs", description=__doc__)
    ap.add_argument("--rig-law", "--law-dir", dest="rig_law", type=Path,
                    help="folder emitted by python -m derive --plant quanser_rig --out DIR")
    ap.add_argument("--full-law", type=Path,
                    help="folder emitted by python -m derive --plant quanser_full --out DIR")
    ap.add_argument("--out", type=Path, required=True, help="Markdown page with the markers")
    args = ap.parse_args(argv)
    try:
        text = args.out.read_text()
    except OSError as exc:
        ap.error(f"--out {args.out}: {exc.strerror} (the page with the table's markers)")
    for begin, end in ((BEGIN, END), (MECH_BEGIN, MECH_END)):
        if begin not in text or end not in text:
            ap.error(f"{args.out} has no {begin} ... {end} markers")
    start = time.perf_counter()
    body = table(args.rig_law, args.full_law, log=lambda s: print(s, file=sys.stderr, flush=True))
    foot = "\n".join(footer("make rig-docs", time.perf_counter() - start)).strip()
    text = _between(text, BEGIN, END, f"{body}\n\n{foot}\n")
    args.out.write_text(_between(text, MECH_BEGIN, MECH_END, mechanics_report()))
    print(f"studies.rig_docs: wrote the table of {args.out} in {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
