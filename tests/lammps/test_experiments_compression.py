"""Compression test of the seed (Fig. 2) on the small random packing of the
calibrated concrete: inputs/compression/in.compression -var packing random
-var range 1.5 -var small 1 (data.specimen.small.r15, calibrated.r15.in:
bonds that soften in tension and crush in compression, docs/materials.md).

What the seed reports, what the material promises, and what is asserted
(thresholds justified inline; measured on this run, 1 rank, 2026-12-22,
the session-7 concrete: peak 31.7 MPa at 2.75e-3, secant 0.54 E0, 0.84 x
peak at 1.1 x the peak strain, post-peak minimum 0.39 x peak, 184 breaks,
7 % of the crack segments within 30 deg of the horizontal; session 6's
concrete, 2026-12-21: first break at 0.91 x peak, E0 20.1 GPa, peak 31.7
MPa at 2.50e-3, secant 0.63 E0, 0.74 x peak at 1.1 x, 226 breaks, 12 %;
tools/bench/compression_numbers.py):
  * stage 1 is elastic: no spring breaks, and the curve starts with a
    straight line (the initial modulus E0);
  * the curve bends before the peak (the bonds crush one after the other),
    so the secant modulus at the peak is well below E0;
  * then cracks, a peak, and a softening branch: the stress comes down
    gradually (not the brittle drop to zero of the range-1.1 concrete) and
    later falls below half the peak (the deck's failure criterion);
  * the cracks are inclined rather than horizontal (a broken bond stands
    for the crack segment between its two discs, perpendicular to it).
Deterministic: fixed data file; 1 rank.
"""
import numpy as np
import pytest

import experiments_common as ec
import mortar_testlib as mt
from mortar_analysis.material import curve_metrics  # noqa: E402  (tools/ is on sys.path via mortar_testlib)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("compression")
    r = ec.run_deck("compression", wd, np_=1, packing="random", range=1.5, estage=5e-5)
    return r


@pytest.fixture(scope="module")
def curve(run):
    return mt.table(run.path("stress_strain.txt"))


def test_elastic_stage_then_bend_then_peak(curve):
    strain, stress, broken = curve[:, 0], curve[:, 1], curve[:, 2]
    m = curve_metrics(curve, 1.0, 1.0)
    ipk = int(np.argmax(stress))
    peak = stress[ipk]
    first = int(np.argmax(broken > 0))
    print(f"first break at {stress[first] / peak:.3f} x peak; E0 {m['E0'] / 1e9:.2f} GPa, peak "
          f"{peak:.2f} MPa at {m['strain_at_peak']:.3e}, secant {m['secant_ratio']:.3f} x E0")
    assert broken[0] == 0 and broken[-1] > 0
    # elastic stage: the first break comes only after the stress has reached
    # a good part of the peak (concrete is linear to ~30-50 % of fc; bonds
    # that broke at once would leave no elastic stage); measured 0.91
    assert stress[first] > 0.3 * peak, (stress[first], peak)
    # the initial modulus (slope between 0.05 and 0.3 x peak, as the
    # calibration measures it) is of the order of the concrete's E
    # (30 GPa from the disc displacements; the platen curve adds the
    # platen contacts and the small specimen is confined by the platens):
    # measured 20.1 GPa
    assert 12e9 < m["E0"] < 40e9, m["E0"]
    # the curve bends before the peak: secant at the peak / E0 (issue 12:
    # <= 0.7 on the default specimen, 0.56 there; measured 0.63 here; 0.95
    # without crushing, docs/materials.md), and the strain at the peak is
    # that of concrete (>= 1.5e-3, issue 12; measured 2.50e-3)
    assert m["secant_ratio"] < 0.8, m["secant_ratio"]
    assert m["strain_at_peak"] >= 1.5e-3, m["strain_at_peak"]
    # the peak is of the order of the calibrated compressive strength
    # (29.1 MPa on the default specimen, 31.7 MPa on this one: materials.md)
    assert 20.0 < peak < 45.0, peak


def test_softening_branch(curve):
    strain, stress = curve[:, 0], curve[:, 1]
    ipk = int(np.argmax(stress))
    peak, ep = stress[ipk], strain[ipk]
    assert 0 < ipk < len(stress) - 1                 # a peak inside the run
    post = slice(ipk, len(strain))
    s11 = float(np.interp(1.1 * ep, strain[post], stress[post]))
    print(f"stress at 1.1 x the peak strain {s11 / peak:.3f} x peak, post-peak minimum "
          f"{stress[post].min() / peak:.3f} x peak")
    # a softening branch, not a brittle drop: at 1.1 x the peak strain the
    # stress still holds half of the peak (measured 0.84; the brittle
    # range-1.1 concrete fell to 5 % within 0.02 x its peak strain)
    assert s11 > 0.5 * peak, (s11, peak)
    # ... and it does come down: the stress falls below half the peak (the
    # deck's failure criterion) at a larger strain (the deck loads up to
    # emax 6e-3 for it); measured 0.39 x peak.
    # The fragments, still pressed by the platens, may carry load again
    # (friction), so the minimum after the peak is what counts
    assert stress[post].min() < 0.5 * peak, (stress[post].min(), peak)


def test_cracks_inclined_not_horizontal(run):
    b = ec.broken_bonds(run.dir)
    spec = b["type"] == 1
    crack = ec.crack_angle(b["angle"][spec])
    dev = np.minimum(crack, 180.0 - crack)          # angle of the crack segment from horizontal
    horizontal = np.mean(dev < 30.0)
    print(f"{len(dev)} breaks, {100 * horizontal:.0f} % within 30 deg of the horizontal")
    # isotropic breaking would give 1/3 of the segments within 30 deg of the
    # horizontal; require clearly fewer, i.e. most segments inclined.
    # Measured 12 % (226 breaks). The brittle range-1.1 concrete gave 23 %
    # (the sudden burst at its peak broke bonds of every orientation); the
    # same range-1.5 packing without crushing 18 %: the cracks that grow
    # stably in the softening, crushing material follow the load
    assert len(dev) > 50
    assert horizontal < 0.25, horizontal
    assert np.mean(dev >= 30.0) > 0.75


def test_no_breaks_before_load(run):
    # gravity and the start of the platen motion break nothing: the first
    # break comes after the first tenth of the loading
    b = ec.broken_bonds(run.dir)
    assert b["step"].min() > 0.1 * b["step"].max()
