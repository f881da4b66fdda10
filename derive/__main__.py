"""``python -m derive [--check] [--plant NAME --prefix PFX --out DIR [--force] [--guard-floor V]]``: re-derive the paper, emit.

Also installed as ``heli3dof-derive``. In a source checkout the default output is
generated/; an installed copy needs ``--out DIR`` (``--check`` alone compares the
installed generated package with a fresh derivation).

The output folder keeps a manifest (.heli3dof-manifest) of the files written: a
later run deletes only listed files it no longer produces, never anything else
(your main.c, drivers/ ... stay). A non-empty folder without that manifest is
refused unless --force is given; --force writes into it (overwriting files of the
names it emits) and still deletes nothing it did not write.

--guard-floor V (with --out DIR, never generated/) emits the laws with V as the floor
of all three singular-state guards (COS_PHI_MIN, A_MIN, UBAR_MIN): with a tiny V, such
as 1e-12, the laws run practically without their clamps, for studies.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from derive.emit.config import DEFAULT_PREFIX, c_configs
from derive.emit.contract import DEFAULT_FLOORS, Floors
from derive.emit.emitter import emit_all
from derive.emit.files import diff_files
from derive.emit.render import IN_CHECKOUT, ROOT
from derive.model import paper_plant, quanser_full_plant, quanser_rig_plant, roll_stiffness_plant
from derive.neglect import DEFAULT_ORDER, MAX_ORDER
from derive.pipeline import run_derivation
from heli3dof.cli import Parser, interruptible, program_name
from heli3dof.outdir import MANIFEST, OutputDir, OutputError, manifest_text

GENERATED = ROOT / "generated"
#: The plants ``--plant`` emits.
PLANTS = {"paper": paper_plant, "roll_stiffness": roll_stiffness_plant,
          "quanser_rig": quanser_rig_plant, "quanser_full": quanser_full_plant}
#: The tool named in the output folder's manifest.
TOOL = "derive"


def main(argv: list[str] | None = None) -> int:
    """Run the derivation and write (or, with ``--check``, compare) generated/."""
    ap = Parser(prog=program_name("heli3dof-derive", "python -m derive"), description=__doc__,
                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true",
                    help="regenerate in memory; fail with a unified diff if the output is stale")
    ap.add_argument("--plant", choices=sorted(PLANTS), default="paper",
                    help="plant to derive (default: the paper's Eqs. 1-3, the contract's model)")
    ap.add_argument("--out", type=Path, default=None, metavar="DIR",
                    help="output folder (default generated/ in a source checkout; use another "
                         "one for a non-default plant or prefix). A manifest, "
                         f"DIR/{MANIFEST}, lists what was written; a later run deletes only "
                         "listed files it no longer emits, never other files")
    ap.add_argument("--force", action="store_true",
                    help="write into a non-empty folder that has no manifest; a file of an "
                         "emitted name that no manifest lists is still refused by name, and "
                         "nothing it did not write is deleted")
    ap.add_argument("--prefix", default=DEFAULT_PREFIX, metavar="PFX",
                    help="prefix of every C symbol, status macro, include guard and header "
                         f"(PFX.h, PFX_f32.h, PFX_controller, PFX_E_NONFINITE; default {DEFAULT_PREFIX})")
    ap.add_argument("--guard-floor", type=float, default=None, metavar="V",
                    help="floor of the singular-state guards COS_PHI_MIN, A_MIN and UBAR_MIN "
                         "in what is emitted (default: the contract's 1e-2); only with --out "
                         "DIR, never for generated/ (a tiny V such as 1e-12 runs the laws "
                         "without their clamps, for studies)")
    ap.add_argument("--order", type=int, default=DEFAULT_ORDER, metavar="N",
                    help="keep every term up to epsilon^N in the flat-output correction and in "
                         "the slow model that does not lower the relative degree; the report "
                         f"lists what is dropped (default {DEFAULT_ORDER}, 0..{MAX_ORDER - 1}; "
                         "nothing is dropped for the paper's plant)")
    args = ap.parse_args(argv)
    if not 0 <= args.order < MAX_ORDER:
        ap.error(f"--order must be in 0..{MAX_ORDER - 1}")
    floors = DEFAULT_FLOORS
    if args.guard_floor is not None:
        if args.out is None or args.out.resolve() == GENERATED.resolve():
            ap.error("--guard-floor needs --out DIR: generated/ holds the contract's "
                     "floors (1e-2)")
        try:
            floors = Floors.uniform(args.guard_floor)
        except ValueError as exc:
            ap.error(str(exc))
    if args.out is None:
        if not (IN_CHECKOUT or args.check):
            ap.error("give --out DIR (outside a source checkout the installed generated "
                     "package is not rewritten)")
        args.out = GENERATED
    try:
        c_configs(args.prefix)
    except ValueError as exc:
        ap.error(str(exc))
    if ((args.plant != "paper" or args.prefix != DEFAULT_PREFIX)
            and args.out.resolve() == GENERATED.resolve()):
        ap.error("generated/ holds the contract's model (the paper's plant, prefix "
                 f"'{DEFAULT_PREFIX}'): give --out for plant '{args.plant}', prefix '{args.prefix}'")
    out = OutputDir(args.out, force=args.force, tool=TOOL)
    try:
        out.check_not_a_file() if args.check else out.prepare()
    except OutputError as exc:
        ap.error(str(exc))
    t0 = time.perf_counter()
    print(f"derive: Eqs. 1-3 -> Eqs. 4-65 (plant '{args.plant}')")
    d = run_derivation(PLANTS[args.plant](), log=print, order=args.order)
    print(f"emit: {args.out}/ (prefix '{args.prefix}'"
          + ("" if floors == DEFAULT_FLOORS else f", guard floor {args.guard_floor:g}") + ")")
    files = emit_all(d, args.prefix, log=print, floors=floors)
    if args.check:
        diff = diff_files({**files, MANIFEST: manifest_text(TOOL, files)}, args.out)
        if diff:
            sys.stdout.write(diff)
            print(f"derive --check: {args.out}/ is stale; run `make derive` and commit it")
            return 1
        print(f"derive --check: {args.out}/ is up to date ({len(files)} files, "
              f"{time.perf_counter() - t0:.1f} s)")
        return 0
    try:
        out.write_files(files)
        removed = out.finish()
    except OutputError as exc:
        ap.error(str(exc))
    except OSError as exc:
        ap.error(f"cannot write into {args.out}: {exc}")
    print(f"derive: wrote {len(files)} files to {args.out}"
          + (f", deleted {len(removed)} it wrote before and no longer emits" if removed else "")
          + f" in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(interruptible("python -m derive", main))
