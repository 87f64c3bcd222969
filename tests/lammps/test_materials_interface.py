"""Virtual pull-out test of the steel-concrete interface (issue 12, part 2):
inputs/materials/virtual/in.pullout, a bar embedded over 5 discs in a fixed
block, the table's bond type 5 (MC2010 bond-slip), through tools/calibrate
(python3 -m calibrate interface).

Targets: fib MC2010 Table 6.1-1, good bond, pull-out: tau_max = 2.5
sqrt(fcm) = 14.36 MPa (fcm 33 MPa), plateau s1..s2 = 1..2 mm, linear decay
to tau_f = 0.4 tau_max at s3 = 10 mm; tolerances 10 % (docs/materials.md),
the residual 15 % (it is 10 % low, by the geometry below).
The systematic difference (the bond line turns with the slip: tangential
slip r0 asinh(s/r0) < s, axial share cos phi) is the closed form
virtual.pullout_geometric_tau, which the record must follow within 2 % of
tau_max (rms).
"""
import math

import numpy as np
import pytest

import mortar_testlib as mt  # noqa: F401  (tools/ on the path)
from calibrate import virtual


@pytest.fixture(scope="module")
def record(tmp_path_factory):
    wd = tmp_path_factory.mktemp("pullout")
    return virtual.main(["interface", "--keep", str(wd / "run"), "--record",
                         str(wd / "rec.json")])


def test_pullout_against_mc2010(record):
    m, t = record["measured"], record["target"]
    assert t["tau_max"] == pytest.approx(2.5e6 * math.sqrt(33.0))
    tol = virtual.TOL_INTERFACE
    assert m["tau_max"] == pytest.approx(t["tau_max"], rel=tol["tau_max"])
    assert m["tau_plateau"] == pytest.approx(t["tau_max"], rel=tol["tau_plateau"])
    # the peak lies on the plateau (s1..s2), not in the rising branch
    assert t["s1"] * 0.9 <= m["slip_at_peak"] <= t["s2"] * 1.05
    assert m["tau_mid_decay"] == pytest.approx(m["tau_mid_decay_target"], rel=tol["tau_mid_decay"])
    # the residual misses MC2010's by the geometry of the turned bond (-10 %,
    # the record's verdict says MISSED): below it, within 15 %, and within
    # 2 % of the geometric closed form
    assert 0.85 * t["tau_f"] < m["tau_f"] < t["tau_f"]
    assert m["tau_f"] == pytest.approx(m["geometric_tau_f"], rel=0.02)


def test_pullout_follows_disc_geometry_closed_form(record):
    m = record["measured"]
    assert m["geometric_rms_over_tau_max"] <= virtual.TOL_GEOMETRIC
    # slip is uniform over the short bar (rigid-bar pull-out)
    assert m["loaded_end_minus_mean_slip"] < 0.01 * record["target"]["s1"] * 10
    # the rising branch: at s1/10 the MC2010 stress is 10^-0.4 tau_max
    s, tau = np.array(record["curve"]["slip"]), np.array(record["curve"]["tau"])
    t = record["target"]
    assert np.interp(0.1 * t["s1"], s, tau) == pytest.approx(10 ** -0.4 * t["tau_max"], rel=0.03)


def test_pullout_scales_with_sqrt_fcm(tmp_path):
    rec = virtual.main(["interface", "--fcm", "50", "--keep", str(tmp_path / "run"), "--record",
                        str(tmp_path / "rec.json")])
    assert rec["measured"]["tau_max"] == pytest.approx(2.5e6 * math.sqrt(50.0), rel=0.02)
