#!/usr/bin/env python3
"""Bond time of several lmp-mortar builds on the same lattice, run by run.

A/B comparison for a shared or noisy machine: the builds take turns
(round 1: A, B, ...; round 2: A, B, ...), each run is the bench_bonds.py
lattice deck, and the fastest `Bond` time of each build over the rounds
counts. Stock bond_style harmonic (Debian's build, run through the first
binary) can be added as a yardstick.

    cmake -S . -B build-native -DMORTAR_ARCH=native && cmake --build build-native --target lmp-mortar
    tools/bench/compare_builds.py build/lmp-mortar build-native/lmp-mortar --harmonic
    tools/bench/compare_builds.py build/lmp-mortar build-native/lmp-mortar --nx 578 --ny 578 --steps 300

Python 3 standard library only.
"""
import argparse
import os
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_bonds  # noqa: E402  (the lattice deck, the runner and the log parser)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("binaries", nargs="+", help="lmp-mortar binaries to compare")
    p.add_argument("--nx", type=int, default=183, help="discs per row (default 183: ~100k bonds)")
    p.add_argument("--ny", type=int, default=183, help="rows (default 183)")
    p.add_argument("--steps", type=int, default=1500, help="timed steps per run (default 1500)")
    p.add_argument("--warmup", type=int, default=100)
    p.add_argument("--rounds", type=int, default=4, help="runs per build, interleaved (default 4)")
    p.add_argument("--harmonic", action="store_true", help="also run bond_style harmonic")
    p.add_argument("--temp", type=float, default=1e-3)
    p.add_argument("--seed", type=int, default=84923)
    args = p.parse_args(argv)
    args.ny_cells = (args.ny + 1) // 2
    args.np, args.mpirun = 1, "mpirun"
    binaries = [os.path.abspath(b) for b in args.binaries]
    for b in binaries:
        if not os.path.exists(b):
            p.error(f"{b} not found")

    runs = [(b, "mortar") for b in binaries] + ([(binaries[0], "harmonic")] if args.harmonic else [])
    best = {}
    workdir = tempfile.mkdtemp(prefix="compare_builds.")
    try:
        for k in range(args.rounds):
            for binary, style in runs:
                args.lmp = binary
                r = bench_bonds.run_style(style, args, workdir)
                key = (binary, style)
                best.setdefault(key, []).append(r["Bond"])
                print(f"round {k + 1}: {style:8s} {binary}: Bond {r['Bond']:.4f} s", flush=True)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    bonds_steps = r["bonds"] * r["steps"]
    print(f"\n{r['atoms']} discs, {r['bonds']} bonds, {r['steps']} steps, fastest of {args.rounds}:")
    for (binary, style), times in best.items():
        t = min(times)
        print(f"  {style:8s} {t:.4f} s  {1e9 * t / bonds_steps:6.2f} ns/bond/step  {binary}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
