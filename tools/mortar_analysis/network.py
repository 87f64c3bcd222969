"""The intact-bond network at a stage and its connected pieces (fragments)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bonddump import BreakSet
from .datafile import Topology, pair_keys
from .errors import AnalysisError


@dataclass
class BondState:
    """The intact bonds at one step. `idx` are positions in the topology's
    atom order; fn/fs are None unless they come from a bond dump."""

    step: int
    pairs: np.ndarray          # (B, 2) atom ids, id1 < id2
    idx: np.ndarray            # (B, 2) atom indices
    types: np.ndarray
    fn: np.ndarray | None
    fs: np.ndarray | None
    source: str

    def __len__(self) -> int:
        return len(self.pairs)


def match_breaks(topology: Topology, breaks: BreakSet) -> np.ndarray:
    """The one check of breaks against a topology (``summary``, ``cracks``,
    the stage pictures and fragments all go through it): the index in
    topology.bonds of each break's bond, -1 for a break the topology has no
    bond for that happened at or before its timestep T (before the file was
    written; a break at step T itself may come either side of a write_data
    at T).

    AnalysisError, naming the breakage log, the bond and the step, when a
    break names an atom the topology does not have, or when a break after T
    is not one of its bonds: the files do not belong together."""
    kb = pair_keys(breaks.id1, breaks.id2)
    if len(kb) == 0:
        return np.empty(0, np.int64)
    atoms = topology.ids
    for ids in (breaks.id1, breaks.id2):
        k = np.clip(np.searchsorted(atoms, ids), 0, max(len(atoms) - 1, 0))
        unknown = atoms[k] != ids if len(atoms) else np.ones(len(ids), bool)
        if np.any(unknown):
            r = int(np.argmax(unknown))
            raise AnalysisError(
                f"the break of bond {int(breaks.id1[r])}-{int(breaks.id2[r])} at step "
                f"{int(breaks.step[r])}: atom id {int(ids[r])} is not an atom of "
                f"{topology.source} ({int(np.sum(unknown))} such breaks): breakage log and "
                f"topology do not belong together", breaks.label)
    keys = pair_keys(topology.bonds[:, 0], topology.bonds[:, 1])   # sorted
    if len(keys) == 0:
        pos = np.zeros(len(kb), np.int64)
        found = np.zeros(len(kb), bool)
    else:
        pos = np.clip(np.searchsorted(keys, kb), 0, len(keys) - 1)
        found = keys[pos] == kb
    bad = ~found & (breaks.step > topology.timestep)
    if np.any(bad):
        k = int(np.argmax(bad))
        hint = (" (the topology has no bonds: give the data file, --data, or the bond dump, "
                "--bonds)" if len(keys) == 0 else "")
        raise AnalysisError(
            f"the break of bond {int(breaks.id1[k])}-{int(breaks.id2[k])} at step "
            f"{int(breaks.step[k])} is not a bond of {topology.source} "
            f"({int(np.sum(bad))} such breaks): breakage log and topology do not belong "
            f"together{hint}", breaks.label)
    return np.where(found, pos, -1)


def intact_mask(topology: Topology, breaks: BreakSet, step: int) -> np.ndarray:
    """Boolean mask over topology.bonds: not broken at or before `step`
    (those breaks checked by :func:`match_breaks`)."""
    where = match_breaks(topology, breaks.upto(step))
    mask = np.ones(len(topology.bonds), dtype=bool)
    mask[where[where >= 0]] = False
    return mask


def state_from_breaks(topology: Topology, breaks: BreakSet, step: int) -> BondState:
    mask = intact_mask(topology, breaks, step)
    pairs = topology.bonds[mask]
    idx = np.column_stack([topology.index(pairs[:, 0]), topology.index(pairs[:, 1])]) \
        if len(pairs) else np.empty((0, 2), np.int64)
    return BondState(step, pairs, idx, topology.bond_types[mask], None, None,
                     f"{topology.source} minus {breaks.label}")


def components(n: int, edges: np.ndarray) -> np.ndarray:
    """Connected-component label (0..k-1, arbitrary order) of each of n
    nodes joined by `edges` (E, 2) of node indices."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    if n == 0:
        return np.empty(0, np.int64)
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    g = coo_matrix((np.ones(len(e), dtype=np.int8), (e[:, 0], e[:, 1])), shape=(n, n))
    _, labels = connected_components(g, directed=False)
    return labels.astype(np.int64)


@dataclass
class Fragments:
    """Connected pieces of the intact-bond graph at one stage, ordered by
    mass (largest first, ties by smallest atom id). Fragment 0 is the main
    body."""

    step: int
    labels: np.ndarray     # (N,) fragment number of each atom (-1: not part of the body)
    size: np.ndarray       # particles per fragment
    mass: np.ndarray
    x: np.ndarray          # centre of mass
    y: np.ndarray
    vx: np.ndarray         # centre-of-mass velocity (nan without velocities)
    vy: np.ndarray
    min_id: np.ndarray     # smallest atom id (a name that survives re-ordering)
    gap: np.ndarray        # smallest surface gap to the main body (0 for it)
    v_away: np.ndarray     # speed away from the main body's centre, relative to it
    status: np.ndarray     # "main", "separated" (gap > gap_tol) or "cracked" (in place)
    gap_tol: float

    def __len__(self) -> int:
        return len(self.size)

    def rows(self) -> list[dict]:
        return [dict(fragment=k, particles=int(self.size[k]), mass=float(self.mass[k]),
                     x=float(self.x[k]), y=float(self.y[k]), vx=float(self.vx[k]),
                     vy=float(self.vy[k]), min_id=int(self.min_id[k]), gap=float(self.gap[k]),
                     v_away=float(self.v_away[k]), status=str(self.status[k]))
                for k in range(len(self))]


def find_fragments(step: int, ids: np.ndarray, pos: np.ndarray, mass: np.ndarray,
                   radius: np.ndarray, bond_idx: np.ndarray, vel: np.ndarray | None = None,
                   gap_tol: float | None = None, include: np.ndarray | None = None
                   ) -> Fragments:
    """Fragments of atoms (sorted by id) joined by intact bonds `bond_idx`.

    include: boolean mask of the atoms that belong to the body (default
    all); the others get label -1 and take no part (e.g. platen discs that
    never had a bond). gap_tol: a piece whose smallest surface gap to the
    main body exceeds it is 'separated', otherwise 'cracked' (broken off but
    still in place); default 0.2 x the median diameter."""
    n_all = len(ids)
    if include is not None and not np.all(include):
        sub = np.flatnonzero(include)
        remap = np.full(n_all, -1, np.int64)
        remap[sub] = np.arange(len(sub))
        e = remap[np.asarray(bond_idx, np.int64).reshape(-1, 2)]
        e = e[(e >= 0).all(axis=1)]
        fr = find_fragments(step, ids[sub], pos[sub], mass[sub], radius[sub], e,
                            None if vel is None else vel[sub], gap_tol)
        labels = np.full(n_all, -1, np.int64)
        labels[sub] = fr.labels
        fr.labels = labels
        return fr
    n = n_all
    raw = components(n, bond_idx)
    nraw = int(raw.max()) + 1 if n else 0
    m_raw = np.bincount(raw, weights=mass, minlength=nraw)
    minid_raw = np.full(nraw, np.iinfo(np.int64).max)
    np.minimum.at(minid_raw, raw, ids)
    order = np.lexsort((minid_raw, -m_raw))          # mass desc, then min id
    rank = np.empty(nraw, np.int64)
    rank[order] = np.arange(nraw)
    labels = rank[raw]
    size = np.bincount(labels, minlength=nraw)
    msum = np.bincount(labels, weights=mass, minlength=nraw)
    x = np.bincount(labels, weights=mass * pos[:, 0], minlength=nraw) / msum
    y = np.bincount(labels, weights=mass * pos[:, 1], minlength=nraw) / msum
    if vel is not None:
        vx = np.bincount(labels, weights=mass * vel[:, 0], minlength=nraw) / msum
        vy = np.bincount(labels, weights=mass * vel[:, 1], minlength=nraw) / msum
    else:
        vx = np.full(nraw, np.nan)
        vy = np.full(nraw, np.nan)
    min_id = minid_raw[order]
    if gap_tol is None:
        gap_tol = 0.2 * float(np.median(2.0 * radius)) if n else 0.0
    gap = np.zeros(nraw)
    main = labels == 0
    other = ~main
    if nraw > 1:
        from scipy.spatial import cKDTree
        tree = cKDTree(pos[main])
        k = int(min(8, np.count_nonzero(main)))
        d, j = tree.query(pos[other], k=k)
        d = d.reshape(len(d), -1)
        j = j.reshape(len(j), -1)
        rmain = radius[main]
        g_atom = np.min(d - radius[other][:, None] - rmain[j], axis=1)
        gap[1:] = np.inf
        np.minimum.at(gap, labels[other], g_atom)
    dx, dy = x - x[0], y - y[0]
    dist = np.hypot(dx, dy)
    with np.errstate(invalid="ignore", divide="ignore"):
        v_away = np.where(dist > 0, ((vx - vx[0]) * dx + (vy - vy[0]) * dy) / dist, 0.0)
    status = np.where(gap > gap_tol, "separated", "cracked").astype(object)
    if nraw:
        status[0] = "main"
    return Fragments(step, labels, size, msum, x, y, vx, vy, min_id, gap, v_away,
                     status, float(gap_tol))
