"""Compression test of the seed (Fig. 2) on the small random packing:
inputs/compression/in.compression -var packing random -var small 1.

What the seed reports and what is asserted (thresholds justified inline):
  * stage 1 is elastic: no spring breaks, and the stress grows linearly;
  * then cracks, a peak, and softening (the stress falls below half the
    peak: the deck's failure criterion);
  * the cracks are inclined rather than horizontal (a broken bond stands
    for the crack segment between its two discs, perpendicular to it).
Deterministic: fixed data file, fixed seed; 1 rank.
"""
import numpy as np
import pytest

import experiments_common as ec
import mortar_testlib as mt


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    wd = tmp_path_factory.mktemp("compression")
    r = ec.run_deck("compression", wd, np_=1, packing="random", estage=5e-5)
    return r


def test_elastic_stage_then_peak_then_softening(run):
    ss = mt.table(run.path("stress_strain.txt"))
    strain, stress, broken = ss[:, 0], ss[:, 1], ss[:, 2]
    ipk = int(np.argmax(stress))
    peak = stress[ipk]
    first = int(np.argmax(broken > 0))
    assert broken[0] == 0 and broken[-1] > 0
    # elastic stage: the first break comes only after the stress has reached
    # a good part of the peak (concrete is linear to ~30-50 % of fc; a
    # bonded packing whose bonds break at once would have no elastic stage)
    assert stress[first] > 0.3 * peak, (stress[first], peak)
    # ... and up to it the curve is a straight line through the origin
    # after the velocity ramp (R^2 of a linear fit > 0.995)
    lo = strain[first] * 0.25
    m = (strain > lo) & (np.arange(len(strain)) < first)
    assert m.sum() >= 5
    coef = np.polyfit(strain[m], stress[m], 1)
    res = stress[m] - np.polyval(coef, strain[m])
    r2 = 1 - np.sum(res ** 2) / np.sum((stress[m] - stress[m].mean()) ** 2)
    assert r2 > 0.995, r2
    # a peak inside the run, then softening: after the peak the stress falls
    # below half of it (the deck's failure criterion) at a larger strain; the
    # fragments, still pressed by the platens, may carry load again later
    # (residual friction), so the minimum after the peak is what counts
    assert 0 < ipk < len(stress) - 1
    post = stress[ipk:]
    assert post.min() < 0.5 * peak, (post.min(), peak)
    assert strain[ipk + int(np.argmin(post))] > strain[ipk]
    # the peak is of the order of the calibrated compressive strength of
    # concrete (docs/materials.md: ~13 MPa reached for the default specimen;
    # the small specimen is narrower and more confined by the platens)
    assert 6.0 < peak < 30.0, peak


def test_cracks_inclined_not_horizontal(run):
    b = ec.broken_bonds(run.dir)
    spec = b["type"] == 1
    crack = ec.crack_angle(b["angle"][spec])
    dev = np.minimum(crack, 180.0 - crack)          # angle of the crack segment from horizontal
    horizontal = np.mean(dev < 30.0)
    # isotropic breaking would give 1/3 of the segments within 30 deg of the
    # horizontal; require clearly fewer, i.e. most segments inclined
    assert len(dev) > 50
    assert horizontal < 0.25, horizontal
    assert np.mean(dev >= 30.0) > 0.75


def test_no_breaks_before_load(run):
    # gravity and the start of the platen motion break nothing: the first
    # break comes after the first tenth of the loading
    b = ec.broken_bonds(run.dir)
    assert b["step"].min() > 0.1 * b["step"].max()
