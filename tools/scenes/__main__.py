"""Command line of the scene builder (python3 -m scenes ... from tools/)."""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

from . import builder
from . import scenes as sc

ROOT = Path(os.environ.get("MORTAR_ROOT") or Path(__file__).resolve().parents[2])   # the checkout


def _overrides(items):
    out = {}
    for it in items or []:
        k, _, v = it.partition("=")
        out[k] = float(v) if k != "psd" else v
    return out


def cmd_build(args):
    t = time.time()
    tol = builder.DEFAULT_TOL if args.tol is None else args.tol
    if args.range is not None:
        tol = builder.tol_for_range(args.range)
    try:
        a = builder.build(args.scene, small=args.small, seed=args.seed, psd=args.psd,
                          packing=args.packing, tol=tol, overrides=_overrides(args.set),
                          verbose=args.verbose)
    except ValueError as exc:
        sys.exit(f"scenes build {args.scene}: {exc}")
    stem = args.name or (args.scene + (".small" if args.small else ""))
    cmdline = "python3 -m scenes build " + " ".join(sys.argv[2:])
    data, inc = builder.write(a, args.out, stem, cmdline)
    print(f"{data}: {a.stats['atoms']} discs, {a.stats['bonds']} bonds, packing fraction "
          f"{a.stats['phi_packing']:.4f} (box) / {a.stats['phi_region']:.4f} ({a.stats['region']}),"
          f" coordination {a.stats['coordination']:.2f}, min gap/d {a.stats['min_gap_over_d']:.2e},"
          f" {time.time() - t:.1f} s")
    print(f"{inc}: deck include")
    if args.verbose:
        print(json.dumps(a.stats, indent=1))


def cmd_all(args):
    out = Path(args.out)
    names = args.scenes or list(sc.DEFAULTS)
    for name in names:
        for small in (False, True):
            if args.only_small and not small:
                continue
            t = time.time()
            a = builder.build(name, small=small, seed=args.seed)
            stem = name + (".small" if small else "")
            cmdline = f"python3 -m scenes build {name}{' --small' if small else ''} --seed {args.seed}"
            data, _ = builder.write(a, out / sc.DECK_OF[name], stem, cmdline)
            print(f"{data}: {a.stats['atoms']} discs, {a.stats['bonds']} bonds, phi "
                  f"{a.stats['phi_packing']:.4f} / {a.stats['phi_region']:.4f}, z "
                  f"{a.stats['coordination']:.2f}, {time.time() - t:.1f} s", flush=True)


def cmd_info(args):
    try:
        stats = builder.read_stats(args.data)
    except ValueError as exc:
        sys.exit(str(exc))
    print(json.dumps(stats, indent=1))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m scenes",
                                 description="Deterministic disc-packing scenes for the mortar decks")
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("build", help="build one scene")
    b.add_argument("scene", choices=list(sc.DEFAULTS))
    b.add_argument("--small", action="store_true", help="the small (test) version")
    b.add_argument("--seed", type=int, default=1)
    b.add_argument("--psd", help="grading: mono:D | uniform:DMIN,DMAX | fuller:DMIN,DMAX[,Q] | "
                                 "sieve:D1=P1,D2=P2,... (metres, mass passing)")
    b.add_argument("--packing", choices=["random", "hex"], default="random")
    rng = b.add_mutually_exclusive_group()
    rng.add_argument("--tol", type=float, default=None,
                     help="bond when gap <= tol x (Ri + Rj) (random packings; default "
                          f"{builder.DEFAULT_TOL})")
    rng.add_argument("--range", type=float, default=None, metavar="R",
                     help="interaction range: bond when the centre distance is <= R x (Ri + Rj), "
                          "i.e. --tol R-1 (default 1.1; see docs/mechanism.md)")
    b.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="geometry parameter (metres), e.g. --set W=0.15; see scenes.DEFAULTS")
    b.add_argument("-o", "--out", default=".", help="output directory")
    b.add_argument("--name", help="file stem (default SCENE[.small])")
    b.add_argument("-v", "--verbose", action="store_true")
    b.set_defaults(func=cmd_build)
    a = sub.add_parser("all", help="build every scene, default and small, into OUT/<deck>/")
    a.add_argument("-o", "--out", default=str(ROOT / "inputs"))
    a.add_argument("--seed", type=int, default=1)
    a.add_argument("--only-small", action="store_true")
    a.add_argument("scenes", nargs="*")
    a.set_defaults(func=cmd_all)
    i = sub.add_parser("info", help="print the statistics stored in a data file")
    i.add_argument("data")
    i.set_defaults(func=cmd_info)
    e = sub.add_parser("experiments", help="run the six decks and make docs/figures "
                                            "(python3 -m scenes experiments --help)",
                       add_help=False)
    e.set_defaults(func=None)
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "experiments":
        from . import experiments
        return experiments.main(argv[1:])
    args = ap.parse_args(argv)
    args.func(args)


if __name__ == "__main__":
    main()
