#!/usr/bin/python3
"""Rewrite the reference YAML files of tests/reference/ from lmp-mortar at
1 rank (README.md of this folder).

    /usr/bin/python3 tests/reference/regenerate.py [CASE ...] [--lmp PATH]

Every case of refcase.CASES by default. Before writing, the case is checked
for robustness: at least one break in each mode before the "init" state and
at least one after it; no break at a reference step; and no bond closer to
its failure threshold than MIN_MARGIN (relative), at any step, nor any break
that passed it by less than that (a state where round-off would decide a
break is no reference). A case that fails stops the script and is not
written.
"""
import argparse
import datetime
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import refcase as rc  # noqa: E402

MIN_MARGIN = 1e-6


def robustness(case, workdir):
    """Run the case once more with the listing of the intact bonds every step
    (fix mortar bonds 1); return (smallest margin, smallest exceedance)."""
    extra = ("dump            bl all local 1 bonds.dump f_m_bonds[1] f_m_bonds[2] "
             "f_m_bonds[5] f_m_bonds[6]\n"
             "dump_modify     bl format float %.17g\n")
    deck = rc.lammps_loading(case, fix_options="log breaks.log bonds 1", extra=extra) + \
        rc.reference_commands(case, dump=False)
    rc.mt.run_lammps(deck, workdir, files=rc.lammps_files(case))
    return (rc.break_margins(case, workdir / "bonds.dump"),
            min(rc.break_exceedances(case, workdir / "breaks.log")))


def generate(case, workdir):
    c = rc.CASES[case]
    run = rc.mt.run_lammps(rc.lammps_loading(case) + rc.reference_commands(case),
                           workdir / "ref", files=rc.lammps_files(case))
    state = rc.state_from_outputs(workdir / "ref", run)
    init, end = state["init"]["step"], state["run"]["step"]
    assert init == c["pre_steps"] and end == init + c["run_steps"], (init, end)
    before = [b for b in state["breaks"] if b[0] <= init]
    after = [b for b in state["breaks"] if b[0] > init]
    problems = []
    for mode in ("tension", "shear"):
        if not [b for b in before if b[3] == mode]:
            problems.append(f"no {mode} break before the init state")
    if not after:
        problems.append("no break between the init and run states")
    if [b for b in state["breaks"] if b[0] in (init, end)]:
        problems.append("a break at a reference step")
    margin, exceed = robustness(case, workdir / "margins")
    if margin < MIN_MARGIN or exceed < MIN_MARGIN:
        problems.append(f"a bond within {MIN_MARGIN:g} of its threshold "
                        f"(margin {margin:.3e}, exceedance {exceed:.3e})")
    if problems:
        raise SystemExit(f"case {case}: not a robust reference: " + "; ".join(problems))
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%a %b %d %H:%M:%S %Y")
    changed = rc.write_yaml(case, state, rc.yaml_path(case), rc.lammps_version(run.log), date)
    print(f"{rc.yaml_path(case)}: {'rewritten' if changed else 'unchanged'}; "
          f"{len(before)} breaks before init, {len(after)} after; "
          f"closest bond to failure {margin:.2e}, smallest exceedance {exceed:.2e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cases", nargs="*", default=sorted(rc.CASES))
    ap.add_argument("--lmp", help="lmp-mortar to run (default $MORTAR_LMP or build/lmp-mortar)")
    args = ap.parse_args()
    if args.lmp:
        rc.mt.LMP = Path(args.lmp).resolve()
    with tempfile.TemporaryDirectory() as tmp:
        for case in args.cases:
            generate(case, Path(tmp) / case)


if __name__ == "__main__":
    main()
