"""``curve``: load against displacement (or stress against strain) from the
thermo columns of a LAMMPS log, or from a column table (fix print file
with a '#' title line), with the peak marked.

Columns are named as in the log's header (v_strain, f_m[2], Time, ...;
thermo keywords such as step, time, bonds are accepted too). All run blocks
that have both columns are joined. --y2 adds a second curve on a right axis
(e.g. f_m[2], the broken springs). --stages marks steps (needs a Step
column).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from .. import draw
from ..errors import AnalysisError
from ..thermo import Table, is_log, read_table, thermo_table


def load_columns(path: str, names: list[str]):
    if is_log(path):
        return thermo_table(path, names)
    t = read_table(path)
    for n in names:
        t.resolve(n)
    return t


def find_peak(x: np.ndarray, y: np.ndarray, kind: str = "max") -> int:
    if len(y) == 0:
        raise AnalysisError("no data points")
    if kind == "max":
        return int(np.nanargmax(y))
    if kind == "min":
        return int(np.nanargmin(y))
    return int(np.nanargmax(np.abs(y)))


def make_curve(source: str, xcol: str, ycol: str, out: str | Path, y2: str | None = None,
               xscale: float = 1.0, yscale: float = 1.0, xlabel: str | None = None,
               ylabel: str | None = None, peak: str = "max", stages: list[int] | None = None,
               dpi: float = 150.0, title: str | None = None,
               steps: tuple[int | None, int | None] | None = None) -> tuple[Path, dict]:
    names = [xcol, ycol] + ([y2] if y2 else [])
    want_step = bool(stages) or steps is not None
    t = load_columns(source, names + (["Step"] if want_step else []))
    if steps is not None:
        st = t.col("Step")
        lo = -np.inf if steps[0] is None else steps[0]
        hi = np.inf if steps[1] is None else steps[1]
        keep = (st >= lo) & (st <= hi)
        if not np.any(keep):
            raise AnalysisError(f"no thermo row with steps in {steps[0]}:{steps[1]}", source)
        t = Table(t.source, t.names, t.data[keep], t.lines[keep])
    x = t.col(xcol) * xscale
    y = t.col(ycol) * yscale
    k = find_peak(x, y, peak)
    fig = draw.new_figure(6.0, 4.2, dpi)
    ax = fig.add_subplot(111)
    ax.plot(x, y, color="black", lw=1.3, label=t.resolve(ycol))
    ax.plot([x[k]], [y[k]], "o", ms=8, mfc="none", mec=draw.TENSION_COLOR, mew=2,
            label=f"peak {y[k]:.4g} at {x[k]:.4g}")
    if stages:
        st = t.col("Step")
        for s in stages:
            xs = np.interp(s, st, x)
            ax.axvline(xs, color="#999999", lw=0.8, ls="--")
            ax.text(xs, ax.get_ylim()[1], f" {s}", rotation=90, va="top", fontsize=6,
                    color="#777777")
    ax.set_xlabel(xlabel or (t.resolve(xcol) + (f" x {xscale:g}" if xscale != 1 else "")))
    ax.set_ylabel(ylabel or (t.resolve(ycol) + (f" x {yscale:g}" if yscale != 1 else "")))
    ax.grid(alpha=0.3)
    if y2:
        ax2 = ax.twinx()
        ax2.plot(x, t.col(y2), color=draw.SHEAR_COLOR, lw=1.0, label=t.resolve(y2))
        ax2.set_ylabel(t.resolve(y2), color=draw.SHEAR_COLOR)
    ax.legend(fontsize=8, loc="best")
    if title:
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    out = Path(out)
    path = draw.save(fig, out if out.suffix else out.with_suffix(".png"))
    info = {"source": str(source), "x": t.resolve(xcol), "y": t.resolve(ycol), "points": len(x),
            "peak_index": k, "peak_x": float(x[k]), "peak_y": float(y[k]),
            "peak_line": int(t.lines[k])}
    if want_step:
        info["peak_step"] = int(t.col("Step")[k])
    return path, info


def add_parser(sub, parents) -> None:
    p = sub.add_parser("curve", parents=parents, help="load-displacement / stress-strain curve "
                       "from the log's thermo columns, peak marked", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--table", metavar="FILE", help="column table instead of --log (fix print "
                   "file with a '#' title line)")
    p.add_argument("--x", dest="xcol", required=True, help="x column, e.g. v_strain")
    p.add_argument("--y", dest="ycol", required=True, help="y column, e.g. v_stress")
    p.add_argument("--y2", help="second curve on a right axis, e.g. f_m[2]")
    p.add_argument("--xscale", type=float, default=1.0, help="multiply x by this")
    p.add_argument("--yscale", type=float, default=1.0, help="multiply y by this")
    p.add_argument("--xlabel")
    p.add_argument("--ylabel")
    p.add_argument("--title")
    p.add_argument("--peak", choices=("max", "min", "abs"), default="max")
    p.add_argument("--steps", help="only thermo rows with steps A:B (either end may be empty)")
    p.add_argument("--mark-steps", help="comma-separated steps to mark (e.g. the figure stages)")
    p.add_argument("--json", metavar="FILE", help="write the peak as JSON")
    p.add_argument("--dpi", type=float, default=150.0)
    p.add_argument("-o", "--out", default="curve.png")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    source = args.table or args.log
    if not source:
        raise AnalysisError("curve needs --log FILE (LAMMPS log) or --table FILE")
    stages = [int(s) for s in args.mark_steps.split(",")] if args.mark_steps else None
    steps = None
    if args.steps:
        a, _, b = args.steps.partition(":")
        try:
            steps = (int(a) if a else None, int(b) if b else None)
        except ValueError:
            raise AnalysisError(f"bad --steps {args.steps!r}: use A:B") from None
    path, info = make_curve(source, args.xcol, args.ycol, args.out, args.y2, args.xscale,
                            args.yscale, args.xlabel, args.ylabel, args.peak, stages, args.dpi,
                            args.title, steps)
    print(f"peak {info['y']} = {info['peak_y']:.6g} at {info['x']} = {info['peak_x']:.6g} "
          f"({source}:{info['peak_line']})")
    if args.json:
        Path(args.json).write_text(json.dumps(info, indent=1) + "\n")
    print(path)
    return 0
