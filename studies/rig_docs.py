"""``python -m studies.rig_docs --law-dir DIR --out docs/quanser_rig.md``: the measured rig table.

Runs the paper's law and the law derived for the lab rig on the rig model
(:mod:`sim.model.rig`) for the sine (Figs. 4-6) and step (Figs. 2-3) commands, yaw
inertia ratios ``J = 1`` and ``0.5``, ``epsilon`` at the lab value and at 0, and
writes the table between the ``<!-- rig-table -->`` markers of the page.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from heli3dof.generated import LAB_HELICOPTER

from studies.footer import footer
from sim.model.rig import load_law, run
from sim.model.scenarios import get_scenario

BEGIN, END = "<!-- rig-table:begin -->", "<!-- rig-table:end -->"
T_FINAL = 40.0


def table(law_dir: Path, job=None) -> str:
    """The Markdown table of errors (last 10 s of 40 s) and peak roll, both laws;
    ``job`` (:class:`sim.cli.progress.Sections`) is told of each command's rows."""
    from sim.cli.progress import Sections

    job = Sections("rig_docs", enabled=False) if job is None else job
    rig_law = load_law(law_dir)
    om2 = LAB_HELICOPTER["Omega2"]
    rows = ["| command | J | epsilon | yaw error, paper law | yaw error, rig law | ratio "
            "| pitch error, paper / rig | peak roll, paper / rig |",
            "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name in ("sine", "step"):
        scenario = get_scenario(name, t_final=T_FINAL)
        cases = [(j, eps) for j in (1.0, 0.5) for eps in (LAB_HELICOPTER["epsilon"], 0.0)]
        with job.section(f"{name} runs", total=len(cases)) as bar:
            for j, eps in cases:
                paper, rig = (run(law, scenario, eps, om2, j, rig_law) for law in ("paper", "rig"))
                bar.advance(1)
                ratio = paper.err_psib / rig.err_psib
                rows.append(f"| {name} | {j:g} | {eps:.4g} | {paper.err_psib:.3g} deg "
                            f"| {rig.err_psib:.2g} deg | {ratio:.3g} "
                            f"| {paper.err_thb:.2g} / {rig.err_thb:.2g} deg "
                            f"| {paper.max_phi:.1f} / {rig.max_phi:.1f} deg |")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    """Replace the table of ``--out`` (between its markers) with a fresh measurement."""
    ap = argparse.ArgumentParser(prog="python -m studies.rig_docs", description=__doc__)
    ap.add_argument("--law-dir", type=Path, required=True,
                    help="folder emitted by python -m derive --plant quanser_rig --out DIR")
    ap.add_argument("--out", type=Path, required=True, help="Markdown page with the markers")
    args = ap.parse_args(argv)
    text = args.out.read_text()
    if BEGIN not in text or END not in text:
        ap.error(f"{args.out} has no {BEGIN} ... {END} markers")
    from sim.cli.progress import Sections

    head, rest = text.split(BEGIN, 1)
    start = time.perf_counter()
    job = Sections("rig_docs", total=2)
    body = table(args.law_dir, job)
    foot = "\n".join(footer("make rig-docs", time.perf_counter() - start)).strip()
    args.out.write_text(f"{head}{BEGIN}\n{body}\n\n{foot}\n{END}{rest.split(END, 1)[1]}")
    job.close()
    print(f"studies.rig_docs: wrote the table of {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
