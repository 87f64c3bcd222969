"""Portal frame under an increasing horizontal force, seed Fig. 3:
inputs/frame/in.frame -var small 1 (range-1.5 packing, the calibrated
concrete of calibrated.r15.in: bonds that soften before they break).

The seed: shear cracks at the foot of the frame first, then cracks at the
corners.  A portal frame fixed at its base and loaded at the beam has its
largest bending moments at the column ends: at the feet (largest, the base
is rigid while the beam rotates a little) and under the beam.

A crack of the softening concrete starts where its bonds pass their
strength and begin to soften (the fictitious crack: the bond dump's history
column n1 > 0) and is through when they break.  The seed's order is that of
the crack starts; the order of the first complete breaks is not asserted:
softening feet shed moment to the corners, and in the small frame the left
corner breaks through (step 22 388) between the right foot (21 825) and the
left foot (25 099), while its bonds started to soften 6 000 steps after
both feet's.  Asserted:
  * the first softening bonds are at a foot (within 0.15 hc of the base);
  * both feet soften before the first corner does (within 0.25 hc below
    the beam, or in the beam, within two beam depths of the joint face);
  * by the end both feet and both corners have broken bonds (the four
    hinges of a sway mechanism).
Measured (small, 1 rank, bond dumps every 2 000 steps): both feet at step
10 000, left corner 16 000, right corner 18 000; 32 breaks. The same order
with a finer small packing (9-18 mm discs: feet 10 400 / 13 000, corners
20 800 / 26 000) and in the default frame (docs/experiments.md).
Deterministic: shipped data file, 1 rank.
"""
import numpy as np
import pytest

import experiments_common as ec


@pytest.fixture(scope="module")
def frame_run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("frame")
    ec.run_deck("frame", wd, np_=1)
    return ec.damage_onset(wd), ec.broken_bonds(wd), ec.scene_vars("frame")


def regions(x, y, v):
    """Feet: within 0.15 hc of the base; corners: above 0.75 hc and within
    two member depths (2 hb) of the joint face, in the column top or the
    beam end (where the plastic hinge of a member forms: in the small frame
    the right one opens in the beam 1.5 hb from the joint face)."""
    L, wc, hc, hb = v["L"], v["wc"], v["hc"], v["hb"]
    foot, corner = y < 0.15 * hc, y > 0.75 * hc
    left, right = x < 0.5 * L, x >= 0.5 * L
    return dict(foot_left=foot & left, foot_right=foot & right,
                corner_left=corner & (x < wc + 2 * hb), corner_right=corner & (x > L - wc - 2 * hb))


def test_feet_soften_first_then_corners(frame_run):
    onset, _, v = frame_run
    assert len(onset["step"]) >= 10
    r = regions(onset["x"], onset["y"], v)
    first = {k: int(onset["step"][m].min()) if m.any() else None for k, m in r.items()}
    print("first softening bonds:", first)
    assert r["foot_left"][0] or r["foot_right"][0], (onset["x"][0], onset["y"][0])
    first_corner = min(s for k, s in first.items() if k.startswith("corner") and s is not None)
    assert first["foot_left"] is not None and first["foot_left"] < first_corner
    assert first["foot_right"] is not None and first["foot_right"] < first_corner


def test_four_hinges(frame_run):
    _, b, v = frame_run
    r = regions(b["x"], b["y"], v)
    print({k: int(m.sum()) for k, m in r.items()}, "of", len(b["step"]), "breaks")
    assert len(b["step"]) >= 10
    for k, m in r.items():
        assert m.any(), k
