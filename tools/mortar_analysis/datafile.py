"""The topology of a run: atoms (id, type, radius, mass, initial position)
and the bonds at the start.

From a LAMMPS data file (``write_data`` after ``create_bonds``, or the file
given to ``read_data``): MDAnalysis's DATA parser reads the atoms and the
bonds (the topology); the package itself reads the columns MDAnalysis leaves
out for ``atom_style hybrid sphere bond`` (diameter and density, hence radius
and mass) and checks the file line by line, so that a malformed line is
reported with its number.

Without a data file, :func:`topology_from_dumps` builds the same object from
the first frame of the atom dump and the first frame of the bond dump.
"""
from __future__ import annotations

import io
import math
import re
import tempfile
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from .dumpfile import Box, FrameInfo, read_columns
from .errors import AnalysisError, require_file

# Atom styles: the Atoms columns, without the optional 3 image flags.
# hybrid: id type x y z, then the sub-styles' own fields in their order.
_SUBSTYLE_FIELDS = {
    "sphere": ["diameter", "density"],
    "bond": ["molecule"], "angle": ["molecule"], "molecular": ["molecule"],
    "full": ["molecule", "q"], "charge": ["q"], "atomic": [],
}
ATOM_STYLES = {
    "atomic": ["id", "type", "x", "y", "z"],
    "charge": ["id", "type", "q", "x", "y", "z"],
    "sphere": ["id", "type", "diameter", "density", "x", "y", "z"],
    "bond": ["id", "molecule", "type", "x", "y", "z"],
    "angle": ["id", "molecule", "type", "x", "y", "z"],
    "molecular": ["id", "molecule", "type", "x", "y", "z"],
    "full": ["id", "molecule", "type", "q", "x", "y", "z"],
}
DEFAULT_STYLE = "hybrid sphere bond"
_SECTIONS = {"Atoms", "Velocities", "Masses", "Bonds", "Angles", "Dihedrals", "Impropers",
             "Ellipsoids", "Lines", "Triangles", "Bodies", "Pair Coeffs", "PairIJ Coeffs",
             "Bond Coeffs", "Angle Coeffs", "Dihedral Coeffs", "Improper Coeffs",
             "BondBond Coeffs", "BondAngle Coeffs", "MiddleBondTorsion Coeffs",
             "EndBondTorsion Coeffs", "AngleTorsion Coeffs", "AngleAngleTorsion Coeffs",
             "BondBond13 Coeffs", "AngleAngle Coeffs",
             # fix mortar's bond history (`fix ... mortar data yes`, docs/fix_mortar.md)
             "MortarHistory"}


def style_columns(style: str) -> list[str]:
    """Column names of the Atoms section for an atom style name
    (``hybrid sphere bond``, ``sphere``, ...) or an explicit column list
    (``id type x y z diameter density molecule``)."""
    words = style.split()
    if not words:
        raise AnalysisError("empty atom style")
    if words[0] == "hybrid":
        cols = ["id", "type", "x", "y", "z"]
        for sub in words[1:]:
            if sub not in _SUBSTYLE_FIELDS:
                raise AnalysisError(f"atom style 'hybrid ... {sub} ...' is not known to this "
                                    f"tool; give the Atoms columns explicitly, e.g. "
                                    f"--atom-style 'id type x y z diameter density molecule'")
            cols += [c for c in _SUBSTYLE_FIELDS[sub] if c not in cols]
        return cols
    if len(words) == 1 and words[0] in ATOM_STYLES:
        return list(ATOM_STYLES[words[0]])
    if len(words) == 1:
        raise AnalysisError(f"atom style {style!r} is not known to this tool; give the Atoms "
                            f"columns explicitly, e.g. --atom-style 'id type x y z diameter "
                            f"density molecule'")
    missing = [c for c in ("id", "type", "x", "y") if c not in words]
    if missing:
        raise AnalysisError(f"atom style columns {style!r} lack {', '.join(missing)}")
    return words


@dataclass
class Topology:
    """Atoms sorted by id, bonds as sorted id pairs (id1 < id2)."""

    source: str
    timestep: int
    ids: np.ndarray
    types: np.ndarray
    pos: np.ndarray            # (N, 2) float64, at `timestep`
    radius: np.ndarray | None
    mass: np.ndarray | None
    bonds: np.ndarray          # (B, 2) int64
    bond_types: np.ndarray     # (B,) int64
    box: Box | None

    @property
    def natoms(self) -> int:
        return len(self.ids)

    def index(self, ids: np.ndarray, what: str = "", path: str | Path | None = None,
              line: int | None = None) -> np.ndarray:
        """Positions of atom ids in `self.ids`; AnalysisError naming `path`
        and `line` when an id is not an atom of the topology."""
        ids = np.asarray(ids, dtype=np.int64)
        if len(self.ids) == 0:
            k = np.zeros(len(ids), dtype=np.int64)
            bad = np.ones(len(ids), dtype=bool)
        else:
            k = np.clip(np.searchsorted(self.ids, ids), 0, len(self.ids) - 1)
            bad = self.ids[k] != ids
        if np.any(bad):
            first = int(ids[np.argmax(bad)])
            raise AnalysisError(f"{what}atom id {first} is not an atom of {self.source}"
                                f" ({int(np.sum(bad))} unknown ids)", path, line)
        return k


def check_finite_xy(xy: np.ndarray, ids: np.ndarray, path: str | Path,
                    lines: np.ndarray | int, where: str) -> None:
    """AnalysisError naming the file, the line, `where` (e.g. "in the frame
    at step 100") and the atom id of the first non-finite coordinate of
    `xy` (rows in file order; `lines`: the line of each row, or one line
    for all)."""
    bad = ~np.isfinite(xy)
    if not bad.any():
        return
    row, axis = np.argwhere(bad)[0]
    line = int(lines if np.isscalar(lines) else np.asarray(lines)[row])
    nbad = int(np.count_nonzero(bad.any(axis=1)))
    raise AnalysisError(f"the coordinates of atom {int(ids[row])} {where} are not finite: "
                        f"{'xy'[axis]} = {float(xy[row, axis])} ({nbad} atom(s) with a non-finite "
                        f"coordinate; the run probably became unstable)", path, line)


def pair_keys(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """One int64 per unordered pair of atom ids."""
    lo = np.minimum(a, b).astype(np.int64)
    hi = np.maximum(a, b).astype(np.int64)
    return (lo << 32) | hi


@dataclass
class DataLayout:
    """A data file as laid out, nothing converted but the header: the title
    line, the header's counts ('N atoms', 'N bond types', ...), box lines
    and comment lines, and each section's title line, title comment and
    (line, text) rows (comments stripped)."""

    path: Path
    title: str
    timestep: int
    counts: dict[str, int]
    box_rows: dict[str, tuple[float, float]]
    tilt: tuple[float, float, float]
    comments: list[str]
    sections: dict[str, tuple[int, str, list[tuple[int, str]]]]

    def rows(self, name: str) -> list[list[str]]:
        """The rows of a section split into words ([] when it is missing)."""
        return [t.split() for _, t in self.sections.get(name, (0, "", []))[2]]


def read_layout(path: str | Path) -> DataLayout:
    """The layout of a LAMMPS data file (see :class:`DataLayout`); raises on
    a section given twice or a malformed box line."""
    path = require_file(path, "data file")
    header: list[tuple[int, str]] = []
    comments: list[str] = []
    sections: dict[str, tuple[int, str, list[tuple[int, str]]]] = {}
    current: str | None = None
    title = ""
    with open(path, "r", errors="replace") as f:
        for lineno, raw in enumerate(f, 1):
            if lineno == 1:          # the title line
                title = raw.rstrip("\r\n")
                continue
            body, _, comment = raw.partition("#")
            text = body.strip()
            if not text:
                if current is None and comment.strip():
                    comments.append(raw.strip())
                continue
            if text in _SECTIONS:
                if text in sections:
                    raise AnalysisError(f"section {text!r} appears twice", path, lineno)
                current = text
                sections[text] = (lineno, comment.strip(), [])
                continue
            if current is None:
                header.append((lineno, text))
            else:
                sections[current][2].append((lineno, text))
    counts: dict[str, int] = {}
    box_rows: dict[str, tuple[float, float]] = {}
    tilt = (0.0, 0.0, 0.0)
    for lineno, text in header:
        m = re.match(r"^(\d+)\s+(atoms|bonds|angles|dihedrals|impropers|atom types|bond types|"
                     r"angle types|dihedral types|improper types|extra bond per atom|"
                     r"extra special per atom)$", text)
        if m:
            counts[m.group(2)] = int(m.group(1))
            continue
        edge = re.match(r"^(\S+)\s+(\S+)\s+([xyz])lo\s+[xyz]hi$", text)
        tilts = re.match(r"^(\S+)\s+(\S+)\s+(\S+)\s+xy\s+xz\s+yz$", text)
        if edge or tilts:
            words = edge.groups()[:2] if edge else tilts.groups()
            try:
                nums = tuple(float(v) for v in words)
            except ValueError:
                raise AnalysisError(f"malformed box line {text!r}", path, lineno) from None
            if edge:
                box_rows[edge.group(3)] = nums  # type: ignore[assignment]
            else:
                tilt = nums  # type: ignore[assignment]
    m = re.search(r"timestep\s*=\s*(\d+)", title)
    return DataLayout(path, title, int(m.group(1)) if m else 0, counts, box_rows, tilt,
                      comments, sections)


def _table(path: Path, name: str, rows: list[tuple[int, str]], ncols: Sequence[int]) -> np.ndarray:
    """Numbers of a data-file section; every row must have one of `ncols` values."""
    if not rows:
        return np.empty((0, ncols[0]))
    text = "\n".join(t for _, t in rows).encode()
    try:
        arr = np.loadtxt(io.BytesIO(text), dtype=np.float64, ndmin=2, comments=None)
        ok = arr.shape[0] == len(rows) and arr.shape[1] in ncols
    except ValueError:
        ok = False
    if ok:
        return arr
    width = len(rows[0][1].split())
    for lineno, t in rows:
        toks = t.split()
        if len(toks) not in ncols or len(toks) != width:
            raise AnalysisError(f"malformed line of the {name} section: {len(toks)} values, "
                                f"expected {' or '.join(map(str, ncols))}", path, lineno)
        for tok in toks:
            try:
                float(tok)
            except ValueError:
                raise AnalysisError(f"malformed line of the {name} section: {tok!r} is not a "
                                    f"number", path, lineno) from None
    raise AnalysisError(f"malformed {name} section", path, rows[0][0])


def read_data(path: str | Path, atom_style: str | None = None,
              use_mdanalysis: bool = True) -> Topology:
    """Topology from a LAMMPS data file (see module doc)."""
    lay = read_layout(path)
    path, counts, sections, box_rows, tilt = lay.path, lay.counts, lay.sections, lay.box_rows, \
        lay.tilt
    timestep = lay.timestep
    if "atoms" not in counts:
        raise AnalysisError("not a LAMMPS data file: no 'N atoms' line in the header", path)
    if "Atoms" not in sections:
        raise AnalysisError("data file has no Atoms section", path)
    a_line, a_comment, a_rows = sections["Atoms"]
    if len(a_rows) != counts["atoms"]:
        raise AnalysisError(f"the Atoms section has {len(a_rows)} lines, the header says "
                            f"{counts['atoms']} atoms", path, a_line)
    style = atom_style or (a_comment if a_comment and a_comment != "hybrid" else DEFAULT_STYLE)
    cols = style_columns(style)
    arr = _table(path, "Atoms", a_rows, (len(cols), len(cols) + 3))
    if arr.shape[1] not in (len(cols), len(cols) + 3):
        raise AnalysisError(f"the Atoms lines have {arr.shape[1]} values; atom style "
                            f"{style!r} has {len(cols)} (+3 image flags). Give --atom-style",
                            path, a_rows[0][0])
    c = {name: arr[:, k] for k, name in enumerate(cols)}
    ids = c["id"].astype(np.int64)
    check_finite_xy(np.column_stack([c["x"], c["y"]]), ids, path,
                    np.array([ln for ln, _ in a_rows]), "in the Atoms section")
    order = np.argsort(ids, kind="stable")
    if np.any(np.diff(ids[order]) == 0):
        dup = ids[order][np.flatnonzero(np.diff(ids[order]) == 0)[0]]
        raise AnalysisError(f"atom id {dup} appears twice in the Atoms section", path, a_line)
    ids = ids[order]
    types = c["type"].astype(np.int64)[order]
    pos = np.column_stack([c["x"], c["y"]])[order]
    radius = mass = None
    if "diameter" in c:
        radius = 0.5 * c["diameter"][order]
        dens = c["density"][order]
        mass = np.where(radius > 0, dens * 4.0 / 3.0 * math.pi * radius ** 3, dens)
    bonds = np.empty((0, 2), dtype=np.int64)
    btypes = np.empty(0, dtype=np.int64)
    if "Bonds" in sections:
        b_line, _, b_rows = sections["Bonds"]
        if "bonds" in counts and len(b_rows) != counts["bonds"]:
            raise AnalysisError(f"the Bonds section has {len(b_rows)} lines, the header says "
                                f"{counts['bonds']} bonds", path, b_line)
        barr = _table(path, "Bonds", b_rows, (4,)).astype(np.int64)
        for col in (2, 3):
            k = np.searchsorted(ids, barr[:, col])
            k = np.clip(k, 0, len(ids) - 1)
            bad = ids[k] != barr[:, col]
            if np.any(bad):
                r = int(np.argmax(bad))
                raise AnalysisError(f"bond {barr[r, 0]} joins atom {barr[r, col]}, which is not "
                                    f"in the Atoms section", path, b_rows[r][0])
        bonds = np.sort(barr[:, 2:4], axis=1)
        btypes = barr[:, 1]
    elif counts.get("bonds", 0) > 0:
        raise AnalysisError(f"the header says {counts['bonds']} bonds but there is no Bonds "
                            f"section", path)
    box = None
    if all(a in box_rows for a in "xyz"):
        box = Box((box_rows["x"][0], box_rows["y"][0], box_rows["z"][0]),
                  (box_rows["x"][1], box_rows["y"][1], box_rows["z"][1]), tilt,
                  (False, False, False))
    if use_mdanalysis:
        ours = sections.get("MortarHistory")
        own_lines = set() if ours is None else {ours[0], *(n for n, _ in ours[2])}
        ids, types, bonds, btypes = _mdanalysis_topology(path, cols, ids, types, bonds, btypes,
                                                         own_lines)
    korder = np.lexsort((bonds[:, 1], bonds[:, 0])) if len(bonds) else np.empty(0, np.int64)
    return Topology(str(path), timestep, ids, types, pos, radius, mass, bonds[korder],
                    btypes[korder], box)


def import_mdanalysis():
    """MDAnalysis, imported without its import-time deprecation warnings."""
    # record=True: MDAnalysis adds its own warning filters while importing,
    # so 'ignore' alone does not silence it; recorded warnings are dropped
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("ignore")
        try:
            import MDAnalysis
        except ImportError as exc:  # pragma: no cover - Debian has python3-mdanalysis
            raise AnalysisError(f"MDAnalysis is not importable ({exc}); install "
                                f"python3-mdanalysis") from None
    return MDAnalysis


def _mdanalysis_topology(path: Path, cols: list[str], ids: np.ndarray, types: np.ndarray,
                         bonds: np.ndarray, btypes: np.ndarray, own_lines: set[int]):
    """Atoms and bonds as MDAnalysis's DATAParser reads them; checked against
    the line-by-line reading (they must agree). `own_lines` (1-based) are
    those of sections MDAnalysis does not know (fix mortar's MortarHistory):
    it reads a copy without them."""
    if own_lines:
        with tempfile.TemporaryDirectory() as tmp:
            copy = Path(tmp) / path.name
            with open(path) as src, open(copy, "w") as dst:
                dst.writelines(line for n, line in enumerate(src, 1) if n not in own_lines)
            return _mdanalysis_topology(copy, cols, ids, types, bonds, btypes, set())
    mda = import_mdanalysis()
    mda_style = " ".join({"molecule": "resid", "q": "charge"}.get(c, c) for c in cols)
    if "z" not in cols:
        mda_style += " z"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            u = mda.Universe(str(path), format="DATA", atom_style=mda_style)
        except Exception as exc:  # MDAnalysis raises various types
            raise AnalysisError(f"MDAnalysis could not read the data file: {exc}", path) from None
    m_ids = np.asarray(u.atoms.ids, dtype=np.int64)
    m_types = np.asarray(u.atoms.types).astype(np.int64)
    if not (np.array_equal(m_ids, ids) and np.array_equal(m_types, types)):
        raise AnalysisError("MDAnalysis and the line-by-line reading disagree on the atoms "
                            "(atom style?)", path)
    if len(bonds) == 0:
        return m_ids, m_types, bonds, btypes
    group = u.bonds                      # built on each access: once only
    bix = np.asarray(group.indices, dtype=np.int64).reshape(-1, 2)
    m_bonds = np.sort(m_ids[bix], axis=1)
    bt = getattr(group, "_bondtypes", None)
    if bt is None or len(bt) != len(bix):  # pragma: no cover - other MDAnalysis versions
        bt = [b.type for b in group]
    m_btypes = np.asarray(bt).astype(np.int64)
    if len(m_bonds) != len(bonds):
        raise AnalysisError(f"MDAnalysis reads {len(m_bonds)} distinct bonds, the Bonds section "
                            f"has {len(bonds)} lines (a bond listed twice?)", path)
    return m_ids, m_types, m_bonds, m_btypes


def topology_from_dumps(atoms: FrameInfo, bonds: FrameInfo | None,
                        density: float = 1.0) -> Topology:
    """Topology from the first atom-dump frame (ids, types, positions,
    radius) and the first bond-dump frame (the bonds). Without a data file
    the mass is the disc area x `density` (the dump has no mass column)."""
    from .bonddump import bond_table  # local import: bonddump imports this module
    col = read_columns(atoms)
    if "id" not in col:
        raise AnalysisError("the atom dump has no 'id' column", atoms.path, atoms.data_line - 1)
    ids = col["id"].astype(np.int64)
    order = np.argsort(ids)
    ids = ids[order]
    types = col["type"].astype(np.int64)[order] if "type" in col else np.ones(len(ids), np.int64)
    xy = _xy(col, atoms)
    check_finite_xy(xy, col["id"], atoms.path, atoms.data_line + np.arange(len(xy)),
                    f"in the frame at step {atoms.step}")
    pos = xy[order]
    radius, mass = radius_mass_columns(col, order)
    if mass is None and radius is not None:
        mass = density * math.pi * radius ** 2
    if bonds is not None:
        bt = bond_table(bonds)
        b = np.column_stack([bt["id1"], bt["id2"]])
        btypes = bt["type"] if "type" in bt else np.ones(len(b), np.int64)
        src = f"{atoms.path} (step {atoms.step}) + {bonds.path} (step {bonds.step})"
        timestep = bonds.step
    else:
        b = np.empty((0, 2), np.int64)
        btypes = np.empty(0, np.int64)
        src = f"{atoms.path} (step {atoms.step})"
        timestep = atoms.step
    k = np.lexsort((b[:, 1], b[:, 0])) if len(b) else np.empty(0, np.int64)
    return Topology(src, timestep, ids, types, pos, radius, mass, b[k], btypes[k], atoms.box)


def radius_mass_columns(col: dict[str, np.ndarray], order: np.ndarray
                        ) -> tuple[np.ndarray | None, np.ndarray | None]:
    """Disc radius (a radius or diameter column) and mass (a mass column) of
    a dump frame's columns, rows in `order`; None for what it lacks."""
    radius = mass = None
    if "radius" in col:
        radius = col["radius"][order]
    elif "diameter" in col:
        radius = 0.5 * col["diameter"][order]
    if "mass" in col:
        mass = col["mass"][order]
    return radius, mass


def _xy(col: dict[str, np.ndarray], info: FrameInfo, coords: str = "auto") -> np.ndarray:
    """(N, 2) positions from whichever coordinate columns the dump has:
    x y, xu yu, xs ys or xsu ysu (scaled ones converted with the box)."""
    options = {"x": ("x", "y"), "xu": ("xu", "yu"), "xs": ("xs", "ys"), "xsu": ("xsu", "ysu")}
    names = list(options) if coords == "auto" else [coords]
    for name in names:
        cx, cy = options[name]
        if cx in col and cy in col:
            if name in ("xs", "xsu"):
                if info.box is None:
                    raise AnalysisError("scaled coordinates need the box bounds", info.path,
                                        info.line)
                x, y = info.box.scaled_to_real(col[cx], col[cy])
                return np.column_stack([x, y])
            return np.column_stack([col[cx], col[cy]])
    want = " or ".join(f"{a} {b}" for a, b in (options[n] for n in names))
    raise AnalysisError(f"the atom dump has no coordinate columns ({want}); it has "
                        f"{' '.join(info.columns)}", info.path, info.data_line - 1)
