"""The six scenes of the seed paper as disc assemblies.

A scene is a set of rectangular regions (specimen, platens, base, columns,
beam, masonry blocks, wall, steel bar) cut out of one dense packing, so that
discs of neighbouring regions touch without overlapping.  Every disc gets an
atom type by region, every bond (pair of near neighbours) a bond type by the
pair of regions it joins; masonry bonds that join two different blocks are
the weaker mortar *joints*.

Atom and bond types are numbered the same way in every scene, so that the
decks share one material table (``inputs/materials/materials.in``):

  atom types                          bond types
  1 concrete / masonry unit           1 concrete (inside a block / a member)
  2 fixed base, or bottom platen      2 mortar joint (between blocks, block-base,
  3 loaded beam, or top platen          wall-frame)
  4 strong frame concrete             3 strong frame concrete
  5 steel bar                         4 steel (bar-bar, bar anchorage)
                                      5 steel-concrete interface
                                      6 glue (unbreakable: loading beam, platens
                                        in tension tests)

Coordinates in metres; y is up; the base or bottom platen lies below y = 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

AT = dict(concrete=1, base=2, load=3, frame=4, steel=5)
BT = dict(concrete=1, joint=2, strong=3, steel=4, steelcon=5, glue=6)
N_ATOM_TYPES = 5
N_BOND_TYPES = 6
ATOM_TYPE_NAMES = {1: "concrete / masonry unit", 2: "fixed base / bottom platen",
                   3: "loaded beam / top platen", 4: "strong frame concrete", 5: "steel bar"}
BOND_TYPE_NAMES = {1: "concrete", 2: "mortar joint", 3: "strong frame concrete", 4: "steel",
                   5: "steel-concrete interface", 6: "glue (unbreakable)"}
# densities (kg/m^3) written to the data file (the decks reset them from the
# material table with set type N density/disc)
RHO = {1: 2400.0, 2: 2400.0, 3: 2400.0, 4: 2400.0, 5: 7850.0}


@dataclass
class Rect:
    name: str
    x0: float
    x1: float
    y0: float
    y1: float
    atype: int

    def contains(self, x, y):
        return (x >= self.x0) & (x < self.x1) & (y >= self.y0) & (y < self.y1)


@dataclass
class SceneDef:
    """Geometry of a scene: regions (first match wins), pinned discs, block
    layout for masonry, the bond rule, variables for the deck."""
    name: str
    regions: list
    bbox: tuple                       # (xlo, xhi, ylo, yhi) of the packing
    psd: str                          # default grading
    bond_rule: callable               # (ti, tj, bi, bj) arrays -> bond type (0 = none)
    pinned: np.ndarray = None         # (M, 3) x, y, r of steel discs
    blocks: callable = None           # (x, y) -> block id (> 0) for masonry discs
    vars: dict = field(default_factory=dict)
    notes: str = ""


def _sym_rule(table, default=0):
    """Bond rule from {(ti, tj): type} (symmetric)."""
    full = {}
    for (a, b), v in table.items():
        full[(a, b)] = v
        full[(b, a)] = v

    def rule(ti, tj, bi, bj):
        out = np.full(len(ti), default, dtype=int)
        for (a, b), v in full.items():
            out[(ti == a) & (tj == b)] = v
        return out
    return rule


# ---------------------------------------------------------------------------
# scene definitions; p = dict of geometry parameters (metres)

DEFAULTS = {
    "specimen": dict(W=0.10, H=0.20, tp=0.012, over=0.25,
                     psd="fuller:2e-3,4e-3", psd_small="fuller:2e-3,4e-3", W_small=0.04,
                     H_small=0.08),
    "frame": dict(L=0.50, wc=0.08, hc=0.50, hb=0.08, hbase=0.06, ext=0.06,
                  psd="fuller:6e-3,12e-3", psd_small="fuller:12e-3,24e-3"),
    "wall": dict(W=1.0, H=0.8, lb=0.25, hbk=0.10, hbase=0.10, ext=0.10, hbeam=0.10,
                 psd="fuller:15e-3,30e-3", psd_small="fuller:20e-3,40e-3"),
    "wall_frame": dict(W=1.0, H=0.8, lb=0.25, hbk=0.10, hbase=0.10, ext=0.10, wc=0.12,
                       hb=0.12, psd="fuller:15e-3,30e-3", psd_small="fuller:20e-3,40e-3"),
    "rc_wall": dict(W=1.0, H=0.8, hbase=0.10, ext=0.10, hbeam=0.10, db=0.02, xb=0.5,
                    anchor=0.07, top=1.0, edge=0.05, etop=1.0, psd="fuller:15e-3,30e-3",
                    psd_small="fuller:20e-3,40e-3", db_small=0.025),
    "rc_wall_short": dict(W=1.0, H=0.8, hbase=0.10, ext=0.10, hbeam=0.10, db=0.02, xb=0.5,
                          anchor=0.07, top=0.5, edge=0.05, etop=1.0, cedge=0.15,
                          psd="fuller:15e-3,30e-3", psd_small="fuller:20e-3,40e-3", db_small=0.025),
    # virtual test of the masonry joints (tools/calibrate joints): two
    # blocks W x hbk, one bed joint between them, glued to a fixed base
    # and to a loading platen
    "couplet": dict(W=0.5, hbk=0.10, tp=0.03, psd="fuller:15e-3,30e-3",
                    psd_small="fuller:15e-3,30e-3"),
}

# the deck each scene belongs to
DECK_OF = {"specimen": "compression", "frame": "frame", "wall": "wall",
           "wall_frame": "wall_frame", "rc_wall": "rc_wall", "rc_wall_short": "rc_wall_short",
           "couplet": "materials/virtual"}


def params(name, small=False, overrides=None):
    if name not in DEFAULTS:
        raise KeyError(f"unknown scene {name!r}: {', '.join(DEFAULTS)}")
    base = dict(DEFAULTS[name])
    p = {k: v for k, v in base.items() if not k.endswith("_small")}
    if small:
        for k, v in base.items():
            if k.endswith("_small"):
                p[k[:-6]] = v
    for k, v in (overrides or {}).items():
        if k not in p:
            raise KeyError(f"scene {name} has no parameter {k!r} ({', '.join(sorted(p))})")
        p[k] = type(p[k])(v) if not isinstance(p[k], str) else str(v)
    return p


def running_bond(x0, y0, lb, hbk, ncourses_hint=None):
    """Block id of a running-bond (stretcher bond) masonry pattern with the
    first course from y0, the first full block from x0; odd courses are
    shifted by half a block.  Ids are positive and unique per block."""
    def blocks(x, y):
        c = np.floor((y - y0) / hbk).astype(int)
        shift = np.where(c % 2 == 1, 0.5 * lb, 0.0)
        k = np.floor((x - x0 + shift) / lb).astype(int)
        return 1 + (c * 1000 + (k + 10))
    return blocks


def scene_def(name, small=False, overrides=None):
    p = params(name, small, overrides)
    c, b, ld, fr, st = AT["concrete"], AT["base"], AT["load"], AT["frame"], AT["steel"]
    if name == "specimen":
        W, H, tp = p["W"], p["H"], p["tp"]
        ov = p["over"] * W
        regions = [Rect("specimen", 0, W, 0, H, c),
                   Rect("platen_bottom", -ov, W + ov, -tp, 0, b),
                   Rect("platen_top", -ov, W + ov, H, H + tp, ld)]
        rule = _sym_rule({(c, c): BT["concrete"], (c, b): BT["glue"], (c, ld): BT["glue"]})
        return SceneDef(name, regions, (-ov, W + ov, -tp, H + tp), p["psd"], rule,
                        vars=dict(W=W, H=H, tp=tp, over=ov),
                        notes="specimen W x H between platens (types 2, 3); glue bonds "
                              "(type 6) join the end discs to the platens, for tension tests")
    if name == "frame":
        L, wc, hc, hb, hbase, ext = (p[k] for k in ("L", "wc", "hc", "hb", "hbase", "ext"))
        regions = [Rect("base", -ext, L + ext, -hbase, 0, b),
                   Rect("column_left", 0, wc, 0, hc, c),
                   Rect("column_right", L - wc, L, 0, hc, c),
                   Rect("beam", 0, L, hc, hc + hb, ld)]
        rule = _sym_rule({(c, c): BT["concrete"], (c, ld): BT["concrete"],
                          (ld, ld): BT["concrete"], (c, b): BT["concrete"]})
        return SceneDef(name, regions, (-ext, L + ext, -hbase, hc + hb), p["psd"], rule,
                        vars=dict(L=L, wc=wc, hc=hc, hb=hb, hbase=hbase, H=hc + hb),
                        notes="portal frame: columns (type 1) and beam (type 3, loaded), all "
                              "concrete bonds (type 1), cast on a fixed base (type 2)")
    if name == "wall":
        W, H, lb, hbk, hbase, ext, hbeam = (p[k] for k in
                                             ("W", "H", "lb", "hbk", "hbase", "ext", "hbeam"))
        regions = [Rect("base", -ext, W + ext, -hbase, 0, b),
                   Rect("wall", 0, W, 0, H, c),
                   Rect("beam", 0, W, H, H + hbeam, ld)]
        rule = _masonry_rule({(c, b): BT["joint"], (c, ld): BT["glue"], (ld, ld): BT["glue"]})
        return SceneDef(name, regions, (-ext, W + ext, -hbase, H + hbeam), p["psd"], rule,
                        blocks=running_bond(0.0, 0.0, lb, hbk),
                        vars=dict(W=W, H=H, lb=lb, hbk=hbk, hbase=hbase, hbeam=hbeam),
                        notes="masonry wall of blocks (running bond) on a fixed base, mortar "
                              "joints (type 2) between blocks and on the base, loading beam "
                              "glued on top (type 3 atoms, type 6 bonds)")
    if name == "wall_frame":
        W, H, lb, hbk, hbase, ext, wc, hb = (p[k] for k in
                                              ("W", "H", "lb", "hbk", "hbase", "ext", "wc", "hb"))
        regions = [Rect("base", -wc - ext, W + wc + ext, -hbase, 0, b),
                   Rect("wall", 0, W, 0, H, c),
                   Rect("column_left", -wc, 0, 0, H, fr),
                   Rect("column_right", W, W + wc, 0, H, fr),
                   Rect("beam", -wc, W + wc, H, H + hb, ld)]
        rule = _masonry_rule({(c, b): BT["joint"], (c, fr): BT["joint"], (c, ld): BT["joint"],
                              (fr, fr): BT["strong"], (fr, ld): BT["strong"],
                              (ld, ld): BT["strong"], (fr, b): BT["strong"]})
        return SceneDef(name, regions, (-wc - ext, W + wc + ext, -hbase, H + hb), p["psd"],
                        rule, blocks=running_bond(0.0, 0.0, lb, hbk),
                        vars=dict(W=W, H=H, lb=lb, hbk=hbk, hbase=hbase, wc=wc, hb=hb),
                        notes="the masonry wall inside a strong concrete frame: columns "
                              "(type 4) and beam (type 3, loaded) with strong bonds (type 3), "
                              "mortar joints (type 2) between wall and frame")
    if name == "couplet":
        W, hbk, tp = p["W"], p["hbk"], p["tp"]
        H = 2 * hbk
        regions = [Rect("base", 0, W, -tp, 0, b),
                   Rect("couplet", 0, W, 0, H, c),
                   Rect("platen", 0, W, H, H + tp, ld)]
        rule = _masonry_rule({(c, b): BT["glue"], (c, ld): BT["glue"], (b, b): BT["glue"],
                              (ld, ld): BT["glue"]})
        return SceneDef(name, regions, (0, W, -tp, H + tp), p["psd"], rule,
                        blocks=lambda x, y: 1 + (y >= hbk).astype(int),
                        vars=dict(W=W, H=H, hbk=hbk, tp=tp),
                        notes="masonry couplet: two blocks W x hbk (concrete bonds, type 1) "
                              "joined by one bed joint (type 2) at y = hbk, glued (type 6) "
                              "to a fixed base (type 2 atoms) and a loading platen (type 3)")
    if name in ("rc_wall", "rc_wall_short"):
        # the seed's bar at x = xb W (figs. 6, 7) and, with edge > 0, two
        # flexural bars with their centres edge (m) from the faces, as a
        # shear wall has at its ends (the mid-width bar sits near the
        # neutral axis of the cantilever and is hardly strained).  Each bar
        # runs from the base anchorage up to top x H (the seed's bar) or
        # etop x H (the edge bars); a full height (>= 1) goes into the beam
        # by the anchorage length.  With cedge > 0 (rc_wall_short), two more
        # flexural bars with their centres cedge (m) from the faces, cut off
        # with the seed's bar at top x H: the inner layer of the end zones'
        # steel ends at the bar cut-off, the edge bars go on (part of the
        # vertical steel curtailed, docs/experiments.md, rc_wall_short)
        W, H, hbase, ext, hbeam, db, xb, anchor, top, edge, etop = (
            p[k] for k in ("W", "H", "hbase", "ext", "hbeam", "db", "xb", "anchor", "top",
                           "edge", "etop"))
        cedge = p.get("cedge", 0.0)
        xbar = xb * W
        if edge > 0 and not (db < edge < xbar - db):
            raise ValueError(f"edge bars at {edge} m: must lie between db and the middle bar")
        y0 = -anchor

        def chain(xk, frac):
            y1 = H + min(anchor, 0.7 * hbeam) if frac >= 1.0 else frac * H
            nb = int(math.floor((y1 - y0) / db))
            ys = y0 + db * (0.5 + np.arange(nb))
            return np.column_stack([np.full(nb, xk), ys, np.full(nb, 0.5 * db * (1 - 1e-9))])
        bars = [chain(xbar, top)] + ([chain(edge, etop), chain(W - edge, etop)] if edge > 0 else [])
        if cedge > 0:
            if not (edge > 0 and edge + 2 * db < cedge < xbar - 2 * db):
                raise ValueError(f"curtailed bars at {cedge} m: must lie between the edge bars "
                                 "and the middle bar, 2 db from both")
            bars += [chain(cedge, top), chain(W - cedge, top)]
        pinned = np.vstack(bars)
        nb = len(bars[0])
        regions = [Rect("base", -ext, W + ext, -hbase, 0, b),
                   Rect("wall", 0, W, 0, H, c),
                   Rect("beam", 0, W, H, H + hbeam, ld)]
        rule = _sym_rule({(c, c): BT["concrete"], (c, b): BT["concrete"],
                          (c, ld): BT["glue"], (ld, ld): BT["glue"],
                          (st, st): BT["steel"], (st, c): BT["steelcon"],
                          (st, b): BT["steel"], (st, ld): BT["steel"]})
        v = dict(W=W, H=H, hbase=hbase, hbeam=hbeam, db=db, xbar=xbar,
                 ybar0=y0, ybar1=y0 + nb * db, nbars=len(bars))
        if edge > 0:
            v.update(xedge1=edge, xedge2=W - edge, yedge1=y0 + len(bars[1]) * db)
        if cedge > 0:
            v.update(xcut1=cedge, xcut2=W - cedge, ycut1=y0 + len(bars[3]) * db)
        return SceneDef(name, regions, (-ext, W + ext, -hbase, H + hbeam), p["psd"], rule,
                        pinned=pinned, vars=v,
                        notes="reinforced concrete wall: chains of steel discs (type 5, steel "
                              "bonds type 4, interface bonds type 5) at x = xbar"
                              + (" and at xedge1, xedge2 (flexural bars)" if edge > 0 else "")
                              + (" and xcut1, xcut2 (flexural bars cut off at ycut1)" if cedge > 0 else "")
                              + " from the base anchorage up to ybar1; loading beam glued on top")
    raise KeyError(name)


def _masonry_rule(table):
    """Bonds between two masonry discs (type 1): concrete inside a block,
    joint across blocks; other pairs from table."""
    other = _sym_rule(table)
    c = AT["concrete"]

    def rule(ti, tj, bi, bj):
        out = other(ti, tj, bi, bj)
        both = (ti == c) & (tj == c)
        out[both & (bi == bj)] = BT["concrete"]
        out[both & (bi != bj)] = BT["joint"]
        return out
    return rule
