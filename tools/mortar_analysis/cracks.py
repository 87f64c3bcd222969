"""Crack statistics from the broken bonds.

Orientation convention: the crack left by a broken bond runs perpendicular
to the bond (the bond joins the two faces of the crack). Its angle is
measured counter-clockwise from +x in [0, 180) degrees: a vertical bond
leaves a horizontal crack (0 degrees), a horizontal bond a vertical crack
(90 degrees). Histogram bins are centred on multiples of the bin width, so
that 0 (horizontal) and 90 (vertical) are bin centres.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bonddump import BreakSet, SHEAR, TENSION
from .datafile import Topology
from .dumpfile import Box
from .errors import AnalysisError
from .network import match_breaks


def crack_angle(dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """Crack angle (degrees, [0, 180)) of bonds with vector (dx, dy)."""
    bond = np.degrees(np.arctan2(dy, dx))
    return np.mod(bond + 90.0, 180.0)


def orientation_histogram(angles: np.ndarray, nbins: int = 18) -> tuple[np.ndarray, np.ndarray]:
    """(bin centres in degrees, counts); bin k covers [k w - w/2, k w + w/2)
    modulo 180 with w = 180/nbins."""
    if nbins <= 0:
        raise AnalysisError("the number of orientation bins must be > 0")
    w = 180.0 / nbins
    a = np.mod(np.asarray(angles, float) + 0.5 * w, 180.0)
    k = np.minimum((a // w).astype(np.int64), nbins - 1)
    return np.arange(nbins) * w, np.bincount(k, minlength=nbins)


def mean_orientation(angles: np.ndarray) -> tuple[float, float]:
    """Axial mean direction (degrees, [0, 180)) and its resultant length
    R in [0, 1] (1: all cracks parallel, 0: no preferred direction)."""
    if len(angles) == 0:
        return float("nan"), float("nan")
    t = np.radians(2.0 * np.asarray(angles, float))
    c, s = np.mean(np.cos(t)), np.mean(np.sin(t))
    return float(np.mod(np.degrees(np.arctan2(s, c)) / 2.0, 180.0)), float(np.hypot(c, s))


@dataclass
class CrackSet:
    """Broken bonds with their crack angle."""

    breaks: BreakSet
    angle: np.ndarray          # degrees, [0, 180)
    length: np.ndarray         # bond length used for the angle
    source: str                # where the bond directions came from

    def by_mode(self, mode: int) -> np.ndarray:
        return self.breaks.mode == mode


def bond_vectors(topology: Topology, breaks: BreakSet, pos: np.ndarray,
                 box: Box | None) -> tuple[np.ndarray, np.ndarray]:
    """id1 -> id2 vectors of the broken bonds for atom positions `pos`
    (topology order), closest image in periodic directions."""
    i = topology.index(breaks.id1, "breakage log: ", breaks.label)
    j = topology.index(breaks.id2, "breakage log: ", breaks.label)
    dx = pos[j, 0] - pos[i, 0]
    dy = pos[j, 1] - pos[i, 1]
    if box is not None and any(box.periodic[:2]):
        dx, dy = box.min_image(dx, dy)
    return dx, dy


def crack_set(topology: Topology, breaks: BreakSet, frame_positions=None,
              frame_steps: np.ndarray | None = None, box: Box | None = None) -> CrackSet:
    """Crack angles of all breaks.

    With `frame_positions` (a callable: frame number -> (pos, box)) and
    the frames' steps, each bond's direction is taken from the latest frame
    at or before its break (frames read one at a time, only those needed);
    breaks before the first frame, or without frames, use the topology's
    positions."""
    match_breaks(topology, breaks)
    n = len(breaks)
    dx = np.zeros(n)
    dy = np.zeros(n)
    if frame_positions is None or frame_steps is None or len(frame_steps) == 0:
        dx, dy = bond_vectors(topology, breaks, topology.pos, box)
        return CrackSet(breaks, crack_angle(dx, dy), np.hypot(dx, dy), topology.source)
    k = np.searchsorted(frame_steps, breaks.step, side="right") - 1
    before = k < 0
    if np.any(before):
        sub = breaks.subset(before)
        dx[before], dy[before] = bond_vectors(topology, sub, topology.pos, box)
    for f in np.unique(k[~before]):
        sel = k == f
        pos, fbox = frame_positions(int(f))
        dx[sel], dy[sel] = bond_vectors(topology, breaks.subset(sel), pos, fbox)
    return CrackSet(breaks, crack_angle(dx, dy), np.hypot(dx, dy), "atom-dump frames")


def density_map(x: np.ndarray, y: np.ndarray, extent: tuple[float, float, float, float],
                cell: float, weights: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Breaks per unit area on a grid of square cells: (H[ny, nx], xedges,
    yedges)."""
    x0, x1, y0, y1 = extent
    if cell <= 0:
        raise AnalysisError("the density-map cell size must be > 0")
    nx = max(1, int(np.ceil((x1 - x0) / cell)))
    ny = max(1, int(np.ceil((y1 - y0) / cell)))
    xe = x0 + cell * np.arange(nx + 1)
    ye = y0 + cell * np.arange(ny + 1)
    h, _, _ = np.histogram2d(y, x, bins=(ye, xe), weights=weights)
    return h / (cell * cell), xe, ye


def damage_map(break_x: np.ndarray, break_y: np.ndarray, bond_x: np.ndarray,
               bond_y: np.ndarray, extent: tuple[float, float, float, float], cell: float
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fraction of the bonds of each cell that broke (cell by initial bond
    midpoint vs break position); nan where a cell had no bond."""
    hb, xe, ye = density_map(break_x, break_y, extent, cell)
    h0, _, _ = density_map(bond_x, bond_y, extent, cell)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(h0 > 0, hb / h0, np.nan), xe, ye


def timeline(breaks: BreakSet) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Cumulative number of breaks against step: {'total'|'tension'|'shear':
    (steps, counts)} as step functions (one point per distinct step)."""
    out = {}
    for name, sel in (("total", np.ones(len(breaks), bool)), ("tension", breaks.mode == TENSION),
                      ("shear", breaks.mode == SHEAR)):
        s = breaks.step[sel]
        u, c = np.unique(s, return_counts=True)
        out[name] = (u, np.cumsum(c))
    return out
