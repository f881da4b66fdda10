"""docs/identification.md: heli3dof-identify on a 60 s log of a rig that differs from the model.

The log comes from the independent rig simulation of :mod:`studies.reference.rig_flight`
(the identification issue's rig: Omega2 x1.15, K_f x0.9, epsilon x1.3, friction 0.2/0.1,
nu 0.9, pendulum 1.25 rad/s^2, rotor lag 1/6 s, lab encoders, 1 kHz). The study runs the
command on it as a user would, times it (wall clock: the page names the machine), and
keeps the identified values with their intervals, the true ones, the held-out validation
and the lab model's validation on the same windows, and the figure; then the rigs of
:mod:`studies.identify_rigs`, identified and flown.

``python -m studies.identify_docs`` (``make identify-docs``) measures and fills the page's
blocks; ``--render`` fills them from the results file alone.
"""
from __future__ import annotations

import contextlib
import io
import sys
import tempfile
import time
import tomllib
from pathlib import Path


from heli3dof.cli import Parser
from heli3dof.outdir import OutputError
from studies.pages import add_force_option, fill_study

PAGE = Path(__file__).resolve().parents[1] / "docs" / "identification.md"
FIGURE = PAGE.parent / "figures" / "identification_validation.png"
NAME = "identify-docs"
TABLE, RIGS = "identify-table", "identify-rigs"
RENDERED = (TABLE, RIGS)
T_LOG = 60.0


def _validation_of(params: list[float], tau: float, flight) -> list[float]:
    """rms free-run errors (rad) of a model on the held-out windows of the flight, each from
    the log's smoothed state (the command's own validation, identify.run.validate)."""
    from identify.log import Log
    from identify.run import Settings, validate
    from studies.reference import rig_flight

    t, counts, volts, _ = flight
    log = Log("flight", t, counts, volts)
    return validate(log, params, tau, Settings(counts=rig_flight.COUNTS)).rms.tolist()


def measure() -> dict:
    """Fly, identify, validate; the rigs (the results file's content without its run record)."""
    from heli3dof import generated
    from studies import identify_rigs
    from identify.cli import main
    from heli3dof.logfile import write_log
    from identify.model import PARAMETERS, nominal
    from studies.reference import rig_flight

    flight = rig_flight.fly(T_LOG)
    with tempfile.TemporaryDirectory() as tmp:
        log, out = Path(tmp) / "flight.csv", Path(tmp) / "rig.toml"
        write_log(log, *flight[:3])
        buf = io.StringIO()
        start = time.perf_counter()
        with contextlib.redirect_stdout(buf):
            code = main([str(log), "--out", str(out), "--plot", str(FIGURE), "--force"])
        seconds = time.perf_counter() - start
        if code != 0:
            raise RuntimeError(f"heli3dof-identify failed on the study's log (exit {code})")
        with open(out, "rb") as f:
            rig = tomllib.load(f)
    lab = nominal(generated.LAB_PHYSICAL)
    fit = rig["fit"]
    return {"t_log": T_LOG, "seconds": seconds, "printed": buf.getvalue().splitlines(),
            "true": dict(rig_flight.TRUE), "fit": {k: list(fit[k]) for k in PARAMETERS + ("motor_lag",)},
            "validation": {"identified": _validation_of([fit[n][0] for n in PARAMETERS],
                                                        fit["motor_lag"][0], flight),
                           "lab": _validation_of([lab[n] for n in PARAMETERS], 0.0, flight)},
            "figure": str(FIGURE.relative_to(PAGE.parent)), "rigs": identify_rigs.measure()}


def render_blocks(data: dict) -> dict[str, str]:
    """The table, the validation lines and the time; the rigs' tables and the footer."""
    from studies.footer import footer_lines
    from studies.identify_rigs import render

    lines = ["| parameter | rig | identified | 95 % interval | error |", "|---|---:|---:|---:|---:|"]
    for name, (v, lo, hi) in data["fit"].items():
        true = data["true"][name]
        lines.append(f"| `{name}` | {true:.5g} | {v:.5g} | [{lo:.5g}, {hi:.5g}] | "
                     f"{100 * (v - true) / true:+.2f} % |")
    outside = [n for n, (_, lo, hi) in data["fit"].items() if not lo <= data["true"][n] <= hi]
    lines += ["", "The intervals hold the encoders' noise, not the smoothing's bias: "
              + (f"the rig's value lies outside the interval of {', '.join(outside)}."
                 if outside else "here every one holds the rig's value.")]
    ident, lab = data["validation"]["identified"], data["validation"]["lab"]
    lines += ["", "Held-out validation (the last quarter of the log, free runs of 2 s from its "
              "smoothed state with the logged voltages), rms error of psi, theta, phi: "
              "identified model "
              + ", ".join(f"{e:.3g}" for e in ident) + " rad; the lab model the law was given, "
              "no lag, on the same windows: " + ", ".join(f"{e:.3g}" for e in lab) + " rad.",
              "", f"![held-out validation]({data['figure']})", "",
              f"The command took {data['seconds']:.1f} s for the {data['t_log']:g} s log "
              "(60 000 rows) on the machine below."]
    return {TABLE: "\n".join(lines).rstrip(),
            RIGS: "\n".join([render(data["rigs"])] + footer_lines(data["run"])).rstrip()}


def write(args) -> Path:
    from studies.footer import run_record

    def measured() -> dict:
        start = time.perf_counter()
        data = measure()
        command = f"make {NAME}" if args.out.resolve() == PAGE else \
            f"python -m studies.identify_docs --out {args.out}"
        data["run"] = run_record(command, time.perf_counter() - start)
        return data

    return fill_study(args.out, NAME, RENDERED, measured, render_blocks, args.force, args.render,
                      args.allow_dirty)


def main(argv: list[str] | None = None) -> int:
    ap = Parser(prog="python -m studies.identify_docs", description=__doc__)
    ap.add_argument("--out", type=Path, default=PAGE, help="the page with the blocks")
    ap.add_argument("--render", action="store_true", help="fill from the results file only")
    add_force_option(ap)
    args = ap.parse_args(argv)
    try:
        write(args)
    except OutputError as exc:
        ap.error(str(exc))
    print(f"studies.identify_docs: wrote the blocks of {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
