"""tools/mortar_analysis on synthetic inputs with known answers: fragments
of a given set of broken bonds, the crack-orientation histogram of a given
crack set (crack = perpendicular to the broken bond), the density map, the
timeline, the load curve's peak, and independence of the row order (as in
dumps of MPI runs)."""
from __future__ import annotations

import csv
import json
import math
import os
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(os.environ.get("MORTAR_ROOT", Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(ROOT / "tools"))

from mortar_analysis import (AnalysisError, Run, RunFiles, find_fragments,  # noqa: E402
                             read_breaks, read_data)
from mortar_analysis import synth  # noqa: E402
from mortar_analysis.cli import main as cli  # noqa: E402
from mortar_analysis.cracks import (crack_angle, crack_set, density_map,  # noqa: E402
                                    mean_orientation, orientation_histogram, timeline)

NX, NY = 8, 6          # hex patch: atom k at row k // NX, column k % NX, id k + 1
A = 1.0
R = 0.5


def patch():
    pos = synth.hex_positions(NX, NY, A)
    bonds = synth.lattice_bonds(pos, 1.01 * A)
    n = len(pos)
    ids = np.arange(1, n + 1)
    mass = np.where(np.arange(n) < NX, 2.0, 1.0)      # bottom row heavier
    return ids, pos, bonds, mass


def row_of(k):
    return k // NX


@pytest.fixture
def cut_patch(tmp_path):
    """Data file of the patch; breaks that cut it between rows 2 and 3 and
    isolate the corner atom (row 0, column 0); an atom dump frame with the
    top piece moved up and given a velocity."""
    ids, pos, bonds, mass = patch()
    n = len(ids)
    radius = np.full(n, R)
    rng = np.random.default_rng(1)
    synth.write_data(tmp_path / "p.data", ids, np.ones(n, np.int64), pos, radius, mass, bonds,
                     order=rng.permutation(n))
    r0, r1 = row_of(bonds[:, 0]), row_of(bonds[:, 1])
    cut = ((r0 <= 2) & (r1 >= 3)) | (bonds[:, 0] == 0) | (bonds[:, 1] == 0)
    cb = bonds[cut]
    mid = 0.5 * (pos[cb[:, 0]] + pos[cb[:, 1]])
    steps = np.arange(len(cb)) * 10 + 100
    flip = rng.random(len(cb)) < 0.5          # id order as any rank writes it
    i1 = np.where(flip, ids[cb[:, 1]], ids[cb[:, 0]])
    i2 = np.where(flip, ids[cb[:, 0]], ids[cb[:, 1]])
    synth.write_breaklog(tmp_path / "breaks.log", steps, i1, i2, mid[:, 0], mid[:, 1],
                         np.where(np.arange(len(cb)) % 4 == 0, 2, 1))
    top = row_of(np.arange(n)) >= 3
    corner = np.arange(n) == 0
    pos1 = pos.copy()
    pos1[top, 1] += 3.0
    vel = np.zeros((n, 2))
    vel[top] = (0.5, 1.0)
    vel[corner] = (-2.0, 0.0)
    last = int(steps[-1])
    with open(tmp_path / "atoms.dump", "w") as f:
        synth.write_atom_frame(f, 0, ids, np.ones(n, np.int64), pos, radius, np.zeros((n, 2)),
                               rng=rng)
        synth.write_atom_frame(f, last, ids, np.ones(n, np.int64), pos1, radius, vel, rng=rng)
    return dict(ids=ids, pos=pos, pos1=pos1, bonds=bonds, mass=mass, top=top, corner=corner,
                vel=vel, last=last, ncut=int(cut.sum()), dir=tmp_path)


def test_known_fragments(cut_patch):
    c = cut_patch
    run = Run(RunFiles(data=str(c["dir"] / "p.data"), dumps=[str(c["dir"] / "atoms.dump")],
                       breaks=[str(c["dir"] / "breaks.log")], warn=False))
    assert run.topology.natoms == NX * NY and len(run.topology.bonds) == len(c["bonds"])
    snap = run.trajectory.read(run.atom_index.at(c["last"]))
    fr = run.fragments(snap)
    assert len(fr) == 3
    bottom = ~c["top"] & ~c["corner"]
    m = c["mass"]
    # ordered by mass: bottom (main body), top, corner atom
    expect_sizes = [int(bottom.sum()), int(c["top"].sum()), 1]
    assert fr.size.tolist() == expect_sizes
    for k, sel in enumerate([bottom, c["top"], c["corner"]]):
        assert fr.mass[k] == pytest.approx(m[sel].sum())
        assert fr.x[k] == pytest.approx(np.sum(m[sel] * c["pos1"][sel, 0]) / m[sel].sum())
        assert fr.y[k] == pytest.approx(np.sum(m[sel] * c["pos1"][sel, 1]) / m[sel].sum())
        assert fr.vx[k] == pytest.approx(np.sum(m[sel] * c["vel"][sel, 0]) / m[sel].sum())
        assert fr.vy[k] == pytest.approx(np.sum(m[sel] * c["vel"][sel, 1]) / m[sel].sum())
        assert set(snap.ids[fr.labels == k]) == set(c["ids"][sel])
    assert fr.min_id.tolist() == [2, NX * 3 + 1, 1]
    # the top piece was moved 3 up: closest pair = row 2 and row 3 (offset by A/2)
    assert fr.status.tolist() == ["main", "separated", "cracked"]
    gap_top = math.hypot(0.5 * A, 3.0 + math.sqrt(3) / 2 * A) - 2 * R
    assert fr.gap[1] == pytest.approx(gap_top, rel=1e-9)
    assert fr.gap[2] == pytest.approx(0.0, abs=1e-12)
    assert fr.v_away[1] > 0
    # before any break: one piece
    snap0 = run.trajectory.read(run.atom_index.at(0))
    assert len(run.fragments(snap0)) == 1


def test_fragments_cli_table(cut_patch, tmp_path):
    c = cut_patch
    d = c["dir"]
    rc = cli(["fragments", "--data", str(d / "p.data"), "--dump", str(d / "atoms.dump"),
              "--breaks", str(d / "breaks.log"), "--stages", "all", "--csv",
              str(tmp_path / "f.csv"), "-o", str(tmp_path / "f.png"), "--no-progress"])
    assert rc == 0
    rows = list(csv.DictReader(open(tmp_path / "f.csv")))
    last = [r for r in rows if int(r["step"]) == c["last"]]
    assert [int(r["particles"]) for r in last] == [NX * 3 - 1, NX * 3, 1]
    assert [r["status"] for r in last] == ["main", "separated", "cracked"]
    assert (tmp_path / "f.png").stat().st_size > 1000


def test_fragments_function_on_a_chain():
    # 6 atoms in a line, bonds 1-2 2-3 4-5 5-6 (3-4 broken): two pieces of 3
    ids = np.arange(1, 7)
    pos = np.column_stack([np.arange(6.0), np.zeros(6)])
    pos[3:, 0] += 2.0
    bonds = np.array([[0, 1], [1, 2], [3, 4], [4, 5]])
    mass = np.array([1, 1, 1, 2, 2, 2.0])
    fr = find_fragments(7, ids, pos, mass, np.full(6, 0.5), bonds)
    assert fr.size.tolist() == [3, 3]
    assert fr.min_id.tolist() == [4, 1]          # the heavier piece is the main body
    assert fr.x.tolist() == pytest.approx([6.0, 1.0])
    assert fr.gap[1] == pytest.approx(2.0)
    assert np.isnan(fr.vx).all()


def test_unbonded_atoms_are_not_fragments(tmp_path):
    """Discs that never had a bond (platens, loose grains) are not pieces of
    the body, unless asked for."""
    ids, pos, bonds, mass = patch()
    n = len(ids)
    extra = np.array([[100.0, 0.0], [102.0, 0.0]])
    allpos = np.vstack([pos, extra])
    allids = np.arange(1, n + 3)
    synth.write_data(tmp_path / "u.data", allids, np.r_[np.ones(n, np.int64), [2, 2]], allpos,
                     np.full(n + 2, R), np.r_[mass, [1.0, 1.0]], bonds)
    for include, expect in ((False, [n]), (True, [n, 1, 1])):
        run = Run(RunFiles(data=str(tmp_path / "u.data"), warn=False,
                           include_unbonded=include))
        top = run.topology
        fr = find_fragments(0, top.ids, top.pos, top.mass, top.radius,
                            run.bonds_at(0).idx, include=run.body_mask())
        assert fr.size.tolist() == expect
        assert (fr.labels[-2:] == -1).all() != include


def test_crack_angle_convention():
    # vertical bond -> horizontal crack (0), horizontal bond -> vertical crack (90)
    assert crack_angle(np.array([0.0]), np.array([1.0]))[0] == pytest.approx(0.0)
    assert crack_angle(np.array([0.0]), np.array([-1.0]))[0] == pytest.approx(0.0)
    assert crack_angle(np.array([1.0]), np.array([0.0]))[0] == pytest.approx(90.0)
    assert crack_angle(np.array([-1.0]), np.array([0.0]))[0] == pytest.approx(90.0)
    # a bond at +60 degrees leaves a crack at 150 degrees
    assert crack_angle(np.array([0.5]), np.array([math.sqrt(3) / 2]))[0] == pytest.approx(150.0)


# bond angle (degrees) -> number of broken bonds; expected 18-bin histogram
CRACK_SET = {90.0: 7, 93.0: 1, 0.0: 4, 178.0: 1, 60.0: 3, 120.0: 2, 47.0: 1, -88.0: 2}


def expected_histogram():
    h = np.zeros(18, int)
    h[0] = 7 + 1 + 2          # bonds at 90, 93, -88 -> cracks 0, 3, 2 (horizontal)
    h[9] = 4 + 1              # bonds at 0, 178 -> cracks 90, 88 (vertical)
    h[15] = 3                 # bond 60 -> crack 150
    h[3] = 2                  # bond 120 -> crack 30
    h[14] = 1                 # bond 47 -> crack 137
    return h


def crack_inputs(tmp_path, rotate_in_frame=False):
    """Pairs of atoms with bonds at the angles of CRACK_SET, all broken at
    step 500 (shear for every third); optionally an atom-dump frame at step
    400 where every pair is turned by 90 degrees."""
    pos, bonds, angles = [], [], []
    k = 0
    for ang, count in CRACK_SET.items():
        for _ in range(count):
            c = np.array([3.0 * (k % 5), 3.0 * (k // 5)])
            d = 0.5 * np.array([math.cos(math.radians(ang)), math.sin(math.radians(ang))])
            pos += [c - d, c + d]
            bonds.append([2 * k, 2 * k + 1])
            angles.append(ang)
            k += 1
    pos = np.array(pos)
    bonds = np.array(bonds)
    n = len(pos)
    ids = np.arange(1, n + 1)
    synth.write_data(tmp_path / "c.data", ids, np.ones(n, np.int64), pos, np.full(n, 0.45),
                     np.ones(n), bonds)
    mid = 0.5 * (pos[bonds[:, 0]] + pos[bonds[:, 1]])
    mode = np.where(np.arange(len(bonds)) % 3 == 0, 2, 1)
    synth.write_breaklog(tmp_path / "c.log", np.full(len(bonds), 500), ids[bonds[:, 1]],
                         ids[bonds[:, 0]], mid[:, 0], mid[:, 1], mode)
    if rotate_in_frame:
        rot = pos.copy()
        for i, j in bonds:
            c = 0.5 * (pos[i] + pos[j])
            for a in (i, j):
                d = pos[a] - c
                rot[a] = c + np.array([-d[1], d[0]])
        with open(tmp_path / "c.dump", "w") as f:
            synth.write_atom_frame(f, 0, ids, np.ones(n, np.int64), pos, np.full(n, 0.45))
            synth.write_atom_frame(f, 400, ids, np.ones(n, np.int64), rot, np.full(n, 0.45))
            synth.write_atom_frame(f, 600, ids, np.ones(n, np.int64), pos, np.full(n, 0.45))
    return np.array(angles), mode


def test_orientation_histogram_of_known_crack_set(tmp_path):
    angles, mode = crack_inputs(tmp_path)
    top = read_data(tmp_path / "c.data")
    breaks = read_breaks(tmp_path / "c.log")
    cs = crack_set(top, breaks)
    centres, counts = orientation_histogram(cs.angle, 18)
    assert centres[0] == 0.0 and centres[9] == 90.0
    assert counts.tolist() == expected_histogram().tolist()
    # per mode (mode follows the bond order of crack_inputs; breaks are sorted by ids)
    b = breaks
    assert int(np.sum(b.mode == 2)) == int(np.sum(mode == 2))


def test_cracks_cli_json_and_frames_directions(tmp_path):
    crack_inputs(tmp_path, rotate_in_frame=True)
    out = tmp_path / "cr.png"
    js = tmp_path / "cr.json"
    base = ["cracks", "--data", str(tmp_path / "c.data"), "--breaks", str(tmp_path / "c.log"),
            "-o", str(out), "--json", str(js), "--no-progress"]
    assert cli(base + ["--directions", "data"]) == 0
    s = json.loads(js.read_text())
    assert s["histogram_all"] == expected_histogram().tolist()
    assert s["breaks"] == sum(CRACK_SET.values())
    assert s["tension"] + s["shear"] == s["breaks"]
    assert s["histogram_tension"][0] + s["histogram_shear"][0] == expected_histogram()[0]
    assert out.stat().st_size > 1000
    # directions from the frame before the break (step 400: every pair turned by 90 degrees)
    assert cli(base + ["--dump", str(tmp_path / "c.dump"), "--directions", "frames"]) == 0
    s2 = json.loads(js.read_text())
    assert s2["directions_from"] == "atom-dump frames"
    assert s2["histogram_all"] == np.roll(expected_histogram(), 9).tolist()


def test_horizontal_crack_reads_horizontal():
    # a row of broken near-vertical bonds (a hex lattice cut between two rows
    # has bonds at 60 and 120 degrees; a square lattice at 90)
    ang = crack_angle(np.zeros(10), np.ones(10))
    mean, r = mean_orientation(ang)
    assert mean == pytest.approx(0.0, abs=1e-9) and r == pytest.approx(1.0)
    hexcut = crack_angle(np.array([0.5, -0.5] * 5), np.full(10, math.sqrt(3) / 2))
    mean, r = mean_orientation(hexcut)
    assert min(mean, 180 - mean) == pytest.approx(0.0, abs=1e-9)
    assert r == pytest.approx(0.5)


def test_density_map_and_timeline():
    x = np.array([0.5, 0.6, 1.5, 3.9])
    y = np.array([0.5, 0.4, 0.5, 1.9])
    h, xe, ye = density_map(x, y, (0.0, 4.0, 0.0, 2.0), 1.0)
    assert h.shape == (2, 4)
    expect = np.zeros((2, 4))
    expect[0, 0] = 2
    expect[0, 1] = 1
    expect[1, 3] = 1
    assert np.array_equal(h, expect)          # cell area 1
    h2, _, _ = density_map(x, y, (0.0, 4.0, 0.0, 2.0), 2.0)
    assert h2.sum() * 4.0 == pytest.approx(4.0)


def test_timeline_counts(cut_patch):
    b = read_breaks(cut_patch["dir"] / "breaks.log")
    tl = timeline(b)
    s, c = tl["total"]
    assert c[-1] == cut_patch["ncut"] and np.all(np.diff(s) > 0)
    assert tl["tension"][1][-1] + tl["shear"][1][-1] == cut_patch["ncut"]
    assert b.count_upto(np.array([99, 100, 10 ** 9])).tolist() == [0, 1, cut_patch["ncut"]]


def test_row_order_does_not_matter(tmp_path, cut_patch):
    """The same frame written sorted and shuffled, the bonds in any order
    and direction: identical analysis."""
    c = cut_patch
    ids, pos, bonds, mass = patch()
    n = len(ids)
    radius = np.full(n, R)
    results = []
    for k, rng in enumerate([None, np.random.default_rng(5)]):
        d = tmp_path / f"o{k}"
        d.mkdir()
        with open(d / "a.dump", "w") as f:
            synth.write_atom_frame(f, 0, ids, np.ones(n, np.int64), pos, radius, rng=rng)
            synth.write_atom_frame(f, c["last"], ids, np.ones(n, np.int64), c["pos1"], radius,
                                   c["vel"], rng=rng)
        mid = 0.5 * (pos[bonds[:, 0]] + pos[bonds[:, 1]])
        with open(d / "b.dump", "w") as f:
            synth.write_bond_frame(f, 0, ids[bonds[:, 0]], ids[bonds[:, 1]], mid,
                                   np.arange(len(bonds), dtype=float), np.zeros(len(bonds)),
                                   np.ones(len(bonds), np.int64), ((0, 9), (0, 9), (0, 1)),
                                   rng=rng)
        run = Run(RunFiles(data=str(c["dir"] / "p.data"), dumps=[str(d / "a.dump")],
                           bonds=[str(d / "b.dump")], breaks=[str(c["dir"] / "breaks.log")],
                           warn=False))
        snap = run.trajectory.read(run.atom_index.at(c["last"]))
        st0 = run.bonds_at(0)
        order = np.lexsort((st0.pairs[:, 1], st0.pairs[:, 0]))
        fr = run.fragments(snap)
        results.append((snap.pos, snap.vel, st0.pairs[order], st0.fn[order], fr.size, fr.x))
    for a, b in zip(*results):
        assert np.array_equal(a, b)


def test_curve_peak(tmp_path):
    log = tmp_path / "log.lammps"
    x = np.linspace(0, 1, 21)
    y = np.sin(np.pi * x) * (1 + x)          # peak inside, at a known row
    k = int(np.argmax(y))
    lines = ["LAMMPS (29 Sep 2021 - Update 2)", "Step v_e v_s f_m[2] ",
             *[f"{i * 10} {float(x[i])!r} {float(y[i])!r} {i}" for i in range(11)],
             "Loop time of 0.1 on 1 procs for 100 steps with 4 atoms", "",
             "WARNING: something", "Step v_e v_s f_m[2] ",
             *[f"{i * 10} {float(x[i])!r} {float(y[i])!r} {i}" for i in range(10, 21)],
             "Loop time of 0.1 on 1 procs for 100 steps with 4 atoms"]
    log.write_text("\n".join(lines) + "\n")
    from mortar_analysis.commands.curve import make_curve
    path, info = make_curve(str(log), "v_e", "v_s", tmp_path / "c.png", y2="f_m[2]")
    assert info["points"] == 21                      # the repeated step 100 counted once
    assert info["peak_y"] == pytest.approx(y[k]) and info["peak_x"] == pytest.approx(x[k])
    assert info["peak_line"] == (3 + k if k <= 10 else 18 + (k - 10))
    assert path.stat().st_size > 1000
    with pytest.raises(AnalysisError, match="v_nothere"):
        make_curve(str(log), "v_e", "v_nothere", tmp_path / "c2.png")
