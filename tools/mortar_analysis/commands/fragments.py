"""``fragments``: the connected pieces of the intact-spring graph.

At each stage: the number of fragments, and for each its number of
particles, mass, centre of mass, centre-of-mass velocity (when the dump has
vx vy), the smallest surface gap to the main body (the heaviest fragment),
its speed away from the main body, and its status: ``main``, ``separated``
(gap larger than --gap, default 0.2 median diameters) or ``cracked``
(broken off but still in place). Writes a CSV table (one row per stage and
fragment), a picture of the stages with the fragments coloured and, for
more than one stage, the number of fragments and the main body's mass
fraction against the step.

Without an atom dump the positions are those of the data file (stages are
then any steps; velocities unknown).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from .. import draw
from ..errors import AnalysisError
from types import SimpleNamespace

from ..network import find_fragments
from ..run import Run
from ..trajectory import progress_bar
from . import common


def stage_fragments(run: Run, stages: str, gap_tol: float | None = None,
                    progress: bool | None = None, keep_snapshots: int = 0):
    """[(Fragments, snapshot-or-None)] for the stages; snapshots are kept
    only for the first `keep_snapshots` / last stages (for pictures)."""
    out = []
    if run.has_dumps:
        frames = run.atom_index.select(stages)
        keep = set(_panel_choice(len(frames), keep_snapshots))
        for k, snap in enumerate(run.trajectory.iterate(frames, progress, "fragments")):
            fr = run.fragments(snap, gap_tol)
            out.append((fr, snap if k in keep else None))
        return out
    top = run.topology
    r = top.radius if top.radius is not None else np.full(top.natoms, 0.5)
    m = top.mass if top.mass is not None else np.pi * r ** 2
    steps = []
    for t in str(stages).split(","):
        t = t.strip()
        if t.lower() in ("first", "all"):
            steps.append(top.timestep)
        elif t.lower() == "last":
            steps.append(int(run.breaks.step[-1]) if len(run.breaks) else top.timestep)
        else:
            try:
                steps.append(int(t))
            except ValueError:
                raise AnalysisError(f"without an atom dump stages are steps, first or last; "
                                    f"not {t!r}") from None
    keep = set(_panel_choice(len(steps), keep_snapshots))
    for k, s in enumerate(progress_bar(steps, len(steps), "fragments", progress)):
        st = run.bonds_at(s)
        fr = find_fragments(s, top.ids, top.pos, m, r, st.idx, None, gap_tol)
        out.append((fr, SimpleNamespace(pos=top.pos, radius=r) if k in keep else None))
    return out


def _panel_choice(n: int, maxp: int) -> list[int]:
    if maxp <= 0 or n == 0:
        return []
    if n <= maxp:
        return list(range(n))
    return sorted({int(round(v)) for v in np.linspace(0, n - 1, maxp)})


def table_rows(results, min_size: int = 1) -> list[dict]:
    rows = []
    for fr, _ in results:
        for row in fr.rows():
            if row["particles"] >= min_size or row["fragment"] == 0:
                rows.append({"step": fr.step, **row})
    return rows


def plot_fragments(run: Run, results, out: Path, dpi: float, panel: float,
                   min_size: int) -> Path:
    shown = [(fr, s) for fr, s in results if s is not None]
    evolution = len(results) > 1
    n = len(shown)
    rmax = max((float(np.max(s.radius)) for _, s in shown), default=0.0)
    extent = common.extent_of([s.pos for _, s in shown], rmax) if shown else None
    aspect = (extent[3] - extent[2]) / (extent[1] - extent[0]) if extent else 1.0
    width = max(panel * n, 0.1) + (4.2 if evolution else 0.0) + 0.3
    height = max(panel * aspect + 0.5, 3.2 if evolution else 0.0)
    fig = draw.new_figure(width, height, dpi)
    for k, (fr, s) in enumerate(shown):
        ax = fig.add_axes([(0.1 + k * panel) / width, 0.05, panel * 0.97 / width,
                           (height - 0.5) / height])
        big = int(np.sum(fr.size >= min_size))
        draw.setup_space(ax, extent, f"step {fr.step}: {big} fragment(s)")
        draw.draw_discs(ax, s.pos, s.radius, draw.fragment_colors(fr.labels, fr.min_id),
                        edgecolor="#555555", linewidth=0.2)
        for j in range(min(len(fr), 12)):
            if fr.size[j] >= max(min_size, 2) or j == 0:
                ax.text(fr.x[j], fr.y[j], str(j), fontsize=7, ha="center", va="center",
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", alpha=0.7, lw=0))
    if evolution:
        steps = np.array([fr.step for fr, _ in results])
        count = np.array([int(np.sum(fr.size >= min_size)) for fr, _ in results])
        main = np.array([fr.mass[0] / fr.mass.sum() for fr, _ in results])
        left = (0.1 + n * panel + 0.6) / width
        ax = fig.add_axes([left, 0.15, 3.2 / width, 0.72])
        ax.step(steps, count, where="post", color="black", label="fragments")
        ax.set_xlabel("step")
        ax.set_ylabel(f"fragments (>= {min_size} particles)")
        ax.grid(alpha=0.3)
        ax2 = ax.twinx()
        ax2.plot(steps, main, color=draw.TENSION_COLOR, lw=1.2)
        ax2.set_ylabel("main body mass fraction", color=draw.TENSION_COLOR)
        ax2.set_ylim(0, 1.05)
        ax.set_title("fragmentation", fontsize=10)
    return draw.save(fig, out)


def add_parser(sub, parents) -> None:
    p = sub.add_parser("fragments", parents=parents, help="connected pieces of the intact-"
                       "spring graph: count, size, mass, centre, velocity, separation",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--stages", default="last", help="as for figures (default last)")
    p.add_argument("--gap", type=float, help="surface gap beyond which a piece counts as "
                   "separated (default 0.2 x median diameter)")
    p.add_argument("--min-size", type=int, default=1, help="smallest fragment counted and "
                   "listed (particles; the main body is always listed)")
    p.add_argument("--panels", type=int, default=4, help="at most this many stage pictures")
    p.add_argument("--panel", type=float, default=3.0)
    p.add_argument("--dpi", type=float, default=150.0)
    p.add_argument("--csv", default="fragments.csv", help="table file (default fragments.csv)")
    p.add_argument("-o", "--out", default="fragments.png")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    run = common.run_from_args(args)
    results = stage_fragments(run, args.stages, args.gap, args.progress, args.panels)
    rows = table_rows(results, args.min_size)
    print(common.write_csv(args.csv, rows))
    for fr, _ in results:
        big = fr.size >= args.min_size
        sep = int(np.sum((fr.status == "separated") & big))
        print(f"step {fr.step}: {int(np.sum(big))} fragment(s) of >= {args.min_size} particles "
              f"(of {len(fr)}), main body {int(fr.size[0])} particles "
              f"({fr.mass[0] / fr.mass.sum():.1%} of the mass), {sep} separated")
    out = Path(args.out)
    print(plot_fragments(run, results, out if out.suffix else out.with_suffix(".png"),
                         args.dpi, args.panel, args.min_size))
    return 0
