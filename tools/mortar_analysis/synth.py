"""Synthetic run outputs with known content, for the tests and the memory
benchmark: a hexagonal patch of discs, its bonds, a data file in the
format ``write_data`` gives for ``atom_style hybrid sphere bond``, atom and
bond dumps (rows shuffled per frame as an MPI run writes them), breakage
logs."""
from __future__ import annotations

import math
from pathlib import Path
from typing import IO, Sequence

import numpy as np


def hex_positions(nx: int, ny: int, a: float = 1.0) -> np.ndarray:
    """(nx*ny, 2) centres of a triangular lattice, rows along x; atom k is
    row k // nx, column k % nx."""
    j, i = np.divmod(np.arange(nx * ny), nx)
    return np.column_stack([a * (i + 0.5 * (j % 2)), a * j * math.sqrt(3.0) / 2.0])


def lattice_bonds(pos: np.ndarray, cutoff: float) -> np.ndarray:
    """(B, 2) 0-based index pairs i < j closer than cutoff, sorted."""
    from scipy.spatial import cKDTree
    pairs = cKDTree(pos).query_pairs(cutoff, output_type="ndarray")
    pairs = np.sort(pairs, axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def write_data(path: str | Path, ids: np.ndarray, types: np.ndarray, pos: np.ndarray,
               radius: np.ndarray, mass: np.ndarray, bonds: np.ndarray,
               bond_types: np.ndarray | None = None, box: Sequence[Sequence[float]] | None = None,
               timestep: int = 0, order: np.ndarray | None = None) -> Path:
    """Data file like write_data's for atom_style hybrid sphere bond:
    Atoms lines 'id type x y z diameter density molecule'; bonds as atom-id
    pairs. `order` permutes the Atoms lines."""
    path = Path(path)
    ids = np.asarray(ids, np.int64)
    n = len(ids)
    if box is None:
        lo = pos.min(axis=0) - 2 * radius.max()
        hi = pos.max(axis=0) + 2 * radius.max()
        box = ((lo[0], hi[0]), (lo[1], hi[1]), (-0.5, 0.5))
    bt = np.ones(len(bonds), np.int64) if bond_types is None else np.asarray(bond_types)
    ntypes = int(np.max(types)) if n else 1
    nbtypes = int(np.max(bt)) if len(bt) else 1
    dens = mass / (4.0 / 3.0 * math.pi * radius ** 3)
    k = np.arange(n) if order is None else np.asarray(order)
    with open(path, "w") as f:
        f.write(f"LAMMPS data file via write_data, version 29 Sep 2021, timestep = {timestep}\n\n")
        f.write(f"{n} atoms\n{ntypes} atom types\n{len(bonds)} bonds\n{nbtypes} bond types\n\n")
        for (a, b), ax in zip(box, "xyz"):
            f.write(f"{float(a)!r} {float(b)!r} {ax}lo {ax}hi\n")
        f.write("\nAtoms # hybrid\n\n")
        arr = np.column_stack([ids[k], types[k], pos[k, 0], pos[k, 1], np.zeros(n),
                               2 * radius[k], dens[k], np.zeros(n)])
        np.savetxt(f, arr, fmt="%d %d %.17g %.17g %g %.17g %.17g %d")
        if len(bonds):
            f.write("\nBonds\n\n")
            barr = np.column_stack([np.arange(1, len(bonds) + 1), bt, ids[bonds[:, 0]],
                                    ids[bonds[:, 1]]])
            np.savetxt(f, barr, fmt="%d")
    return path


def write_patch_data(path: str | Path, nx: int, ny: int
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Data file of a hex patch of nx x ny discs (radius 0.5, mass 1, type
    1, bonds to the nearest neighbours). Returns (ids, types, positions,
    radii, 0-based bond pairs)."""
    pos = hex_positions(nx, ny)
    n = len(pos)
    ids = np.arange(1, n + 1)
    types = np.ones(n, np.int64)
    radius = np.full(n, 0.5)
    bonds = lattice_bonds(pos, 1.01)
    write_data(path, ids, types, pos, radius, np.ones(n), bonds)
    return ids, types, pos, radius, bonds


def write_patch(d: str | Path, nx: int, ny: int, nframes: int = 3, every: int = 100,
                shuffle: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The patch of :func:`write_patch_data` at rest: d/s.data and d/a.dump
    (`nframes` frames, steps 0, every, ...; rows shuffled per frame unless
    not `shuffle`). Returns (ids, positions, 0-based bond pairs)."""
    d = Path(d)
    ids, types, pos, radius, bonds = write_patch_data(d / "s.data", nx, ny)
    with open(d / "a.dump", "w") as f:
        for k in range(nframes):
            write_atom_frame(f, every * k, ids, types, pos, radius, np.zeros((len(ids), 2)),
                             rng=np.random.default_rng(k) if shuffle else None)
    return ids, pos, bonds


def _header(f: IO[str], step: int, n: int, kind: str, box, columns: Sequence[str]) -> None:
    f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF {kind}\n{n}\n")
    f.write("ITEM: BOX BOUNDS mm mm pp\n")
    for a, b in box:
        f.write(f"{a:.16e} {b:.16e}\n")
    f.write(f"ITEM: {kind} {' '.join(columns)}\n")


def write_atom_frame(f: IO[str], step: int, ids: np.ndarray, types: np.ndarray,
                     pos: np.ndarray, radius: np.ndarray, vel: np.ndarray | None = None,
                     box=None, rng: np.random.Generator | None = None, z: bool = True) -> None:
    """One dump custom frame: id type x y [z] radius [vx vy vz]; rows
    shuffled when rng is given."""
    n = len(ids)
    k = rng.permutation(n) if rng is not None else np.arange(n)
    if box is None:
        lo = pos.min(axis=0) - radius.max()
        hi = pos.max(axis=0) + radius.max()
        box = ((lo[0], hi[0]), (lo[1], hi[1]), (-0.5, 0.5))
    cols = ["id", "type", "x", "y"] + (["z"] if z else []) + ["radius"]
    parts = [ids[k], types[k], pos[k, 0], pos[k, 1], radius[k]]
    fmt = "%d %d %.10g %.10g" + (" 0" if z else "") + " %.10g"
    if vel is not None:
        cols += ["vx", "vy"] + (["vz"] if z else [])
        parts += [vel[k, 0], vel[k, 1]]
        fmt += " %.8g %.8g" + (" 0" if z else "")
    _header(f, step, n, "ATOMS", box, cols)
    np.savetxt(f, np.column_stack(parts), fmt=fmt)


def write_bond_frame(f: IO[str], step: int, id1: np.ndarray, id2: np.ndarray, mid: np.ndarray,
                     fn: np.ndarray, fs: np.ndarray, btype: np.ndarray, box,
                     rng: np.random.Generator | None = None, fix_id: str = "m") -> None:
    """One dump local frame of fix ID_bonds's array (7 columns); rows
    shuffled (and each pair's order flipped at random) when rng is given."""
    n = len(id1)
    k = rng.permutation(n) if rng is not None else np.arange(n)
    a, b = id1[k], id2[k]
    if rng is not None:
        flip = rng.random(n) < 0.5
        a, b = np.where(flip, b, a), np.where(flip, a, b)
    cols = [f"f_{fix_id}_bonds[{c}]" for c in range(1, 8)]
    _header(f, step, n, "ENTRIES", box, cols)
    np.savetxt(f, np.column_stack([a, b, mid[k, 0], mid[k, 1], fn[k], fs[k], btype[k]]),
               fmt="%d %d %.8g %.8g %.8g %.8g %d")


def write_breaklog(path: str | Path, step: np.ndarray, id1: np.ndarray, id2: np.ndarray,
                   x: np.ndarray, y: np.ndarray, mode: np.ndarray, fn: np.ndarray | None = None,
                   fs: np.ndarray | None = None, btype: np.ndarray | None = None) -> Path:
    """Breakage log in fix mortar's format (mode 1 tension, 2 shear)."""
    n = len(step)
    fn = np.zeros(n) if fn is None else fn
    fs = np.zeros(n) if fs is None else fs
    btype = np.ones(n, np.int64) if btype is None else btype
    words = np.where(np.asarray(mode) == 1, "tension", "shear")
    with open(path, "w") as f:
        f.write("# step id1 id2 x y mode fn fs type\n")
        for r in range(n):
            f.write(f"{int(step[r])} {int(id1[r])} {int(id2[r])} {x[r]:.10g} {y[r]:.10g} "
                    f"{words[r]} {fn[r]:.10g} {fs[r]:.10g} {int(btype[r])}\n")
    return Path(path)
