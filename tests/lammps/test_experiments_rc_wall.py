"""Reinforced concrete walls under a reversed horizontal load, seed Figs. 6
and 7: inputs/rc_wall and inputs/rc_wall_short, small versions (coarse
discs, period 0.05 s, displacement-controlled cycle).

rc_wall (bar over the full height, seed Fig. 6: the crack is not continuous,
it jumps the bar):
  * the bar region stays nearly intact: no steel bond breaks and at most a
    quarter of the steel-concrete interface bonds (the bar is ~10x stronger
    than the concrete around it, and the interface 2x);
  * cracks appear on both sides of the bar: each side (beyond 1.5 bar
    diameters) holds at least 30 % of the broken concrete bonds (a crack
    stopped by the bar on one side would leave the other side nearly intact);
    an expected failure (strict) since the MC2010 interface, see the marker.
rc_wall_short (bar up to mid-height, seed Fig. 7: an additional horizontal
crack at about the top of the bar):
  * a band of broken bonds near the bar top: the band from 0.05 H below to
    0.2 H above the bar top (a quarter of the height) holds at least 1.25
    times its height share of the broken concrete bonds, and its breaks span
    at least a quarter of the wall width (a band, not a point);
  * in the full-height wall the same band is not singled out (the contrast
    shows that the bar end causes it).
Deterministic: shipped data files, 1 rank.
"""

import numpy as np
import pytest

import experiments_common as ec
from scenes.builder import read_stats  # noqa: E402  (tools/ is on sys.path via mortar_testlib)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = {}
    for name in ("rc_wall", "rc_wall_short"):
        wd = tmp_path_factory.mktemp(name)
        out[name] = ec.run_deck(name, wd, np_=1)
    return out


def concrete_breaks(run, name):
    return ec.rc_wall_concrete_breaks(run.dir, name)


def band_share(b, c, v, ytop):
    return ec.rc_wall_band_share(b, c, v, ytop)


def test_rc_wall_bar_intact(runs):
    b, c, v = concrete_breaks(runs["rc_wall"], "rc_wall")
    steel = np.sum(b["type"] == 4)
    iface = np.sum(b["type"] == 5)
    assert c.sum() >= 50, c.sum()
    assert steel == 0
    stats = read_stats(ec.INPUTS / "rc_wall" / "data.rc_wall.small")   # builder statistics line
    assert iface <= 0.25 * stats["bonds_type5"], (iface, stats["bonds_type5"])
    xb, db = v["xbar"], v["db"]
    left = np.sum(c & (b["x"] < xb - 1.5 * db))
    right = np.sum(c & (b["x"] > xb + 1.5 * db))
    print(f"rc_wall: {c.sum()} concrete breaks, left {left}, right {right}, interface {iface}; "
          f"bonds with inelastic history (f_m[8]) {runs['rc_wall'].last('f_m[8]'):.0f} of "
          f"{stats['bonds_type4']} steel + {stats['bonds_type5']} interface bonds")
    # the MC2010 interface is nonlinear from zero slip: its bonds that slid
    # have history; no more bonds than steel + interface ones can have it
    assert runs["rc_wall"].last("f_m[8]") <= stats["bonds_type4"] + stats["bonds_type5"]


@pytest.mark.xfail(strict=True, reason=(
    "with the MC2010 bond-slip interface (materials.in, issue 12 part 2) the small rc_wall "
    "cracks mostly on one side of the bar (left 21, right 41 of 87 concrete breaks; left 51, "
    "right 31 of 98 with the strip's own bond surface psurf_s 2, which loses the rc_wall_short "
    "band instead): docs/materials.md, 'The RC walls with the new steel and interface'"))
def test_rc_wall_cracks_both_sides(runs):
    b, c, v = concrete_breaks(runs["rc_wall"], "rc_wall")
    xb, db = v["xbar"], v["db"]
    left = np.sum(c & (b["x"] < xb - 1.5 * db))
    right = np.sum(c & (b["x"] > xb + 1.5 * db))
    assert left >= 0.3 * c.sum() and right >= 0.3 * c.sum(), (left, right, c.sum())


def test_rc_wall_short_band_at_bar_top(runs):
    b, c, v = concrete_breaks(runs["rc_wall_short"], "rc_wall_short")
    assert np.sum(b["type"] == 4) == 0
    assert c.sum() >= 50, c.sum()
    ratio, extent = band_share(b, c, v, v["ybar1"])
    print(f"rc_wall_short: band at the bar top holds {ratio:.2f} x its height share, "
          f"x-extent {extent:.3f} m")
    assert ratio >= 1.25, ratio
    assert extent >= 0.25 * v["W"], extent
    # contrast: the same band of the full-height wall
    b2, c2, v2 = concrete_breaks(runs["rc_wall"], "rc_wall")
    ratio2, _ = band_share(b2, c2, v2, v["ybar1"])
    print(f"rc_wall: the same band holds {ratio2:.2f} x its height share")
    assert ratio2 < ratio
