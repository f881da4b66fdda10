"""Figures of the sim package: the PNGs are produced with the expected size (no pixel test)."""
from __future__ import annotations

import struct
from pathlib import Path

import pytest

from sim import get_scenario, simulate
from sim.cli.main import main
from sim.run.plots import DPI, FIGSIZE, plot_baseline_comparison, plot_remark3, plot_run
from studies.figures import FIGURES, make_figures

FAST = {"rtol": 1e-6, "atol": 1e-8}


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) from the PNG IHDR chunk."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def short_run():
    return simulate(get_scenario("step", t_final=2.0), **FAST)


def test_plot_run_writes_png_of_expected_size(short_run, tmp_path):
    path = plot_run(short_run, tmp_path / "sub" / "run.png")
    assert path.stat().st_size > 20_000
    assert png_size(path) == (int(FIGSIZE[0] * DPI), int(FIGSIZE[1] * DPI))


def test_comparison_and_remark3_figures(short_run, tmp_path):
    base = simulate(get_scenario("step", t_final=2.0), law="baseline", **FAST)
    runs = [("baseline", base), ("two-timescale", short_run)]
    p1 = plot_baseline_comparison(runs, tmp_path / "b.png")
    p2 = plot_remark3([("plain", short_run), ("baseline", base)], tmp_path / "r.png")
    for p in (p1, p2):
        width, height = png_size(p)
        assert p.stat().st_size > 20_000 and width >= 800 and height >= 400


def test_make_figures_subset_and_names(tmp_path):
    assert len(FIGURES) == len(set(FIGURES)) and all(f.endswith(".png") for f in FIGURES)
    [(path, seconds)] = make_figures(tmp_path, workers=1, only=["step_vtol.png"])
    assert path == tmp_path / "step_vtol.png" and path.stat().st_size > 20_000 and seconds > 0
    with pytest.raises(ValueError, match="unknown figure"):
        make_figures(tmp_path, only=["fig7.png"])


def test_cli_simulate_plot(tmp_path):
    out = tmp_path / "cli.png"
    # --allow-infeasible: the lab sine from rest needs more than the lab rotors give (exit 3)
    assert main(["simulate", "--scenario", "sine", "--t-final", "2", "--plot", str(out),
                 "--track-tol", "10", "--allow-infeasible"]) == 0
    assert png_size(out) == (int(FIGSIZE[0] * DPI), int(FIGSIZE[1] * DPI))


def test_figures_entry_rejects_zero_workers(capsys):
    from studies.figures import main

    with pytest.raises(SystemExit) as exc:
        main(["--workers", "0"])
    assert exc.value.code == 2
    assert "--workers must be >= 1" in capsys.readouterr().err
