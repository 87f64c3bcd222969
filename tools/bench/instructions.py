#!/usr/bin/env python3
"""Instructions per bond per step of bond_style mortar and harmonic.

Runs the lattice deck of bench_bonds.py under valgrind's callgrind, which
counts instructions (repeatable whatever else the machine is doing), and
reports the count of the bond force routine divided by bonds x steps.

    /usr/bin/python3 tools/bench/instructions.py [--nx 60 --ny 40 --steps 300]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_bonds  # noqa: E402  (same deck, one definition)

ROUTINE = {"harmonic": r"BondHarmonic::compute", "mortar": r"BondMortar::eval<"}


def instructions(style: str, args: argparse.Namespace, workdir: str) -> float:
    deck = bench_bonds.DECK.format(style=style, nx=args.nx, nyc=args.ny, temp=0.01, seed=4928,
                                   bond_block=bench_bonds.BOND[style], fix_block=bench_bonds.FIX[style],
                                   dt=bench_bonds.DT, steps=args.steps, warmup=0)
    path = os.path.join(workdir, f"in.{style}")
    with open(path, "w") as f:
        f.write(deck)
    out = os.path.join(workdir, f"callgrind.{style}")
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", args.lmp,
                    "-in", path, "-log", os.path.join(workdir, f"log.{style}"), "-screen", "none"],
                   check=True, cwd=workdir, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    report = subprocess.run(["callgrind_annotate", out], check=True, capture_output=True,
                            text=True).stdout
    total = 0
    for line in report.splitlines():
        if re.search(ROUTINE[style], line):
            total += int(line.split()[0].replace(",", ""))
    log = open(os.path.join(workdir, f"log.{style}")).read()
    bonds = int(re.findall(r"^\s*\d+\s+(\d+)\s+\S+\s*$", log, re.M)[-1])
    return total / (bonds * args.steps)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--nx", type=int, default=60)
    p.add_argument("--ny", type=int, default=40)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--lmp", default=os.path.join(bench_bonds.ROOT, "build", "lmp-mortar"))
    args = p.parse_args()
    with tempfile.TemporaryDirectory() as workdir:
        counts = {s: instructions(s, args, workdir) for s in ("harmonic", "mortar")}
    for style, n in counts.items():
        print(f"{style:9s} {n:7.1f} instructions per bond per step")
    print(f"ratio mortar/harmonic = {counts['mortar'] / counts['harmonic']:.2f}")


if __name__ == "__main__":
    main()
