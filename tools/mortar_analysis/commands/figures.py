"""``figures``: the seed paper's pictures at chosen stages.

One column per stage, one row per picture kind:

* ``particles``: the discs to scale (coloured by fragment, type,
  displacement or speed);
* ``springs``: the intact mortar springs (bonds) as lines between disc
  centres; a broken spring is missing, so cracks show as gaps;
* ``forces``: the normal-force distribution: each intact spring coloured
  by its normal force (red tension, blue compression, one colour scale for
  all stages) and drawn wider the larger |fn| is (needs the bond dump);
* ``cracks``: every spring broken so far as a short crack segment across
  it (red tension, blue shear) over the faint particles and springs.
"""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Sequence

import numpy as np

from .. import draw
from ..errors import AnalysisError
from ..run import Run
from . import common

KINDS = ("particles", "springs", "forces", "cracks")


def make_figures(run: Run, stages: str | Sequence[str], kinds: Sequence[str], out: str | Path,
                 color: str = "fragment", panel: float = 2.6, dpi: float = 150.0,
                 fmax: float | None = None, separate: bool = False,
                 progress: bool | None = None) -> list[Path]:
    """Draw the stage figure(s); returns the files written."""
    for k in kinds:
        if k not in KINDS:
            raise AnalysisError(f"unknown picture kind {k!r} (choose from {', '.join(KINDS)})")
    frames = run.atom_index.select(stages)
    need_forces = "forces" in kinds
    data = [common.stage_data(run, snap, need_forces)
            for snap in run.trajectory.iterate(frames, progress, "stages")]
    rmax = max(float(np.max(sd.snap.radius)) for sd in data)
    extent = common.extent_of([sd.snap.pos for sd in data], rmax)
    if need_forces and fmax is None:
        fmax = max((float(np.max(np.abs(sd.bonds.fn))) for sd in data if len(sd.bonds)),
                   default=1.0) or 1.0
    aspect = (extent[3] - extent[2]) / (extent[1] - extent[0])
    title_h, bar_w = 0.4, 0.55
    cell_w, cell_h = panel, panel * aspect
    out = Path(out)
    written: list[Path] = []
    groups = ([[(r, c)] for r in range(len(kinds)) for c in range(len(data))] if separate
              else [[(r, c) for r in range(len(kinds)) for c in range(len(data))]])
    for group in groups:
        rows = sorted({r for r, _ in group})
        cols = sorted({c for _, c in group})
        width = cell_w * len(cols) + bar_w + 0.2
        height = (cell_h + title_h) * len(rows) + 0.1
        fig = draw.new_figure(width, height, dpi)
        for rr, r in enumerate(rows):
            kind = kinds[r]
            bar = None
            for cc, c in enumerate(cols):
                sd = data[c]
                left = (0.1 + cc * cell_w) / width
                bottom = (height - (rr + 1) * (cell_h + title_h)) / height
                ax = fig.add_axes([left, bottom, cell_w / width * 0.97, cell_h / height])
                info = {"particles": "particles", "springs": f"{len(sd.bonds)} springs",
                        "forces": "normal forces", "cracks": f"{len(sd.broken)} broken"}[kind]
                title = f"step {sd.snap.step}\n{info}"
                draw.setup_space(ax, extent, title)
                if kind == "particles":
                    bar = common.draw_particles(ax, run, sd, color)
                elif kind == "springs":
                    common.draw_springs(ax, sd)
                elif kind == "forces":
                    norm = common.draw_forces(ax, sd, fmax)
                    bar = (norm, "RdBu_r", "normal force (+ tension)")
                elif kind == "cracks":
                    common.draw_cracks(ax, run, sd)
            if bar is not None:
                from matplotlib import colormaps
                from matplotlib.cm import ScalarMappable
                norm, cmap, label = bar
                bottom = (height - (rr + 1) * (cell_h + title_h)) / height
                cax = fig.add_axes([(0.1 + len(cols) * cell_w + 0.05) / width,
                                    bottom + 0.1 * cell_h / height, 0.12 / width,
                                    0.8 * cell_h / height])
                cb = fig.colorbar(ScalarMappable(norm=norm, cmap=colormaps[cmap]), cax=cax)
                cb.set_label(label, fontsize=7)
                cb.ax.tick_params(labelsize=6)
        if separate:
            r, c = group[0]
            path = out.with_name(f"{out.stem}_{kinds[r]}_{data[c].snap.step}{out.suffix or '.png'}")
        else:
            path = out if out.suffix else out.with_suffix(".png")
        written.append(draw.save(fig, path))
    return written


def add_parser(sub, parents) -> None:
    p = sub.add_parser("figures", parents=parents, help="stage pictures: particles, springs, "
                       "normal forces, cracks", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--stages", default="first,last", help="steps, first, last, all, A:B, "
                   "every:K or #i, comma separated (default first,last)")
    p.add_argument("--kinds", default="particles,springs,forces",
                   help=f"picture kinds, comma separated, of {', '.join(KINDS)} "
                   "(default particles,springs,forces)")
    p.add_argument("--color", choices=common.COLOR_MODES, default="fragment",
                   help="disc colours of the particles picture (default fragment)")
    p.add_argument("--fmax", type=float, help="force of the full colour scale (default: the "
                   "largest |fn| of the stages shown)")
    p.add_argument("--panel", type=float, default=2.6, help="panel width, inches")
    p.add_argument("--dpi", type=float, default=150.0)
    p.add_argument("--separate", action="store_true", help="one file per stage and kind "
                   "(OUT_kind_step.png)")
    p.add_argument("-o", "--out", default="figures.png")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    run = common.run_from_args(args)
    kinds = [k.strip() for k in args.kinds.split(",") if k.strip()]
    paths = make_figures(run, args.stages, kinds, args.out, args.color, args.panel, args.dpi,
                         args.fmax, args.separate, args.progress)
    for p in paths:
        print(p)
    return 0
