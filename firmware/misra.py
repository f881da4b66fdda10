"""MISRA C:2012 findings of the firmware's C, by cppcheck's misra addon, against the record.

Usage: python firmware/misra.py [--gen DIR] [--write]

Runs ``cppcheck --addon=misra`` on the generated float files (``generated/c/*_f32_*.c``)
and on the rig loop (``rig_loop.c``, ``rig_encoder.c``, ``rig_excitation.c``,
``board/rig_board.c``), counts the findings per group and rule, and compares them with
firmware/misra-record.json: every finding must be recorded with its rule, count and reason. Exit 0 when the counts
are the record's, 1 otherwise (each difference one line), 2 without cppcheck.
``--write`` rewrites the record's counts (a new rule gets an empty reason, which the
check refuses until one is written) and firmware/README.md's deviation table.
"""
from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

FW = Path(__file__).resolve().parent
REPO = FW.parent
RECORD = FW / "misra-record.json"
README = FW / "README.md"
BLOCK = "misra"
#: The mandatory and required rules cppcheck 2.10 checks; every other is advisory.
REQUIRED = {"1.3", "2.1", "2.2", "3.1", "3.2", "4.1", "5.1", "5.2", "5.3", "5.4", "5.5",
            "5.6", "5.7", "5.8", "6.1", "6.2", "7.1", "7.2", "7.3", "7.4", "8.1", "8.2",
            "8.3", "8.4", "8.5", "8.6", "8.8", "8.10", "8.12", "8.14", "9.1", "9.2", "9.3",
            "9.4", "9.5", "10.1", "10.2", "10.3", "10.4", "10.6", "10.7", "10.8", "11.1",
            "11.2", "11.3", "11.6", "11.7", "11.8", "11.9", "12.2", "12.5", "13.1", "13.2",
            "13.5", "13.6", "14.1", "14.2", "14.3", "14.4", "15.2", "15.3", "15.6", "15.7",
            "16.1", "16.2", "16.3", "16.4", "16.5", "16.6", "16.7", "17.1", "17.2", "17.3",
            "17.4", "17.6", "17.7", "18.1", "18.2", "18.3", "18.6", "18.7", "18.8", "19.1",
            "20.2", "20.3", "20.4", "20.6", "20.7", "20.8", "20.9", "20.11", "20.12",
            "20.13", "20.14", "21.1", "21.2", "21.3", "21.4", "21.5", "21.6", "21.7", "21.8",
            "21.9", "21.10", "21.11", "21.13", "21.14", "21.15", "21.16", "21.17", "21.18",
            "21.19", "21.20", "22.1", "22.2", "22.3", "22.4", "22.5", "22.6", "22.7",
            "22.8", "22.9", "22.10"}


def groups(gen: Path) -> dict[str, tuple[list[Path], list[Path]]]:
    """``{group: (sources, include dirs)}``."""
    rig = [FW / "rig_loop.c", FW / "rig_encoder.c", FW / "rig_excitation.c",
           FW / "board" / "rig_board.c"]
    return {"generated": (sorted(gen.glob("*_f32_*.c")), [gen]),
            "rig": (rig, [FW, FW / "board", FW / "board" / "host", gen])}


def findings(sources: list[Path], includes: list[Path], extra: list[Path] = ()) -> Counter:
    """``Counter({rule: findings})`` of cppcheck's misra addon on ``sources``."""
    out = subprocess.run(["cppcheck", "-q", "--addon=misra", "--std=c11", "-j", "2",
                          *(f"-I{d}" for d in [*includes, *extra]), *map(str, sources)],
                         capture_output=True, text=True, check=True)
    return Counter(re.findall(r"\[misra-c2012-(\d+\.\d+)\]", out.stderr))


def measure(gen: Path) -> dict[str, dict[str, int]]:
    """Counts per group and rule (the rig group with the settings header written)."""
    sys.path.insert(0, str(FW))
    import rig_params

    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "rig_params.h").write_text(rig_params.header(1000.0))
        return {name: dict(sorted(findings(src, inc, [Path(tmp)]).items(),
                                  key=lambda kv: tuple(map(int, kv[0].split(".")))))
                for name, (src, inc) in groups(gen).items()}


def compare(counts: dict, record: dict) -> list[str]:
    """What differs between measured counts and the record (empty: nothing)."""
    bad = []
    for group, rules in counts.items():
        rec = record.get(group, {})
        for rule in sorted(set(rules) | set(rec)):
            n, entry = rules.get(rule, 0), rec.get(rule, {"count": 0, "reason": ""})
            if n != entry["count"]:
                bad.append(f"misra {group}: rule {rule}: {n} finding(s), the record says "
                           f"{entry['count']}")
            elif n and not entry["reason"].strip():
                bad.append(f"misra {group}: rule {rule}: {n} finding(s) without a reason")
    return bad


def table(record: dict) -> str:
    """firmware/README.md's deviation table, from the record."""
    rows = ["| files | rule | kind | findings | reason |", "|---|---|---|---:|---|"]
    for group, rules in record.items():
        for rule, e in rules.items():
            kind = "required" if rule in REQUIRED else "advisory"
            rows.append(f"| {group} | {rule} | {kind} | {e['count']} | {e['reason']} |")
    return "\n".join(rows)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description="MISRA C:2012 findings against the record.")
    ap.add_argument("--gen", type=Path, default=REPO / "generated" / "c")
    ap.add_argument("--write", action="store_true", help="rewrite the record's counts")
    args = ap.parse_args(argv)
    if shutil.which("cppcheck") is None:
        print("misra: cppcheck not found (Debian package cppcheck)", file=sys.stderr)
        return 2
    counts = measure(args.gen)
    record = json.loads(RECORD.read_text())
    if args.write:
        record = {g: {r: {"count": n, "reason": record.get(g, {}).get(r, {}).get("reason", "")}
                      for r, n in rules.items()} for g, rules in counts.items()}
        RECORD.write_text(json.dumps(record, indent=1) + "\n")
        sys.path.insert(0, str(REPO))
        from studies.results import fill

        README.write_text(fill(README.read_text(), {BLOCK: table(record)}))
    bad = compare(counts, record)
    for m in bad:
        print(m)
    total = {g: sum(r.values()) for g, r in counts.items()}
    print(f"misra: {total} findings; " + ("as recorded" if not bad else f"{len(bad)} difference(s)"))
    return 0 if not bad else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
