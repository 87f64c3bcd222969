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
  * both phases break a substantial number of bonds: both families exist.
Deterministic: shipped data file, 1 rank.
"""
import re

import numpy as np
import pytest

import experiments_common as ec
import mortar_testlib as mt


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("wall")
    return ec.run_deck("wall", wd, np_=1)


def phases(run):
    b = ec.broken_bonds(run.dir)
    dt = float(re.search(r"dt = ([0-9.eE+-]+) s", run.log).group(1))
    ld = mt.table(run.path("load_disp.txt"))
    t = b["step"] * dt
    F = np.interp(t, ld[:, 0], ld[:, 1])
    return b, t, F


def families(angles):
    ca = ec.crack_angle(angles)
    down = np.sum((ca > 105) & (ca < 165))     # '\' : from upper left to lower right
    up = np.sum((ca > 15) & (ca < 75))         # '/' : from lower left to upper right
    return int(down), int(up)


def test_precompression_breaks_nothing(run):
    b, t, F = phases(run)
    tpre = 0.1 * 0.05
    assert len(t) > 0 and t.min() > tpre


def test_both_diagonal_families(run):
    b, t, F = phases(run)
    wall = b["y"] > 0.02          # leave out the bed joint on the base (sliding, horizontal)
    pos = wall & (F > 0)
    neg = wall & (F < 0)
    dp, up_p = families(b["angle"][pos])
    dn, up_n = families(b["angle"][neg])
    print(f"F>0: {pos.sum()} breaks, families \\ {dp} / {up_p};  F<0: {neg.sum()} breaks, "
          f"\\ {dn} / {up_n}")
    # enough cracking in each direction for statistics (tens of segments)
    assert dp + up_p >= 30 and dn + up_n >= 30
    # the push cracks mainly along '\', the pull mainly along '/': a clear
    # majority (30 % more; isotropic cracking would give a ratio near 1)
    assert dp > 1.3 * up_p, (dp, up_p)
    assert up_n > 1.3 * dn, (up_n, dn)


def test_wall_frame_deck(tmp_path):
    """inputs/wall_frame (small): run_deck checks its outputs (start.data,
    dumps with z = 0, read by MDAnalysis); the frame carries a load and the
    wall cracks: every break of the log is counted in load_disp.txt, split
    into tension and shear, and the load rose to a peak first."""
    ec.run_deck("wall_frame", tmp_path, np_=1)
    ld = np.loadtxt(tmp_path / "load_disp.txt")
    recs = mt.parse_breaklog(tmp_path / "breaks.log")
    broken, tension, shear = ld[-1, 3], ld[-1, 4], ld[-1, 5]
    assert len(recs) == broken > 50
    assert tension + shear == broken and tension > 0 and shear > 0
    assert sum(r["mode"] == "tension" for r in recs) == tension
    assert np.max(np.abs(ld[:, 1])) > 10 * abs(ld[0, 1])
