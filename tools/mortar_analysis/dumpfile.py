"""Text LAMMPS dump files: ``dump custom`` (ITEM: ATOMS) and ``dump local``
(ITEM: ENTRIES), one file with many frames or one file per frame.

Reading is in two passes so that memory stays bounded whatever the size:

* :meth:`DumpIndex.scan` walks every file once, checks the structure of
  every frame (the ITEM lines, the step and count lines, the box, that each
  frame has exactly as many rows as its ``NUMBER OF`` line says) and keeps
  only a small :class:`FrameInfo` per frame (byte offset of the rows, the
  step, the box, the columns). Data rows are skipped by counting newlines
  in large binary chunks; nothing is converted.
* :func:`read_rows` converts the rows of one frame (numpy's C ``loadtxt``)
  when that frame is needed.

Every problem is an :class:`~mortar_analysis.errors.AnalysisError` naming
the file and the line.
"""
from __future__ import annotations

import glob
import io
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from .errors import AnalysisError, require_file

_CHUNK = 1 << 21
_NL = 10


@dataclass(frozen=True)
class Box:
    """A LAMMPS box as a dump writes it (orthogonal or triclinic)."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    tilt: tuple[float, float, float]      # xy xz yz (zero when orthogonal)
    periodic: tuple[bool, bool, bool]

    @staticmethod
    def from_bounds(bounds: Sequence[Sequence[float]], flags: Sequence[str]) -> "Box":
        """From the three BOX BOUNDS lines (2 or 3 numbers each) and the flags."""
        b = [list(map(float, row)) for row in bounds]
        if all(len(row) == 3 for row in b):
            xy, xz, yz = b[0][2], b[1][2], b[2][2]
            xlo = b[0][0] - min(0.0, xy, xz, xy + xz)
            xhi = b[0][1] - max(0.0, xy, xz, xy + xz)
            ylo = b[1][0] - min(0.0, yz)
            yhi = b[1][1] - max(0.0, yz)
            lo = (xlo, ylo, b[2][0])
            hi = (xhi, yhi, b[2][1])
            tilt = (xy, xz, yz)
        else:
            lo = (b[0][0], b[1][0], b[2][0])
            hi = (b[0][1], b[1][1], b[2][1])
            tilt = (0.0, 0.0, 0.0)
        pflags = [f for f in flags if f not in ("xy", "xz", "yz")]
        periodic = tuple(f == "pp" for f in pflags[:3]) if len(pflags) >= 3 else (False,) * 3
        return Box(lo, hi, tilt, periodic)  # type: ignore[arg-type]

    @property
    def lengths(self) -> np.ndarray:
        return np.array(self.hi) - np.array(self.lo)

    def scaled_to_real(self, xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lx, ly, _ = self.lengths
        return self.lo[0] + xs * lx + ys * self.tilt[0], self.lo[1] + ys * ly

    def min_image(self, dx: np.ndarray, dy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Closest-image separation in the periodic directions (x, y)."""
        lx, ly, _ = self.lengths
        d = minimum_image(np.column_stack([np.ravel(dx), np.ravel(dy)]), (lx, ly),
                          self.periodic[:2], self.tilt[0])
        return d[:, 0].reshape(np.shape(dx)), d[:, 1].reshape(np.shape(dy))


def minimum_image(d: np.ndarray, lengths: Sequence[float], periodic: Sequence[bool],
                  xy: float = 0.0) -> np.ndarray:
    """Separations `d` (N, 2) or (N, 3) moved to the closest periodic image
    in the directions where `periodic` is true (box edge `lengths`, tilt xy
    of a triclinic box), by MDAnalysis.lib.distances.minimize_vectors.

    MDAnalysis keeps the box in float32: the result may be off by about
    1e-7 of a box length, harmless for bond directions, pictures and
    neighbour searches with a margin (tools/scenes keeps its own float64
    minimum image: its packings are bit-for-bit reproducible)."""
    from .datafile import import_mdanalysis      # local import: datafile imports this module
    import_mdanalysis()                           # (without its import-time warnings)
    from MDAnalysis.lib.distances import minimize_vectors
    from MDAnalysis.lib.mdamath import triclinic_box
    d = np.asarray(d, dtype=np.float64)
    if d.ndim != 2 or d.shape[1] not in (2, 3):
        raise ValueError(f"separations must be (N, 2) or (N, 3), not {d.shape}")
    v = np.zeros((len(d), 3))
    v[:, :d.shape[1]] = d
    if len(d) == 0 or not any(periodic):
        return d.copy()
    # a direction that is not periodic gets an edge no separation reaches
    span = 4.0 * float(np.max(np.abs(v))) + 1.0
    edge = [float(lengths[k]) if k < len(periodic) and periodic[k] else span for k in range(3)]
    tilt = xy if len(periodic) > 1 and periodic[1] else 0.0
    if tilt == 0.0:
        box = np.array(edge + [90.0, 90.0, 90.0])
    else:
        box = triclinic_box(np.array([edge[0], 0.0, 0.0]), np.array([tilt, edge[1], 0.0]),
                            np.array([0.0, 0.0, edge[2]]))
    out = minimize_vectors(v, box)[:, :d.shape[1]]
    for k in range(d.shape[1]):       # (MDAnalysis returns L * (d / L) there)
        if not (k < len(periodic) and periodic[k]):
            out[:, k] = d[:, k]
    return out


@dataclass(frozen=True)
class FrameInfo:
    """Where one frame of a dump is and what it holds (no data)."""

    path: Path
    number: int            # frame number within its file, 0-based
    line: int              # line of the frame's first ITEM line, 1-based
    step: int
    count: int             # NUMBER OF ATOMS / ENTRIES
    kind: str              # "ATOMS" (dump custom) or "ENTRIES" (dump local)
    box: Box | None
    columns: tuple[str, ...]
    data_offset: int       # byte offset of the first row
    data_size: int         # bytes of all rows
    data_line: int         # line of the first row

    @property
    def where(self) -> str:
        return f"{self.path}:{self.line}"


def expand_paths(paths: Iterable[str | Path], what: str) -> list[Path]:
    """Paths as given; an argument that is not a file but a glob pattern
    (atoms.*.dump) is expanded. Every result must be an existing file."""
    out: list[Path] = []
    for p in paths:
        s = str(p)
        if not Path(s).exists() and any(c in s for c in "*?["):
            matches = sorted(glob.glob(s))
            if not matches:
                raise AnalysisError(f"no file matches the pattern of the {what}", s)
            out.extend(Path(m) for m in matches)
        else:
            out.append(require_file(s, what))
    return out


def _line_text(raw: bytes) -> str:
    return raw.decode("utf-8", "replace").rstrip("\r\n")


class _Scanner:
    """Index pass over one file."""

    def __init__(self, path: Path, what: str) -> None:
        self.path = path
        self.what = what
        self.lineno = 0

    def fail(self, msg: str, line: int | None = None) -> AnalysisError:
        return AnalysisError(msg, self.path, self.lineno if line is None else line)

    def value_line(self, f, item: str, frame_line: int) -> str:
        raw = f.readline()
        if not raw:
            raise self.fail(f"truncated {self.what}: the file ends after 'ITEM: {item}' "
                            f"(frame starting at line {frame_line})")
        self.lineno += 1
        return _line_text(raw).strip()

    def skip_rows(self, f, n: int, step: int, kind: str, frame_line: int) -> int:
        """Skip n rows; return their byte size. Raises on a truncated frame
        or an ITEM line among the rows."""
        start = f.tell()
        remaining = n
        seen_lines = 0
        consumed = 0
        tail = b"\n"      # virtual newline before the first row (not counted)
        while remaining > 0:
            chunk = f.read(_CHUNK)
            if not chunk:
                break
            is_nl = np.frombuffer(chunk, dtype=np.uint8) == _NL    # faster than bytes.count
            count = int(np.count_nonzero(is_nl))
            if count >= remaining:     # the frame ends in this chunk: find where
                end = int(np.flatnonzero(is_nl)[remaining - 1]) + 1
                got = remaining
            else:
                end = len(chunk)
                got = count
            # an ITEM line among the rows: inside the chunk, or across its start
            hit = chunk.find(b"\nITEM:", 0, end)
            edge = (tail + chunk[:6]).find(b"\nITEM:")
            if 0 <= edge < len(tail):
                row = seen_lines - tail.count(b"\n") + (tail + chunk[:6])[:edge + 1].count(b"\n")
            elif hit >= 0:
                row = seen_lines + chunk.count(b"\n", 0, hit + 1)
            else:
                row = -1
            if row >= 0:
                raise self.fail(
                    f"truncated frame: the frame at step {step} (line {frame_line}) announces "
                    f"{n} rows (NUMBER OF {kind}) but has only {row} before an ITEM line",
                    self.lineno + row + 1)
            consumed += end
            seen_lines += got
            remaining -= got
            tail = chunk[max(0, end - 5):end]
        if remaining > 0:
            # the last row may lack its newline
            if remaining == 1 and consumed > 0:
                f.seek(start + consumed - 1)
                last = f.read(1)
                if last != b"\n":
                    f.seek(start + consumed)
                    self.lineno += n
                    return consumed
            raise self.fail(
                f"truncated {self.what}: the frame at step {step} (line {frame_line}) "
                f"announces {n} rows (NUMBER OF {kind}), the file ends after {seen_lines}",
                self.lineno + seen_lines + 1)
        f.seek(start + consumed)
        self.lineno += n
        return consumed

    def scan(self) -> list[FrameInfo]:
        frames: list[FrameInfo] = []
        hdr: dict | None = None
        last_frame: FrameInfo | None = None
        with open(self.path, "rb") as f:
            while True:
                raw = f.readline()
                if not raw:
                    break
                self.lineno += 1
                text = _line_text(raw).strip()
                if not text:
                    if hdr is None:
                        continue
                    raise self.fail("blank line inside a frame header")
                if not text.startswith("ITEM:"):
                    if last_frame is not None and hdr is None:
                        raise self.fail(
                            f"expected 'ITEM: TIMESTEP', found {text[:60]!r}: the frame at step "
                            f"{last_frame.step} (line {last_frame.line}) has more rows than its "
                            f"NUMBER OF {last_frame.kind} line says ({last_frame.count})")
                    raise self.fail(f"not a LAMMPS text dump: expected an 'ITEM:' line, "
                                    f"found {text[:60]!r}")
                item = text[5:].strip()
                if item in ("UNITS", "TIME", "TIMESTEP"):
                    if hdr is not None and "step" in hdr:
                        raise self.fail(f"truncated frame: the frame starting at line {hdr['line']} "
                                        f"has no ITEM: ATOMS/ENTRIES section before this new frame")
                    if hdr is None:
                        hdr = {"line": self.lineno}
                    value = self.value_line(f, item, hdr["line"])
                    if item == "TIMESTEP":
                        try:
                            hdr["step"] = int(value.split()[0])
                        except (ValueError, IndexError):
                            raise self.fail(f"malformed timestep {value!r}") from None
                elif item.startswith("NUMBER OF "):
                    if hdr is None or "step" not in hdr:
                        raise self.fail(f"'ITEM: {item}' before 'ITEM: TIMESTEP'")
                    value = self.value_line(f, item, hdr["line"])
                    try:
                        hdr["count"] = int(value.split()[0])
                    except (ValueError, IndexError):
                        raise self.fail(f"malformed count {value!r}") from None
                    if hdr["count"] < 0:
                        raise self.fail(f"negative count {hdr['count']}")
                elif item.startswith("BOX BOUNDS"):
                    if hdr is None:
                        raise self.fail("'ITEM: BOX BOUNDS' before 'ITEM: TIMESTEP'")
                    flags = item.split()[2:]
                    rows = []
                    for _ in range(3):
                        value = self.value_line(f, "BOX BOUNDS", hdr["line"])
                        try:
                            nums = [float(v) for v in value.split()]
                        except ValueError:
                            nums = []
                        if len(nums) not in (2, 3):
                            raise self.fail(f"malformed box bounds {value!r}")
                        rows.append(nums)
                    hdr["box"] = Box.from_bounds(rows, flags)
                elif item.startswith("ATOMS") or item.startswith("ENTRIES"):
                    kind = "ATOMS" if item.startswith("ATOMS") else "ENTRIES"
                    if hdr is None or "step" not in hdr or "count" not in hdr:
                        raise self.fail(f"'ITEM: {kind}' without a preceding TIMESTEP and "
                                        f"NUMBER OF {kind} line")
                    columns = tuple(item.split()[1:])
                    if not columns:
                        raise self.fail(f"'ITEM: {kind}' names no columns")
                    offset = f.tell()
                    data_line = self.lineno + 1
                    size = self.skip_rows(f, hdr["count"], hdr["step"], kind, hdr["line"])
                    last_frame = FrameInfo(self.path, len(frames), hdr["line"], hdr["step"],
                                           hdr["count"], kind, hdr.get("box"), columns, offset,
                                           size, data_line)
                    frames.append(last_frame)
                    hdr = None
                else:
                    raise self.fail(f"unknown dump item 'ITEM: {item}'")
        if hdr is not None:
            raise self.fail(f"truncated {self.what}: the frame starting at line {hdr['line']} "
                            f"ends before its ITEM: ATOMS/ENTRIES rows", self.lineno)
        return frames


def _steps_text(steps: np.ndarray) -> str:
    if len(steps) == 0:
        return "none"
    if len(steps) <= 8:
        return ", ".join(str(int(s)) for s in steps)
    d = np.diff(steps)
    if np.all(d == d[0]):
        return f"{int(steps[0])} to {int(steps[-1])} every {int(d[0])}"
    return ", ".join(str(int(s)) for s in steps[:4]) + ", ..., " + ", ".join(
        str(int(s)) for s in steps[-3:])


def scan_file(path: str | Path, what: str = "dump") -> list[FrameInfo]:
    """Every frame of one dump file in file order, a step written twice
    included (:class:`DumpIndex` sorts by step and keeps one of each)."""
    return _Scanner(require_file(path, what), what).scan()


class DumpIndex:
    """All frames of one or more dump files, sorted by step.

    A step found more than once (a file per frame written twice, a run that
    re-writes its first frame) keeps its last occurrence; ``duplicates``
    counts the dropped ones."""

    def __init__(self, frames: list[FrameInfo], paths: list[Path], what: str,
                 duplicates: int = 0, file_frames: dict[Path, int] | None = None) -> None:
        self.frames = frames
        self.file_frames = file_frames or {}
        self.paths = paths
        self.what = what
        self.duplicates = duplicates
        self.steps = np.array([fr.step for fr in frames], dtype=np.int64)

    @classmethod
    def scan(cls, paths: Iterable[str | Path] | str | Path, what: str = "dump",
             kind: str | None = None) -> "DumpIndex":
        if isinstance(paths, (str, Path)):
            paths = [paths]
        files = expand_paths(paths, what)
        if not files:
            raise AnalysisError(f"no {what} given")
        allframes: list[FrameInfo] = []
        file_frames: dict[Path, int] = {}
        for p in files:
            frames = scan_file(p, what)
            file_frames[p] = len(frames)
            if not frames:
                raise AnalysisError(f"{what} holds no frame (empty file?)", p, 1)
            if kind is not None:
                for fr in frames:
                    if fr.kind != kind:
                        want = "dump custom (ITEM: ATOMS)" if kind == "ATOMS" else \
                            "dump local (ITEM: ENTRIES)"
                        raise AnalysisError(f"this is not a {want} as a {what} should be",
                                            p, fr.data_line - 1)
            allframes.extend(frames)
        order = sorted(range(len(allframes)), key=lambda k: (allframes[k].step, k))
        kept: dict[int, FrameInfo] = {}
        for k in order:
            kept[allframes[k].step] = allframes[k]
        frames = [kept[s] for s in sorted(kept)]
        return cls(frames, files, what, len(allframes) - len(frames), file_frames)

    @property
    def label(self) -> str:
        if len(self.paths) == 1:
            return str(self.paths[0])
        return f"{self.paths[0]} (+{len(self.paths) - 1} files)"

    def __len__(self) -> int:
        return len(self.frames)

    def steps_text(self) -> str:
        return _steps_text(self.steps)

    def has(self, step: int) -> bool:
        k = int(np.searchsorted(self.steps, step))
        return k < len(self.steps) and self.steps[k] == step

    def at(self, step: int) -> FrameInfo:
        """The frame at exactly this step, or AnalysisError listing the steps."""
        k = int(np.searchsorted(self.steps, step))
        if k < len(self.steps) and self.steps[k] == step:
            return self.frames[k]
        near = self.steps[np.argmin(np.abs(self.steps - step))] if len(self.steps) else None
        raise AnalysisError(
            f"stage {step} does not exist in the {self.what}: its {len(self.steps)} frames are "
            f"at steps {self.steps_text()} (nearest: {near})", self.label)

    def latest_at_or_before(self, step: int) -> FrameInfo | None:
        k = int(np.searchsorted(self.steps, step, side="right")) - 1
        return self.frames[k] if k >= 0 else None

    def select(self, spec: str | Sequence[str] | None) -> list[FrameInfo]:
        """Frames named by a stage specification: comma-separated steps,
        ``first``, ``last``, ``all``, ``A:B`` (steps A..B), ``every:K`` (every
        K-th frame), ``#i`` (frame number i, negative from the end)."""
        if spec is None:
            return list(self.frames)
        tokens: list[str] = []
        for part in ([spec] if isinstance(spec, str) else list(spec)):
            tokens += [t.strip() for t in str(part).split(",") if t.strip()]
        if not tokens:
            raise AnalysisError("empty stage list")
        out: list[FrameInfo] = []
        n = len(self.frames)
        for t in tokens:
            tl = t.lower()
            if tl == "all":
                out += self.frames
            elif tl == "first":
                out.append(self.frames[0])
            elif tl == "last":
                out.append(self.frames[-1])
            elif tl.startswith("every:"):
                try:
                    k = int(tl[6:])
                except ValueError:
                    raise AnalysisError(f"bad stage {t!r}: every:K needs an integer K") from None
                if k <= 0:
                    raise AnalysisError(f"bad stage {t!r}: K must be > 0")
                sel = list(range(0, n, k))
                if sel[-1] != n - 1:
                    sel.append(n - 1)
                out += [self.frames[i] for i in sel]
            elif tl.startswith("#"):
                try:
                    i = int(tl[1:])
                except ValueError:
                    raise AnalysisError(f"bad stage {t!r}: #i needs an integer i") from None
                if not -n <= i < n:
                    raise AnalysisError(f"stage {t} does not exist in the {self.what}: it has "
                                        f"{n} frames (#0 to #{n - 1})", self.label)
                out.append(self.frames[i])
            elif ":" in tl:
                a, b = tl.split(":", 1)
                try:
                    lo = int(a) if a else int(self.steps[0])
                    hi = int(b) if b else int(self.steps[-1])
                except ValueError:
                    raise AnalysisError(f"bad stage range {t!r}") from None
                sel = [fr for fr in self.frames if lo <= fr.step <= hi]
                if not sel:
                    raise AnalysisError(f"stage range {t} holds no frame of the {self.what} "
                                        f"(steps {self.steps_text()})", self.label)
                out += sel
            else:
                try:
                    step = int(float(t))
                except ValueError:
                    raise AnalysisError(f"bad stage {t!r}: use steps, first, last, all, "
                                        f"A:B, every:K or #i") from None
                out.append(self.at(step))
        # keep order of first appearance, no repeats
        seen: set[int] = set()
        uniq = []
        for fr in out:
            if fr.step not in seen:
                seen.add(fr.step)
                uniq.append(fr)
        return uniq


def _locate_bad_row(info: FrameInfo, buf: bytes) -> AnalysisError:
    ncol = len(info.columns)
    lines = buf.split(b"\n")
    for k, raw in enumerate(lines[:info.count]):
        toks = raw.split()
        line = info.data_line + k
        if len(toks) != ncol:
            return AnalysisError(
                f"malformed row of the frame at step {step_of(info)}: {len(toks)} values, "
                f"the ITEM: {info.kind} line names {ncol} ({' '.join(info.columns)})",
                info.path, line)
        for tok in toks:
            try:
                float(tok)
            except ValueError:
                return AnalysisError(f"malformed row of the frame at step {step_of(info)}: "
                                     f"{tok.decode(errors='replace')!r} is not a number",
                                     info.path, line)
    return AnalysisError(f"malformed rows in the frame at step {step_of(info)}", info.path,
                         info.data_line)


def step_of(info: FrameInfo) -> int:
    return info.step


def read_rows(info: FrameInfo) -> np.ndarray:
    """The rows of one frame as a (count, ncolumns) float64 array."""
    ncol = len(info.columns)
    if info.count == 0:
        return np.empty((0, ncol))
    with open(info.path, "rb") as f:
        f.seek(info.data_offset)
        buf = f.read(info.data_size)
    try:
        arr = np.loadtxt(io.BytesIO(buf), dtype=np.float64, ndmin=2, comments=None)
    except ValueError:
        raise _locate_bad_row(info, buf) from None
    if arr.shape != (info.count, ncol):
        raise _locate_bad_row(info, buf)
    return arr


_NONFINITE = (b"nan", b"inf", b"NaN", b"Inf", b"NAN", b"INF")


def may_hold_nonfinite(info: FrameInfo) -> bool:
    """True when the rows of a frame contain the text of a NaN or an
    infinity (a cheap search of the bytes; nothing is converted)."""
    if info.count == 0:
        return False
    with open(info.path, "rb") as f:
        f.seek(info.data_offset)
        buf = f.read(info.data_size)
    return any(word in buf for word in _NONFINITE)


def read_columns(info: FrameInfo) -> dict[str, np.ndarray]:
    """{column name: 1D array} of one frame."""
    arr = read_rows(info)
    return {c: arr[:, k] for k, c in enumerate(info.columns)}
