"""The extension's own outputs: the intact-bond dump (``fix ID_bonds``
local array through ``dump local``) and the breaks (the breakage log of
``fix mortar ... log FILE`` or the ``breaks N`` local array through
``dump local``).

Both are read by column position [k] of the fix's local array, whatever
the fix ID (``f_m_bonds[5]`` is column 5, fn). Atom-id pairs are stored
sorted (id1 < id2) so that the result does not depend on which MPI rank
owned the bond.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from .dumpfile import DumpIndex, FrameInfo, read_rows
from .errors import AnalysisError, require_file
from .thermo import numbered_lines

BOND_FIELDS = ("id1", "id2", "xmid", "ymid", "fn", "fs", "type")
BREAK_FIELDS = ("step", "id1", "id2", "x", "y", "mode", "fn", "fs", "type")
TENSION, SHEAR = 1, 2
MODE_NAMES = {TENSION: "tension", SHEAR: "shear"}
_MODE_CODES = {"tension": TENSION, "shear": SHEAR, "1": TENSION, "2": SHEAR}


def _field_columns(info: FrameInfo, fields: Sequence[str]) -> dict[str, int]:
    """{field: column} of a dump local frame: by the [k] suffix of the
    column names (f_m_bonds[5] -> field 5), by the field names themselves,
    or by position when there are exactly len(fields) columns."""
    cols = info.columns
    byk: dict[int, int] = {}
    for j, name in enumerate(cols):
        m = re.search(r"\[(\d+)\]$", name)
        if m:
            byk[int(m.group(1))] = j
    if len(byk) == len(cols) and byk:
        return {f: byk[k + 1] for k, f in enumerate(fields) if k + 1 in byk}
    if set(fields) & set(cols):
        return {f: cols.index(f) for f in fields if f in cols}
    if len(cols) == len(fields):
        return {f: j for j, f in enumerate(fields)}
    raise AnalysisError(f"cannot tell which columns are {' '.join(fields)}: the ITEM: ENTRIES "
                        f"line names {' '.join(cols)}", info.path, info.data_line - 1)


def bond_table(info: FrameInfo) -> dict[str, np.ndarray]:
    """Intact bonds of one bond-dump frame: id1 < id2 (int64), and whichever
    of xmid ymid fn fs type the dump has."""
    where = _field_columns(info, BOND_FIELDS)
    for f in ("id1", "id2"):
        if f not in where:
            raise AnalysisError(f"the bond dump has no {f} column (f_ID_bonds[1] and [2] are "
                                f"needed)", info.path, info.data_line - 1)
    rows = read_rows(info)
    a = rows[:, where["id1"]].astype(np.int64)
    b = rows[:, where["id2"]].astype(np.int64)
    out = {"id1": np.minimum(a, b), "id2": np.maximum(a, b)}
    for f in ("xmid", "ymid", "fn", "fs"):
        if f in where:
            out[f] = rows[:, where[f]]
    if "type" in where:
        out["type"] = rows[:, where["type"]].astype(np.int64)
    return out


class BondDump:
    """Frames of the intact-bond dump."""

    def __init__(self, paths: Iterable[str | Path] | str | Path) -> None:
        self.index = DumpIndex.scan(paths, "bond dump", kind="ENTRIES")

    def at(self, step: int) -> dict[str, np.ndarray]:
        return bond_table(self.index.at(step))

    def has(self, step: int) -> bool:
        return self.index.has(step)


@dataclass
class BreakSet:
    """All broken bonds, sorted by (step, id1, id2); id1 < id2."""

    sources: list[str]
    step: np.ndarray
    id1: np.ndarray
    id2: np.ndarray
    x: np.ndarray
    y: np.ndarray
    mode: np.ndarray     # 1 tension, 2 shear
    fn: np.ndarray
    fs: np.ndarray
    type: np.ndarray

    def __len__(self) -> int:
        return len(self.step)

    @property
    def label(self) -> str:
        return ", ".join(self.sources)

    def subset(self, mask: np.ndarray) -> "BreakSet":
        return BreakSet(self.sources, *(getattr(self, f)[mask] for f in BREAK_FIELDS))

    def upto(self, step: int) -> "BreakSet":
        """Breaks at or before `step`."""
        return self.subset(self.step <= step)

    def count_upto(self, steps: np.ndarray, mode: int | None = None) -> np.ndarray:
        """Number of breaks at or before each of `steps` (vectorised)."""
        s = self.step if mode is None else self.step[self.mode == mode]
        return np.searchsorted(s, np.asarray(steps), side="right")

    @staticmethod
    def empty(source: str = "(no breaks)") -> "BreakSet":
        z = np.empty(0)
        zi = np.empty(0, np.int64)
        return BreakSet([source], zi, zi, zi, z, z, zi, z, z, zi)

    @staticmethod
    def build(sources: list[str], cols: dict[str, np.ndarray]) -> "BreakSet":
        id1 = np.asarray(cols["id1"], np.int64)
        id2 = np.asarray(cols["id2"], np.int64)
        lo, hi = np.minimum(id1, id2), np.maximum(id1, id2)
        step = np.asarray(cols["step"], np.int64)
        order = np.lexsort((hi, lo, step))
        bs = BreakSet(sources, step[order], lo[order], hi[order],
                      np.asarray(cols["x"], float)[order], np.asarray(cols["y"], float)[order],
                      np.asarray(cols["mode"], np.int64)[order],
                      np.asarray(cols["fn"], float)[order], np.asarray(cols["fs"], float)[order],
                      np.asarray(cols["type"], np.int64)[order])
        # the same break listed twice (dump local more often than breaks N): keep one
        if len(bs):
            keep = np.ones(len(bs), bool)
            keep[1:] = ~((np.diff(bs.step) == 0) & (np.diff(bs.id1) == 0) & (np.diff(bs.id2) == 0))
            if not keep.all():
                bs = bs.subset(keep)
        return bs


@dataclass
class BreakLog:
    """One breakage log as written: its comment lines (the first is the
    header '# step id1 id2 x y mode fn fs type') and its records in file
    order, as columns (mode 1 tension, 2 shear), with the line of each."""

    path: Path
    comments: list[str]
    columns: dict[str, np.ndarray]
    lines: np.ndarray

    def __len__(self) -> int:
        return len(self.lines)

    def records(self) -> list[dict]:
        """The records as dicts (mode as its word, tension or shear)."""
        c = self.columns
        ints = ("step", "id1", "id2", "type")
        return [{f: (MODE_NAMES[int(c[f][k])] if f == "mode" else
                     int(c[f][k]) if f in ints else float(c[f][k])) for f in BREAK_FIELDS}
                for k in range(len(self))]


def read_breaklog(path: str | Path) -> BreakLog:
    """A breakage log of fix mortar (LAMMPS or LIGGGHTS), checked line by
    line: 9 fields, mode tension/shear (or 1/2), numbers where numbers
    belong; AnalysisError naming the file and the line otherwise."""
    path = require_file(path, "breakage log")
    comments: list[str] = []
    step, id1, id2, x, y, mode, fn, fs, typ, where = ([] for _ in range(10))
    with open(path, "r", errors="replace") as f:
        for lineno, s in numbered_lines(f):
            if s.startswith("#"):
                comments.append(s)
                continue
            t = s.split()
            if len(t) != 9:
                raise AnalysisError(f"malformed breakage-log line: {len(t)} fields, expected 9 "
                                    f"(step id1 id2 x y mode fn fs type)", path, lineno)
            m = _MODE_CODES.get(t[5].lower())
            if m is None:
                raise AnalysisError(f"malformed breakage-log line: mode {t[5]!r} is neither "
                                    f"tension nor shear", path, lineno)
            try:
                step.append(int(t[0]))
                id1.append(int(t[1]))
                id2.append(int(t[2]))
                x.append(float(t[3]))
                y.append(float(t[4]))
                fn.append(float(t[6]))
                fs.append(float(t[7]))
                typ.append(int(t[8]))
            except ValueError:
                raise AnalysisError(f"malformed breakage-log line: {s[:80]!r}", path,
                                    lineno) from None
            mode.append(m)
            where.append(lineno)
    cols = {"step": np.array(step, np.int64), "id1": np.array(id1, np.int64),
            "id2": np.array(id2, np.int64), "x": np.array(x, float), "y": np.array(y, float),
            "mode": np.array(mode, np.int64), "fn": np.array(fn, float),
            "fs": np.array(fs, float), "type": np.array(typ, np.int64)}
    return BreakLog(path, comments, cols, np.array(where, np.int64))


def _read_breakdump(paths: list[Path]) -> dict[str, np.ndarray]:
    index = DumpIndex.scan(paths, "breaks dump", kind="ENTRIES")
    parts: dict[str, list[np.ndarray]] = {f: [] for f in BREAK_FIELDS}
    for info in index.frames:
        where = _field_columns(info, BREAK_FIELDS)
        missing = [f for f in BREAK_FIELDS if f not in where]
        if missing:
            raise AnalysisError(f"the breaks dump lacks {' '.join(missing)} (dump all nine "
                                f"columns f_ID[1] ... f_ID[9])", info.path, info.data_line - 1)
        rows = read_rows(info)
        for f in BREAK_FIELDS:
            parts[f].append(rows[:, where[f]])
        bad = ~np.isin(rows[:, where["mode"]], (TENSION, SHEAR))
        if np.any(bad):
            raise AnalysisError("malformed breaks-dump row: mode is neither 1 nor 2", info.path,
                                info.data_line + int(np.argmax(bad)))
    return {f: np.concatenate(v) if v else np.empty(0) for f, v in parts.items()}


def read_breaks(paths: Iterable[str | Path] | str | Path) -> BreakSet:
    """Breaks from breakage logs and/or breaks dumps (told apart by their
    first line: a dump starts with 'ITEM:')."""
    if isinstance(paths, (str, Path)):
        paths = [paths]
    from .dumpfile import expand_paths
    files = expand_paths(paths, "breakage log")
    logs, dumps = [], []
    for p in files:
        with open(p, "rb") as f:
            head = f.read(64).lstrip()
        (dumps if head.startswith(b"ITEM:") else logs).append(p)
    parts = [read_breaklog(p).columns for p in logs]
    if dumps:
        parts.append(_read_breakdump(dumps))
    cols = {f: np.concatenate([p[f] for p in parts]) for f in BREAK_FIELDS}
    return BreakSet.build([str(p) for p in files], cols)
