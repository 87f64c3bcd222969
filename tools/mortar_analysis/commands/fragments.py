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
import csv
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Iterator

import numpy as np

from .. import draw
from ..errors import AnalysisError
from ..network import Fragments, find_fragments
from ..run import Run
from ..trajectory import progress_bar
from . import common

ROW_FIELDS = ["step", "fragment", "particles", "mass", "x", "y", "vx", "vy", "min_id", "gap",
              "v_away", "status"]


def iter_stage_fragments(run: Run, stages: str, gap_tol: float | None = None,
                         progress: bool | None = None, keep: set[int] | None = None
                         ) -> Iterator[tuple[Fragments, object | None]]:
    """(Fragments, snapshot or None) of each stage, one at a time; the
    snapshot is given only for the stage numbers in `keep` (pictures)."""
    keep = keep or set()
    if run.has_dumps:
        frames = run.atom_index.select(stages)
        for k, snap in enumerate(run.trajectory.iterate(frames, progress, "fragments")):
            yield run.fragments(snap, gap_tol), (snap if k in keep else None)
        return
    top = run.topology
    r = top.radius if top.radius is not None else np.full(top.natoms, 0.5)
    m = top.mass if top.mass is not None else np.pi * r ** 2
    for k, s in enumerate(progress_bar(data_steps(run, stages), None, "fragments", progress)):
        st = run.bonds_at(s)
        fr = find_fragments(s, top.ids, top.pos, m, r, st.idx, None, gap_tol, run.body_mask())
        yield fr, (SimpleNamespace(pos=top.pos, radius=r) if k in keep else None)


def data_steps(run: Run, stages: str) -> list[int]:
    """Stages without an atom dump: steps, first (the data file's), last
    (the last break)."""
    top = run.topology
    steps = []
    for t in str(stages).split(","):
        t = t.strip()
        if t.lower() == "first":
            steps.append(top.timestep)
        elif t.lower() == "last":
            steps.append(int(run.breaks.step[-1]) if len(run.breaks) else top.timestep)
        else:
            try:
                steps.append(int(t))
            except ValueError:
                raise AnalysisError(f"without an atom dump stages are steps, first or last; "
                                    f"not {t!r}") from None
    return steps


def stage_count(run: Run, stages: str) -> int:
    return len(run.atom_index.select(stages)) if run.has_dumps else len(data_steps(run, stages))


def panel_choice(n: int, maxp: int) -> set[int]:
    """At most maxp stage numbers out of n, evenly spread, first and last included."""
    if maxp <= 0 or n == 0:
        return set()
    if n <= maxp:
        return set(range(n))
    return {int(round(v)) for v in np.linspace(0, n - 1, maxp)}


def stage_fragments(run: Run, stages: str, gap_tol: float | None = None,
                    progress: bool | None = None) -> list[Fragments]:
    """Fragments of every stage, labels dropped (a list: for scripts and
    tests; the command line streams instead)."""
    out = []
    for fr, _ in iter_stage_fragments(run, stages, gap_tol, progress):
        fr.labels = None
        out.append(fr)
    return out


@dataclass
class Evolution:
    """Per-stage numbers kept for the fragmentation plot (a few per stage)."""

    steps: list[int] = field(default_factory=list)
    count: list[int] = field(default_factory=list)
    main_fraction: list[float] = field(default_factory=list)
    separated: list[int] = field(default_factory=list)

    def add(self, fr: Fragments, min_size: int) -> None:
        big = fr.size >= min_size
        self.steps.append(fr.step)
        self.count.append(int(np.sum(big)))
        self.main_fraction.append(float(fr.mass[0] / fr.mass.sum()))
        self.separated.append(int(np.sum((fr.status == "separated") & big)))


def fragments_table(run: Run, stages: str, csv_path: str | Path, min_size: int = 1,
                    gap_tol: float | None = None, panels: int = 4,
                    progress: bool | None = None):
    """Stream the stages: rows written to `csv_path` as each stage is done;
    returns (Evolution, [(Fragments, snapshot)] of the picture stages)."""
    keep = panel_choice(stage_count(run, stages), panels)
    evo = Evolution()
    shown = []
    csv_path = Path(csv_path)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=ROW_FIELDS)
        w.writeheader()
        for fr, snap in iter_stage_fragments(run, stages, gap_tol, progress, keep):
            for row in fr.rows():
                if row["particles"] >= min_size or row["fragment"] == 0:
                    w.writerow({"step": fr.step, **row})
            evo.add(fr, min_size)
            if snap is not None:
                shown.append((fr, snap))
            else:
                fr.labels = None
    return evo, shown


def plot_fragments(evo: Evolution, shown, out: Path, dpi: float, panel: float,
                   min_size: int) -> Path:
    evolution = len(evo.steps) > 1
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
        left = (0.1 + n * panel + 0.6) / width
        ax = fig.add_axes([left, 0.15, 3.2 / width, 0.72])
        ax.step(evo.steps, evo.count, where="post", color="black", label="fragments")
        ax.step(evo.steps, evo.separated, where="post", color="#777777", ls="--",
                label="separated")
        from matplotlib.ticker import MaxNLocator
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_xlabel("step")
        ax.set_ylabel(f"fragments (>= {min_size} particles)")
        ax.legend(fontsize=7, loc="center left")
        ax.grid(alpha=0.3)
        ax2 = ax.twinx()
        ax2.plot(evo.steps, evo.main_fraction, color=draw.TENSION_COLOR, lw=1.2)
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
    evo, shown = fragments_table(run, args.stages, args.csv, args.min_size, args.gap,
                                 args.panels, args.progress)
    print(args.csv)
    lines = list(zip(evo.steps, evo.count, evo.main_fraction, evo.separated))
    for step, count, frac, sep in (lines if len(lines) <= 20 else lines[:3] + lines[-3:]):
        print(f"step {step}: {count} fragment(s) of >= {args.min_size} particles, main body "
              f"{frac:.1%} of the mass, {sep} separated")
    out = Path(args.out)
    print(plot_fragments(evo, shown, out if out.suffix else out.with_suffix(".png"),
                         args.dpi, args.panel, args.min_size))
    return 0
