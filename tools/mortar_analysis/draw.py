"""Drawing helpers (matplotlib object API, Agg canvas: no pyplot state).

Discs are drawn to scale (EllipseCollection in data units), bonds and
cracks as LineCollections whose widths are given in data units and
converted to points for the axes they are drawn in.
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import Normalize, to_rgba
from matplotlib.figure import Figure

TENSION_COLOR = "#d62728"     # red
SHEAR_COLOR = "#1f77b4"       # blue
MAIN_COLOR = "#c8c8c8"
OUTSIDE_COLOR = "#6e6e6e"
FRAGMENT_COLORS = ["#e6550d", "#3182bd", "#31a354", "#756bb1", "#e7ba52", "#d6616b",
                   "#17becf", "#8c6d31", "#ce6dbd", "#637939", "#843c39", "#7b4173"]
TYPE_COLORS = ["#bdbdbd", "#636363", "#9ecae1", "#fdae6b", "#a1d99b", "#bcbddc"]


def new_figure(width: float, height: float, dpi: float) -> Figure:
    fig = Figure(figsize=(width, height), dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


def save(fig: Figure, path: str | Path) -> Path:
    path = Path(path)
    if path.parent and not path.parent.exists():
        path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def setup_space(ax, extent: Sequence[float], title: str | None = None,
                axis_labels: bool = False) -> None:
    x0, x1, y0, y1 = extent
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    if axis_labels:
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.tick_params(labelsize=7)
    else:
        ax.set_xticks([])
        ax.set_yticks([])
    if title:
        ax.set_title(title, fontsize=8)


def points_per_unit(ax) -> float:
    """Points per data unit of an equal-aspect axes (from its box size)."""
    fig = ax.figure
    w_in, h_in = fig.get_size_inches()
    pos = ax.get_position()
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    sx = pos.width * w_in / max(abs(x1 - x0), 1e-300)
    sy = pos.height * h_in / max(abs(y1 - y0), 1e-300)
    return 72.0 * min(sx, sy)


def draw_discs(ax, pos: np.ndarray, radius: np.ndarray, colors, edgecolor="none",
               linewidth: float = 0.0, alpha: float = 1.0, zorder: float = 1) -> None:
    d = 2.0 * np.asarray(radius, float)
    coll = EllipseCollection(d, d, np.zeros(len(d)), units="xy", offsets=np.asarray(pos),
                             offset_transform=ax.transData, facecolors=colors,
                             edgecolors=edgecolor, linewidths=linewidth, alpha=alpha,
                             zorder=zorder)
    ax.add_collection(coll, autolim=False)


def draw_segments(ax, p0: np.ndarray, p1: np.ndarray, colors, width_data, zorder: float = 2,
                  min_points: float = 0.15, **kw) -> LineCollection:
    """Segments p0 -> p1 with widths given in data units (scalar or array)."""
    seg = np.stack([p0, p1], axis=1)
    lw = np.maximum(np.asarray(width_data, float) * points_per_unit(ax), min_points)
    coll = LineCollection(seg, colors=colors, linewidths=lw, zorder=zorder,
                          capstyle="butt", **kw)
    ax.add_collection(coll, autolim=False)
    return coll


def fragment_colors(labels: np.ndarray, min_id: np.ndarray) -> np.ndarray:
    """RGBA per atom: the main body (label 0) grey, every other fragment a
    colour chosen by its smallest atom id (stable from frame to frame),
    atoms outside the body (label -1) dark grey."""
    pal = np.array([to_rgba(c) for c in FRAGMENT_COLORS])
    per_frag = pal[np.asarray(min_id) % len(pal)]
    if len(per_frag):
        per_frag[0] = to_rgba(MAIN_COLOR)
    per_frag = np.vstack([per_frag, [to_rgba(OUTSIDE_COLOR)]])
    lab = np.asarray(labels)
    return per_frag[np.where(lab < 0, len(per_frag) - 1, lab)]


def type_colors(types: np.ndarray) -> np.ndarray:
    pal = np.array([to_rgba(c) for c in TYPE_COLORS])
    return pal[(np.asarray(types) - 1) % len(pal)]


def scalar_colors(values: np.ndarray, cmap: str = "viridis", vmin=None, vmax=None):
    from matplotlib import colormaps
    norm = Normalize(vmin=np.nanmin(values) if vmin is None else vmin,
                     vmax=np.nanmax(values) if vmax is None else vmax)
    return colormaps[cmap](norm(values)), norm


def crack_segments(mid: np.ndarray, bond_dx: np.ndarray, bond_dy: np.ndarray,
                   length: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """End points of crack segments: through the bond midpoints,
    perpendicular to the bonds, of the given lengths."""
    r = np.hypot(bond_dx, bond_dy)
    r = np.where(r > 0, r, 1.0)
    tx, ty = -bond_dy / r, bond_dx / r
    half = 0.5 * np.asarray(length)
    d = np.column_stack([tx * half, ty * half])
    return mid - d, mid + d
