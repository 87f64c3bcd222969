"""The double-edge notched tension test of in.compression (-var notch D,
inputs/compression/notch.in): the fracture energy G_F of one crack, as the
calibration measures it (tools/calibrate --notch, docs/materials.md).

* the notch: the concrete discs whose centres lie in the two slots (D x W
  deep from each side face, range x dmax wide, at mid-height) are deleted
  with exactly their bonds, and no bond spans a slot (checked against the
  shipped data file, disc by disc and bond by bond);
* the test on the small r15 specimen with the calibrated concrete: the
  crack runs between the notches, the stress comes back to 0, the bonds'
  own dissipation is a part of the platens' work, G_F in its band;
* bad values of notch and notchw stop the deck before any run.
"""
import re

import numpy as np
import pytest

import experiments_common as ec
import mortar_testlib as mt
from calibrate.tests import run_test, scene_include
from mortar_analysis.bonddump import read_breaklog
from mortar_analysis.datafile import read_data

DECK = mt.ROOT / "inputs" / "compression" / "in.compression"
SDIR = mt.ROOT / "inputs" / "compression"
NOTCH = 0.1          # the calibration's notch depth per side (x W)
# the small r15 specimen with calibrated.r15.in, measured (run_test, 1 rank,
# 0.1 /s; the default specimen: 157.1 J/m^2, the calibration's G_F)
SMALL_GF_NOTCHED = 119.8     # J/m^2


def slot_mask(xy, s, notch, width):
    """Points inside one of the two notch slots of the scene s."""
    depth = notch * s["W"]
    in_y = np.abs(xy[:, 1] - 0.5 * s["H"]) <= 0.5 * width
    return in_y & ((xy[:, 0] <= depth) | (xy[:, 0] >= s["W"] - depth))


def mid_crossings(top, mid, keep_x):
    """Bonds (id pairs) whose segment crosses y = mid at an x where keep_x(x)."""
    pos = {int(i): p for i, p in zip(top.ids, top.pos)}
    out = set()
    for (a, b) in top.bonds:
        (x1, y1), (x2, y2) = pos[int(a)], pos[int(b)]
        if (y1 - mid) * (y2 - mid) < 0:
            x = x1 + (x2 - x1) * (mid - y1) / (y2 - y1)
            if keep_x(x):
                out.add((int(a), int(b)))
    return out


@pytest.mark.parametrize("np_", [1, 2])
def test_notch_deletes_the_slot_discs_and_every_bond_across(tmp_path, np_):
    # the same discs and bonds go on 1 and 2 ranks (the slots are regions of
    # the data file's positions, before any step)
    run = mt.run_lammps(None, tmp_path, input_path=DECK, timeout=120, np_=np_,
                        variables=dict(packing="random", range=1.5, small=1, mode="tension",
                                       notch=NOTCH, sdir=SDIR, emax=2e-5, estage=1e-5,
                                       epost=1e-5))
    s = scene_include(True, 1.5)
    mid = 0.5 * s["H"]
    width = 1.5 * s["dmax"] * 1.0001
    orig = read_data(SDIR / "data.specimen.small.r15", use_mdanalysis=False)
    start = read_data(tmp_path / "start.data", use_mdanalysis=False)
    doomed = set(orig.ids[(orig.types == 1) & slot_mask(orig.pos, s, NOTCH, width)].tolist())
    assert len(doomed) >= 4
    m = re.search(r"^notch: depth (\S+) m .* width (\S+) m, (\d+) discs deleted, ligament (\S+) m",
                  run.log, re.M)
    assert m, "the deck prints the notch"
    assert float(m.group(1)) == pytest.approx(NOTCH * s["W"], rel=1e-9)
    assert float(m.group(2)) == pytest.approx(width, rel=1e-3)
    assert int(m.group(3)) == len(doomed)
    assert float(m.group(4)) == pytest.approx((1 - 2 * NOTCH) * s["W"], rel=1e-9)
    # exactly the slot discs are gone, with exactly their bonds (the glue
    # bonds of the tension test stay)
    assert set(orig.ids.tolist()) - set(start.ids.tolist()) == doomed
    kept = {tuple(b) for b in orig.bonds.tolist() if not (set(b) & doomed)}
    assert {tuple(b) for b in start.bonds.tolist()} == kept
    # no bond spans a slot; the ligament keeps every bond across mid-height
    depth = NOTCH * s["W"]
    in_notch = lambda x: x <= depth or x >= s["W"] - depth            # noqa: E731
    in_lig = lambda x: not in_notch(x)                                # noqa: E731
    assert mid_crossings(orig, mid, in_notch), "the shipped specimen has bonds where the notch goes"
    assert not mid_crossings(start, mid, in_notch)
    lig0 = {b for b in mid_crossings(orig, mid, in_lig) if not (set(b) & doomed)}
    assert mid_crossings(start, mid, in_lig) == lig0 and len(lig0) > 20


@pytest.fixture(scope="module")
def notched(tmp_path_factory):
    wd = tmp_path_factory.mktemp("notched_r15")
    return run_test("tension", {}, small=True, np_=1, keep=wd, range_=1.5, rate=0.1,
                    wpost=3e-4, notch=NOTCH)


def test_notched_crack_runs_between_the_notches(notched):
    s = scene_include(True, 1.5)
    log = read_breaklog(notched["dir"] + "/breaks.log")
    conc = log.columns["type"] == 1
    y = log.columns["y"][conc]
    near = np.abs(y - 0.5 * s["H"]) <= 3 * s["dmax"]
    print(f"notched small r15: {conc.sum()} concrete breaks, {near.mean():.2%} within 3 dmax "
          f"of the notch plane; G_F {notched['GF']:.1f} J/m^2 (f_m[7] {notched['GF_dissipated']:.1f}),"
          f" ft_net {notched['ft_net'] / 1e6:.3f} MPa, residual {notched['residual']:.4f}")
    assert conc.sum() >= 10
    assert SMALL_GF_NOTCHED * 0.85 < notched["GF"] < SMALL_GF_NOTCHED * 1.15
    assert near.mean() >= 0.9                     # one crack, at the notch
    assert notched["residual"] < 0.02             # through: the work is complete
    assert 0.3 * notched["GF"] < notched["GF_dissipated"] < notched["GF"]


BAD = [
    (dict(notch=0.5), "in.compression: notch = 0.5: the notch depth per side must be in [0, 0.5)"),
    (dict(notch=-0.1), "in.compression: notch = -0.1: the notch depth per side must be in [0, 0.5)"),
    (dict(notch=0.1, mode="compression"), "in.compression: notch = 0.1: a notch needs -var mode tension"),
    (dict(notch=0.1, packing="lattice"), "in.compression: notch = 0.1: a notch needs -var mode tension"),
    (dict(notch=0.1, notchw=-1e-3), "in.compression: notchw = -0.001: the notch width must be >= 0"),
    (dict(notch=0.1, notchw=1e-3), "notch.in: notchw = 0.001 m: the notch must be at least range x dmax"),
]


@pytest.mark.parametrize("variables,text", BAD, ids=[str(v) for v, _ in BAD])
def test_bad_notch_stops_the_deck(tmp_path, variables, text):
    var = dict(packing="random", range=1.5, small=1, mode="tension", sdir=SDIR)
    var.update(variables)
    run = mt.run_lammps(None, tmp_path, input_path=DECK, check=False, timeout=60, variables=var)
    msg = mt.error_message(run.stdout + "\n" + run.log)
    assert msg is not None and run.returncode != 0, run.stdout[-2000:]
    assert msg.startswith(f"ERROR: {text}"), msg
    assert "Loop time" not in run.log      # stopped before any run


def test_material_analysis_reports_the_notched_test(notched):
    # python3 -m mortar_analysis material reads the notch from the log: G_F
    # per ligament, no E and nu (the notch is in the fitted middle)
    from mortar_analysis import material
    from mortar_analysis.commands.material import report_lines
    m = material.measure(notched["dir"])
    s = scene_include(True, 1.5)
    assert m["ligament"] == pytest.approx((1 - 2 * NOTCH) * s["W"], rel=1e-9)
    assert m["GF"] == pytest.approx(notched["GF"], rel=1e-12)
    assert m["ft_net"] == pytest.approx(notched["ft_net"], rel=1e-12)
    assert "E" not in m and "nu" not in m
    assert report_lines(m)[1].split()[:2] == ["G_F", f"{m['GF']:.1f}"]
