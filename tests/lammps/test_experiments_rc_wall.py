"""Reinforced concrete walls under a reversed horizontal load, seed Figs. 6
and 7: inputs/rc_wall and inputs/rc_wall_short, small versions (coarse
discs, range-1.5 packing with the calibrated concrete of calibrated.r15.in,
B500B bars, the MC2010 bond-slip interface; period 0.05 s, one
displacement-controlled cycle of 0.5 % drift, starting at rest: rampin 1).

The walls have the seed's bar at mid-width and two flexural bars near the
edges (rc_wall_short: two more, cut off; docs/experiments.md: the seed's
single bar sits near the neutral axis of the cantilever and never yields;
a shear wall has its tension reinforcement at its ends).  Each bar strip
holds as_s = 1.5e-3 m^2 of steel per m of thickness (the decks' default).

rc_wall (bars over the full height, seed Fig. 6: the crack is not
continuous, it jumps the bar):
  * the bars yield and none ruptures: steel bonds with a plastic elongation
    (bond dump history n1 > 0) at the end, no steel bond in the breakage
    log; the interface does not break either.  Measured 19 of 180 steel
    bonds yielded (largest plastic strain 5.5e-3), 0 ruptured;
  * cracks on both sides of the mid-width bar: each side (beyond 1.5 bar
    diameters) holds at least 30 % of the broken concrete bonds (a crack
    stopped by the bar on one side would leave the other side nearly
    intact).  Measured 410 left, 283 right of 738 (56 % / 38 %); with the
    single bar and the MC2010 interface (before the edge bars) 21 / 41 of
    87, the expected failure this test had then.
rc_wall_short (the mid-width bar up to mid-height, seed Fig. 7: an
additional horizontal crack at about the top of the bar; with it two inner
flexural bars 0.15 m from the faces end there, the edge bars go on: part
of the vertical steel is cut off, docs/experiments.md):
  * the bars yield, none ruptures (measured 12 of 201 yielded, all in the
    left edge bar about the cut-off, 0 ruptured);
  * a band of broken bonds at the bar top: the band from 0.05 H below to
    0.2 H above the bar top (a quarter of the height) holds at least 1.25
    times its height share of the broken concrete bonds, its breaks span at
    least a quarter of the wall width, and the same band of the full-height
    wall holds less.  Measured 1.89, 0.97 m (full-height wall 0.79).  With
    only the mid-width bar cut off (the edge bars full height) it was an
    expected failure, 1.06: that bar sits near the neutral axis, and the
    distributed diagonal cracks hid its end; with all bars cut off the
    wall breaks at the cut-off before any bar yields (band 0.78).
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


def check_bars_yield_none_ruptures(run, name):
    b, c, v = concrete_breaks(run, name)
    steel = ec.steel_yield(run.dir)
    stats = read_stats(ec.INPUTS / name / f"data.{name}.small")   # builder statistics line
    iface = int(np.sum(b["type"] == 5))
    print(f"{name}: {steel['yielded']} of {steel['steel_bonds']} steel bonds yielded (largest "
          f"plastic strain {steel['max_plastic_strain']:.2e}), {steel['ruptured']} ruptured; "
          f"{c.sum()} concrete breaks, {iface} interface breaks; bonds with inelastic history "
          f"(f_m[8]) {run.last('f_m[8]'):.0f}")
    assert c.sum() >= 50, c.sum()
    assert steel["yielded"] > 0
    assert steel["ruptured"] == 0 and np.sum(b["type"] == 4) == 0
    assert iface <= 0.25 * stats["bonds_type5"], (iface, stats["bonds_type5"])
    # f_m[8] counts every bond with inelastic history (softened or crushed
    # concrete, yielded steel, slipped interface): no more than the bonds
    assert run.last("f_m[8]") <= stats["bonds"]
    return b, c, v


def test_rc_wall_bars_yield_none_ruptures(runs):
    check_bars_yield_none_ruptures(runs["rc_wall"], "rc_wall")


def test_rc_wall_cracks_both_sides(runs):
    b, c, v = concrete_breaks(runs["rc_wall"], "rc_wall")
    xb, db = v["xbar"], v["db"]
    left = np.sum(c & (b["x"] < xb - 1.5 * db))
    right = np.sum(c & (b["x"] > xb + 1.5 * db))
    print(f"rc_wall: {c.sum()} concrete breaks, {left} left and {right} right of the mid-width bar")
    assert np.sum(b["type"] == 4) == 0                  # the bar bridges the crack
    assert left >= 0.3 * c.sum() and right >= 0.3 * c.sum(), (left, right, c.sum())


def test_rc_wall_short_bars_yield_none_ruptures(runs):
    check_bars_yield_none_ruptures(runs["rc_wall_short"], "rc_wall_short")


def test_rc_wall_short_band_at_bar_top(runs):
    b, c, v = concrete_breaks(runs["rc_wall_short"], "rc_wall_short")
    assert c.sum() >= 50, c.sum()
    ratio, extent = band_share(b, c, v, v["ybar1"])
    print(f"rc_wall_short: band at the bar top holds {ratio:.2f} x its height share, "
          f"x-extent {extent:.3f} m")
    b2, c2, v2 = concrete_breaks(runs["rc_wall"], "rc_wall")
    ratio2, _ = band_share(b2, c2, v2, v["ybar1"])
    print(f"rc_wall: the same band holds {ratio2:.2f} x its height share")
    assert ratio >= 1.25, ratio
    assert extent >= 0.25 * v["W"], extent
    # contrast: the same band of the full-height wall
    assert ratio2 < ratio
