"""LAMMPS and LIGGGHTS logs: the thermo output (every run block), the
'Loop time of' lines and the timing breakdown; and column tables such as
the files of ``fix print`` / ``fix ave/time`` (a ``#`` header line names
the columns)."""
from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Iterable, Iterator

import numpy as np

from .errors import AnalysisError, require_file

_NUM = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^[-+]?(inf|nan)$", re.I)

# thermo_style keyword -> header word of LAMMPS 29Sep2021
KEYWORDS = {"step": "Step", "elapsed": "Elapsed", "time": "Time", "dt": "Dt", "cpu": "CPU",
            "temp": "Temp", "press": "Press", "pe": "PotEng", "ke": "KinEng", "etotal": "TotEng",
            "enthalpy": "Enthalpy", "evdwl": "E_vdwl", "ecoul": "E_coul", "epair": "E_pair",
            "ebond": "E_bond", "atoms": "Atoms", "bonds": "Bonds", "vol": "Volume",
            "lx": "Lx", "ly": "Ly", "lz": "Lz", "pxx": "Pxx", "pyy": "Pyy", "pzz": "Pzz",
            "pxy": "Pxy", "pxz": "Pxz", "pyz": "Pyz"}


def _isnum(tok: str) -> bool:
    return bool(_NUM.match(tok))


def numbered_lines(lines: Iterable[str]) -> Iterator[tuple[int, str]]:
    """(1-based line number, the line stripped) of the lines that are not
    blank: the walk every text-table reader of the package makes."""
    for lineno, raw in enumerate(lines, 1):
        text = raw.strip()
        if text:
            yield lineno, text


@dataclass
class Table:
    """Named columns of numbers, with where each row came from."""

    source: str
    names: list[str]
    data: np.ndarray            # (rows, columns)
    lines: np.ndarray           # line number of each row

    def has(self, name: str) -> bool:
        return self.resolve(name, missing_ok=True) is not None

    def resolve(self, name: str, missing_ok: bool = False) -> str | None:
        if name in self.names:
            return name
        alias = KEYWORDS.get(name.lower())
        if alias in self.names:
            return alias
        low = {n.lower(): n for n in self.names}
        if name.lower() in low:
            return low[name.lower()]
        if missing_ok:
            return None
        raise AnalysisError(f"no column {name!r}; the columns are: {' '.join(self.names)}",
                            self.source)

    def col(self, name: str) -> np.ndarray:
        return self.data[:, self.names.index(self.resolve(name))]


def parse_log(lines: Iterable[str], source: str = "<log text>") -> list[Table]:
    """Every thermo block of a LAMMPS or LIGGGHTS log (its lines or its
    text): from a header line starting with 'Step' to 'Loop time of' (or an
    ERROR line, or the end: a run that stopped keeps the rows it printed);
    lines inside that are not one number per column (warnings, output of
    fixes) are skipped. The columns are kept in header order, so that a
    header word that repeats (LIGGGHTS drops the v_/c_/f_ prefixes) can be
    taken by position (``Table.data[:, k]``).

    (lammps.formats.LogFile of python3-lammps does not serve here: it drops
    rows holding nan or inf, files a short row's values under the wrong
    columns, merges repeated header words, forgets a block that no 'Loop
    time of' line closes, and keeps no line numbers for messages.)"""
    if isinstance(lines, str):
        lines = lines.splitlines()
    blocks: list[Table] = []
    names: list[str] | None = None
    rows: list[list[float]] = []
    where: list[int] = []

    def close() -> None:
        if names is not None:
            arr = np.array(rows, dtype=float).reshape(-1, len(names))
            blocks.append(Table(source, names, arr, np.array(where, dtype=np.int64)))

    for lineno, raw in numbered_lines(lines):
        words = raw.split()
        if words[0] == "Step" and not any(_isnum(w) for w in words):
            close()
            names, rows, where = words, [], []
            continue
        if names is None:
            continue
        if raw.startswith("Loop time of") or raw.startswith("ERROR"):
            close()
            names = None
            continue
        if len(words) == len(names) and all(_isnum(w) for w in words):
            rows.append([float(w) for w in words])
            where.append(lineno)
    close()
    return blocks


def read_log_blocks(path: str | Path) -> list[Table]:
    """Every thermo block of a log file (see :func:`parse_log`)."""
    path = require_file(path, "LAMMPS log")
    with open(path, "r", errors="replace") as f:
        return parse_log(f, str(path))


@dataclass(frozen=True)
class Loop:
    """One run as its log sums it up: the 'Loop time of T on P procs for S
    steps with N atoms' line, the 'X% CPU use with ...' line after it and
    the run's 'Per MPI rank memory allocation (min/avg/max)' line (None
    where the log has none)."""

    seconds: float
    procs: int
    steps: int
    atoms: int
    line: int
    cpu_use: float | None = None
    memory_mb: tuple[float, float, float] | None = None


_LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_CPU_USE = re.compile(r"^([0-9.]+)% CPU use with")
_MEMORY = re.compile(r"^Per MPI rank memory allocation \(min/avg/max\) = (\S+) \| (\S+) \| "
                     r"(\S+) Mbytes")


def loops(text: str) -> list[Loop]:
    """The runs of a log's text, one :class:`Loop` per 'Loop time of' line."""
    out: list[Loop] = []
    memory = None
    for lineno, raw in enumerate(text.splitlines(), 1):
        m = _MEMORY.match(raw)
        if m:
            memory = (float(m.group(1)), float(m.group(2)), float(m.group(3)))
            continue
        m = _LOOP.match(raw)
        if m:
            out.append(Loop(float(m.group(1)), int(m.group(2)), int(m.group(3)),
                            int(m.group(4)), lineno, None, memory))
            memory = None
            continue
        m = _CPU_USE.match(raw)
        if m and out and out[-1].cpu_use is None:
            out[-1] = replace(out[-1], cpu_use=float(m.group(1)))
    return out


def timing_breakdown(text: str) -> dict[str, dict[str, float | None]]:
    """The last 'MPI task timing breakdown' table of a log's text:
    {section (Pair, Bond, Neigh, ...): {column: value}}, the columns named as
    in its header ('min time', 'avg time', 'max time', '%varavg', '%CPU' with
    timer full, '%total'); a blank cell is None. Empty when there is none."""
    parts = text.split("MPI task timing breakdown:")
    if len(parts) < 2:
        return {}
    out: dict[str, dict[str, float | None]] = {}
    header: list[str] | None = None
    for raw in parts[-1].splitlines():
        if raw.startswith("Nlocal") or (header is not None and not raw.strip()):
            break
        cells = [c.strip() for c in raw.split("|")]
        if len(cells) < 3:
            continue
        if cells[0] == "Section":
            header = cells[1:]
            continue
        if header is None or not re.fullmatch(r"\w+", cells[0]):
            continue
        vals: dict[str, float | None] = {}
        for name, cell in zip(header, cells[1:]):
            vals[name] = float(cell) if cell and _isnum(cell) else None
        out[cells[0]] = vals
    return out


def thermo_table(path: str | Path, names: list[str]) -> Table:
    """The rows of every block holding all of `names`, concatenated; the
    first row of a block that repeats the previous block's last step is
    dropped."""
    blocks = read_log_blocks(path)
    if not blocks:
        raise AnalysisError("no thermo output in this log (no header line starting with 'Step')",
                            path)
    use = [b for b in blocks if all(b.has(n) for n in names)]
    if not use:
        have = sorted({n for b in blocks for n in b.names})
        missing = [n for n in names if not any(b.has(n) for b in blocks)]
        raise AnalysisError(f"no thermo block has the column(s) {' '.join(missing or names)}; "
                            f"the log's columns are: {' '.join(have)}", path)
    cols = [use[0].resolve(n) for n in names]
    parts, lparts = [], []
    last_step = None
    for b in use:
        arr = np.column_stack([b.col(c) for c in cols]) if len(b.data) else np.empty(
            (0, len(cols)))
        ln = b.lines
        if b.has("Step") and len(b.data):
            st = b.col("Step")
            if last_step is not None and st[0] == last_step:
                arr, ln, st = arr[1:], ln[1:], st[1:]
            if len(st):
                last_step = st[-1]
        parts.append(arr)
        lparts.append(ln)
    return Table(str(path), cols, np.concatenate(parts), np.concatenate(lparts))


def read_table(path: str | Path) -> Table:
    """A whitespace table whose last '#' line before the numbers names the
    columns (fix print ... title, fix ave/time)."""
    path = require_file(path, "table")
    names: list[str] | None = None
    rows: list[list[float]] = []
    lines: list[int] = []
    with open(path, "r", errors="replace") as f:
        for lineno, s in numbered_lines(f):
            if s.startswith("#"):
                if not rows:
                    names = s.lstrip("#").split()
                continue
            words = s.split()
            if names is None:
                names = [f"c{k + 1}" for k in range(len(words))]
            if len(words) != len(names) or not all(_isnum(w) for w in words):
                raise AnalysisError(f"malformed table row: expected {len(names)} numbers "
                                    f"({' '.join(names)})", path, lineno)
            rows.append([float(w) for w in words])
            lines.append(lineno)
    if names is None or not rows:
        raise AnalysisError("the table has no rows", path)
    return Table(str(path), names, np.array(rows), np.array(lines, dtype=np.int64))


def is_log(path: str | Path) -> bool:
    """True for a LAMMPS log (it has a thermo header 'Step ...')."""
    with open(require_file(path, "file"), "r", errors="replace") as f:
        for raw in f:
            w = raw.split()
            if w and w[0] == "Step" and not any(_isnum(x) for x in w):
                return True
    return False
