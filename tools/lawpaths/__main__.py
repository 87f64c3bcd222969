"""python3 -m lawpaths [--out docs/figures/law_paths.png] [--workdir DIR]

Runs each law of bond_style mortar along its path (lawpaths.LAWS) with
lmp-mortar and draws force against deformation, one panel per law, from
the runs' thermo output; prints the peak force and the energy dissipated
(fix mortar f_m[7]) of each.
"""
from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from . import LAWS, ROOT, run_path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python3 -m lawpaths", description=__doc__.split("\n\n")[1])
    p.add_argument("--out", type=Path, default=ROOT / "docs" / "figures" / "law_paths.png")
    p.add_argument("--workdir", type=Path, help="keep the runs here (default: a temporary dir)")
    p.add_argument("--lmp", help="lmp-mortar (default: $MORTAR_LMP or build/lmp-mortar)")
    args = p.parse_args(argv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ncols = 3
    nrows = -(-len(LAWS) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(13.5, 3.75 * nrows), squeeze=False)
    for ax in axes.flat[len(LAWS):]:
        ax.set_visible(False)
    with tempfile.TemporaryDirectory() as tmp:
        base = args.workdir or Path(tmp)
        for n, (name, case) in enumerate(LAWS.items(), start=1):
            print(f"[{n}/{len(LAWS)}] {name}: bond_coeff 1 {case.coeff}", flush=True)
            path = run_path(base / name, case.coeff, list(case.legs), args.lmp)
            ax = axes.flat[n - 1]
            intact = path.col("f_m[1]") > 0
            if case.spring == "normal":
                x, y, labels = path.stretch, path.fn, ("r - r0", "fn (tension > 0)")
            else:
                x, y, labels = path.slip, path.fs, ("us", "fs")
            ax.plot(x[intact], y[intact], "-", lw=1.2)
            ax.plot(x[intact][-1:], y[intact][-1:], "x", color="C3")
            ax.set_title(case.title, fontsize=8.5)
            ax.set_xlabel(labels[0])
            ax.set_ylabel(labels[1])
            ax.grid(alpha=0.3)
            state = "broken" if path.col("f_m[2]")[-1] > 0 else "intact"
            print(f"      peak |force| {abs(y).max():.6g}, dissipated {path.col('f_m[7]')[-1]:.6g}, "
                  f"{state} at the end", flush=True)
    fig.suptitle("bond_style mortar: one bond along a load/unload/reload path (lmp-mortar runs; "
                 "x: last step intact)", fontsize=9)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
