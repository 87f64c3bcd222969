#!/usr/bin/python3
"""Regenerate the pictures of docs/analysis.md.

Runs the tiny notched-plate deck (in.notched, next to this script) with
build/lmp-mortar in a scratch directory, then every subcommand of
mortar_analysis on its output, writing the PNGs (and a small GIF) to
docs/figures/analysis/. The command lines it runs are printed; they are the
examples of the docs page.

    /usr/bin/python3 tools/mortar_analysis/examples/make_docs_figures.py
    ... --lmp build/lmp-mortar --out docs/figures/analysis --workdir /tmp/notched
"""
from __future__ import annotations

import argparse
import os
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
TOOLS = HERE.parents[1]
ROOT = TOOLS.parent
sys.path.insert(0, str(TOOLS))

from mortar_analysis.cli import main as cli  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lmp", default=os.environ.get("MORTAR_LMP", str(ROOT / "build" /
                                                                     "lmp-mortar")))
    ap.add_argument("--out", default=str(ROOT / "docs" / "figures" / "analysis"))
    ap.add_argument("--workdir", help="where the deck runs (default: a temporary directory)")
    args = ap.parse_args()
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    tmp = None
    if args.workdir:
        wd = Path(args.workdir)
        wd.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="notched_")
        wd = Path(tmp.name)
    deck = HERE / "in.notched"
    proc = subprocess.run([args.lmp, "-in", str(deck), "-nocite", "-screen", "none"], cwd=wd,
                          capture_output=True, text=True)
    if proc.returncode != 0:
        print(proc.stdout[-3000:], proc.stderr[-3000:], file=sys.stderr)
        return 1
    print(f"# deck run in {wd}: {args.lmp} -in {deck}")
    inputs = ["--data", "notched.data", "--dump", "atoms.dump", "--bonds", "bonds.dump",
              "--breaks", "breaks.log", "--log", "log.lammps"]
    commands = [
        ["summary", *inputs, "--csv", "summary.csv"],
        ["figures", *inputs, "--stages", "0,3600,3800,last", "--kinds",
         "particles,springs,forces,cracks", "-o", str(out / "figures.png"), "--dpi", "85"],
        ["cracks", *inputs, "--cell", "0.01", "-o", str(out / "cracks.png"), "--json",
         "cracks.json", "--dpi", "100"],
        ["fragments", *inputs, "--stages", "all", "--panels", "3", "--csv", "fragments.csv",
         "-o", str(out / "fragments.png"), "--dpi", "110"],
        ["curve", "--log", "log.lammps", "--x", "v_dd", "--y", "v_load", "--y2", "f_m[2]",
         "--steps", "0:5000", "--xscale", "1e6", "--xlabel", "top-row displacement (um)",
         "--ylabel", "load (N per m of thickness)", "--mark-steps", "3600,3800",
         "-o", str(out / "curve.png"), "--dpi", "110"],
        ["movie", *inputs, "--every", "3", "--width", "3.2", "--dpi", "60", "--fps", "6",
         "-o", str(out / "movie.gif")],
    ]
    cwd = os.getcwd()
    os.chdir(wd)
    try:
        for cmd in commands:
            shown = [c.replace(str(out), "docs/figures/analysis") for c in cmd]
            print("\n$ python3 -m mortar_analysis " + " ".join(shlex.quote(c) for c in shown))
            rc = cli(cmd + ["--no-progress"])
            if rc != 0:
                return rc
    finally:
        os.chdir(cwd)
        if tmp is not None:
            tmp.cleanup()
    return 0


if __name__ == "__main__":
    sys.exit(main())
