"""tools/calibrate's adjustment rule (no LAMMPS run): each coefficient moves
the measured property towards its target by the scaling the model obeys."""
import math
import sys

import numpy as np
import pytest

import mortar_testlib as mt

sys.path.insert(0, str(mt.ROOT / "tools"))
from calibrate.__main__ import k_for_nu, nu_affine, update  # noqa: E402

TGT = dict(E=27.5e9, nu=0.2, ft=2.5e6, fc=30e6)
COEF = dict(vp_c=4000.0, vs_c=2300.0, kt_c=1.0, cr_c=3.0, mu_c=0.3)


def meas(E, nu, ft, fc):
    return dict(E=E, nu=nu, ft=ft, fc=fc)


def test_nu_relation_inverse():
    for nu in (0.0, 0.1, 0.2, 0.3):
        assert nu_affine(k_for_nu(nu)) == pytest.approx(nu)


def test_first_update_scalings():
    m = meas(E=36.2e9, nu=0.242, ft=2.15e6, fc=12.9e6)
    new = update(COEF, m, TGT, history=[])
    # E ~ vp^2
    assert new["vp_c"] == pytest.approx(4000 * math.sqrt(27.5 / 36.2))
    # ft ~ kt
    assert new["kt_c"] == pytest.approx(2.5 / 2.15)
    # nu: the shifted lattice relation lands on the target
    k_new = (new["vs_c"] / new["vp_c"]) ** 2
    offset = 0.242 - nu_affine((2300 / 4000) ** 2)
    assert nu_affine(k_new) + offset == pytest.approx(0.2)
    # fc: scaled for the new kt, then the cohesion ratio takes the rest
    assert new["cr_c"] == pytest.approx(3.0 * 30e6 / (12.9e6 * new["kt_c"] / 1.0))


def test_cohesion_kept_when_fc_does_not_respond():
    h0 = dict(coef=dict(COEF), meas=meas(27e9, 0.2, 2.5e6, 14.0e6))
    c1 = dict(COEF, cr_c=6.0)
    m1 = meas(27e9, 0.2, 2.5e6, 14.1e6)          # doubling cr: fc +0.7 %
    new = update(c1, m1, TGT, history=[h0, dict(coef=c1, meas=m1)])
    assert new["cr_c"] == 6.0 and "note_cr" in new


def test_cohesion_secant_when_fc_responds():
    h0 = dict(coef=dict(COEF), meas=meas(27e9, 0.2, 2.5e6, 20e6))
    c1 = dict(COEF, cr_c=4.0)
    m1 = meas(27e9, 0.2, 2.5e6, 25e6)            # fc linear in cr: 5 MPa per unit
    new = update(c1, m1, TGT, history=[h0, dict(coef=c1, meas=m1)])
    assert new["cr_c"] == pytest.approx(5.0)


# --- interaction range 1.5, softening bonds (issue 12) -------------------
from calibrate.__main__ import SHAPE, TARGET_SOFT, verdict  # noqa: E402
from calibrate.tests import curve_metrics, scene_stem  # noqa: E402

SOFT = dict(COEF, kg_c=0.1, kgs_c=1.0, soft_c=1)


def soft_meas(**kw):
    m = dict(E=30e9, nu=0.2, ft=2.6e6, fc=30e6, GF=137.0, fc_ft=30 / 2.6,
             strain_at_peak=2e-3, secant_ratio=0.6, post13=0.6)
    m.update(kw)
    return m


def test_fracture_energy_factor_scales_with_gf():
    # GF ~ kg_c (the work of separation of the bonds a crack cuts)
    new = update(SOFT, soft_meas(GF=274.0), TARGET_SOFT, history=[])
    assert new["kg_c"] == pytest.approx(0.05)
    assert new["kgs_c"] == 1.0                                  # never adjusted


def test_fracture_energy_factor_secant_through_the_last_other_kg():
    # the notched test's G_F is affine in kg_c (part of the platens' work goes
    # to dashpots and to bonds beside the crack): GF = 100 + 1600 kg_c; the
    # secant through two iterations lands on the target, the proportional
    # rule would not
    def gf(kg):
        return 100.0 + 1600.0 * kg
    c0, c1 = dict(SOFT, kg_c=0.05), dict(SOFT, kg_c=0.042)
    hist = [dict(coef=c0, meas=soft_meas(GF=gf(0.05))), dict(coef=c1, meas=soft_meas(GF=gf(0.042)))]
    new = update(c1, soft_meas(GF=gf(0.042)), TARGET_SOFT, history=hist)
    assert gf(new["kg_c"]) == pytest.approx(TARGET_SOFT["GF"], rel=1e-12)
    # a step of more than a factor 2 is cut to it
    far = update(c1, soft_meas(GF=1000.0), TARGET_SOFT, history=[])
    assert far["kg_c"] == pytest.approx(0.5 * 0.042)


def test_crushing_force_lowered_while_the_curve_is_too_straight():
    crushing = dict(SOFT, crush_c=6.0, crs_c=0.23)
    new = update(crushing, soft_meas(secant_ratio=0.95, post13=0.1), TARGET_SOFT, history=[])
    assert new["crush_c"] == pytest.approx(6.0 * 0.85) and "note_crush" in new
    assert new["crs_c"] == 0.23 and new["kgs_c"] == 1.0     # the other shape coefficients kept
    # the curve bends enough (secant <= 0.7): crush_c kept; without crushing nothing to lower
    kept = update(crushing, soft_meas(secant_ratio=0.7), TARGET_SOFT, history=[])
    assert kept["crush_c"] == 6.0 and "note_crush" not in kept
    off = update(dict(crushing, crush_c=0.0), soft_meas(secant_ratio=0.95), TARGET_SOFT, history=[])
    assert off["crush_c"] == 0.0 and "note_crush" not in off


def test_verdict_bands_of_issue_12():
    v = verdict(soft_meas(E=33.5e9, nu=0.21, ft=2.85e6, GF=100.0, fc_ft=9.9,
                          strain_at_peak=1.5e-3, secant_ratio=0.71, post13=0.5), TARGET_SOFT)
    assert {k: ok for k, (_, _, ok) in v.items()} == dict(
        E=False, nu=True, ft=False, GF=False, fc_ft=False, strain_at_peak=True,
        secant_ratio=False, post13=True)
    assert set(SHAPE) <= set(v)


def test_curve_metrics_on_a_closed_form_curve():
    # linear to the peak 3 MPa at 1e-3 (E0 3 GPa), then linear softening to 0
    # at 3e-3: post13 = 1 - 0.3e-3/2e-3 = 0.85, secant ratio 1, and the work
    # per crack area H x area under the curve = 0.1 m x 3e6 Pa x 3e-3 / 2
    e = np.linspace(0, 3e-3, 3001)
    s = np.where(e <= 1e-3, 3.0 * e / 1e-3, 3.0 * (3e-3 - e) / 2e-3)
    z = np.zeros_like(e)
    m = curve_metrics(np.column_stack([e, s, z, z, z, 0.1 * e]), H=0.1, W=0.05)
    assert m["peak_Pa"] == pytest.approx(3e6) and m["strain_at_peak"] == pytest.approx(1e-3)
    assert m["E0"] == pytest.approx(3e9, rel=1e-6)
    assert m["secant_ratio"] == pytest.approx(1.0, rel=1e-6)
    assert m["post13"] == pytest.approx(0.85, rel=1e-4)
    assert m["work"] == pytest.approx(0.1 * 3e6 * 3e-3 / 2, rel=1e-5)
    assert m["residual"] == pytest.approx(0.0, abs=1e-9)
    assert m["dissipated"] == pytest.approx(0.1 * 3e-3 / 0.05)


def test_scene_stems():
    assert scene_stem(False, 1.1) == "specimen"
    assert scene_stem(True, 1.1) == "specimen.small"
    assert scene_stem(False, 1.5) == "specimen.r15"
    assert scene_stem(True, 1.5) == "specimen.small.r15"
    for stem in ("specimen.r15", "specimen.small.r15"):
        assert (mt.ROOT / "inputs" / "compression" / f"data.{stem}").exists()
