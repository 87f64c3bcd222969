#!/usr/bin/env python3
"""Instructions per bond per step of bond_style mortar and harmonic.

Runs the lattice deck of bench_bonds.py under valgrind's callgrind, which
counts instructions (repeatable whatever else the machine is doing), and
reports the count of the bond force routine divided by bonds x steps.

    /usr/bin/python3 tools/bench/instructions.py [--nx 60 --ny 40 --steps 300]
    /usr/bin/python3 tools/bench/instructions.py --step --nx 40 --steps 200   # whole step

valgrind 3.19 (Debian bookworm) cannot execute AVX-512 and reports a CPU
without it, so the default (portable) build runs its AVX2 copy of the bond
loop under valgrind; a -DMORTAR_ARCH=native build on an AVX-512 CPU stops.
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_bonds  # noqa: E402  (same deck, one definition)

ROUTINE = {"harmonic": r"BondHarmonic::compute",
           "mortar": r"BondMortar::eval<|law_pass<|add_forces\("}  # the loop and its passes


def callgrind(arguments: list, workdir: str) -> None:
    """Run valgrind's callgrind; explain the one failure users meet."""
    proc = subprocess.run(["valgrind", "--tool=callgrind"] + arguments, cwd=workdir,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if proc.returncode == 0:
        return
    if proc.returncode == -signal.SIGILL or "unhandled instruction" in proc.stderr:
        sys.exit("instructions.py: valgrind cannot run this build's instructions (valgrind 3.19 "
                 "has no AVX-512, which a -DMORTAR_ARCH=native build uses on this CPU). Count "
                 "the default (portable) build, whose AVX2 copy valgrind runs:\n  "
                 "cmake -S . -B build-portable -DMORTAR_ARCH= && "
                 "cmake --build build-portable -j2 --target lmp-mortar\n  "
                 "tools/bench/instructions.py --lmp build-portable/lmp-mortar")
    sys.exit(f"instructions.py: valgrind failed (exit {proc.returncode}):\n{proc.stderr[-2000:]}")


def instructions(style: str, args: argparse.Namespace, workdir: str) -> float:
    deck = bench_bonds.deck(style, args.nx, args.ny, args.steps, 0, temp=0.01, seed=4928)
    path = os.path.join(workdir, f"in.{style}")
    with open(path, "w") as f:
        f.write(deck)
    out = os.path.join(workdir, f"callgrind.{style}")
    callgrind([f"--callgrind-out-file={out}", args.lmp, "-in", path,
               "-log", os.path.join(workdir, f"log.{style}"), "-screen", "none"], workdir)
    report = subprocess.run(["callgrind_annotate", out], check=True, capture_output=True,
                            text=True).stdout
    total = 0
    for line in report.splitlines():
        if re.search(ROUTINE[style], line):
            total += int(line.split()[0].replace(",", ""))
    log = open(os.path.join(workdir, f"log.{style}")).read()
    bonds = int(re.findall(r"^\s*\d+\s+(\d+)\s+\S+\s*$", log, re.M)[-1])
    return total / (bonds * args.steps)


def step_instructions(variant: str, args: argparse.Namespace, workdir: str) -> float:
    """Instructions per particle per step of the whole time-step loop
    (Verlet::run only: no set-up) of bench_scaling's bonded / contacts-only
    decks (same periodic packing, mortar bonds + gran/hooke/history or
    gran/hooke/history alone)."""
    import bench_scaling  # noqa: E402  (the whole-step decks)
    if variant == "bonded":
        deck = bench_scaling.make_deck("mortar", args.nx, args.steps, 0, contacts=True)
    else:
        deck = bench_scaling.make_deck("harmonic", args.nx, args.steps, 0, contacts=True, remove_bonds=True)
    path = os.path.join(workdir, f"in.step_{variant}")
    with open(path, "w") as f:
        f.write(deck)
    out = os.path.join(workdir, f"callgrind.step_{variant}")
    log = os.path.join(workdir, f"log.step_{variant}")
    callgrind([f"--callgrind-out-file={out}", "--toggle-collect=*Verlet::run*", args.lmp,
               "-in", path, "-log", log, "-screen", "none"], workdir)
    report = subprocess.run(["callgrind_annotate", out], check=True, capture_output=True, text=True).stdout
    m = re.search(r"^\s*([0-9,]+)\s+(\(100.0%\)\s+)?PROGRAM TOTALS", report, re.M)
    total = int(m.group(1).replace(",", ""))
    atoms = int(re.findall(r"with (\d+) atoms", open(log).read())[-1])
    return total / (atoms * args.steps)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--nx", type=int, default=60)
    p.add_argument("--ny", type=int, default=40)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--step", action="store_true",
                   help="whole step instead: bonded (mortar + contacts) against contacts only, "
                        "per particle per step, on an nx x nx periodic packing")
    p.add_argument("--lmp", default=os.path.join(bench_bonds.ROOT, "build", "lmp-mortar"))
    args = p.parse_args()
    if args.step:
        with tempfile.TemporaryDirectory() as workdir:
            counts = {v: step_instructions(v, args, workdir) for v in ("contacts", "bonded")}
        for v, n in counts.items():
            print(f"{v:9s} {n:8.1f} instructions per particle per step (whole step)")
        print(f"ratio bonded/contacts = {counts['bonded'] / counts['contacts']:.2f}")
        return
    with tempfile.TemporaryDirectory() as workdir:
        counts = {s: instructions(s, args, workdir) for s in ("harmonic", "mortar")}
    for style, n in counts.items():
        print(f"{style:9s} {n:7.1f} instructions per bond per step")
    print(f"ratio mortar/harmonic = {counts['mortar'] / counts['harmonic']:.2f}")


if __name__ == "__main__":
    main()
