"""Portal frame under an increasing horizontal force, seed Fig. 3:
inputs/frame/in.frame -var small 1.

The seed: shear cracks at the foot of the frame first, then cracks at the
corners.  A portal frame fixed at its base and loaded at the beam has its
largest bending moments at the column ends: at the feet (largest, the base
is rigid while the beam rotates a little) and under the beam.  Asserted on
the breakage log:
  * the first break is at a foot (within 0.15 hc of the base);
  * both feet crack before the first corner break (within 0.25 hc below the
    beam, or in the beam over a column);
  * both corners (left and right column) crack before the run ends (a sway
    mechanism needs four hinges).
Deterministic: shipped data file, 1 rank.
"""
import numpy as np
import pytest

import experiments_common as ec


@pytest.fixture(scope="module")
def breaks(tmp_path_factory):
    wd = tmp_path_factory.mktemp("frame")
    ec.run_deck("frame", wd, np_=1)
    return ec.broken_bonds(wd), ec.scene_vars("frame")


def test_feet_first_then_corners(breaks):
    b, v = breaks
    L, wc, hc = v["L"], v["wc"], v["hc"]
    order = np.argsort(b["step"], kind="stable")
    x, y, step = b["x"][order], b["y"][order], b["step"][order]
    assert len(step) >= 10
    foot = y < 0.15 * hc
    corner = y > 0.75 * hc
    left, right = x < 0.5 * L, x >= 0.5 * L
    assert foot[0], (x[0], y[0])
    first_corner = step[corner].min()
    assert step[foot & left].min() < first_corner
    assert step[foot & right].min() < first_corner
    # both corners crack (within a column width of each column, below or in the beam)
    assert np.any(corner & (x < 2 * wc)) and np.any(corner & (x > L - 2 * wc))
