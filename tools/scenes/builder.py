"""Scene builder: packing -> regions -> bonds -> LAMMPS data file + deck include.

Pipeline (deterministic for a given seed, numpy Generator):
  1. one dense packing (random jammed, or hexagonal) of the scene's bounding
     box, with the steel bar discs pinned in it;
  2. every disc gets the atom type of the first region that holds its centre
     (discs outside all regions are dropped), and a block id for masonry;
  3. bonds: every pair of discs whose gap is at most ``tol`` times the sum of
     their radii (random packings; the 6 lattice neighbours for hex), typed by
     the scene's bond rule (type 0 = no bond);
  4. discs of bonded materials left without any bond (rattlers) are dropped;
  5. written as a LAMMPS data file (atom_style hybrid sphere bond: id type x y
     z diameter density molecule, molecule = block id) and a deck include
     (``variable s_... equal ...``: geometry, counts, sizes, packing fraction).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from . import packing as pk
from . import psd as psdmod
from . import scenes as sc


@dataclass
class Assembly:
    name: str
    x: np.ndarray
    r: np.ndarray
    atype: np.ndarray
    block: np.ndarray
    bonds: np.ndarray          # (M, 3): i, j (0-based), type
    box: tuple
    stats: dict = field(default_factory=dict)
    vars: dict = field(default_factory=dict)
    notes: str = ""


DEFAULT_TOL = 0.1


def tol_for_range(range_: float) -> float:
    """The bond tolerance of an interaction range: a pair is bonded when its
    centre distance is at most range_ x (Ri + Rj), i.e. gap <= (range_ - 1) x
    (Ri + Rj) (Scholtes & Donze 2013; Yade's CPM concrete uses 1.5)."""
    if not range_ >= 1.0:
        raise ValueError(f"interaction range must be >= 1 (contact distance), not {range_!r}")
    return float(range_) - 1.0


def find_bonds(x, r, tol):
    """Pairs (i < j, sorted) whose gap is at most tol x (Ri + Rj), and their gaps."""
    tree = cKDTree(x)
    p = tree.query_pairs(2 * float(r.max()) * (1 + tol), output_type="ndarray")
    if len(p) == 0:
        return np.zeros((0, 2), int), np.zeros(0)
    p = np.sort(p, axis=1)
    p = p[np.lexsort((p[:, 1], p[:, 0]))]
    d = np.hypot(*(x[p[:, 1]] - x[p[:, 0]]).T)
    gap = d - (r[p[:, 0]] + r[p[:, 1]])
    keep = gap <= tol * (r[p[:, 0]] + r[p[:, 1]])
    return p[keep], gap[keep]


def build(name, small=False, seed=1, psd=None, packing="random", tol=0.1, overrides=None,
          verbose=False):
    sd = sc.scene_def(name, small, overrides)
    grading = psdmod.parse(psd or sd.psd)
    xlo, xhi, ylo, yhi = sd.bbox
    W, H = xhi - xlo, yhi - ylo
    if packing == "random":
        pinned = sd.pinned
        P = pk.random_packing(grading, W, H, seed, pinned=pinned,
                              pinned_tag=None if pinned is None else np.ones(len(pinned), int),
                              origin=(xlo, ylo), verbose=verbose)
    elif packing == "hex":
        P = pk.hex_packing(grading, W, H, seed, origin=(xlo, ylo))
        if sd.pinned is not None:
            # hex with a bar: replace the lattice discs in the bar's column by
            # the bar chain (lattice discs overlapping a bar disc are removed)
            tree = cKDTree(P.x)
            drop = set()
            for (bx, by, br) in sd.pinned:
                for k in tree.query_ball_point((bx, by), br + float(P.r.max())):
                    if np.hypot(*(P.x[k] - (bx, by))) < br + P.r[k]:
                        drop.add(k)
            keep = np.array([k not in drop for k in range(len(P.x))])
            P.x = np.concatenate([sd.pinned[:, :2], P.x[keep]])
            P.r = np.concatenate([sd.pinned[:, 2], P.r[keep]])
            P.pinned = np.concatenate([np.ones(len(sd.pinned), bool), P.pinned[keep]])
            P.tag = np.concatenate([np.ones(len(sd.pinned), int), P.tag[keep]])
    else:
        raise ValueError(f"packing must be random or hex, not {packing!r}")
    phi_box = P.phi
    x, r = P.x, P.r
    # regions
    atype = np.zeros(len(x), int)
    for reg in reversed(sd.regions):           # first match wins
        atype[reg.contains(x[:, 0], x[:, 1])] = reg.atype
    atype[P.tag == 1] = sc.AT["steel"]
    block = np.zeros(len(x), int)
    if sd.blocks is not None:
        m = atype == sc.AT["concrete"]
        block[m] = sd.blocks(x[m, 0], x[m, 1])
    keep = atype > 0
    x, r, atype, block = x[keep], r[keep], atype[keep], block[keep]
    # bonds
    if packing == "hex":
        a = P.info["spacing"]
        pairs = cKDTree(x).query_pairs(1.01 * a, output_type="ndarray")
        pairs = np.sort(pairs, axis=1)
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
        gaps = np.hypot(*(x[pairs[:, 1]] - x[pairs[:, 0]]).T) - r[pairs[:, 0]] - r[pairs[:, 1]]
    else:
        pairs, gaps = find_bonds(x, r, tol)
    bt = sd.bond_rule(atype[pairs[:, 0]], atype[pairs[:, 1]], block[pairs[:, 0]],
                      block[pairs[:, 1]])
    m = bt > 0
    pairs, gaps, bt = pairs[m], gaps[m], bt[m]
    # drop rattlers of bonded materials (no bond at all)
    nb = np.bincount(pairs.ravel(), minlength=len(x))
    bonded_material = np.isin(atype, [sc.AT["concrete"], sc.AT["frame"], sc.AT["steel"]])
    if name == "frame":
        bonded_material |= atype == sc.AT["load"]
    rattler = bonded_material & (nb == 0)
    newid = np.cumsum(~rattler) - 1
    x, r, atype, block = x[~rattler], r[~rattler], atype[~rattler], block[~rattler]
    pairs = newid[pairs]
    # statistics
    overl = _min_gap(x, r)
    st = dict(scene=name, small=bool(small), seed=int(seed), packing=packing,
              grading=grading.describe(), tol=tol, atoms=int(len(x)), bonds=int(len(pairs)),
              rattlers_dropped=int(rattler.sum()), phi_packing=round(phi_box, 4),
              radius_factor=round(float(P.info.get("radius_factor", 1.0)), 5),
              dmin=float(2 * r.min()), dmax=float(2 * r.max()),
              dmean=float(np.mean(2 * r)), min_gap_over_d=float(overl))
    for t in range(1, sc.N_ATOM_TYPES + 1):
        st[f"atoms_type{t}"] = int(np.sum(atype == t))
    for t in range(1, sc.N_BOND_TYPES + 1):
        st[f"bonds_type{t}"] = int(np.sum(bt == t))
    # packing fraction inside the main region (discs with centres inside)
    main = sd.regions[1] if name != "specimen" else sd.regions[0]
    inside = main.contains(x[:, 0], x[:, 1])
    a_main = (main.x1 - main.x0) * (main.y1 - main.y0)
    st["phi_region"] = round(float(np.sum(math.pi * r[inside] ** 2) / a_main), 4)
    st["region"] = main.name
    # coordination (bonds per disc) of the bonded materials
    nb = np.bincount(pairs.ravel(), minlength=len(x))
    bm = np.isin(atype, [sc.AT["concrete"], sc.AT["frame"]])
    st["coordination"] = round(float(np.mean(nb[bm])), 3) if bm.any() else 0.0
    st["max_bonds_per_atom"] = int(nb.max()) if len(nb) else 0
    if len(gaps):
        st["bond_gap_mean_over_d"] = float(np.mean(gaps / (r[pairs[:, 0]] + r[pairs[:, 1]])))
    if sd.blocks is not None:
        st["blocks"] = int(len(np.unique(block[block > 0])))
    dm = float(r.max()) * 2
    box = (xlo - 2 * dm, xhi + 2 * dm, ylo - 2 * dm, yhi + 2 * dm, -0.5 * dm, 0.5 * dm)
    bonds = np.column_stack([pairs, bt]) if len(pairs) else np.zeros((0, 3), int)
    v = dict(sd.vars)
    v.update(dmin=st["dmin"], dmax=st["dmax"], dmean=st["dmean"], phi=st["phi_region"],
             natoms=st["atoms"], nbonds=st["bonds"], xlo=xlo, xhi=xhi, ylo=ylo, yhi=yhi)
    if sd.pinned is not None:
        # interface bonds per bar disc (materials.in: the bar surface one
        # interface bond stands for, A_b = 2 db x 1 m / nif)
        v["nif"] = interface_bonds_per_bar_disc(atype, bonds)
    if packing == "random" and abs(tol - DEFAULT_TOL) > 1e-12:
        # interaction range (only when not the default, so that the shipped
        # includes stay what the builder writes): inputs/materials/scene.in
        # widens the ghost cutoff for the longer bonds
        v["range"] = 1.0 + float(tol)
    return Assembly(name, x, r, atype, block, bonds, box, st, v, sd.notes)


def interface_bonds_per_bar_disc(atype: np.ndarray, bonds: np.ndarray) -> float:
    """Steel-concrete interface bonds (type 5) per bar disc that has any:
    atype the atom types (0-based rows), bonds (M, 3) i, j (0-based), type."""
    b = np.asarray(bonds)
    if len(b) == 0:
        return 0.0
    iface = b[b[:, 2] == sc.BT["steelcon"]]
    if len(iface) == 0:
        return 0.0
    ends = iface[:, :2].ravel()
    steel = np.unique(ends[np.asarray(atype)[ends] == sc.AT["steel"]])
    return float(len(iface) / len(steel))


def _min_gap(x, r):
    """Smallest gap / diameter over all touching-range pairs (< 0 = overlap)."""
    tree = cKDTree(x)
    p = tree.query_pairs(2 * float(r.max()) * 1.01, output_type="ndarray")
    if len(p) == 0:
        return float("inf")
    d = np.hypot(*(x[p[:, 1]] - x[p[:, 0]]).T)
    s = r[p[:, 0]] + r[p[:, 1]]
    return float(np.min((d - s) / s))


def data_text(a: Assembly, command=""):
    xlo, xhi, ylo, yhi, zlo, zhi = a.box
    out = [f"LAMMPS data file: scene {a.name} (tools/scenes) {command}".rstrip(), ""]
    out.append(f"{len(a.x)} atoms")
    out.append(f"{len(a.bonds)} bonds")
    out.append(f"{sc.N_ATOM_TYPES} atom types")
    out.append(f"{sc.N_BOND_TYPES} bond types")
    out.append("")
    out.append(f"{xlo:.9g} {xhi:.9g} xlo xhi")
    out.append(f"{ylo:.9g} {yhi:.9g} ylo yhi")
    out.append(f"{zlo:.9g} {zhi:.9g} zlo zhi")
    out.append("")
    out.append("# atom types: " + "; ".join(f"{k} {v}" for k, v in sc.ATOM_TYPE_NAMES.items()))
    out.append("# bond types: " + "; ".join(f"{k} {v}" for k, v in sc.BOND_TYPE_NAMES.items()))
    out += stats_comment_lines(a.stats)
    out.append("")
    out.append("Atoms # hybrid")
    out.append("")
    for k in range(len(a.x)):
        rad = a.r[k]
        mass = sc.RHO[int(a.atype[k])] * math.pi * rad ** 2        # per m of thickness
        dens = mass / (4.0 / 3.0 * math.pi * rad ** 3)              # LAMMPS: 4/3 pi r^3 in read_data
        out.append(f"{k + 1} {a.atype[k]} {a.x[k, 0]:.9e} {a.x[k, 1]:.9e} 0 "
                   f"{2 * rad:.9e} {dens:.9e} {a.block[k]}")
    if len(a.bonds):
        out += ["", "Bonds", ""]
        for n, (i, j, t) in enumerate(a.bonds):
            out.append(f"{n + 1} {t} {i + 1} {j + 1}")
    out.append("")
    return "\n".join(out)


# LIGGGHTS 3.8's read_data reads header lines of at most 256 characters:
# the statistics go into comment lines short enough for both engines.
STATS_LINE_WIDTH = 100


def stats_comment_lines(stats: dict) -> list[str]:
    """The statistics as JSON in '# ' comment lines of at most
    STATS_LINE_WIDTH characters, split between items."""
    items = [json.dumps({k: v})[1:-1] for k, v in sorted(stats.items())]
    lines, current = [], "{"
    for n, item in enumerate(items):
        piece = item + ("}" if n == len(items) - 1 else ",")
        if len(current) > 1 and len(current) + 1 + len(piece) > STATS_LINE_WIDTH - 2:
            lines.append(current)
            current = " " + piece
        else:
            current += ("" if current == "{" else " ") + piece
    lines.append(current)
    return ["# " + line for line in lines]


def read_stats(path) -> dict:
    """The statistics the builder writes into the header of a data file
    (the JSON of stats_comment_lines, over one or more '# ' comment lines),
    read with mortar_analysis.datafile (the one reader of data files)."""
    from mortar_analysis.datafile import read_layout
    layout = read_layout(path)
    text, inside = "", False
    for line in layout.comments:
        body = line[2:] if line.startswith("# ") else line[1:]
        if body.startswith("{"):
            inside = True
        if inside:
            text += body
            if body.rstrip().endswith("}"):
                return json.loads(text)
    raise ValueError(f"{path}: no scene statistics lines (not written by tools/scenes)")


def vars_text(a: Assembly, data_name=""):
    out = [f"# scene {a.name}: geometry and statistics (tools/scenes), for the deck",
           f"# {a.notes}"]
    for k, v in a.vars.items():
        out.append(f"variable s_{k} equal {v:.9g}" if isinstance(v, float)
                   else f"variable s_{k} equal {v}")
    return "\n".join(out) + "\n"


def write(a: Assembly, outdir, stem=None, command=""):
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    stem = stem or a.name
    data = outdir / f"data.{stem}"
    data.write_text(data_text(a, command))
    inc = outdir / f"{stem}.scene.in"
    inc.write_text(vars_text(a))
    return data, inc
