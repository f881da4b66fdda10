"""``python -m derive [--check]``: re-derive the paper and emit generated/."""
from __future__ import annotations

import argparse
import sys
import time

from derive.emit.emitter import emit_all
from derive.emit.files import diff_files, write_files
from derive.emit.render import ROOT
from derive.pipeline import run_derivation

GENERATED = ROOT / "generated"


def main(argv: list[str] | None = None) -> int:
    """Run the derivation and write (or, with ``--check``, compare) generated/."""
    ap = argparse.ArgumentParser(prog="python -m derive", description=__doc__)
    ap.add_argument("--check", action="store_true",
                    help="regenerate in memory; fail with a unified diff if generated/ is stale")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    print("derive: Eqs. 1-3 -> Eqs. 4-65")
    d = run_derivation(log=print)
    print("emit: generated/")
    files = emit_all(d, log=print)
    if args.check:
        diff = diff_files(files, GENERATED)
        if diff:
            sys.stdout.write(diff)
            print("derive --check: generated/ is stale; run `make derive` and commit it")
            return 1
        print(f"derive --check: generated/ is up to date ({len(files)} files, "
              f"{time.perf_counter() - t0:.1f} s)")
        return 0
    write_files(files, GENERATED)
    print(f"derive: wrote {len(files)} files to generated/ in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
