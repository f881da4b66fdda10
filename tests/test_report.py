"""The derivation report's findings: verdicts in generated/DERIVATION.md and in docs/derivation.md.

The drift check guarantees that the committed report is what ``make derive``
renders; these tests assert what it says. The expected verdicts are the
project's findings, written here by hand: the sign error of Eqs. 28, 29, 44 and
58, the missing Omega^2 of Eq. 10, and the OCR repairs.
"""
import re

import pytest
import sympy as sp

from derive.normal_form import ETA_SYMS
from derive.symbols import EPS, OMEGA2, PHI, PHI_D, latex
from tests.conftest import REPO

PAPER_ERRORS = {"10", "28", "29", "44", "58"}
OCR_REPAIRS = {"3", "16", "27", "30", "43", "45", "49", "59"}
REPORT = (REPO / "generated" / "DERIVATION.md").read_text(encoding="utf-8")


def sections() -> dict[str, tuple[str, str]]:
    """Eq. label -> (verdict, section text) from the "### Eq. N: verdict" headings."""
    parts = re.split(r"^### Eq\. (.+?): (.+)$", REPORT, flags=re.M)
    return {eq: (verdict, body) for eq, verdict, body in zip(parts[1::3], parts[2::3], parts[3::3])}


def residual(body: str) -> str:
    m = re.search(r"Residual \(derived - printed, after OCR repair\):\n\n```math\n(.*)\n```", body)
    return m.group(1) if m else ""


def test_every_verdict_of_the_report():
    found = sections()
    assert len(found) == 46     # every printed equation (group) of derive/printed.py
    assert {eq for eq, (v, _) in found.items() if v == "differs (paper error)"} == PAPER_ERRORS
    assert {eq for eq, (v, _) in found.items() if v == "same after OCR repair"} == OCR_REPAIRS
    others = {v for eq, (v, _) in found.items() if eq not in PAPER_ERRORS | OCR_REPAIRS}
    assert others == {"same", "input", "definition", "restatement"}
    # a residual is shown exactly where the paper is wrong
    assert {eq for eq, (_, body) in found.items() if residual(body)} == PAPER_ERRORS


def test_discrepancy_table_lists_the_same_findings():
    table = REPORT.split("## Discrepancies with the printed paper")[1].split("\n## ")[0]
    rows = dict(re.findall(r"^\| ([\w, -]+) \| (differs \(paper error\)|same after OCR repair) \|",
                           table, flags=re.M))
    assert rows == {**{eq: "differs (paper error)" for eq in PAPER_ERRORS},
                    **{eq: "same after OCR repair" for eq in OCR_REPAIRS}}


@pytest.mark.parametrize("eq", ["29", "44", "58"])
def test_printed_law_misses_by_4_phid2_tan_phi(eq):
    """u_d(derived) - u_d(printed) = -4 phi'^2 tan(phi): the sign of 2 phi'^2 tan(phi)."""
    assert residual(sections()[eq][1]) == latex(-4 * PHI_D**2 * sp.tan(PHI))


def test_eq_10_misses_the_factor_omega2():
    """eta1'' = (Omega^2/epsilon) sin(eta1); the paper prints sin(eta1)/epsilon."""
    assert residual(sections()["10"][1]) == latex((OMEGA2 - 1) * sp.sin(ETA_SYMS[0]) / EPS)


def test_the_derivation_page_states_the_reports_findings():
    """docs/derivation.md names the same equations as the report."""
    page = (REPO / "docs" / "derivation.md").read_text(encoding="utf-8")
    sign = re.search(r"\*\*Eqs\. ([\d, ]+): sign error in the paper\.\*\*", page)
    assert sign and set(sign.group(1).split(", ")) == PAPER_ERRORS - {"10"}
    assert re.search(r"\*\*Eq\. 10: missing factor\.\*\*", page)
    ocr = re.search(r"\*\*OCR damage\*\* \(same after repair\): Eqs\. (\d+) and (\d+) print `b`"
                    r" for `phi`;\s+Eqs\. ([\d/, ]+) and (\d+) lose derivative dots", page)
    assert ocr, "docs/derivation.md: OCR summary not found"
    listed = set(ocr.group(1, 2, 4)) | {e for part in ocr.group(3).split(", ") for e in part.split("/")}
    # Eqs. 35 and 65 repeat the garbled Eq. 43 (the report checks them there)
    assert listed - {"35", "65"} == OCR_REPAIRS
