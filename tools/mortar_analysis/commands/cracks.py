"""``cracks``: statistics of the broken springs.

Three panels (or three files with --separate):

* broken springs over time by mode: cumulative numbers of tension, shear
  and all breaks against the step (or, with --log and --x, against a thermo
  column such as the strain, interpolated at the break steps);
* rose diagram of crack orientation: the crack of a broken spring runs
  perpendicular to the spring, so a horizontal crack (a row of broken
  vertical springs) reads horizontal (0/180 degrees); the diagram is
  axial (each bin drawn twice, opposite), stacked tension + shear;
* crack density map: broken springs per unit area on a square grid over
  the specimen (or, with --damage, the broken fraction of each cell's
  springs), with the break positions of the breakage record.

A bond's direction is taken at the latest atom-dump frame before it broke
(only the frames needed are read) or, without a dump, from the data file.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from .. import draw
from ..bonddump import SHEAR, TENSION, BreakSet
from ..cracks import (CrackSet, crack_set, damage_map, density_map, mean_orientation,
                      orientation_histogram, timeline)
from ..errors import AnalysisError
from ..run import Run
from ..thermo import thermo_table
from ..trajectory import progress_bar
from . import common


def compute_cracks(run: Run, until: int | None = None, directions: str = "auto",
                   progress: bool | None = None) -> CrackSet:
    """Crack angles of the breaks (up to `until`)."""
    if not run.has_breaks:
        raise AnalysisError("crack statistics need the breakage log or the breaks dump "
                            "(--breaks FILE)")
    breaks = run.breaks if until is None else run.breaks.upto(until)
    top = run.topology
    use_frames = directions == "frames" or (directions == "auto" and run.has_dumps)
    if directions == "frames" and not run.has_dumps:
        raise AnalysisError("--directions frames needs the atom dump (--dump)")
    if not use_frames:
        return crack_set(top, breaks)
    index = run.atom_index
    traj = run.trajectory
    needed = np.unique(np.searchsorted(index.steps, breaks.step, side="right") - 1)
    needed = needed[needed >= 0]
    bar = iter(progress_bar(range(len(needed)), len(needed), "bond directions", progress))

    def positions(k: int):
        next(bar, None)
        snap = traj.read(index.frames[k])
        return snap.pos, snap.box

    box = index.frames[0].box
    return crack_set(top, breaks, positions, index.steps, box)


def summary_dict(cs: CrackSet, nbins: int) -> dict:
    b = cs.breaks
    out: dict = {"breaks": int(len(b)), "tension": int(np.sum(b.mode == TENSION)),
                 "shear": int(np.sum(b.mode == SHEAR)), "directions_from": cs.source,
                 "bins_deg": orientation_histogram(cs.angle, nbins)[0].tolist()}
    for name, sel in (("all", np.ones(len(b), bool)), ("tension", b.mode == TENSION),
                      ("shear", b.mode == SHEAR)):
        _, counts = orientation_histogram(cs.angle[sel], nbins)
        mean, r = mean_orientation(cs.angle[sel])
        out[f"histogram_{name}"] = counts.tolist()
        out[f"mean_angle_{name}"] = None if np.isnan(mean) else round(mean, 3)
        out[f"alignment_{name}"] = None if np.isnan(r) else round(r, 4)
    if len(b):
        out["first_step"] = int(b.step[0])
        out["last_step"] = int(b.step[-1])
    return out


def _x_of_steps(steps: np.ndarray, log: str | None, xcol: str | None):
    if xcol is None or xcol.lower() == "step":
        return steps.astype(float), "step"
    if log is None:
        raise AnalysisError("--x needs the LAMMPS log (--log FILE)")
    t = thermo_table(log, ["Step", xcol])
    st, xv = t.col("Step"), t.col(xcol)
    order = np.argsort(st, kind="stable")
    return np.interp(steps, st[order], xv[order]), t.names[1]


def plot_timeline(ax, breaks: BreakSet, log: str | None, xcol: str | None) -> None:
    tl = timeline(breaks)
    label = "step"
    styles = {"total": dict(color="#888888", lw=3.0, alpha=0.6),
              "tension": dict(color=draw.TENSION_COLOR, lw=1.4),
              "shear": dict(color=draw.SHEAR_COLOR, lw=1.4, ls="--")}
    for name in ("total", "tension", "shear"):
        s, c = tl[name]
        if len(s) == 0:
            ax.plot([], [], label=f"{name} (0)", **styles[name])
            continue
        x, label = _x_of_steps(s, log, xcol)
        ax.step(np.concatenate([[x[0]], x]), np.concatenate([[0], c]), where="post",
                label=f"{name} ({int(c[-1])})", **styles[name])
    ax.set_xlabel(label)
    ax.ticklabel_format(axis="x", style="sci", scilimits=(-3, 4))
    ax.set_ylabel("broken springs (cumulative)")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    ax.set_title("breaks by mode", fontsize=10)


def plot_rose(ax, cs: CrackSet, nbins: int) -> None:
    w = np.radians(180.0 / nbins)
    b = cs.breaks
    centres, ct = orientation_histogram(cs.angle[b.mode == TENSION], nbins)
    _, cs_ = orientation_histogram(cs.angle[b.mode == SHEAR], nbins)
    th = np.radians(np.concatenate([centres, centres + 180.0]))
    t2 = np.concatenate([ct, ct])
    s2 = np.concatenate([cs_, cs_])
    ax.bar(th, t2, width=w, bottom=0, color=draw.TENSION_COLOR, edgecolor="white", lw=0.5,
           label="tension")
    ax.bar(th, s2, width=w, bottom=t2, color=draw.SHEAR_COLOR, edgecolor="white", lw=0.5,
           label="shear")
    ax.set_theta_zero_location("E")
    ax.set_theta_direction(1)
    ax.set_xticks(np.radians(np.arange(0, 360, 45)))
    ax.tick_params(labelsize=7)
    mean, r = mean_orientation(cs.angle)
    extra = "" if np.isnan(mean) else f"\nmean {mean:.0f}°, alignment {r:.2f}"
    ax.set_title(f"crack orientation (⊥ bond){extra}", fontsize=10)
    ax.legend(fontsize=7, loc="lower left", bbox_to_anchor=(-0.15, -0.12))


def plot_density(ax, fig, run: Run, cs: CrackSet, cell: float | None, damage: bool) -> None:
    top = run.topology
    b = cs.breaks
    r = top.radius if top.radius is not None else np.full(top.natoms, 0.5)
    d = float(np.median(2 * r))
    cell = cell or 2.0 * d
    pos = top.pos
    x0, x1 = pos[:, 0].min() - d, pos[:, 0].max() + d
    y0, y1 = pos[:, 1].min() - d, pos[:, 1].max() + d
    if len(b):
        x0, x1 = min(x0, b.x.min() - d), max(x1, b.x.max() + d)
        y0, y1 = min(y0, b.y.min() - d), max(y1, b.y.max() + d)
    ext = (x0, x1, y0, y1)
    if damage:
        i, j = top.index(top.bonds[:, 0]), top.index(top.bonds[:, 1])
        mid = 0.5 * (pos[i] + pos[j])
        h, xe, ye = damage_map(b.x, b.y, mid[:, 0], mid[:, 1], ext, cell)
        label = "broken fraction of the springs"
        vmax = 1.0
    else:
        h, xe, ye = density_map(b.x, b.y, ext, cell)
        label = "broken springs per unit area"
        vmax = None
    draw.draw_discs(ax, pos, r, "#eeeeee", edgecolor="#dddddd", linewidth=0.2, zorder=0)
    hm = np.ma.masked_where(~(h > 0), h)
    mesh = ax.pcolormesh(xe, ye, hm, cmap="inferno_r", vmin=0, vmax=vmax, zorder=1, alpha=0.85)
    if len(b):
        ax.scatter(b.x, b.y, s=1.5, c="black", zorder=2, lw=0)
    draw.setup_space(ax, (x0, x1, y0, y1), f"crack density (cell {cell:.3g})",
                     axis_labels=True)
    cb = fig.colorbar(mesh, ax=ax, fraction=0.046, pad=0.03)
    cb.set_label(label, fontsize=8)
    cb.ax.tick_params(labelsize=7)


def make_crack_plots(run: Run, out: str | Path, until: int | None = None, nbins: int = 18,
                     cell: float | None = None, damage: bool = False, xcol: str | None = None,
                     directions: str = "auto", separate: bool = False, dpi: float = 150.0,
                     progress: bool | None = None) -> tuple[list[Path], dict]:
    cs = compute_cracks(run, until, directions, progress)
    out = Path(out)
    if not out.suffix:
        out = out.with_suffix(".png")
    written = []
    log = run.files.log
    if separate:
        specs = [("time", None), ("rose", "polar"), ("density", None)]
        for name, proj in specs:
            fig = draw.new_figure(5.0, 4.2, dpi)
            ax = fig.add_subplot(111, projection=proj)
            if name == "time":
                plot_timeline(ax, cs.breaks, log, xcol)
            elif name == "rose":
                plot_rose(ax, cs, nbins)
            else:
                plot_density(ax, fig, run, cs, cell, damage)
            fig.tight_layout()
            written.append(draw.save(fig, out.with_name(f"{out.stem}_{name}{out.suffix}")))
    else:
        fig = draw.new_figure(15.0, 4.6, dpi)
        ax1 = fig.add_subplot(131)
        ax2 = fig.add_subplot(132, projection="polar")
        ax3 = fig.add_subplot(133)
        plot_timeline(ax1, cs.breaks, log, xcol)
        plot_rose(ax2, cs, nbins)
        plot_density(ax3, fig, run, cs, cell, damage)
        fig.tight_layout()
        written.append(draw.save(fig, out))
    summ = summary_dict(cs, nbins)
    return written, summ


def add_parser(sub, parents) -> None:
    p = sub.add_parser("cracks", parents=parents, help="breaks over time by mode, rose diagram "
                       "of crack orientation, crack density map", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--until", type=int, help="only breaks at or before this step")
    p.add_argument("--bins", type=int, default=18, help="orientation bins over 180 degrees "
                   "(default 18: 10 degrees, centred on 0, 10, ..., 170)")
    p.add_argument("--cell", type=float, help="density-map cell size (default 2 diameters)")
    p.add_argument("--damage", action="store_true", help="map the broken fraction of the "
                   "springs instead of breaks per area")
    p.add_argument("--x", dest="xcol", help="thermo column for the time axis (with --log), "
                   "e.g. v_strain or Time")
    p.add_argument("--directions", choices=("auto", "frames", "data"), default="auto",
                   help="bond directions from the atom-dump frame before each break (frames), "
                   "from the data file (data), or frames when a dump is given (auto)")
    p.add_argument("--separate", action="store_true", help="three files OUT_time, OUT_rose, "
                   "OUT_density")
    p.add_argument("--json", metavar="FILE", help="write the counts and histograms as JSON")
    p.add_argument("--dpi", type=float, default=150.0)
    p.add_argument("-o", "--out", default="cracks.png")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    run = common.run_from_args(args)
    paths, summ = make_crack_plots(run, args.out, args.until, args.bins, args.cell, args.damage,
                                   args.xcol, args.directions, args.separate, args.dpi,
                                   args.progress)
    print(f"{summ['breaks']} broken springs: {summ['tension']} tension, {summ['shear']} shear; "
          f"mean crack angle {summ['mean_angle_all']} deg (alignment {summ['alignment_all']}); "
          f"directions from {summ['directions_from']}")
    if args.json:
        Path(args.json).write_text(json.dumps(summ, indent=1) + "\n")
        print(args.json)
    for p in paths:
        print(p)
    return 0
