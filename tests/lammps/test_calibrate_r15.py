"""Concrete at interaction range 1.5 with softening bonds (issue 12): the
r15 specimens and their material, on the small specimen (1 rank).

* the deck picks the data file and the calibration by -var range: range 1.1
  keeps data.specimen.small and the brittle calibrated.in (no gn/gs), range
  1.5 reads data.specimen.small.r15 and calibrated.r15.in, whose bond
  type 1 softens with G_n = kg_c gf_c dmean and G_s = kgs_c rII_c gf_c
  dmean (inputs/materials/materials.in, docs/materials.md);
* the direct tension test of tools/calibrate on the small r15 specimen:
  the tensile strength, the fracture energy (work of the platens per crack
  area) and the bonds' own dissipation f_m[7] inside documented bands;
* its compression test: the crushing bonds (bond_coeff crush) bend the
  curve before the peak (issue 12's secant bound and peak strain, fc/ft),
  which the same material without crushing does not.
"""
import re
import sys

import pytest

import experiments_common as ec
import mortar_testlib as mt

sys.path.insert(0, str(mt.ROOT / "tools"))
from calibrate.tests import run_test, scene_include  # noqa: E402


# the small r15 specimen with calibrated.r15.in, measured (tools/calibrate.tests.run_test, 1 rank, 0.1 /s)
SMALL_FT = 2.375e6     # Pa (default specimen: 2.58 MPa)
SMALL_GF = 120.5       # J/m^2, platen work per W of the unnotched test (default specimen: 316;
                       # a size effect of the spread damage, docs/materials.md)


def index_vars(path):
    return {m.group(1): float(m.group(2)) for m in re.finditer(
        r"^variable\s+(\w+)\s+index\s+([-+0-9.eE]+)\s", path.read_text(), re.M)}


@pytest.mark.parametrize("range_", [1.1, 1.5])
def test_range_picks_data_and_calibration(tmp_path, range_):
    # a few hundred steps of compression: enough for the set-up's printout
    run = ec.run_deck("compression", tmp_path, np_=1, packing="random", range=range_,
                      emax=2e-5, estage=1e-5, epost=1e-5)
    s = scene_include(True, range_)
    assert re.search(rf"^\s+{int(s['nbonds'])} bonds$", run.log, re.M)   # read_data: the right file
    soft = re.search(r"^materials: concrete softens: G_n ([-+0-9.eE]+) J/m per bond.*G_s ([-+0-9.eE]+) J/m",
                     run.log, re.M)
    if range_ == 1.1:
        assert soft is None and re.search(r"^materials: concrete Ft [0-9]", run.log, re.M)
        return
    assert soft, "range 1.5: bond type 1 must soften"
    mat = index_vars(mt.ROOT / "inputs" / "materials" / "materials.in")
    cal = index_vars(mt.ROOT / "inputs" / "materials" / "calibrated.r15.in")
    v = dict(mat, **cal)
    assert v["soft_c"] == 1
    assert float(soft.group(1)) == pytest.approx(v["kg_c"] * v["gf_c"] * s["dmean"], rel=1e-9)
    assert float(soft.group(2)) == pytest.approx(
        v["kgs_c"] * v["rII_c"] * v["gf_c"] * s["dmean"], rel=1e-9)


@pytest.fixture(scope="module")
def tension(tmp_path_factory):
    wd = tmp_path_factory.mktemp("tension_r15")
    return run_test("tension", {}, small=True, np_=1, keep=wd, range_=1.5, rate=0.1, wpost=3e-4)


def test_tension_strength_and_fracture_energy(tension):
    # bands: the small specimen with the coefficients calibrated on the
    # default one (docs/materials.md, "Concrete at interaction range 1.5":
    # small specimen ft and GF as measured there, +-15 %)
    t = tension
    print(f"small r15 tension: ft {t['peak_Pa'] / 1e6:.3f} MPa, GF {t['work']:.1f} J/m^2, "
          f"f_m[7]/W {t['dissipated']:.1f} J/m^2, residual {t['residual']:.4f}, "
          f"E {t['E'] / 1e9:.2f} GPa")
    assert SMALL_FT * 0.85 < t["peak_Pa"] < SMALL_FT * 1.15
    assert SMALL_GF * 0.85 < t["work"] < SMALL_GF * 1.15
    # the crack is through: the stress is back near 0 (the work is complete)
    assert t["residual"] < 0.02
    # the bonds dissipate part of the platens' work (the rest: dashpots,
    # contacts, kinetic energy of the pieces), never more
    assert 0.3 * t["work"] < t["dissipated"] < t["work"]


@pytest.fixture(scope="module")
def compression(tmp_path_factory):
    wd = tmp_path_factory.mktemp("compression_r15")
    return run_test("compression", {"epost": 2e-4}, small=True, np_=1, keep=wd, range_=1.5,
                    rate=0.1)


@pytest.fixture(scope="module")
def compression_without_crushing(tmp_path_factory):
    wd = tmp_path_factory.mktemp("compression_r15_nocrush")
    return run_test("compression", {"epost": 2e-4, "crush_c": 0}, small=True, np_=1, keep=wd,
                    range_=1.5, rate=0.1)


def test_crushing_bends_the_compression_curve(compression, compression_without_crushing, tension):
    # measured (1 rank, 0.1 /s): with crushing fc 31.7 MPa at 2.50e-3, secant
    # 0.63 E0; without: 33.6 MPa at 1.60e-3, secant 0.95 E0 (docs/materials.md)
    c, c0 = compression, compression_without_crushing
    print(f"small r15 compression: fc {c['peak_Pa'] / 1e6:.2f} MPa at {c['strain_at_peak']:.3e}, "
          f"secant {c['secant_ratio']:.3f}, post13 {c['post13']:.3f}; without crushing "
          f"{c0['peak_Pa'] / 1e6:.2f} MPa at {c0['strain_at_peak']:.3e}, secant "
          f"{c0['secant_ratio']:.3f}")
    assert c["secant_ratio"] <= 0.7                 # issue 12: the curve bends before the peak
    assert c0["secant_ratio"] >= 0.85               # ... because of the crushing
    assert c["strain_at_peak"] >= 1.5e-3            # issue 12
    assert c["strain_at_peak"] > 1.2 * c0["strain_at_peak"]
    assert c["peak_Pa"] / tension["peak_Pa"] >= 10.0    # fc/ft
