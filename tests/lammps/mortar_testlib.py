"""Helpers of the LAMMPS-level tests of the mortar extension.

Write a deck (and data files) to a directory, run build/lmp-mortar on it
(optionally under mpirun), turn a LAMMPS ERROR into a Python exception
carrying the message and the tail of the log, and give the thermo blocks
of log.lammps, the fix's breakage log, dump local / dump custom files and
data files in the shapes the tests use, as tools/mortar_analysis reads
them (the one reader of these files).

Environment (set by tests/CMakeLists.txt, defaults for a manual run):
  MORTAR_LMP   path of lmp-mortar      (default <root>/build/lmp-mortar)
  MORTAR_LIB   path of libmortar.so    (default <root>/build/libmortar.so)
  MORTAR_ROOT  repository root         (default: two levels above this file)
  MORTAR_LAMMPS_VERSION  YYYYMMDD of the LAMMPS built against (default: from `lmp-mortar -h`)
"""
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(os.environ.get("MORTAR_ROOT", Path(__file__).resolve().parents[2]))
if str(ROOT / "tools") not in sys.path:
    sys.path.insert(0, str(ROOT / "tools"))
from mortar_analysis import bonddump as _bonddump  # noqa: E402  (the one reader of outputs)
from mortar_analysis import datafile as _datafile  # noqa: E402
from mortar_analysis import dumpfile as _dumpfile  # noqa: E402
from mortar_analysis import thermo as _thermo  # noqa: E402
LMP = Path(os.environ.get("MORTAR_LMP", ROOT / "build" / "lmp-mortar"))
LIB = Path(os.environ.get("MORTAR_LIB", ROOT / "build" / "libmortar.so"))

MONTHS = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()


def version_number(text):
    """'29 Sep 2021' -> 20210929 (LAMMPS's version string as a number)."""
    d, m, y = text.split()[:3]
    return int(y) * 10000 + (MONTHS.index(m[:3]) + 1) * 100 + int(d)


def _lammps_version():
    if os.environ.get("MORTAR_LAMMPS_VERSION"):
        return int(os.environ["MORTAR_LAMMPS_VERSION"])
    out = subprocess.run([str(LMP), "-h"], capture_output=True, text=True, env={**os.environ, **MPI_ENV}).stdout
    m = re.search(r"Simulator - (\d{1,2} [A-Z][a-z]{2} \d{4})", out)
    if not m:
        raise RuntimeError(f"cannot tell the LAMMPS version of {LMP}: set MORTAR_LAMMPS_VERSION")
    return version_number(m.group(1))


MPI_ENV = {
    "OMPI_ALLOW_RUN_AS_ROOT": "1",
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
    "OMPI_MCA_rmaps_base_oversubscribe": "1",
    "OMP_NUM_THREADS": "1",
}


# LAMMPS version (YYYYMMDD) of lmp-mortar, and the deck syntax that differs
# between the two supported versions (29Sep2021, Debian 12; 4Feb2025, Debian 13).
LAMMPS_VERSION = _lammps_version()
# compute reduce of local data: 4Feb2025 needs 'inputs local' (default
# peratom), 29Sep2021 has no such keyword and takes local data as it is
REDUCE_LOCAL = " inputs local" if LAMMPS_VERSION > 20210929 else ""


class LammpsError(RuntimeError):
    """LAMMPS stopped with an ERROR (or crashed). `message` is the ERROR line."""

    def __init__(self, message, tail, returncode):
        self.message = message
        self.tail = tail
        self.returncode = returncode
        super().__init__(f"{message}\n(rc={returncode}) tail of output:\n{tail}")


# ---------------------------------------------------------------------------
# running


# thermo_style custom keyword -> header word printed by LAMMPS (29Sep2021)
THERMO_HEADER = _thermo.KEYWORDS


class Run:
    """Result of one LAMMPS run: directory, texts, thermo blocks."""

    def __init__(self, workdir, stdout, stderr, returncode, logname="log.lammps"):
        self.dir = Path(workdir)
        self.stdout = stdout
        self.stderr = stderr
        self.returncode = returncode
        logpath = self.dir / logname
        self.log = logpath.read_text(errors="replace") if logpath.exists() else ""
        self.thermo = parse_thermo(self.log if self.log else stdout)

    def col(self, name, block=None):
        """Thermo column `name` (thermo_style keyword or header word),
        concatenated over all run blocks (block=None) or of run block `block`
        (0-based, negative from the end)."""
        name = THERMO_HEADER.get(name, name)
        blocks = self.thermo if block is None else [self.thermo[block]]
        found = [b[name] for b in blocks if name in b]
        if not found:
            raise KeyError(f"thermo column {name!r} not in {list(self.thermo[0]) if self.thermo else []}")
        return np.concatenate(found)

    def last(self, name):
        return self.col(name)[-1]

    def path(self, name):
        return self.dir / name

    def warnings(self):
        return [ln for ln in (self.log or self.stdout).splitlines() if ln.startswith("WARNING")]


def error_message(text):
    """First LAMMPS ERROR line in text (None if there is none)."""
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("ERROR"):
            return s
    return None


def _tail(text, n=40):
    return "\n".join(text.splitlines()[-n:])


def run_lammps(deck, workdir, np_=1, files=None, name="in.deck", check=True, timeout=300,
               variables=None, binary=None, logname="log.lammps", input_path=None):
    """Write `deck` (and `files`: {name: text}) into workdir, run LAMMPS
    (or `binary`, e.g. liggghts-mortar, which takes the same command line).

    input_path runs an existing deck instead of `deck`. np_ > 1 runs under
    `mpirun --oversubscribe -np np_`. With check=True an ERROR or a non-zero
    exit raises LammpsError; with check=False the Run is returned anyway (see
    Run.returncode, error_message(run.stdout)).
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    for fname, text in (files or {}).items():
        (workdir / fname).write_text(text)
    if input_path is None:
        (workdir / name).write_text(deck)
    exe = Path(binary or LMP)
    if not exe.exists():
        raise FileNotFoundError(f"{exe} not found (build the project first)")
    cmd = [str(exe), "-in", str(input_path or name), "-log", logname, "-nocite"]
    for k, v in (variables or {}).items():
        cmd += ["-var", str(k), str(v)]
    if np_ > 1:
        cmd = ["mpirun", "--oversubscribe", "-np", str(np_)] + cmd
    env = dict(os.environ)
    env.update(MPI_ENV)
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, errors="replace",
                          timeout=timeout, env=env)
    run = Run(workdir, proc.stdout, proc.stderr, proc.returncode, logname)
    if check:
        msg = error_message(proc.stdout) or error_message(run.log) or error_message(proc.stderr)
        if msg or proc.returncode != 0:
            tail = _tail((run.log or proc.stdout) + "\n--- stderr ---\n" + proc.stderr)
            raise LammpsError(msg or f"LAMMPS exited with code {proc.returncode}", tail,
                              proc.returncode)
    return run


def expect_error(deck, workdir, np_=1, files=None, timeout=120):
    """Run a deck that must fail; return the ERROR line (raise if it ran fine)."""
    run = run_lammps(deck, workdir, np_=np_, files=files, check=False, timeout=timeout)
    text = run.stdout + "\n" + run.log + "\n" + run.stderr
    msg = error_message(text)
    if msg is None:
        raise AssertionError(
            f"deck did not stop with a LAMMPS ERROR (rc={run.returncode}); tail:\n{_tail(text)}")
    return msg


# ---------------------------------------------------------------------------
# parsing: every file is read by tools/mortar_analysis (one reader of dumps,
# data files, logs and breakage logs); these give its results the shapes the
# tests use


def parse_thermo(text):
    """Thermo blocks of a LAMMPS log: list (one per run) of {column: array}."""
    return [{h: arr[:, k] for k, h in enumerate(header)} for header, arr in thermo_tables(text)]


def thermo_tables(text):
    """Thermo blocks as (header words, 2D array) pairs, one per run
    (mortar_analysis.thermo.parse_log: a block starts at a header line
    beginning with 'Step' and ends at 'Loop time of'; non-numeric lines
    inside are skipped). Use the arrays by position where header words can
    repeat (LIGGGHTS drops the v_/c_/f_ prefixes)."""
    return [(b.names, b.data) for b in _thermo.parse_log(text)]


def loops(text):
    """The 'Loop time of' lines of a log text (mortar_analysis.thermo.Loop:
    seconds, procs, steps, atoms)."""
    return _thermo.loops(text)


def parse_breaklog(path):
    """Breakage log of fix mortar: list of dicts with keys
    step id1 id2 x y mode fn fs type (mode is the word), in file order."""
    return _bonddump.read_breaklog(path).records()


def breaklog_header(path):
    """The comment lines of a breakage log (its header first)."""
    return _bonddump.read_breaklog(path).comments


def bond_pairs(records):
    """Set of sorted (id1, id2) tuples of breakage records."""
    return {tuple(sorted((r["id1"], r["id2"]))) for r in records}


def parse_dump(path):
    """Dump file (custom or local): list of snapshots in file order
    {'step': int, 'columns': [...], 'data': 2D array, 'box': 3x2 array of
    lo, hi (empty without BOX BOUNDS)}."""
    snaps = []
    for fr in _dumpfile.scan_file(path):
        box = (np.column_stack([fr.box.lo, fr.box.hi]) if fr.box is not None
               else np.zeros((0, 2)))
        snaps.append(dict(step=fr.step, columns=list(fr.columns), data=_dumpfile.read_rows(fr),
                          box=box))
    return snaps


def dump_columns(snap):
    """{column: 1D array} of one dump snapshot."""
    return {c: snap["data"][:, k] for k, c in enumerate(snap["columns"])}


def dump_by_id(path, index=-1):
    """Last (or index-th) snapshot of a dump custom with an 'id' column,
    as {column: array sorted by id}."""
    snap = parse_dump(path)[index]
    cols = dump_columns(snap)
    order = np.argsort(cols["id"])
    return {c: v[order] for c, v in cols.items()}


def without_zero_masses(text):
    """A data file written by write_data without its Masses section: stock
    LAMMPS writes one of zeros for hybrid sphere bond (per-type masses that
    are never set) and then refuses to read it back."""
    return re.sub(r"\nMasses\n\n(\d+ \S+\n)+", "\n", text)


def data_file_counts(path):
    """Header counts ({'atoms': N, 'bonds': M, ...}) and the rows of each
    section as lists of words, of a data file."""
    layout = _datafile.read_layout(path)
    return dict(layout.counts), {name: layout.rows(name) for name in layout.sections}


def table(path):
    """The numbers of a column table (fix print file with a '#' title
    line) as a 2D array (mortar_analysis.thermo.read_table)."""
    return _thermo.read_table(path).data


def minimum_image(d, lengths, periodic):
    """Separations d (N, 2) moved to the closest image in the periodic
    directions (mortar_analysis: MDAnalysis minimize_vectors)."""
    return _dumpfile.minimum_image(d, lengths, periodic)


# ---------------------------------------------------------------------------
# writing decks and data files


def sphere_density(mass, radius):
    """Data-file density giving `mass` (Debian LAMMPS uses 4/3 pi r^3 also in 2d)."""
    return mass / (4.0 / 3.0 * math.pi * radius ** 3)


def write_data(path, *args, **kwargs):
    """Write data_text(*args, **kwargs) to path."""
    Path(path).write_text(data_text(*args, **kwargs))


def num(x):
    """A number as LAMMPS reads it back exactly: repr of the Python float
    (numpy 2 prints a numpy scalar as 'np.float64(...)'); subnormal values
    (|x| < 2.2e-308, e.g. the tail of a Gaussian pulse) become 0, because
    LAMMPS 4Feb2025 rejects them as out of range (29Sep2021 read them)."""
    x = float(x)
    return "0.0" if x != 0.0 and abs(x) < 2.2250738585072014e-308 else repr(x)


def data_text(atoms, bonds=(), box=((-10, 10), (-10, 10), (-0.5, 0.5)), velocities=None,
              atom_types=1, bond_types=1, extra_bonds_per_atom=0):
    """Text of a data file for atom_style hybrid sphere bond.

    atoms: iterable of (id, type, x, y, radius, mass)
    bonds: iterable of (bond_id, type, i, j)
    velocities: {id: (vx, vy, wz)}"""
    atoms = list(atoms)
    bonds = list(bonds)
    out = ["LAMMPS data file (mortar tests)", ""]
    out.append(f"{len(atoms)} atoms")
    out.append(f"{len(bonds)} bonds")
    out.append(f"{atom_types} atom types")
    out.append(f"{bond_types} bond types")
    if extra_bonds_per_atom:
        out.append(f"{extra_bonds_per_atom} extra bond per atom")
    out.append("")
    for (lo, hi), ax in zip(box, "xyz"):
        out.append(f"{num(lo)} {num(hi)} {ax}lo {ax}hi")
    out += ["", "Atoms # hybrid", ""]
    for (aid, typ, x, y, rad, mass) in atoms:
        out.append(f"{aid} {typ} {num(x)} {num(y)} 0.0 {num(2.0 * rad)} {num(sphere_density(mass, rad))} 1")
    if velocities:
        out += ["", "Velocities", ""]
        for aid, (vx, vy, wz) in sorted(velocities.items()):
            out.append(f"{aid} {num(vx)} {num(vy)} 0.0 0.0 0.0 {num(wz)}")
    if bonds:
        out += ["", "Bonds", ""]
        for (bid, typ, i, j) in bonds:
            out.append(f"{bid} {typ} {i} {j}")
    out.append("")
    return "\n".join(out)


def hex_lattice(nx, ny, spacing=1.0, origin=(0.0, 0.0)):
    """Positions (N,2) of a triangular (hexagonal close-packed) patch, rows along x."""
    pts = []
    for j in range(ny):
        for i in range(nx):
            x = origin[0] + spacing * (i + 0.5 * (j % 2))
            y = origin[1] + spacing * j * math.sqrt(3.0) / 2.0
            pts.append((x, y))
    return np.array(pts)


def neighbour_bonds(pos, cutoff, period_x=None):
    """(i, j) 0-based pairs with distance < cutoff, i < j, sorted; with
    period_x the x distance is taken to the closest periodic image."""
    pairs = []
    pos = np.asarray(pos, float)
    for i in range(len(pos)):
        d = pos[i + 1:] - pos[i]
        if period_x:
            d = minimum_image(d, (period_x, 0.0), (True, False))
        r = np.hypot(d[:, 0], d[:, 1])
        pairs += [(i, i + 1 + int(k)) for k in np.nonzero(r < cutoff)[0]]
    return pairs


def lattice_data(pos, radius, mass, bonds, box, velocities=None, types=None, bond_types=None,
                 atom_types=1, nbond_types=1, extra_bonds_per_atom=0):
    """Data-file text for a lattice: pos (N,2), 0-based bond pairs."""
    rad = np.broadcast_to(np.asarray(radius, float), (len(pos),))
    ms = np.broadcast_to(np.asarray(mass, float), (len(pos),))
    atoms = [(k + 1, 1 if types is None else int(types[k]), float(p[0]), float(p[1]),
              float(rad[k]), float(ms[k])) for k, p in enumerate(pos)]
    blist = [(b + 1, 1 if bond_types is None else int(bond_types[b]), i + 1, j + 1)
             for b, (i, j) in enumerate(bonds)]
    return data_text(atoms, blist, box=box, velocities=velocities, atom_types=atom_types,
                     bond_types=nbond_types, extra_bonds_per_atom=extra_bonds_per_atom)


def random_velocities(n, scale, wscale, seed, masses=None):
    """{id: (vx, vy, wz)} with zero total linear momentum."""
    rng = np.random.default_rng(seed)
    v = rng.normal(0.0, scale, (n, 2))
    m = np.ones(n) if masses is None else np.asarray(masses, float)
    v -= (m[:, None] * v).sum(0) / m.sum()
    w = rng.normal(0.0, wscale, n)
    return {k + 1: (float(v[k, 0]), float(v[k, 1]), float(w[k])) for k in range(n)}


HEADER_2D = """\
units           lj
dimension       2
atom_style      hybrid sphere bond
atom_modify     map array
boundary        {boundary}
newton          on
comm_modify     vel yes {comm_cutoff}
"""


def header(boundary="f f p", comm_cutoff=None):
    cc = f"cutoff {comm_cutoff}" if comm_cutoff else ""
    return HEADER_2D.format(boundary=boundary, comm_cutoff=cc)


# ---------------------------------------------------------------------------
# signal analysis


def crossings(t, y, direction=0):
    """Times of the zero crossings of y(t) by linear interpolation.
    direction > 0 only upward, < 0 only downward, 0 both."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    out = []
    for k in range(len(y) - 1):
        a, b = y[k], y[k + 1]
        if a == 0.0:
            continue
        if (a < 0.0 <= b and direction >= 0) or (a > 0.0 >= b and direction <= 0):
            out.append(t[k] + (t[k + 1] - t[k]) * a / (a - b))
    return np.array(out)


def period_from_crossings(t, y):
    """Mean period from the upward zero crossings (at least two needed)."""
    c = crossings(t, y, direction=+1)
    if len(c) < 2:
        raise AssertionError(f"fewer than two upward zero crossings ({len(c)}): no oscillation")
    return float(np.mean(np.diff(c)))


def peaks(t, y):
    """Times and values of the local maxima of y, refined by a parabola through 3 points."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    tp, yp = [], []
    dt = t[1] - t[0]
    for k in range(1, len(y) - 1):
        if y[k] > y[k - 1] and y[k] >= y[k + 1]:
            a, b, c = y[k - 1], y[k], y[k + 1]
            den = a - 2 * b + c
            s = 0.5 * (a - c) / den if den != 0 else 0.0
            tp.append(t[k] + s * dt)
            yp.append(b - 0.25 * (a - c) * s)
    return np.array(tp), np.array(yp)


def rel(a, b):
    """Relative difference |a-b|/|b|."""
    return abs(a - b) / abs(b)
