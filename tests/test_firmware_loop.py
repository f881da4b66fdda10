"""The rig loop's firmware (firmware/rig_loop.c) through its line protocol: the host program
and the target under QEMU flown by the simulator's plant through the fault scenarios
(firmware/lockstep.py), each judged (firmware/judge.py); the fault state's unit checks
(firmware/rig_unit.c); the protocol's bad lines; the settings against the package's."""
from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import heli3dof
from heli3dof import generated

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "firmware"))
import judge  # noqa: E402
import lockstep  # noqa: E402
import scenarios  # noqa: E402

ARM = bool(shutil.which("arm-none-eabi-gcc") and shutil.which("qemu-system-arm"))
needs_arm = pytest.mark.skipif(not ARM, reason="needs arm-none-eabi-gcc and qemu-system-arm")
#: The scenarios the target flies too: all of them.
TARGET = {sc.name for sc in scenarios.SCENARIOS}


def _scenario(name: str) -> scenarios.Scenario:
    return next(sc for sc in scenarios.SCENARIOS if sc.name == name)


def _make(build: Path, *targets: str, **var: str) -> None:
    extra = [f"{k}={v}" for k, v in var.items()]
    subprocess.run(["make", "-s", "-C", str(REPO / "firmware"), f"BUILD={build}",
                    f"PY={sys.executable}", *extra, *targets], check=True)


@pytest.fixture(scope="module")
def build(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("rig")
    _make(out, "rig-replay", "rig-replay-double", "rig-unit", "board-check-host",
          *(["rig-uart", "rig-board-arm"] if ARM else []))
    return out


@pytest.fixture(scope="module")
def host_run(build):
    return lockstep.run_all(build, set())


def test_settings_header_is_the_packages_lab_set(build):
    text = (build / "rig_params.h").read_text()

    def values(name):
        body = re.search(rf"#define {name} \{{(.*)\}}", text).group(1)
        return [float(v) for v in re.findall(r"RIG_REAL\(([^)]*)\)", body)]
    assert values("RIG_P_INIT") == list(heli3dof.LAB_P)
    assert values("RIG_PHYS_INIT") == list(generated.LAB_PHYSICAL)
    assert values("RIG_QE_INIT") == list(heli3dof.estimator_settings(dt=0.001))
    assert values("RIG_QR_INIT") == list(heli3dof.reference_settings(dt=0.001))


def test_print_config_names_the_lab_rig(build):
    cfg = lockstep.config(build)
    assert {"rate_hz": 1000, "counts_psi": 8192, "counts_theta": 4096, "counts_phi": 4096,
            "width_psi": 16, "width_theta": 16, "width_phi": 16, "dir_psi": 1, "dir_theta": 1,
            "dir_phi": 1, "theta_rest": 0.0, "hold_max_ticks": 50, "ramp_ticks": 1000,
            "precision": "float"}.items() <= cfg.items()
    assert (cfg["v_min"], cfg["v_max"]) == tuple(generated.LAB_PHYSICAL[7:])
    # a rig of another configuration prints its own
    other = build / "other"
    _make(other, "rig-replay", RIG_CFLAGS="-DRIG_COUNTS_PSI=4096 -DRIG_DIR_PHI=-1 "
          "-DRIG_WIDTH_THETA=32 -DRIG_MOTOR_FRONT=1")
    cfg = lockstep.config(other)
    assert (cfg["counts_psi"], cfg["dir_phi"], cfg["width_theta"], cfg["motor_front"]) == (
        4096, -1, 32, 1)
    # and flies it: the plant reads that configuration's registers and channels
    nominal = _scenario("nominal")
    flight = lockstep.fly([str(other / "rig_replay")], nominal, cfg)
    assert judge.judge(nominal, flight, flight, cfg) == []


def test_make_C_firmware_rig_replay_builds_into_firmware_build():
    dry = subprocess.run(["make", "-n", "-C", str(REPO / "firmware"), "rig-replay"],
                         capture_output=True, text=True, check=True).stdout
    assert "-o build/rig_replay" in dry


def test_rig_unit_checks_pass(build):
    res = subprocess.run([str(build / "rig_unit")], capture_output=True, text=True)
    assert res.returncode == 0 and res.stdout.strip() == "rig-unit: ok", res.stdout


def test_board_template_runs_its_tick_off_the_board(build):
    """firmware/board/rig_board.c against stand-in hooks (board/host/board_check.c): the
    timer's setup, the order of a tick, the state reports, an overrun run, a re-arm."""
    res = subprocess.run([str(build / "board_check")], capture_output=True, text=True)
    assert res.returncode == 0 and res.stdout.strip() == "board-check: ok", res.stdout


@needs_arm
def test_board_template_builds_for_the_cortex_m4f_without_a_float_promotion(build):
    """Built with -Wconversion -Wdouble-promotion -Werror (firmware/Makefile); no double
    arithmetic helper in the object."""
    syms = subprocess.run(["arm-none-eabi-nm", str(build / "rig_board_arm.o")],
                          capture_output=True, text=True, check=True).stdout
    assert "TIM6_DAC_IRQHandler" in syms and "SysTick_Handler" not in syms
    assert not re.search(r"__aeabi_d|__adddf3|__muldf3", syms)


def test_host_flies_every_scenario_as_it_must(host_run):
    results, bad = host_run
    assert bad == []
    figs = {name: r["host"] for name, r in results["scenarios"].items()}
    for name in ("garbage", "stuck"):        # landed: hold, ramp, V = 0 at a known tick
        assert figs[name]["longest_hold_ticks"] == 50
    assert figs["garbage"]["time_to_zero_s"] == pytest.approx(1.049, abs=1e-9)
    assert figs["stuck"]["time_to_zero_s"] == pytest.approx(3.049, abs=1e-9)
    for name in ("glitch", "jump"):          # one tick on the prediction, no landing
        assert figs[name]["longest_hold_ticks"] == 1 and figs[name]["time_to_zero_s"] is None
    assert figs["setpoint-nan"]["final"][4] == 1000     # every bad set-point counted


def test_readme_fault_table_is_a_fresh_host_run(host_run):
    """firmware/README.md's fault table is the committed results file's, and a run now
    renders the same table (a stale figure fails)."""
    from studies.results import blocks

    committed = json.loads(lockstep.RESULTS.read_text())
    readme = blocks(lockstep.README.read_text())[lockstep.BLOCK]
    assert readme == judge.table(committed)
    assert judge.table(host_run[0]) == readme


def test_judge_and_agree_catch_wrong_flights(host_run, build):
    """The oracles fail plausible wrong flights: a nominal flight judged as a landing, a
    voltage left on after a trip, a ramp that starts late, a target one count off."""
    cfg = lockstep.config(build)
    by = {sc.name: sc for sc in scenarios.SCENARIOS}
    nominal = lockstep.fly([str(build / "rig_replay")], by["nominal"], cfg)
    assert judge.judge(by["garbage"], nominal, nominal, cfg)       # never landed
    garbage = lockstep.fly([str(build / "rig_replay")], by["garbage"], cfg)
    assert judge.judge(by["garbage"], garbage, nominal, cfg) == []
    on = dict(vars(garbage))
    on["V"] = garbage.V.copy()
    on["V"][-1] = (0.5, 0.5)
    assert any("not 0" in m for m in judge.judge(by["garbage"], judge.Flight(**on), nominal, cfg))
    late = dict(vars(garbage))
    late["state"] = np.where(np.arange(len(garbage.t)) == np.flatnonzero(garbage.state == 2)[0],
                             1, garbage.state)
    assert judge.judge(by["garbage"], judge.Flight(**late), nominal, cfg)
    moved = dict(vars(nominal))
    moved["x"] = nominal.x + np.array([0, 0, 2 * math.pi / 4096 * 3, 0, 0, 0])
    assert judge.agree(nominal, judge.Flight(**moved))
    assert judge.agree(nominal, nominal) == []


def test_bad_lines_answer_err_and_leave_the_loop_alone(build):
    lines = ["30000 30000 30000 1.0 0.3", "30000 30000 x 1.0 0.3", "99999999999 0 0 0 0",
             "30000 30000 30000 1.0", "30000 30000 30000 1.0 0.3 7", "rearm 1 2",
             "30000 30000 30000 1.0 0.3", "quit"]
    out = subprocess.run([str(build / "rig_replay")], input="\n".join(lines) + "\n",
                         capture_output=True, text=True, check=True).stdout.splitlines()
    assert len(out) == len(lines)
    assert all(o.startswith("ERR ") for o in out[1:6]), out
    assert out[6].split()[2] == "RUN" and out[7].split()[1] == "1"     # one tick ran
    bad = subprocess.run([str(build / "rig_replay"), "--frobnicate"], capture_output=True,
                         text=True)
    assert bad.returncode == 2 and len(bad.stderr.splitlines()) == 1


def test_double_build_flies_nominal_as_the_float_build(host_run, build):
    cfg = lockstep.config(build)
    nominal = _scenario("nominal")
    f64 = lockstep.fly([str(build / "rig_replay_double")], nominal, cfg)
    f32 = lockstep.fly([str(build / "rig_replay")], nominal, cfg)
    assert judge.judge(nominal, f64, f64, cfg) == []
    assert judge.agree(f64, f32) == []


@needs_arm
def test_target_flies_the_scenarios_and_agrees_with_the_host(build):
    _, bad = lockstep.run_all(build, TARGET)
    assert bad == []


def _fma_count(elf: Path) -> int:
    dis = subprocess.run(["arm-none-eabi-objdump", "-d", str(elf)], capture_output=True,
                         text=True, check=True).stdout
    return len(re.findall(r"\svf[mn]+[as]\.f32\s", dis))


@needs_arm
def test_gnu_c_target_contracts_and_still_agrees(build, tmp_path):
    """GNU C lets GCC fuse a * b + c where the ISO build has none of its own; the fused
    target still flies the nominal scenario as the host does."""
    _make(tmp_path, "rig-uart", STD="gnu11")
    assert _fma_count(tmp_path / "rig_uart.elf") > _fma_count(build / "rig_uart.elf")
    cfg = lockstep.config(build)
    nominal = _scenario("nominal")
    host = lockstep.fly([str(build / "rig_replay")], nominal, cfg)
    target = lockstep.fly([str(REPO / "firmware" / "run-uart"), str(tmp_path / "rig_uart.elf")],
                          nominal, cfg)
    assert judge.judge(nominal, target, target, cfg) == [] and judge.agree(host, target) == []


def test_readme_cost_tables_are_the_results_file_within_budget():
    """firmware/README.md's cost tables are rendered from firmware/rig-bench.results.json,
    whose builds are -O0, -Os and -O2, each within its budget (at -O0: 10 % of a 1 ms tick
    at 168 MHz with wait states, 1 KB of stack)."""
    from studies.results import blocks

    import rig_bench
    import rig_bench_table

    res = json.loads((REPO / "firmware" / "rig-bench.results.json").read_text())
    readme = blocks((REPO / "firmware" / "README.md").read_text())
    assert {k: readme[k] for k in rig_bench_table.BLOCKS} == rig_bench_table.tables(res)
    assert list(res["builds"]) == list(rig_bench.OPTS) and rig_bench.over_budget(res) == []
    over = json.loads(json.dumps(res))
    over["builds"]["-O0"]["stack_bytes"] = 1716       # the -O0 stack without the pragma
    assert rig_bench.over_budget(over)


@needs_arm
@pytest.mark.parametrize("opt", ["-O0", "-Os", "-O2"])
def test_float_objects_need_only_libm_memset_and_memcpy(opt, tmp_path):
    """What firmware/README.md says the generated float files need from the libraries."""
    mcu = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]
    gen = REPO / "generated" / "c"
    objs = []
    for src in sorted(gen.glob("heli3dof_f32_*.c")):
        obj = tmp_path / (src.stem + ".o")
        subprocess.run(["arm-none-eabi-gcc", *mcu, "-std=c11", opt, f"-I{gen}", "-c", str(src),
                        "-o", str(obj)], check=True)
        objs.append(str(obj))
    nm = subprocess.run(["arm-none-eabi-nm", "-u", *objs], capture_output=True, text=True,
                        check=True).stdout
    undefined = {ln.split()[-1] for ln in nm.splitlines() if ln.strip().startswith("U ")
                 and not ln.split()[-1].startswith("heli3dof_f32_")}   # the self-test's calls
    assert undefined <= {"sinf", "cosf", "memset", "memcpy"}, undefined
    assert "`memset` and `memcpy`" in (REPO / "firmware" / "README.md").read_text()


def test_a_logged_run_replays_answer_for_answer(build, tmp_path):
    """rig_replay < NAME.in (the lines of a flight, lockstep.py --lines) answers exactly
    what the flight got: the loop is a function of its lines."""
    cfg = lockstep.config(build)
    glitch = _scenario("glitch")
    flight = lockstep.fly([str(build / "rig_replay")], glitch, cfg)
    lockstep.write_lines(flight, tmp_path / "glitch")
    replay = subprocess.run([str(build / "rig_replay")], stdin=(tmp_path / "glitch.in").open(),
                            capture_output=True, text=True, check=True).stdout
    assert replay == (tmp_path / "glitch.out").read_text()
    assert len(replay.splitlines()) == len(flight.t) + 1          # every tick and quit


#: The command generator's settings that pass the excitation schedule nearly as it is (its
#: elevation reaches 0.65 rad, beyond the default thb_max).
EXCITATION_REFERENCE = "f_psib=2,f_thb=2,rate_psib=1,rate_thb=1,thb_max=0.7"


def test_the_excitation_schedule_is_the_simulators_excitation(build):
    """rig_excitation.c's set-points are the simulator's `excitation` flat commands
    (sim/model/scenarios.py, a separate implementation): to 1e-12 rad in double, 1e-6 in
    float, over the 90 s flight."""
    from heli3dof.models import PlantParams
    from sim.model.scenarios import get_scenario

    n = 90001
    ref = get_scenario("excitation").reference(np.arange(n) / 1000.0, PlantParams("lab", 0.0, 1.0))
    for program, tol in (("rig_replay_double", 1e-12), ("rig_replay", 1e-6)):
        out = subprocess.run([str(build / program), "--print-excitation", str(n)],
                             capture_output=True, text=True, check=True).stdout
        sp = np.loadtxt(out.splitlines())
        assert np.max(np.abs(sp[:, 0] - ref[:, 0])) < tol and np.max(np.abs(sp[:, 1] - ref[:, 5])) < tol
    bad = subprocess.run([str(build / "rig_replay"), "--print-excitation", "x"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1


def test_the_firmware_flies_the_excitation_and_its_log_identifies_the_rig(tmp_path):
    """The float loop, built with EXCITATION_REFERENCE, flies the schedule for 60 s on the
    identification issue's rig (studies.reference.rig_flight: its friction, pendulum, rotor
    lag and gains; an independent simulation): RUN at every tick, within the voltage limits;
    heli3dof-identify on its log (encoder counts and the voltages the loop wrote) recovers
    the rig within the identification goals."""
    from heli3dof.logfile import write_log
    from identify.cli import main as identify
    from studies.reference import rig_flight
    import tomllib

    build = tmp_path / "exc"
    _make(build, "rig-replay", REFERENCE=EXCITATION_REFERENCE)
    cfg = lockstep.config(build)
    sc = lockstep.excitation(build, 60.0, cfg["rate_hz"])
    f = lockstep.fly([str(build / "rig_replay")], sc, cfg, step=rig_flight.rig_step(),
                     z0=np.zeros(8))
    assert set(f.state.tolist()) == {0} and not np.any(f.status & 1024)
    assert np.all((f.V > cfg["v_min"]) & (f.V < cfg["v_max"]))
    steps = np.array([2 * math.pi / cfg[f"counts_{a}"] for a in ("psi", "theta", "phi")])
    write_log(tmp_path / "log.csv", f.t, np.round(f.x[:, 0::2] / steps).astype(np.int64), f.V)
    assert identify([str(tmp_path / "log.csv"), "--out", str(tmp_path / "rig.toml")]) == 0
    with open(tmp_path / "rig.toml", "rb") as fh:
        fit = tomllib.load(fh)["fit"]
    goals = {"epsilon": 0.05, "c_theta": 0.02, "motor_lag": 0.02}   # the others: 1 %
    for name, true in rig_flight.TRUE.items():
        assert abs(fit[name][0] / true - 1) <= goals.get(name, 0.01), (name, fit[name], true)
