"""Yielding of the reinforcing steel from the intact-bond dump of fix mortar.

The bond list of ``fix mortar ... bonds N`` (dumped as ``f_ID_bonds[1..11]``)
carries, after id1 id2 xmid ymid fn fs type, the inelastic history of each
bond in columns 8-11 (n1 n2 s1 s2; docs/fix_mortar.md). For a steel bond
(bond_coeff ... yield ..., type 4 in the scene decks) n1 is its plastic
elongation dp [distance]; its plastic strain is dp / r0, r0 the bond's
length in the data file (the rest length of the scene decks' bonds: the
builder's bonds start unstressed). A steel bond that reaches its rupture
strain breaks and is in the breakage log with its type.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bonddump import _field_columns, bond_table
from .dumpfile import FrameInfo, read_rows
from .errors import AnalysisError

HISTORY_FIELDS = ("id1", "id2", "xmid", "ymid", "fn", "fs", "type", "n1", "n2", "s1", "s2")
STEEL_TYPE = 4          # the scene decks' steel bonds (tools/scenes BT["steel"])


def bond_history(info: FrameInfo) -> dict[str, np.ndarray]:
    """The bond table of one bond-dump frame (bond_table) plus the history
    columns n1 n2 s1 s2; AnalysisError if the dump has no column 8."""
    table = bond_table(info)
    where = _field_columns(info, HISTORY_FIELDS)
    if "n1" not in where:
        raise AnalysisError("the bond dump has no inelastic history: dump f_ID_bonds[8] "
                            "(n1) ... [11] as well (docs/fix_mortar.md)", info.path,
                            info.data_line - 1)
    rows = read_rows(info)
    for f in ("n1", "n2", "s1", "s2"):
        if f in where:
            table[f] = rows[:, where[f]]
    return table


@dataclass
class SteelState:
    step: int
    x: np.ndarray          # bond midpoints (m)
    y: np.ndarray
    strain: np.ndarray     # plastic strain dp / r0 of each intact steel bond
    force: np.ndarray      # normal force fn (N per m of thickness)
    ruptured: int          # steel bonds in the breakage log up to step

    @property
    def yielded(self) -> int:
        return int(np.count_nonzero(self.strain > 0))

    def summary(self) -> dict:
        return dict(step=int(self.step), steel_bonds=int(len(self.strain)),
                    yielded=self.yielded,
                    shortened=int(np.count_nonzero(self.strain < 0)),
                    max_plastic_strain=float(self.strain.max()) if len(self.strain) else 0.0,
                    ruptured=int(self.ruptured))


def steel_state(run, step: int, steel_type: int = STEEL_TYPE) -> SteelState:
    """The steel bonds of the bond-dump frame at `step` of a Run."""
    bd = run.bond_dump
    if bd is None:
        raise AnalysisError("the steel state needs the bond dump (--bonds FILE)")
    info = bd.index.at(step)
    t = bond_history(info)
    sel = t["type"] == steel_type
    top = run.topology
    i1 = top.index(t["id1"][sel], "bond dump: ", info.path, info.line)
    i2 = top.index(t["id2"][sel], "bond dump: ", info.path, info.line)
    r0 = np.hypot(*(top.pos[i2] - top.pos[i1]).T)
    if np.any(r0 <= 0):
        raise AnalysisError("steel bond of zero length in the data file", info.path)
    ruptured = 0
    if run.has_breaks:
        b = run.breaks.upto(step)
        ruptured = int(np.count_nonzero(b.type == steel_type))
    return SteelState(step, t["xmid"][sel], t["ymid"][sel], t["n1"][sel] / r0, t["fn"][sel],
                      ruptured)
