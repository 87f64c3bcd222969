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


RASTER_ATOMS = 20000


def draw_kind(ax, kind: str, run: Run, sd: common.StageData, color: str, fmax: float | None):
    """Draw one panel; returns (norm, cmap, label) of its colour bar or None."""
    if kind == "particles":
        return common.draw_particles(ax, run, sd, color)
    if kind == "springs":
        common.draw_springs(ax, sd)
    elif kind == "forces":
        norm = common.draw_forces(ax, sd, fmax)
        return (norm, "RdBu_r", "normal force (+ tension)")
    elif kind == "cracks":
        common.draw_cracks(ax, run, sd)
    return None


def render_panel(kind: str, run: Run, sd: common.StageData, color: str, fmax: float | None,
                 extent: Sequence[float], width: float, height: float, dpi: float):
    """One panel rendered alone to an RGBA array (its figure freed at once):
    the final figure then holds pixels, not 10^5 discs and springs per panel."""
    x0, x1, y0, y1 = extent
    scale = min(width / (x1 - x0), height / (y1 - y0))
    fig = draw.new_figure((x1 - x0) * scale, (y1 - y0) * scale, dpi)
    ax = fig.add_axes([0, 0, 1, 1])
    draw.setup_space(ax, extent)
    ax.set_axis_off()
    bar = draw_kind(ax, kind, run, sd, color, fmax)
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba()).copy()
    fig.clear()
    return img, bar


def make_figures(run: Run, stages: str | Sequence[str], kinds: Sequence[str], out: str | Path,
                 color: str = "fragment", panel: float = 2.6, dpi: float = 150.0,
                 fmax: float | None = None, separate: bool = False,
                 progress: bool | None = None, raster: bool | None = None) -> list[Path]:
    """Draw the stage figure(s); returns the files written. raster: render
    each panel to pixels first (default: when there are more than
    RASTER_ATOMS discs; keeps memory low for large systems)."""
    for k in kinds:
        if k not in KINDS:
            raise AnalysisError(f"unknown picture kind {k!r} (choose from {', '.join(KINDS)})")
    frames = run.atom_index.select(stages)
    need_forces = "forces" in kinds
    if raster is None:
        raster = run.topology.natoms > RASTER_ATOMS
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
                if raster:
                    img, b = render_panel(kind, run, sd, color, fmax, extent,
                                          cell_w * 0.97, cell_h, dpi)
                    ax.imshow(img, extent=extent, interpolation="antialiased")
                    draw.setup_space(ax, extent, title)
                else:
                    draw.setup_space(ax, extent, title)
                    b = draw_kind(ax, kind, run, sd, color, fmax)
                bar = b if b is not None else bar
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
    rg = p.add_mutually_exclusive_group()
    rg.add_argument("--raster", dest="raster", action="store_true", default=None,
                    help="render each panel to pixels before composing the figure (default "
                    f"above {RASTER_ATOMS} discs: bounded memory)")
    rg.add_argument("--vector", dest="raster", action="store_false",
                    help="keep every disc and spring as a vector object (PDF/SVG output)")
    p.add_argument("--separate", action="store_true", help="one file per stage and kind "
                   "(OUT_kind_step.png)")
    p.add_argument("-o", "--out", default="figures.png")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    run = common.run_from_args(args)
    kinds = [k.strip() for k in args.kinds.split(",") if k.strip()]
    paths = make_figures(run, args.stages, kinds, args.out, args.color, args.panel, args.dpi,
                         args.fmax, args.separate, args.progress, args.raster)
    for p in paths:
        print(p)
    return 0
