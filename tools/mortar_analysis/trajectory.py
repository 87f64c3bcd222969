"""Atom-dump frames as :class:`Snapshot` objects, one at a time.

Two engines read the rows of a frame:

* ``native`` (default): this package's reader (numpy's C ``loadtxt`` on the
  frame's bytes). Reads every column, in float64, 2D dumps with only
  ``x y`` included.
* ``mdanalysis``: MDAnalysis's LAMMPSDUMP reader (``MDAnalysis.Universe``
  with ``format="LAMMPSDUMP"``). It needs the dump to have ``x y z``
  (and ``vx vy vz`` for velocities), keeps float32 coordinates, and reads
  no radius (taken from the data file).

Both sort the atoms by id, so dumps from MPI runs (atoms in rank order)
give the same result as serial ones, and both check every frame against
the topology (same atom ids, same types).
"""
from __future__ import annotations

import sys
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Iterator, Sequence

import numpy as np

from .datafile import Topology, _xy, check_finite_xy, import_mdanalysis, radius_mass_columns
from .dumpfile import Box, DumpIndex, FrameInfo, may_hold_nonfinite, read_columns
from .errors import AnalysisError

ENGINES = ("native", "mdanalysis")


@dataclass
class Snapshot:
    """One frame, atoms sorted by id (the topology's order)."""

    info: FrameInfo
    ids: np.ndarray
    types: np.ndarray
    pos: np.ndarray                 # (N, 2) float64
    vel: np.ndarray | None          # (N, 2) or None when not dumped
    omega: np.ndarray | None        # (N,) omegaz or None
    radius: np.ndarray
    mass: np.ndarray
    columns: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def step(self) -> int:
        return self.info.step

    @property
    def box(self) -> Box | None:
        return self.info.box


def check_coordinates(index: DumpIndex, coords: str = "auto") -> None:
    """Every frame of an atom dump has finite coordinates, or AnalysisError
    naming the file, the line, the step and the atom. Only frames whose
    text holds 'nan' or 'inf' are converted (one pass over the bytes)."""
    for info in index.frames:
        if may_hold_nonfinite(info):
            col = read_columns(info)
            if "id" not in col:
                raise AnalysisError("the atom dump has no 'id' column", info.path,
                                    info.data_line - 1)
            check_finite_xy(_xy(col, info, coords), col["id"], info.path,
                            info.data_line + np.arange(info.count),
                            f"in the frame at step {info.step}")


def progress_bar(iterable: Iterable, total: int | None, desc: str, enabled: bool | None):
    """tqdm progress bar on stderr. enabled=None: only on a terminal."""
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - python3-tqdm is a dependency of MDAnalysis
        return iterable
    disable = (not sys.stderr.isatty()) if enabled is None else (not enabled)
    return tqdm(iterable, total=total, desc=desc, unit="frame", disable=disable,
                file=sys.stderr, dynamic_ncols=True, leave=False)


class AtomTrajectory:
    """The frames of one or more atom dumps (``dump custom``), checked
    against a topology."""

    def __init__(self, paths: Sequence[str | Path] | str | Path, topology: Topology | None,
                 engine: str = "native", coords: str = "auto",
                 index: DumpIndex | None = None) -> None:
        if engine not in ENGINES:
            raise AnalysisError(f"unknown engine {engine!r} (choose {', '.join(ENGINES)})")
        self.index = index if index is not None else DumpIndex.scan(paths, "atom dump",
                                                                     kind="ATOMS")
        self.topology = topology
        self.engine = engine
        self.coords = coords
        self._universe = None
        self._file_offsets: dict[Path, int] = {}

    # -- checks -------------------------------------------------------------

    def _check_ids(self, info: FrameInfo, ids: np.ndarray, types: np.ndarray | None) -> None:
        top = self.topology
        if np.any(np.diff(ids) == 0):
            dup = int(ids[np.flatnonzero(np.diff(ids) == 0)[0]])
            raise AnalysisError(f"atom id {dup} appears twice in the frame at step {info.step}",
                                info.path, info.line)
        if top is None:
            return
        if len(ids) != top.natoms or not np.array_equal(ids, top.ids):
            extra = np.setdiff1d(ids, top.ids)
            missing = np.setdiff1d(top.ids, ids)
            detail = []
            if len(extra):
                detail.append(f"atom id {int(extra[0])} of the dump is not in it")
            if len(missing):
                detail.append(f"atom id {int(missing[0])} of it is not in the dump")
            raise AnalysisError(
                f"the dump does not match {top.source}: the frame at step {info.step} has "
                f"{len(ids)} atoms, the topology {top.natoms}"
                + (f" ({'; '.join(detail)})" if detail else ""), info.path, info.line)
        if types is not None and not np.array_equal(types, top.types):
            k = int(np.argmax(types != top.types))
            raise AnalysisError(
                f"the dump does not match {top.source}: atom {int(ids[k])} has type "
                f"{int(types[k])} in the frame at step {info.step}, type {int(top.types[k])} "
                f"in the topology", info.path, info.line)

    # -- reading ------------------------------------------------------------

    def read(self, info: FrameInfo) -> Snapshot:
        if self.engine == "mdanalysis":
            return self._read_mdanalysis(info)
        return self._read_native(info)

    def _radius_mass(self, info: FrameInfo, col: dict[str, np.ndarray] | None,
                     order: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        top = self.topology
        radius = mass = None
        if col is not None and order is not None:
            radius, mass = radius_mass_columns(col, order)
        if radius is None and top is not None:
            radius = top.radius
        if radius is None:
            raise AnalysisError("no disc radius: the atom dump has no radius column and there is "
                                "no data file with diameters (give --data)", info.path, info.line)
        if mass is None and top is not None and top.mass is not None:
            mass = top.mass
        if mass is None:
            mass = np.pi * radius ** 2
        return radius, mass

    def _read_native(self, info: FrameInfo) -> Snapshot:
        col = read_columns(info)
        if "id" not in col:
            raise AnalysisError("the atom dump has no 'id' column (needed to follow atoms)",
                                info.path, info.data_line - 1)
        ids = col["id"].astype(np.int64)
        order = np.argsort(ids, kind="stable")
        ids = ids[order]
        types = col["type"].astype(np.int64)[order] if "type" in col else None
        self._check_ids(info, ids, types)
        xy = _xy(col, info, self.coords)
        check_finite_xy(xy, col["id"], info.path, info.data_line + np.arange(len(xy)),
                        f"in the frame at step {info.step}")
        pos = xy[order]
        vel = None
        if "vx" in col and "vy" in col:
            vel = np.column_stack([col["vx"], col["vy"]])[order]
        omega = col["omegaz"][order] if "omegaz" in col else None
        radius, mass = self._radius_mass(info, col, order)
        if types is None:
            types = self.topology.types if self.topology is not None else np.ones(len(ids),
                                                                                  np.int64)
        sorted_cols = {k: v[order] for k, v in col.items()}
        return Snapshot(info, ids, types, pos, vel, omega, radius, mass, sorted_cols)

    def _mda(self):
        if self._universe is None:
            mda = import_mdanalysis()
            first = self.index.frames[0]
            have = set(first.columns)
            conv = {"auto": "auto", "x": "unscaled", "xu": "unwrapped", "xs": "scaled",
                    "xsu": "scaled_unwrapped"}[self.coords]
            if not any({a, b, c} <= have for a, b, c in
                       (("x", "y", "z"), ("xu", "yu", "zu"), ("xs", "ys", "zs"),
                        ("xsu", "ysu", "zsu"))):
                raise AnalysisError(
                    "MDAnalysis's LAMMPSDUMP reader needs x y z (or xu yu zu, xs ys zs) columns; "
                    f"this dump has {' '.join(first.columns)}: add z to the dump or use "
                    f"--engine native", first.path, first.data_line - 1)
            paths = [str(p) for p in self.index.paths]
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    u = mda.Universe(paths[0], paths if len(paths) > 1 else paths[0],
                                     topology_format="LAMMPSDUMP", format="LAMMPSDUMP",
                                     lammps_coordinate_convention=conv)
                except Exception as exc:
                    raise AnalysisError(f"MDAnalysis could not read the dump: {exc}",
                                        paths[0]) from None
            self._universe = u
            # global MDAnalysis frame number of frame 0 of each file
            total = 0
            for p in self.index.paths:
                self._file_offsets[p] = total
                total += self.index.file_frames[p]
            if u.trajectory.n_frames != total:
                raise AnalysisError(f"MDAnalysis counts {u.trajectory.n_frames} frames, the index "
                                    f"{total} (frames of different sizes?)", paths[0])
        return self._universe

    def _read_mdanalysis(self, info: FrameInfo) -> Snapshot:
        mda = import_mdanalysis()
        u = self._mda()
        k = self._file_offsets[info.path] + info.number
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ts = u.trajectory[k]
        if int(ts.data.get("step", info.step)) != info.step:
            raise AnalysisError(f"MDAnalysis frame {k} is at step {ts.data.get('step')}, "
                                f"expected {info.step}", info.path, info.line)
        ids = np.sort(np.asarray(u.atoms.ids, dtype=np.int64))
        self._check_ids(info, ids, None)
        pos = np.asarray(ts.positions[:, :2], dtype=np.float64)
        check_finite_xy(pos, ids, info.path, info.line, f"in the frame at step {info.step}")
        version = tuple(int(v) for v in mda.__version__.split(".")[:2] if v.isdigit())
        if version >= (2, 4) and info.box is not None:
            # MDAnalysis >= 2.4 moves the box origin to 0 ("translates the box to the origin")
            pos = pos + np.array(info.box.lo[:2])
        vel = np.asarray(ts.velocities[:, :2], np.float64) if ts.has_velocities else None
        radius, mass = self._radius_mass(info, None, None)
        types = self.topology.types if self.topology is not None else np.ones(len(ids), np.int64)
        return Snapshot(info, ids, types, pos, vel, None, radius, mass, {})

    def iterate(self, frames: Sequence[FrameInfo], progress: bool | None = None,
                desc: str = "frames") -> Iterator[Snapshot]:
        """Snapshots of `frames`, read one at a time (bounded memory)."""
        for info in progress_bar(frames, len(frames), desc, progress):
            yield self.read(info)
