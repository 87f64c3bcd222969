"""``steel``: yielding of the reinforcing bars.

Counts the steel bonds (bond type 4 of the scene decks, --type) with a
plastic elongation (history column n1 of the bond dump, f_ID_bonds[8]) at a
bond-dump frame (the last one by default), their largest plastic strain
dp / r0, and the steel bonds broken (ruptured) up to it; with -o draws the
intact springs of that frame in grey and the steel bonds coloured by their
plastic strain.

    python3 -m mortar_analysis steel --data start.data --bonds 'bonds.*.dump' \\
        --breaks breaks.log [--step N] [-o steel.png] [--json steel.json]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from ..errors import AnalysisError
from ..steel import STEEL_TYPE, steel_state
from . import common


def draw_steel(run, state, out: Path, dpi: int = 150, title: str | None = None) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    bonds = run.bonds_at(state.step)
    pos = run.topology.pos
    seg = np.stack([pos[bonds.idx[:, 0]], pos[bonds.idx[:, 1]]], axis=1)
    steel = bonds.types == STEEL_TYPE
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    ax.add_collection(LineCollection(seg[~steel], colors="0.75", linewidths=0.4))
    # steel bonds in the order of the state (same frame, same selection)
    vmax = max(float(state.strain.max()), 1e-6) if len(state.strain) else 1e-6
    lc = LineCollection(seg[steel], cmap="viridis", linewidths=2.5)
    lc.set_array(np.clip(steel_strain_in_frame_order(run, state, bonds), 0, None) * 1e3)
    lc.set_clim(0, vmax * 1e3)
    ax.add_collection(lc)
    cb = fig.colorbar(lc, ax=ax, shrink=0.8)
    cb.set_label("plastic strain of the steel bonds (1e-3)")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    s = state.summary()
    ax.set_title(title or f"step {state.step}: {s['yielded']} of {s['steel_bonds']} steel bonds "
                 f"yielded, {s['ruptured']} ruptured", fontsize=9)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return out


def steel_strain_in_frame_order(run, state, bonds) -> np.ndarray:
    """The plastic strains of the state in the order of bonds' steel rows
    (both come from the same frame and keep its row order)."""
    n = int(np.count_nonzero(bonds.types == STEEL_TYPE))
    if n != len(state.strain):
        raise AnalysisError(f"step {state.step}: {n} steel bonds in the bond state, "
                            f"{len(state.strain)} in the history")
    return state.strain


def add_parser(sub, parents) -> None:
    p = sub.add_parser("steel", parents=parents, help="yielded / ruptured steel bonds, a picture "
                       "of the bars coloured by plastic strain", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--step", type=int, help="bond-dump frame (default: the last)")
    p.add_argument("-o", "--out", help="figure file (PNG)")
    p.add_argument("--json", help="write the counts as JSON")
    p.add_argument("--dpi", type=int, default=150)
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    run = common.run_from_args(args)
    if run.bond_dump is None:
        raise AnalysisError("steel needs the bond dump (--bonds FILE ...)")
    steps = run.bond_dump.index.steps
    step = int(steps[-1]) if args.step is None else args.step
    state = steel_state(run, step)
    s = state.summary()
    print(f"steel at step {s['step']}: {s['steel_bonds']} intact steel bonds, {s['yielded']} "
          f"yielded (plastic elongation > 0), {s['shortened']} shortened, largest plastic strain "
          f"{s['max_plastic_strain']:.3e}; {s['ruptured']} ruptured")
    if args.json:
        Path(args.json).write_text(json.dumps(s, indent=1))
    if args.out:
        draw_steel(run, state, Path(args.out), args.dpi)
    return 0
