"""MISRA C:2012, checked by cppcheck's misra addon (firmware/misra.py): the generated float
files and the rig loop have exactly the findings firmware/misra-record.json records, each
with a reason, and firmware/README.md's table is the record's."""
from __future__ import annotations

import json
import os
import shutil
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "firmware"))
import misra  # noqa: E402

if shutil.which("cppcheck") is None:
    if os.environ.get("HELI3DOF_REQUIRE_FIRMWARE") == "1":
        pytest.fail("cppcheck not found (HELI3DOF_REQUIRE_FIRMWARE=1)", pytrace=False)
    pytest.skip("needs cppcheck (Debian package cppcheck)", allow_module_level=True)


def test_every_finding_is_recorded_with_its_count_and_a_reason():
    counts = misra.measure(REPO / "generated" / "c")
    assert misra.compare(counts, json.loads(misra.RECORD.read_text())) == []


def test_the_readme_table_is_the_record():
    from studies.results import blocks

    record = json.loads(misra.RECORD.read_text())
    assert blocks(misra.README.read_text())[misra.BLOCK] == misra.table(record)


def test_a_new_finding_fails_the_check(tmp_path):
    """A planted unbraced if (rule 15.6, required) is found, and a count the record does
    not hold, or a finding without a reason, is reported."""
    src = tmp_path / "planted.c"
    src.write_text("int f(int x);\nint f(int x)\n{\n    int y = 0;\n    if (x > 0) y = 1;\n"
                   "    return y;\n}\n")
    assert misra.findings([src], [])["15.6"] == 1
    record = json.loads(misra.RECORD.read_text())
    counts = {g: {r: e["count"] for r, e in rules.items()} for g, rules in record.items()}
    counts["rig"]["15.6"] = 1
    assert any("rule 15.6" in m for m in misra.compare(counts, record))
    rule = next(iter(record["rig"]))
    record["rig"][rule]["reason"] = " "
    counts["rig"].pop("15.6")
    assert any("without a reason" in m for m in misra.compare(counts, record))
