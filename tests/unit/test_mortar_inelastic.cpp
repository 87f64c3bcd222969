// Unit tests of the inelastic bond laws (src_extension/law/mortar_inelastic.h)
// along load, unload and reload paths, against their closed forms.
#include "mortar_inelastic.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace mortar;

namespace {

// Work of the force along a monotonic path from 0 to `end` in n steps
// (trapezoid rule), driving the law through `force(d)`.
template <typename Force> double work_along(double end, int n, Force force)
{
  double work = 0.0, previous = force(0.0);
  for (int k = 1; k <= n; k++) {
    const double f = force(end * k / n);
    work += 0.5 * (f + previous) * end / n;
    previous = f;
  }
  return work;
}

}    // namespace

// ---- normal softening ------------------------------------------------------

TEST(NormalSoftening, PeakEnvelopeAndBreak)
{
  const NormalSoftening p{1000.0, 2.0, 0.01};    // d0 = 0.002, d_u = 0.01
  double dmax = 0.0;
  EXPECT_DOUBLE_EQ(softening_normal(p, 0.001, dmax).fn, 1.0);
  EXPECT_DOUBLE_EQ(softening_normal(p, 0.002, dmax).fn, 2.0);    // the peak
  EXPECT_NEAR(softening_normal(p, 0.006, dmax).fn, 2.0 * (0.01 - 0.006) / 0.008, 1e-12);
  EXPECT_FALSE(softening_normal(p, 0.0099, dmax).broken);
  const SofteningResult end = softening_normal(p, 0.01, dmax);
  EXPECT_TRUE(end.broken);
  EXPECT_NEAR(end.fn, 0.0, 1e-12);
}

TEST(NormalSoftening, WorkOfSeparationIsG)
{
  const NormalSoftening p{1000.0, 2.0, 0.01};
  double dmax = 0.0;
  const double work = work_along(0.01, 20000, [&](double d) { return softening_normal(p, d, dmax).fn; });
  EXPECT_NEAR(work, p.g, 0.01 * p.g);
  EXPECT_NEAR(work, p.g, 1e-6 * p.g);    // in fact to the quadrature error
}

TEST(NormalSoftening, SecantUnloadReloadAndClosure)
{
  const NormalSoftening p{1000.0, 2.0, 0.01};
  double dmax = 0.0;
  const double at = softening_normal(p, 0.006, dmax).fn;    // on the envelope
  EXPECT_NEAR(softening_normal(p, 0.003, dmax).fn, at * 0.5, 1e-12);    // secant to the origin
  EXPECT_NEAR(softening_normal(p, 0.0, dmax).fn, 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(softening_normal(p, -0.001, dmax).fn, -1.0);         // compression: kn
  EXPECT_NEAR(softening_normal(p, 0.006, dmax).fn, at, 1e-12);          // reload: same secant
  EXPECT_NEAR(softening_normal(p, 0.008, dmax).fn, softening_envelope(p, 0.008), 1e-12);
  EXPECT_DOUBLE_EQ(dmax, 0.008);
}

TEST(NormalSoftening, SmallestWorkOfSeparation)
{
  EXPECT_DOUBLE_EQ(smallest_work_of_separation(1000.0, 2.0), 0.002);    // d_u = d0
}

// ---- shear softening -------------------------------------------------------

TEST(ShearSoftening, TriangleUnderZeroNormalForce)
{
  const ShearSoftening p{500.0, 1.0, 0.5, 0.005};    // s0 = 0.002, total slip at zero: 0.01
  ShearState s;
  EXPECT_NEAR(softening_shear(p, -0.001, 0.0, s).fs, 0.5, 1e-12);       // elastic
  EXPECT_NEAR(softening_shear(p, -0.002, 0.0, s).fs, 1.0, 1e-12);       // the peak c
  // softening: linear in the total slip, to zero at 2 G / c = 0.01
  EXPECT_NEAR(softening_shear(p, -0.006, 0.0, s).fs, 1.0 * (0.01 - 0.006) / 0.008, 1e-12);
  EXPECT_FALSE(softening_shear(p, -0.0099, 0.0, s).broken);
  EXPECT_TRUE(softening_shear(p, -0.01001, 0.0, s).broken);
}

TEST(ShearSoftening, WorkIsGAndCompressionAddsFriction)
{
  const ShearSoftening p{500.0, 1.0, 0.5, 0.005};
  ShearState s;
  const double work =
      work_along(0.01, 20000, [&](double u) { return softening_shear(p, -u, 0.0, s).fs; });
  EXPECT_NEAR(work, p.g, 0.01 * p.g);
  ShearState t;
  // under compression N = -2 the capacity is c (1 - kappa/kappa_u) + mu |N|:
  // one step to the slip 0.01 flows back onto it
  const double fs = softening_shear(p, -0.01, -2.0, t).fs;
  EXPECT_GT(t.kappa, 0.0);
  EXPECT_NEAR(fs, 1.0 * (1.0 - t.kappa / 0.01) + 0.5 * 2.0, 1e-12);
  EXPECT_NEAR(t.kappa, (5.0 - 2.0) / (500.0 - 1.0 / 0.01), 1e-15);    // closed-form flow
}

TEST(ShearSoftening, ElasticUnloadingFromThePlasticSlip)
{
  const ShearSoftening p{500.0, 1.0, 0.5, 0.005};
  ShearState s;
  const double at = softening_shear(p, -0.005, 0.0, s).fs;
  const double sp = s.sp;
  EXPECT_NEAR(softening_shear(p, -0.004, 0.0, s).fs, at - 500.0 * 0.001, 1e-12);
  EXPECT_DOUBLE_EQ(s.sp, sp);
  EXPECT_NEAR(softening_shear(p, -0.005, 0.0, s).fs, at, 1e-12);    // reload on the same line
}

// ---- steel -----------------------------------------------------------------

TEST(Steel, YieldHardeningUnloadingBauschingerRupture)
{
  const Steel p{1000.0, 1.0, 0.1, 0.05};    // dy = 0.001, tangent slope 100
  SteelState s;
  const double r0 = 1.0;
  EXPECT_DOUBLE_EQ(steel_normal(p, 0.001, r0, s).fn, 1.0);
  EXPECT_NEAR(steel_normal(p, 0.011, r0, s).fn, 1.0 + 100.0 * 0.010, 1e-12);    // hardening
  EXPECT_NEAR(steel_normal(p, 0.010, r0, s).fn, 2.0 - 1000.0 * 0.001, 1e-12);   // elastic unload
  // reverse yield where the back force minus Fy is reached: 2 - 2 Fy = 0
  EXPECT_NEAR(steel_normal(p, 0.009, r0, s).fn, 0.0, 1e-12);
  EXPECT_NEAR(steel_normal(p, 0.008, r0, s).fn, 0.0 - 100.0 * 0.001, 1e-12);
  EXPECT_FALSE(steel_normal(p, 0.0499, r0, s).ruptured);
  EXPECT_TRUE(steel_normal(p, 0.05, r0, s).ruptured);
}

TEST(Steel, PerfectPlasticityWithoutHardening)
{
  const Steel p{1000.0, 1.0, 0.0, HUGE_VAL};
  SteelState s;
  EXPECT_DOUBLE_EQ(steel_normal(p, 0.01, 1.0, s).fn, 1.0);
  EXPECT_NEAR(s.dp, 0.009, 1e-15);
  EXPECT_DOUBLE_EQ(steel_normal(p, -0.01, 1.0, s).fn, -1.0);
}

// ---- bond-slip -------------------------------------------------------------

TEST(BondSlip, EnvelopeRisingPlateauDecayResidual)
{
  const BondSlip p{1e5, 10.0, 1.0, 2.0, 5.0, 4.0, 0.4};
  BondSlipState s;
  EXPECT_NEAR(bond_slip_shear(p, -0.5, s), 10.0 * std::pow(0.5, 0.4), 1e-9);    // rising
  EXPECT_NEAR(bond_slip_shear(p, -1.5, s), 10.0, 1e-9);                        // plateau
  EXPECT_NEAR(bond_slip_shear(p, -3.5, s), 10.0 - 6.0 * 1.5 / 3.0, 1e-9);      // decay
  EXPECT_NEAR(bond_slip_shear(p, -6.0, s), 4.0, 1e-9);                         // residual
}

TEST(BondSlip, ElasticUnloadingAndDamageKeptOnReversal)
{
  const BondSlip p{100.0, 10.0, 1.0, 2.0, 5.0, 4.0, 0.4};
  BondSlipState s;
  const double at = bond_slip_shear(p, -3.5, s);                 // in the decay: 7
  EXPECT_NEAR(bond_slip_shear(p, -3.4, s), at - 100.0 * 0.1, 1e-9);    // elastic with ks
  // the other way: the plateau is gone, the capacity is F(smax) = 7
  EXPECT_NEAR(bond_slip_shear(p, 3.5, s), -at, 1e-9);
  EXPECT_NEAR(bond_slip_shear(p, 3.45, s), -at + 100.0 * 0.05, 1e-9);    // unloading again
  EXPECT_NEAR(bond_slip_shear(p, 1.5, s), at, 1e-9);    // and the capacity the first way too
}
