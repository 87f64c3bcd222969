"""Masonry wall under a reversed (sinusoidal) horizontal force, seed Fig. 4:
inputs/wall/in.wall -var small 1 (coarse discs, period 0.05 s instead of
0.2 s: the wall's first natural period is ~1 ms, so both are quasi-static;
one displacement-controlled cycle through the deck's stiff actuator).

The seed: shear cracks first; after the force reverses, new cracks crossing
the first ones (the X pattern).  Asserted on the broken bonds, each standing
for the crack segment between its two discs (perpendicular to the bond):
  * the precompression alone breaks nothing;
  * while F > 0 (beam pushed to +x) the segments of the diagonal family
    running down to the right ('\\', 105-165 deg) outnumber the other
    diagonal family ('/', 15-75 deg); while F < 0 the reverse holds;
  * both phases break a substantial number of bonds: both families exist;
  * the same for the wall inside its frame (inputs/wall_frame, seed Fig. 5);
  * the diagonal cracks come before the end bed joints slide: 5 diagonal
    joint breaks happen in the push before either end bed joint has slid by
    0.02 mm (the deck's slip columns of load_disp.txt).
Deterministic: shipped data files (interaction range 1.5: the range-1.5
concrete and the joint factor of inputs/materials/joints.r15.in), 1 rank.
The measures are also those of tools/bench/wall_numbers.py (docs).
"""
import re
from pathlib import Path

import numpy as np
import pytest

import experiments_common as ec
import mortar_testlib as mt


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("wall")
    return ec.run_deck("wall", wd, np_=1)


@pytest.fixture(scope="module")
def run_frame(tmp_path_factory):
    wd = tmp_path_factory.mktemp("wall_frame")
    return ec.run_deck("wall_frame", wd, np_=1)


def load_times(workdir):
    """dt, period and precompression time tpre (= period/10, the deck's
    default) of a run, from its log."""
    log = (Path(workdir) / "log.lammps").read_text()
    dt = float(re.search(r"dt = ([0-9.eE+-]+) s", log).group(1))
    period = float(re.search(r", period ([0-9.eE+-]+) s,", log).group(1))
    return dt, period, 0.1 * period


def phases(workdir):
    """Broken bonds (ec.broken_bonds), their times and the load F on the
    beam at each break (interpolated in load_disp.txt)."""
    b = ec.broken_bonds(workdir)
    dt, _, _ = load_times(workdir)
    ld = mt.table(Path(workdir) / "load_disp.txt")
    t = b["step"] * dt
    F = np.interp(t, ld[:, 0], ld[:, 1])
    return b, t, F


def families(angles):
    ca = ec.crack_angle(angles)
    down = np.sum((ca > 105) & (ca < 165))     # '\' : from upper left to lower right
    up = np.sum((ca > 15) & (ca < 75))         # '/' : from lower left to upper right
    return int(down), int(up)


def inside_wall(b, scene, v):
    """Breaks inside the masonry: above the bed joint on the base (sliding,
    horizontal), and for wall_frame inside the frame (0 < x < W, below the
    wall-frame joint under the frame beam)."""
    m = b["y"] > 0.02
    if scene == "wall_frame":
        m &= (b["x"] > 0.0) & (b["x"] < v["W"]) & (b["y"] < v["H"] - 0.02)
    return m


def end_bed_joints(scene, v):
    """Heights of the two end bed joints: on the foundation (y = 0) and at
    the top of the masonry that can slide: under the top course (glued to
    the loading beam) in wall, the wall-frame joint under the frame beam in
    wall_frame."""
    return (0.0, v["H"] - v["hbk"]) if scene == "wall" else (0.0, v["H"])


# an end bed joint has slid when the discs above it have moved along it
# by more than this relative to those below (load_disp.txt slip columns):
# 2 % of the beam amplitude U0 = 0.96 mm, several times the elastic shear
# across the two disc layers (tau/G x 2 dmax, a few micrometres)
SLIP = 0.02e-3


def sequence(b, t, scene, v, tpre, period, ld, kth=5):
    """Order of joint sliding and diagonal cracking in the push (tpre < t <
    tpre + period/2): the time (ms after tpre) at which either end bed joint
    has slid by SLIP (the slip columns of load_disp.txt), the times of the
    1st and kth shear failure of a bed-joint bond (joint bond, horizontal
    crack segment) of the two end bed joints (breakage log), and of the 1st
    and kth joint break of the '\\' family strictly between them
    (stair-stepped diagonal cracks); the slips when the kth diagonal break
    happens.  None where it did not happen."""
    ca = ec.crack_angle(b["angle"])
    push = (t > tpre) & (t < tpre + 0.5 * period)
    joint = b["type"] == 2
    y0, y1 = end_bed_joints(scene, v)
    at_end = (np.abs(b["y"] - y0) < 0.02) | (np.abs(b["y"] - y1) < 0.02)
    shear_fail = joint & push & at_end & ((ca < 15) | (ca > 165)) & (b["mode"] == 2)
    diag = (joint & push & (b["y"] > y0 + 0.05) & (b["y"] < y1 - 0.05)
            & (ca > 105) & (ca < 165))
    if scene == "wall_frame":
        diag &= (b["x"] > 0.0) & (b["x"] < v["W"])

    def times(mask):
        ts = np.sort(t[mask] - tpre) * 1e3
        return [round(float(ts[k]), 3) if len(ts) > k else None for k in (0, kth - 1)]
    out = dict(shear_fail=times(shear_fail), diag=times(diag), n_shear_fail=int(shear_fail.sum()),
               n_diag=int(diag.sum()), slide=None, slip_at_diag=None)
    if ld.shape[1] >= 8:
        tl = ld[:, 0]
        inpush = (tl > tpre) & (tl < tpre + 0.5 * period)
        slid = inpush & (np.maximum(np.abs(ld[:, 6]), np.abs(ld[:, 7])) > SLIP)
        if slid.any():
            out["slide"] = round(float(tl[np.argmax(slid)] - tpre) * 1e3, 3)
        if out["diag"][1] is not None:
            td = tpre + out["diag"][1] * 1e-3
            out["slip_at_diag"] = [round(float(np.interp(td, tl, ld[:, k])) * 1e3, 4) for k in (6, 7)]
    return out


def measures(workdir, scene, small=None):
    """Everything the tests and tools/bench/wall_numbers.py measure on a run
    of inputs/<scene>: break counts by type and mode, the families inside
    the wall in each half cycle (push: F > 0, pull: F < 0), the peak loads,
    the sliding / diagonal sequence of the push."""
    workdir = Path(workdir)
    if small is None:
        # the small version is the one whose disc count its scene include gives
        small = ec.scene_vars(scene, small=True)["natoms"] == count_atoms(workdir)
    v = ec.scene_vars(scene, small=small)
    b, t, F = phases(workdir)
    _, period, tpre = load_times(workdir)
    ld = mt.table(workdir / "load_disp.txt")
    w = inside_wall(b, scene, v)
    return dict(breaks=len(t), joint=int(np.sum(b["type"] == 2)), block=int(np.sum(b["type"] == 1)),
                frame=int(np.sum(b["type"] == 3)), shear=int(np.sum(b["mode"] == 2)),
                t_first=float(t.min()) if len(t) else float("nan"), tpre=tpre,
                Fmax=float(ld[:, 1].max()), Fmin=float(ld[:, 1].min()),
                push=families(b["angle"][w & (F > 0)]), pull=families(b["angle"][w & (F < 0)]),
                sequence=sequence(b, t, scene, v, tpre, period, ld))


def count_atoms(workdir):
    head = (Path(workdir) / "start.data").read_text().split("Atoms", 1)[0]
    return float(re.search(r"^(\d+) atoms$", head, re.M).group(1))


def test_precompression_breaks_nothing(run):
    b, t, F = phases(run.dir)
    _, _, tpre = load_times(run.dir)
    assert len(t) > 0 and t.min() > tpre


def check_families(m):
    (dp, up_p), (dn, up_n) = m["push"], m["pull"]
    print(f"F>0: families \\ {dp} / {up_p};  F<0: \\ {dn} / {up_n}")
    # enough cracking in each direction for statistics (tens of segments)
    assert dp + up_p >= 30 and dn + up_n >= 30
    # the push cracks mainly along '\', the pull mainly along '/': a clear
    # majority (30 % more; isotropic cracking would give a ratio near 1)
    assert dp > 1.3 * up_p, (dp, up_p)
    assert up_n > 1.3 * dn, (up_n, dn)


def test_both_diagonal_families(run):
    check_families(measures(run.dir, "wall", small=True))


def test_wall_frame_both_diagonal_families(run_frame):
    """The framed wall cracks like the free one (the seed: 'similar to the
    one in Fig. 4'): the same family measure inside the frame."""
    check_families(measures(run_frame.dir, "wall_frame", small=True))


def check_diagonals_before_sliding(m):
    s = m["sequence"]
    print(f"push: an end bed joint slid by {SLIP * 1e3:g} mm at {s['slide']} ms; diagonal '\\' "
          f"joint breaks 1st/5th {s['diag']} ms; slips (base, top) then {s['slip_at_diag']} mm; "
          f"end bed joints' shear failures 1st/5th {s['shear_fail']} ms")
    # the stair-stepped diagonal cracks start before the end bed joints
    # slide: 5 diagonal joint breaks have happened before either end bed
    # joint has slid by SLIP (a wall that slid first would have its slip
    # ahead of its diagonal cracks, as the default wall of the brittle
    # range-1.1 materials did)
    assert s["diag"][1] is not None, s
    assert s["slide"] is None or s["diag"][1] < s["slide"], s


def test_diagonal_cracks_before_joint_sliding(run):
    check_diagonals_before_sliding(measures(run.dir, "wall", small=True))


def test_wall_frame_deck(run_frame):
    """inputs/wall_frame (small): run_deck checks its outputs (start.data,
    dumps with z = 0, read by MDAnalysis); the frame carries a load and the
    wall cracks: every break of the log is counted in load_disp.txt, split
    into tension and shear, and the load rose to a peak first."""
    tmp_path = Path(run_frame.dir)
    ld = np.loadtxt(tmp_path / "load_disp.txt")
    recs = mt.parse_breaklog(tmp_path / "breaks.log")
    broken, tension, shear = ld[-1, 3], ld[-1, 4], ld[-1, 5]
    assert len(recs) == broken > 50
    assert tension + shear == broken and tension > 0 and shear > 0
    assert sum(r["mode"] == "tension" for r in recs) == tension
    assert np.max(np.abs(ld[:, 1])) > 10 * abs(ld[0, 1])


def test_wall_frame_diagonal_cracks_before_sliding(run_frame):
    """The framed wall as the free one: the wall-frame joints and the bed
    joint on the base do not slide before the stair-stepped diagonals."""
    check_diagonals_before_sliding(measures(run_frame.dir, "wall_frame", small=True))
