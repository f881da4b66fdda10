"""Worst-case cycles per call on the Cortex-M4F (studies/bench/m4worst.py): the README tables are
the results file, and a small rerun under QEMU bounds the controller's guard, non-finite and
absurd-angle calls against its nominal one."""
from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest

from studies.bench import m4cases, m4page, m4worst
from studies.results import blocks

REPO = Path(__file__).resolve().parents[1]
TOOLS = shutil.which("arm-none-eabi-gcc") and shutil.which("qemu-system-arm")
#: an absurd roll may cost the controller this much (measured 7.6k cycles with a guard,
#: newlib's __kernel_rem_pio2f; a second sinf/cosf pair there takes it past 14k)
ABSURD_BOUND = 9000


def test_readme_worst_case_tables_are_the_results_file():
    res = json.loads(m4worst.RESULTS.read_text())
    page = blocks((REPO / "firmware" / "README.md").read_text())
    assert page["worst-case"] == m4page.worst_table(res)
    assert page["roll-sweep"] == m4page.sweep_table(res)
    assert page["controller-worst"] == m4page.controller_lines(res)
    assert "times the nominal mean call" in page["controller-worst"]
    assert m4worst.mislabelled(res["cases"]) == []
    assert {r["function"] for r in res["cases"]} == set(m4cases.FUNCTIONS)


def test_mislabelled_finds_a_guard_that_did_not_fire():
    good = {"function": "controller", "class": "guard thrust", "status": 4}
    assert m4worst.mislabelled([good]) == []
    assert m4worst.mislabelled([dict(good, status=0)]) == ["controller guard thrust: status 0"]
    assert m4worst.mislabelled([dict(good, **{"class": "nominal"})]) != []


@pytest.fixture(scope="module")
def controller_calls(tmp_path_factory):
    if not TOOLS:
        if os.environ.get("HELI3DOF_REQUIRE_FIRMWARE") == "1":
            pytest.fail("needs arm-none-eabi-gcc and qemu-system-arm (HELI3DOF_REQUIRE_FIRMWARE=1)")
        pytest.skip("needs arm-none-eabi-gcc and qemu-system-arm")
    cases = m4cases.cases(rows=2, t_final=3.0, functions=("controller",))
    recs = m4worst.measure([c for c in cases if not c.label.startswith("sweep")],
                           tmp_path_factory.mktemp("m4worst"))
    assert m4worst.mislabelled(recs) == []
    return {r["class"]: r for r in recs[2:]}, recs[:2]


def _own(r: dict) -> int:
    return r["cycles"] - r["libm_cycles"]


def test_a_fired_guard_costs_under_twice_the_nominal_call(controller_calls):
    by_class, nominal = controller_calls
    top = max(r["cycles"] for r in nominal)
    # at nominal row 0's roll; a NaN runs both paths in full before it is reported
    for cls, factor in (("guard thrust", 2.0), ("guard eps1", 2.0), ("non-finite", 2.5)):
        r = by_class[cls]
        assert r["cycles"] <= factor * top, (cls, r, top)
        assert r["libm_cycles"] == nominal[0]["libm_cycles"], (cls, r)   # one sinf/cosf pair
    # both paths run: the law's own part of any guarded call (measured 2.3 times its
    # nominal part; near 90 deg sinf/cosf themselves cost more, so the total is not bounded)
    own = max(_own(r) for r in nominal)
    for cls in ("guard cos phi", "guard thrust", "guard eps1"):
        assert _own(by_class[cls]) <= 2.5 * own, (cls, by_class[cls], own)


def test_an_absurd_roll_costs_only_the_librarys_reduction(controller_calls):
    by_class, nominal = controller_calls
    for lab, _ in m4cases.ABSURD:
        alone, guarded = by_class[lab], by_class[f"{lab} + guard thrust"]
        assert alone["libm_cycles"] > 10 * nominal[0]["libm_cycles"]    # the long reduction ran
        assert _own(alone) <= max(_own(r) for r in nominal) + 20
        assert guarded["libm_cycles"] == alone["libm_cycles"]            # not reduced twice
        assert guarded["cycles"] <= ABSURD_BOUND, (lab, guarded)
