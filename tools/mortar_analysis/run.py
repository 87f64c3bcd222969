"""All outputs of one run, read lazily and checked against each other."""
from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .bonddump import BondDump, BreakSet, bond_table, read_breaks
from .datafile import Topology, pair_keys, read_data, topology_from_dumps
from .dumpfile import DumpIndex, FrameInfo
from .errors import AnalysisError
from .network import BondState, find_fragments, Fragments, intact_mask, state_from_breaks
from .trajectory import AtomTrajectory, Snapshot, check_coordinates


@dataclass
class RunFiles:
    """Where the outputs of a run are (any may be missing)."""

    data: str | None = None
    dumps: Sequence[str] = ()
    bonds: Sequence[str] = ()
    breaks: Sequence[str] = ()
    log: str | None = None
    atom_style: str | None = None
    engine: str = "native"
    coords: str = "auto"
    density: float = 1.0
    mdanalysis_data: bool = True
    progress: bool | None = None
    warn: bool = True
    include_unbonded: bool = False     # count never-bonded atoms (platens) as fragments


class Run:
    """Topology, atom trajectory, bond dump, breaks of one run."""

    def __init__(self, files: RunFiles) -> None:
        self.files = files
        self._topology: Topology | None = None
        self._trajectory: AtomTrajectory | None = None
        self._bond_dump: BondDump | None = None
        self._breaks: BreakSet | None = None
        self._atom_index: DumpIndex | None = None
        self._warned: set[str] = set()
        self._body: np.ndarray | None = None

    def warn(self, msg: str) -> None:
        if self.files.warn and msg not in self._warned:
            self._warned.add(msg)
            print(f"mortar_analysis: warning: {msg}", file=sys.stderr)

    # -- the pieces -------------------------------------------------------------

    @property
    def atom_index(self) -> DumpIndex:
        if self._atom_index is None:
            if not self.files.dumps:
                raise AnalysisError("this needs the atom dump (--dump FILE ...)")
            index = DumpIndex.scan(self.files.dumps, "atom dump", kind="ATOMS")
            check_coordinates(index, self.files.coords)
            self._atom_index = index
            if self._atom_index.duplicates:
                self.warn(f"{self._atom_index.label}: {self._atom_index.duplicates} frames repeat "
                          f"a step; the last of each is used")
        return self._atom_index

    @property
    def has_dumps(self) -> bool:
        return bool(self.files.dumps)

    @property
    def bond_dump(self) -> BondDump | None:
        if self._bond_dump is None and self.files.bonds:
            self._bond_dump = BondDump(self.files.bonds)
        return self._bond_dump

    @property
    def breaks(self) -> BreakSet:
        if self._breaks is None:
            if self.files.breaks:
                self._breaks = read_breaks(self.files.breaks)
            else:
                self._breaks = BreakSet.empty()
        return self._breaks

    @property
    def has_breaks(self) -> bool:
        return bool(self.files.breaks)

    @property
    def topology(self) -> Topology:
        if self._topology is None:
            if self.files.data:
                self._topology = read_data(self.files.data, self.files.atom_style,
                                           self.files.mdanalysis_data)
            elif self.files.dumps:
                first_atoms = self.atom_index.frames[0]
                first_bonds = self.bond_dump.index.frames[0] if self.bond_dump else None
                if first_bonds is None:
                    self.warn("no data file and no bond dump: the topology has no bonds")
                self._topology = topology_from_dumps(first_atoms, first_bonds,
                                                     self.files.density)
            else:
                raise AnalysisError("this needs a data file (--data) or an atom dump (--dump)")
        return self._topology

    @property
    def trajectory(self) -> AtomTrajectory:
        if self._trajectory is None:
            self._trajectory = AtomTrajectory(self.files.dumps, self.topology, self.files.engine,
                                              self.files.coords, index=self.atom_index)
        return self._trajectory

    # -- derived --------------------------------------------------------------

    def _check_bond_table(self, info: FrameInfo, table: dict[str, np.ndarray]) -> np.ndarray:
        """Topology indices (B, 2) of the bonds of a bond-dump frame; error if
        one of them is not a bond of the topology."""
        top = self.topology
        keys = pair_keys(top.bonds[:, 0], top.bonds[:, 1])
        kb = pair_keys(table["id1"], table["id2"])
        if len(kb):
            order = np.argsort(kb)                  # sorted queries: faster searchsorted
            pos = np.empty(len(kb), np.int64)
            pos[order] = np.searchsorted(keys, kb[order])
            pos = np.clip(pos, 0, max(len(keys) - 1, 0))
            found = keys[pos] == kb if len(keys) else np.zeros(len(kb), bool)
            if not np.all(found):
                r = int(np.argmax(~found))
                raise AnalysisError(
                    f"the bond dump does not match {top.source}: bond {int(table['id1'][r])}-"
                    f"{int(table['id2'][r])} of the frame at step {info.step} is not one of its "
                    f"bonds", info.path, info.data_line + r)
        i1 = top.index(table["id1"], "bond dump: ", info.path, info.line)
        i2 = top.index(table["id2"], "bond dump: ", info.path, info.line)
        return np.column_stack([i1, i2])

    def bonds_at(self, step: int, need_forces: bool = False, prefer: str = "dump") -> BondState:
        """Intact bonds at `step`: the bond dump's frame at that step when there
        is one, otherwise the topology's bonds minus the breaks up to it.
        prefer="breaks": topology minus breaks whenever breaks are given and
        forces are not needed (much cheaper than converting a bond-dump
        frame; the two agree, which `summary` checks)."""
        bd = self.bond_dump
        use_breaks = prefer == "breaks" and self.has_breaks and not need_forces
        if bd is not None and bd.has(step) and not use_breaks:
            info = bd.index.at(step)
            t = bond_table(info)
            idx = self._check_bond_table(info, t)
            types = t.get("type", np.ones(len(idx), np.int64))
            state = BondState(step, np.column_stack([t["id1"], t["id2"]]), idx, types,
                              t.get("fn"), t.get("fs"), f"{info.path} (step {step})")
            if self.has_breaks:
                n_top = int(np.count_nonzero(intact_mask(self.topology, self.breaks, step)))
                if n_top != len(state):
                    self.warn(f"step {step}: the bond dump lists {len(state)} intact bonds, "
                              f"topology minus breaks gives {n_top}")
            return state
        if need_forces:
            if bd is None:
                raise AnalysisError("the normal-force picture needs the bond dump (--bonds FILE; "
                                    "fix mortar ... bonds N and dump local f_ID_bonds[1..7])")
            bd.index.at(step)   # raises: names the file and the steps it has
        if not self.has_breaks and step > self.topology.timestep:
            self.warn(f"no breakage log or breaks dump (--breaks) and no bond-dump frame at "
                      f"step {step}: all bonds of the topology are taken as intact")
        return state_from_breaks(self.topology, self.breaks, step)

    def body_mask(self) -> np.ndarray | None:
        """Atoms that take part in fragment analysis: those with a bond in
        the topology (discs that never had a bond, such as platens or loose
        grains, are not pieces of the body), unless include_unbonded."""
        if self.files.include_unbonded:
            return None
        if self._body is None:
            top = self.topology
            mask = np.zeros(top.natoms, bool)
            if len(top.bonds):
                mask[top.index(top.bonds.ravel())] = True
            self._body = mask if (mask.any() and not mask.all()) else np.ones(0, bool)
        return self._body if len(self._body) else None

    def fragments(self, snap: Snapshot, gap_tol: float | None = None,
                  state: BondState | None = None) -> Fragments:
        state = state if state is not None else self.bonds_at(snap.step, prefer="breaks")
        return find_fragments(snap.step, snap.ids, snap.pos, snap.mass, snap.radius, state.idx,
                              snap.vel, gap_tol, self.body_mask())

    def reference_positions(self) -> np.ndarray:
        return self.topology.pos
