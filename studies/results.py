"""Results files, and the measured blocks of a page rendered from them.

A study saves everything it measured in a results file (JSON) committed beside
its page (``docs/robustness.md`` -> ``docs/robustness.results.json``); the page is
rendered from that file alone, each measured block between markers::

    <!-- results NAME: rendered from docs/X.results.json by python -m studies.X -->
    ...
    <!-- /results NAME -->

so that a test can render the page again from the file and find any figure that
was edited by hand or left behind by a change of the code (``tests/studies``),
and a page outside docs/ (the README) can carry a block of a study's results
(:func:`fill`).
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

_BLOCK = re.compile(r"<!-- results (?P<name>[\w-]+): [^>]*-->\n(?P<body>.*?)<!-- /results (?P=name) -->",
                    re.S)
# two-sided 97.5 % quantiles of Student's t, by degrees of freedom (95 % intervals)
_T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
         9: 2.262, 10: 2.228, 12: 2.179, 15: 2.131, 19: 2.093, 20: 2.086, 24: 2.064,
         29: 2.045, 30: 2.042, 39: 2.023, 49: 2.010, 99: 1.984}


def results_path(page: Path | str) -> Path:
    """The results file of a page."""
    page = Path(page)
    return page.with_name(page.stem + ".results.json")


def dumps(data: dict) -> str:
    """The JSON text of a results file (NaN must already be None); keys keep their order
    (the order of the designs in a table)."""
    return json.dumps(data, indent=1, allow_nan=False, default=_plain) + "\n"


def save(path: Path | str, data: dict) -> None:
    Path(path).write_text(dumps(data))


def _plain(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        raise TypeError(f"not JSON: {v!r}") from None


def load(path: Path | str) -> dict:
    return json.loads(Path(path).read_text())


def block(name: str, body: str, source: str) -> str:
    """A measured block: ``body`` between its markers; ``source`` names the file and study."""
    return (f"<!-- results {name}: rendered from {source}; do not edit -->\n"
            f"{body.rstrip()}\n<!-- /results {name} -->")


def blocks(text: str) -> dict[str, str]:
    """Name -> body of every measured block of a page."""
    return {m["name"]: m["body"].rstrip() for m in _BLOCK.finditer(text)}


def fill(text: str, bodies: dict[str, str]) -> str:
    """``text`` with the bodies of its blocks named in ``bodies`` replaced."""
    def sub(m):
        if m["name"] not in bodies:
            return m[0]
        head = m[0].split("\n", 1)[0]
        return f"{head}\n{bodies[m['name']].rstrip()}\n<!-- /results {m['name']} -->"
    return _BLOCK.sub(sub, text)


def interval(values) -> tuple[float, float, float]:
    """(mean, lower, upper) of a 95 % confidence interval of the mean (Student's t);
    NaN entries (lost runs) are left out, all-NaN gives NaNs."""
    v = [float(x) for x in values if x is not None and not math.isnan(float(x))]
    if not v:
        return (math.nan,) * 3
    n = len(v)
    mean = sum(v) / n
    if n == 1:
        return mean, math.nan, math.nan
    sd = math.sqrt(sum((x - mean) ** 2 for x in v) / (n - 1))
    dof = max(k for k in _T975 if k <= n - 1)
    half = _T975[dof] * sd / math.sqrt(n)
    return mean, mean - half, mean + half


def separated(a: tuple, b: tuple) -> bool:
    """Two intervals of :func:`interval` that do not overlap."""
    return a[2] < b[1] or b[2] < a[1]
