"""tools/calibrate's adjustment rule (no LAMMPS run): each coefficient moves
the measured property towards its target by the scaling the model obeys."""
import math
import sys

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
