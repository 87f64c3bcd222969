"""Options shared by the subcommands and the stage drawing used by
``figures`` and ``movie``."""
from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from .. import draw
from ..bonddump import BreakSet, TENSION
from ..dumpfile import Box
from ..network import BondState
from ..run import Run, RunFiles
from ..trajectory import Snapshot


def input_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(add_help=False)
    g = p.add_argument_group("inputs (any subset the subcommand needs)")
    g.add_argument("--data", metavar="FILE", help="LAMMPS data file (topology and bonds at the "
                   "start), e.g. from write_data after create_bonds")
    g.add_argument("--dump", metavar="FILE", nargs="+", default=[],
                   help="atom dump(s), dump custom with id type x y [radius vx vy omegaz ...]; "
                   "several files or a quoted pattern ('atoms.*.dump')")
    g.add_argument("--bonds", metavar="FILE", nargs="+", default=[],
                   help="intact-bond dump(s): dump local of f_ID_bonds[1..7] (fix mortar bonds N)")
    g.add_argument("--breaks", metavar="FILE", nargs="+", default=[],
                   help="breakage log (fix mortar log FILE) and/or breaks dump (dump local of "
                   "f_ID[1..9], fix mortar breaks N)")
    g.add_argument("--log", metavar="FILE", help="LAMMPS log (thermo output)")
    g.add_argument("--atom-style", metavar="STYLE", help="Atoms columns of the data file when "
                   "not 'hybrid sphere bond', e.g. 'hybrid bond sphere' or 'id type x y z "
                   "diameter density molecule'")
    g.add_argument("--engine", choices=("native", "mdanalysis"), default="native",
                   help="atom-dump reader (mdanalysis needs x y z columns; default native)")
    g.add_argument("--coords", choices=("auto", "x", "xu", "xs", "xsu"), default="auto",
                   help="coordinate columns to use (auto: the first of x, xu, xs, xsu)")
    g.add_argument("--density", type=float, default=1.0,
                   help="without a data file: mass = density x disc area (default 1)")
    g.add_argument("--no-mdanalysis", action="store_true",
                   help="read the data file with the package's own parser only (same result; "
                   "skips MDAnalysis: ~6 s and 185 MB for 100,000 atoms and 300,000 bonds)")
    g.add_argument("--include-unbonded", action="store_true",
                   help="count discs that never had a bond (platens, loose grains) as "
                   "fragments too")
    o = p.add_argument_group("output")
    pg = o.add_mutually_exclusive_group()
    pg.add_argument("--progress", dest="progress", action="store_true", default=None,
                    help="progress bar even when stderr is not a terminal")
    pg.add_argument("--no-progress", dest="progress", action="store_false")
    o.add_argument("--quiet", action="store_true", help="no warnings")
    return p


def run_from_args(args: argparse.Namespace) -> Run:
    return Run(RunFiles(data=args.data, dumps=args.dump, bonds=args.bonds, breaks=args.breaks,
                        log=args.log, atom_style=args.atom_style, engine=args.engine,
                        coords=args.coords, density=args.density, progress=args.progress,
                        warn=not args.quiet, include_unbonded=args.include_unbonded,
                        mdanalysis_data=not args.no_mdanalysis))


def bond_segments(pos: np.ndarray, idx: np.ndarray, box: Box | None
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of bonds (closest image: a bond across a
    periodic boundary is drawn from its first atom outwards)."""
    p0 = pos[idx[:, 0]]
    dx = pos[idx[:, 1], 0] - p0[:, 0]
    dy = pos[idx[:, 1], 1] - p0[:, 1]
    if box is not None and any(box.periodic[:2]):
        dx, dy = box.min_image(dx, dy)
    return p0, p0 + np.column_stack([dx, dy])


def extent_of(snaps_pos: Sequence[np.ndarray], rmax: float, pad: float = 0.02
              ) -> tuple[float, float, float, float]:
    lo = np.min([p.min(axis=0) for p in snaps_pos], axis=0) - rmax
    hi = np.max([p.max(axis=0) for p in snaps_pos], axis=0) + rmax
    span = hi - lo
    lo -= pad * span
    hi += pad * span
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


@dataclass
class StageData:
    """What one stage picture needs."""

    snap: Snapshot
    bonds: BondState
    broken: BreakSet


def stage_data(run: Run, snap: Snapshot, need_forces: bool = False,
               prefer: str = "dump") -> StageData:
    return StageData(snap, run.bonds_at(snap.step, need_forces, prefer),
                     run.breaks.upto(snap.step))


COLOR_MODES = ("fragment", "type", "displacement", "speed")


def disc_colors(run: Run, sd: StageData, mode: str):
    """(RGBA per disc, (norm, cmap, label) for a colour bar or None)."""
    s = sd.snap
    if mode == "fragment":
        fr = run.fragments(s, state=sd.bonds)
        return draw.fragment_colors(fr.labels, fr.min_id), None
    if mode == "type":
        return draw.type_colors(s.types), None
    if mode == "displacement":
        ref = run.topology.pos
        d = s.pos - ref
        if s.box is not None and any(s.box.periodic[:2]):
            d = np.column_stack(s.box.min_image(d[:, 0], d[:, 1]))
        val = np.hypot(d[:, 0], d[:, 1])
        c, norm = draw.scalar_colors(val, "viridis", 0.0)
        return c, (norm, "viridis", "displacement")
    if mode == "speed":
        if s.vel is None:
            from ..errors import AnalysisError
            raise AnalysisError("colouring by speed needs vx vy in the atom dump",
                                s.info.path, s.info.line)
        val = np.hypot(s.vel[:, 0], s.vel[:, 1])
        c, norm = draw.scalar_colors(val, "viridis", 0.0)
        return c, (norm, "viridis", "speed")
    raise ValueError(mode)


def draw_particles(ax, run: Run, sd: StageData, color: str):
    colors, bar = disc_colors(run, sd, color)
    draw.draw_discs(ax, sd.snap.pos, sd.snap.radius, colors, edgecolor="#555555",
                    linewidth=0.2)
    return bar


def draw_springs(ax, sd: StageData, width_frac: float = 0.14) -> None:
    s = sd.snap
    d = float(np.median(2 * s.radius))
    draw.draw_discs(ax, s.pos, s.radius, "#eeeeee", edgecolor="#cccccc", linewidth=0.2)
    if len(sd.bonds):
        p0, p1 = bond_segments(s.pos, sd.bonds.idx, s.box)
        draw.draw_segments(ax, p0, p1, "black", width_frac * d)


def draw_forces(ax, sd: StageData, fmax: float, width_frac: float = 0.4):
    """Bonds coloured by fn (red tension, blue compression), width ~ |fn|."""
    from matplotlib import colormaps
    from matplotlib.colors import Normalize
    s = sd.snap
    d = float(np.median(2 * s.radius))
    draw.draw_discs(ax, s.pos, s.radius, "#f4f4f4", edgecolor="#dddddd", linewidth=0.2)
    norm = Normalize(-fmax, fmax)
    if len(sd.bonds):
        fn = sd.bonds.fn
        order = np.argsort(np.abs(fn))          # strongest on top
        p0, p1 = bond_segments(s.pos, sd.bonds.idx[order], s.box)
        colors = colormaps["RdBu_r"](norm(fn[order]))
        w = width_frac * d * np.clip(np.abs(fn[order]) / fmax, 0.0, 1.0)
        draw.draw_segments(ax, p0, p1, colors, np.maximum(w, 0.04 * d))
    return norm


def draw_cracks(ax, run: Run, sd: StageData) -> None:
    """Faint discs (fragment colours) and springs; each broken bond as a crack segment through
    the current midpoint of its two discs, perpendicular to them (red:
    tension, blue: shear)."""
    s = sd.snap
    d = float(np.median(2 * s.radius))
    fr = run.fragments(s, state=sd.bonds)
    colors = draw.fragment_colors(fr.labels, fr.min_id)
    colors[:, :3] = 1.0 - 0.35 * (1.0 - colors[:, :3])       # lightened
    draw.draw_discs(ax, s.pos, s.radius, colors, edgecolor="#c8c8c8", linewidth=0.2)
    if len(sd.bonds):
        p0, p1 = bond_segments(s.pos, sd.bonds.idx, s.box)
        draw.draw_segments(ax, p0, p1, "#a0a0a0", 0.06 * d)
    b = sd.broken
    if len(b):
        top = run.topology
        i = top.index(b.id1)
        j = top.index(b.id2)
        p0, p1 = bond_segments(s.pos, np.column_stack([i, j]), s.box)
        mid = 0.5 * (p0 + p1)
        dxy = p1 - p0
        length = np.full(len(b), d)
        a, c = draw.crack_segments(mid, dxy[:, 0], dxy[:, 1], length)
        colors = np.where((b.mode == TENSION)[:, None],
                          np.array(draw.to_rgba(draw.TENSION_COLOR))[None, :],
                          np.array(draw.to_rgba(draw.SHEAR_COLOR))[None, :])
        draw.draw_segments(ax, a, c, colors, 0.18 * d, zorder=3)


def write_csv(path: str | Path, rows: list[dict]) -> Path:
    import csv
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        if not rows:
            f.write("")
            return path
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow(r)
    return path
