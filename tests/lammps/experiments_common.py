"""Helpers of the experiment tests (tests/lammps/test_experiments_*.py):
run a deck of inputs/<name>/ in its small version through mortar_testlib,
and measure the crack pattern from the breakage log and the first atom dump.
"""
from __future__ import annotations

import glob
import re
from pathlib import Path

import numpy as np

import mortar_testlib as mt

INPUTS = mt.ROOT / "inputs"


def run_deck(name, workdir, np_=2, timeout=600, deck=None, **variables):
    """Run inputs/<name>/in.<deck or name> (small version unless small=0 is
    given) in workdir; returns the mortar_testlib.Run."""
    deck = deck or name
    var = dict(small=1, sdir=INPUTS / name)
    var.update(variables)
    text = (INPUTS / name / f"in.{deck}").read_text()
    run = mt.run_lammps(text, workdir, np_=np_, variables=var, timeout=timeout,
                        name=f"in.{deck}")
    check_native_outputs(workdir)
    return run


def check_native_outputs(workdir):
    """Every deck writes atom dumps with x y z (z = 0) and start.data, the
    state at the start: MDAnalysis reads both natively (LAMMPSDUMP, DATA),
    as OVITO does.  Checked: z is 0 in every dump; MDAnalysis reads all dump
    frames with the dump's x, y (float32); its DATA parser reads start.data
    with as many atoms and bonds as its header and the first dump's ids.
    (z is 0 up to round-off, ~1e-17 box sizes, in the discs of a rigid
    body: fix rigid sets their positions from its quaternion.)"""
    import warnings

    import MDAnalysis as mda

    workdir = Path(workdir)
    dumps = dump_files(workdir)
    assert dumps, f"no atoms.*.dump in {workdir}"
    frames = [mt.parse_dump(d)[0] for d in dumps]
    for d, fr in zip(dumps, frames):
        cols = fr["columns"]
        assert cols[cols.index("x"):cols.index("x") + 3] == ["x", "y", "z"], (d, cols)
        # z = 0; the rigid loading beam of the fixity-1 decks (fix rigid
        # rebuilds its discs' positions from a quaternion) has round-off z
        box = np.asarray(fr["box"], float)
        zmax = float(np.max(np.abs(fr["data"][:, cols.index("z")])))
        assert zmax <= 1e-12 * np.max(box[:2, 1] - box[:2, 0]), (d, zmax)
    data = workdir / "start.data"
    assert data.is_file(), "the deck wrote no start.data"
    head = data.read_text().split("Atoms", 1)[0]
    natoms = int(re.search(r"^(\d+) atoms$", head, re.M).group(1))
    nbonds = int(re.search(r"^(\d+) bonds$", head, re.M).group(1))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        top = mda.Universe(str(data), format="DATA", atom_style="id type x y z diameter density resid")
        u = mda.Universe(dumps[0], dumps, topology_format="LAMMPSDUMP", format="LAMMPSDUMP")
    assert len(top.atoms) == natoms and len(top.bonds) == nbonds and nbonds > 0
    assert np.all(top.atoms.positions[:, 2] == 0.0)     # the DATA parser keeps the coordinates
    assert len(u.trajectory) == len(dumps)
    for ts, fr in zip(u.trajectory, frames):
        cols = fr["columns"]
        order = np.argsort(fr["data"][:, cols.index("id")])
        ids = fr["data"][order, cols.index("id")].astype(int)
        assert np.array_equal(np.sort(u.atoms.ids), ids)
        pos = u.atoms.positions[np.argsort(u.atoms.ids)].astype(float)
        xyz = fr["data"][order][:, [cols.index("x"), cols.index("y"), cols.index("z")]]
        # MDAnalysis keeps float32 (Angstrom = the deck's length unit) and
        # puts the origin at the box's lower corner
        lo = np.asarray(fr["box"], float)[:, 0]
        assert np.allclose(pos, xyz - lo, rtol=0, atol=1e-6 * np.max(np.abs(xyz - lo)))
    assert np.array_equal(np.sort(top.atoms.ids), np.sort(frames[0]["data"][:, frames[0]["columns"].index("id")].astype(int)))


def dump_files(workdir, kind="atoms"):
    files = glob.glob(str(Path(workdir) / f"{kind}.*.dump"))
    return sorted(files, key=lambda f: int(re.findall(rf"{kind}\.(\d+)\.dump", f)[0]))


def broken_bonds(workdir):
    """Broken bonds with their geometry at the start: dict of arrays
    step, x, y (midpoint at the break), mode (1 tension, 2 shear), type,
    angle (bond direction from the horizontal, degrees, 0..180), and
    xi, yi, xj, yj (initial centres)."""
    recs = mt.parse_breaklog(Path(workdir) / "breaks.log")
    a0 = mt.dump_by_id(dump_files(workdir)[0])
    index = {int(i): k for k, i in enumerate(a0["id"])}
    out = {k: [] for k in ("step", "x", "y", "mode", "type", "angle", "xi", "yi", "xj", "yj",
                           "fn", "fs")}
    for r in recs:
        i, j = index[r["id1"]], index[r["id2"]]
        xi, yi, xj, yj = a0["x"][i], a0["y"][i], a0["x"][j], a0["y"][j]
        ang = np.degrees(np.arctan2(yj - yi, xj - xi)) % 180.0
        for k, v in (("step", r["step"]), ("x", r["x"]), ("y", r["y"]),
                     ("mode", 1 if r["mode"] == "tension" else 2), ("type", r["type"]),
                     ("angle", ang), ("xi", xi), ("yi", yi), ("xj", xj), ("yj", yj),
                     ("fn", r["fn"]), ("fs", r["fs"])):
            out[k].append(v)
    return {k: np.array(v) for k, v in out.items()}


def crack_angle(bond_angle):
    """Orientation of the crack segment a broken bond stands for (the
    segment between the two discs, perpendicular to the bond), degrees from
    the horizontal in 0..180."""
    return (np.asarray(bond_angle) + 90.0) % 180.0


def scene_vars(name, small=True):
    """The s_* variables of a scene include as floats."""
    stem = {"compression": "specimen"}.get(name, name) + (".small" if small else "")
    text = (INPUTS / name / f"{stem}.scene.in").read_text()
    return {m.group(1): float(m.group(2))
            for m in re.finditer(r"variable s_(\w+) equal (\S+)", text)}


def rc_wall_concrete_breaks(workdir, name):
    """(broken bonds, mask of the concrete ones in the wall, scene vars) of
    an rc_wall / rc_wall_short run: concrete bonds of the wall, leaving out
    the layers at the base and under the beam (flexural cracking of the end
    sections)."""
    v = scene_vars(name)
    b = broken_bonds(workdir)
    H = v["H"]
    c = (b["type"] == 1) & (b["y"] > 0.06 * H) & (b["y"] < 0.97 * H)
    return b, c, v


def rc_wall_band_share(b, c, v, ytop):
    """The band from 0.05 H below to 0.2 H above ytop: its share of the
    concrete breaks c over its share of the wall height (0.91 H), and the
    x-extent of its breaks."""
    H = v["H"]
    lo, hi = ytop - 0.05 * H, ytop + 0.20 * H
    inb = c & (b["y"] >= lo) & (b["y"] < hi)
    share = inb.sum() / max(c.sum(), 1)
    height_share = (hi - lo) / (0.91 * H)
    extent = float(np.ptp(b["x"][inb])) if inb.sum() > 1 else 0.0
    return share / height_share, extent


def rc_wall_measures(workdir, name):
    """The measures of test_experiments_rc_wall.py on one run: concrete
    breaks, left / right of the bar (beyond 1.5 db), steel and interface
    breaks, the band at the bar top / its height share."""
    b, c, v = rc_wall_concrete_breaks(workdir, name)
    xb, db = v["xbar"], v["db"]
    ratio, extent = rc_wall_band_share(b, c, v, v["ybar1"])
    return dict(concrete=int(c.sum()), left=int(np.sum(c & (b["x"] < xb - 1.5 * db))),
                right=int(np.sum(c & (b["x"] > xb + 1.5 * db))),
                steel=int(np.sum(b["type"] == 4)), interface=int(np.sum(b["type"] == 5)),
                band=float(ratio), band_extent=extent)


def steel_yield(workdir, step=None):
    """The steel bonds (type 4) of a scene-deck run at its last bond dump (or
    `step`): mortar_analysis.steel's summary dict (steel_bonds, yielded =
    with plastic elongation, max_plastic_strain, ruptured = steel breaks in
    the breakage log up to that step).  Needs the bond dump with the history
    columns f_m_bonds[8..11] (the RC decks write them)."""
    from mortar_analysis.run import Run, RunFiles
    from mortar_analysis.steel import steel_state

    workdir = Path(workdir)
    run = Run(RunFiles(data=str(workdir / "start.data"), bonds=dump_files(workdir, "bonds"),
                       breaks=[str(workdir / "breaks.log")], warn=False))
    steps = run.bond_dump.index.steps
    return steel_state(run, int(steps[-1]) if step is None else step).summary()


def rc_wall_sides_near_bar(b, c, v, reach=0.1):
    """Concrete breaks c next to the seed's mid-width bar: (left, right)
    counts of those between 1.5 db and reach x W from the bar's axis on
    either side (the crack that jumps the bar, seed Fig. 6)."""
    xb, db, W = v["xbar"], v["db"], v["W"]
    d = b["x"] - xb
    left = int(np.sum(c & (d < -1.5 * db) & (d > -reach * W)))
    right = int(np.sum(c & (d > 1.5 * db) & (d < reach * W)))
    return left, right


def damage_onset(workdir, bond_type=1):
    """Where and when the bonds of one type start to soften: for every bond
    that has softened by the end (history column n1 > 0 in a bond dump,
    f_m_bonds[8]: the largest opening, kept once it passes the elastic
    limit, docs/bond_mortar.md) or broken, the first bond-dump step at which
    it had, or its break step if earlier; dict of arrays step, x, y (bond
    midpoint at that dump / at the break).  The resolution is the dump
    interval; breaks are exact."""
    rec = {}
    for path in dump_files(workdir, "bonds"):
        lines = Path(path).read_text().splitlines()
        step = int(lines[1])
        cols = lines[8].split()[2:]
        if len(cols) < 8:
            raise ValueError(f"{path}: no history column f_m_bonds[8] (n1)")
        a = np.loadtxt(lines[9:], ndmin=2) if len(lines) > 9 else np.zeros((0, len(cols)))
        sel = (a[:, 6] == bond_type) & (a[:, 7] > 0) if len(a) else np.zeros(0, bool)
        for i, j, x, y in a[sel][:, :4]:
            key = (int(min(i, j)), int(max(i, j)))
            if key not in rec:
                rec[key] = (step, x, y)
    for r in mt.parse_breaklog(Path(workdir) / "breaks.log"):
        if r["type"] != bond_type:
            continue
        key = (min(r["id1"], r["id2"]), max(r["id1"], r["id2"]))
        if key not in rec or r["step"] < rec[key][0]:
            rec[key] = (r["step"], r["x"], r["y"])
    v = np.array(list(rec.values())) if rec else np.zeros((0, 3))
    order = np.argsort(v[:, 0], kind="stable")
    return dict(step=v[order, 0].astype(int), x=v[order, 1], y=v[order, 2])
