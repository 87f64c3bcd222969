"""Virtual tests of the masonry bed joint (issue 12, part 2): the couplet of
inputs/materials/virtual/in.couplet (tools/scenes build couplet) in direct
tension and direct shear, joint bonds of the table (type 2) and, for the
blocks' own strength, joint bonds made concrete bonds (-var joint 0).

What must hold (docs/materials.md, "Masonry joints: target against
reached"): the joint couplet fails in the joint, all of its bonds and no
concrete bond; its strength is below the closed-form upper bound n_j Ft_j/W
(every joint bond at its limit at once); the ratio of the joint's tensile
strength to the blocks' is the bond-level ratio ft_j/ft_c = 0.32 within
30 % (measured +24 %: the blocks' failure is a crack through a random
packing, the joint's a straight line of bonds); the shear strength grows
with the precompression (a Mohr-Coulomb friction between 0.3 and 1.2).
The absolute strengths miss the table's targets (ft_j +62 %): a size effect
of kt_c (calibrated on 2-4 mm discs), recorded, not hidden.
"""
import re

import pytest

import mortar_testlib as mt  # noqa: F401  (tools/ on the path)
from calibrate import virtual


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    wd = tmp_path_factory.mktemp("couplet")
    out = {}
    for name, mode, sigma, joint in (("tj", "tension", 0.0, 1), ("tb", "tension", 0.0, 0),
                                     ("s1", "shear", 0.2e6, 1), ("s3", "shear", 1.0e6, 1)):
        out[name] = virtual._couplet(wd / name, mode, sigma, joint, 1)
    return out


def joint_bond_force():
    kt = virtual.calibrated_value("kt_c")
    dmean = float(re.search(r"s_dmean equal (\S+)",
                            (virtual.VDIR / "couplet.scene.in").read_text()).group(1))
    return kt * dmean * virtual.table_value("ft_j")


def test_couplet_fails_in_the_joint(runs):
    nj = int(re.search(r"bonds_type2\": (\d+)", (virtual.VDIR / "data.couplet").read_text())
             .group(1))
    tj = runs["tj"]
    assert tj["broken_joint"] == nj and tj["broken_concrete"] == 0
    W = 0.5
    assert tj["peak"] < nj * joint_bond_force() / W
    # the blocks break in concrete (their 'joint' is concrete-strong)
    assert runs["tb"]["broken_concrete"] > runs["tb"]["broken_joint"]


def test_joint_to_block_strength_ratio(runs):
    ratio = runs["tj"]["peak"] / runs["tb"]["peak"]
    target = virtual.table_value("ft_j") / virtual.table_value("ft_c")
    assert ratio == pytest.approx(target, rel=0.30)
    assert ratio < 0.5


def test_joint_shear_grows_with_precompression(runs):
    s1, s3 = runs["s1"], runs["s3"]
    c, mu = virtual.mohr_coulomb([0.2e6, 1.0e6], [s1["peak"], s3["peak"]])
    assert 0.3 <= mu <= 1.2, mu
    # the shear strength at no load (cohesion) exceeds the tensile strength
    # (bond cohesion = bond tension in the table, fv_j = ft_j, plus friction)
    assert c > runs["tj"]["peak"]
    # the precompression was held during the shear
    assert s3["sigma_mean"] == pytest.approx(1.0e6, rel=0.02)
