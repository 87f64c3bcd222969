// Unit tests of the inelastic bond laws (src_extension/law/mortar_inelastic.h)
// along load, unload and reload paths, against their closed forms.
#include "mortar_inelastic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <vector>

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

// ---- bilinear normal softening (knee R, kneeopen X) -----------------------

namespace {
// kn 1000, Ft 2, G 0.01: d0 = 0.002, W = G - Ft d0/2 = 0.008; with the MC2010
// shape R = X = 0.2 the branch is 2 W / (Ft (R + X)) = 0.02 long: the knee
// (0.4) at d = 0.002 + 0.2 x 0.02 = 0.006, the end at du = 0.022
const NormalSoftening kBilinear{1000.0, 2.0, 0.01, 0.2, 0.2};
}    // namespace

TEST(BilinearSoftening, ThreePointsOfTheEnvelope)
{
  const NormalSoftening &p = kBilinear;
  const SofteningConstants c = softening_constants(p);
  EXPECT_NEAR(c.dk, 0.006, 1e-15);
  EXPECT_NEAR(c.du, 0.022, 1e-15);
  EXPECT_DOUBLE_EQ(softening_envelope(p, 0.002), 2.0);                   // the peak
  EXPECT_NEAR(softening_envelope(p, 0.006), 0.4, 1e-12);                 // the knee
  EXPECT_NEAR(softening_envelope(p, 0.004), 2.0 - 1.6 * 0.5, 1e-12);      // first segment
  EXPECT_NEAR(softening_envelope(p, 0.014), 0.4 * (0.022 - 0.014) / 0.016, 1e-12);    // tail
  EXPECT_EQ(softening_envelope(p, 0.022), 0.0);
  double dmax = 0.0;
  EXPECT_FALSE(softening_normal(p, 0.0219, dmax).broken);
  EXPECT_TRUE(softening_normal(p, 0.022, dmax).broken);
}

TEST(BilinearSoftening, WorkOfSeparationIsGAndDissipationTheAreaLessTheSecantEnergy)
{
  const NormalSoftening &p = kBilinear;
  double dmax = 0.0;
  const double work = work_along(0.022, 44000, [&](double d) { return softening_normal(p, d, dmax).fn; });
  EXPECT_NEAR(work, p.g, 1e-6 * p.g);
  // at every opening: dissipated = work to there - F d / 2 (the secant's store)
  for (double end : {0.003, 0.006, 0.0065, 0.01, 0.02}) {
    double dm = 0.0;
    const double w = work_along(end, 20000, [&](double d) { return softening_normal(p, d, dm).fn; });
    const double stored = 0.5 * softening_envelope(p, end) * end;
    EXPECT_NEAR(softening_normal_dissipation(p, end), w - stored, 1e-7 * p.g) << end;
  }
}

TEST(BilinearSoftening, KneeAndLinearLawAgreeWhereTheyShouldAndOnlyThere)
{
  // the knee on the straight line (R + X = 1, which bond_coeff refuses as
  // the linear law) gives the linear envelope to round-off
  const NormalSoftening linear{1000.0, 2.0, 0.01};
  const NormalSoftening on_line{1000.0, 2.0, 0.01, 0.4, 0.6};
  for (double d : {0.001, 0.002, 0.003, 0.005, 0.008, 0.0099})
    EXPECT_NEAR(softening_envelope(on_line, d), softening_envelope(linear, d), 1e-12) << d;
  // without a knee the constants are the linear law's, bit for bit
  const SofteningConstants c = softening_constants(linear);
  EXPECT_EQ(c.du, 2.0 * 0.01 / 2.0);
  EXPECT_EQ(c.slope, 2.0 / (c.du - 0.002));
  EXPECT_EQ(c.steep, c.slope);
  EXPECT_EQ(c.dk, c.du);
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
  EXPECT_NEAR(steel_normal(p, 0.01, 1.0, s).fn, 1.0, 1e-12);
  EXPECT_NEAR(s.dp, 0.009, 1e-15);
  EXPECT_NEAR(steel_normal(p, -0.01, 1.0, s).fn, -1.0, 1e-12);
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

// ---- crushing ----------------------------------------------------------------

TEST(Crushing, ElasticHardeningUnloadingAndReloading)
{
  const Crushing p{1000.0, 5.0, 0.2};    // dc = Fc/kn = 0.005; tangent 200, H = 250
  double q = 0.0;
  // elastic up to Fc
  EXPECT_EQ(crushing_flow(p, -0.005, q).dq, 0.0);
  EXPECT_EQ(q, 0.0);
  // on the hardening line: |f| = Fc + h kn (|d| - dc)
  for (double d : {-0.006, -0.01, -0.02}) {
    crushing_flow(p, d, q);
    EXPECT_NEAR(-1000.0 * (d + q), 5.0 + 200.0 * (-d - 0.005), 1e-9) << d;
  }
  const double q_end = q;    // (|d| - dc) (1 - h): 0.012
  EXPECT_NEAR(q_end, 0.015 * 0.8, 1e-12);
  // unloading is elastic from the shortened length; so is reloading up to the
  // hardened capacity Fc + H q
  for (double d : {-0.015, -0.005, 0.0, -0.01})
    EXPECT_EQ(crushing_flow(p, d, q).dq, 0.0) << d;
  EXPECT_EQ(q, q_end);
  crushing_flow(p, -0.021, q);
  EXPECT_NEAR(-1000.0 * (-0.021 + q), 5.0 + 200.0 * (0.021 - 0.005), 1e-9);
  // flow = false: the trial state
  double q2 = q;
  EXPECT_EQ(crushing_flow(p, -0.05, q2, false).dq, 0.0);
  EXPECT_EQ(q2, q);
}

TEST(Crushing, PerfectPlasticityAndPlasticWork)
{
  const Crushing p{1000.0, 5.0, 0.0};
  double q = 0.0, dissipated = 0.0;
  for (int n = 1; n <= 1000; n++) dissipated += crushing_flow(p, -0.02 * n / 1000, q).dissipated;
  EXPECT_NEAR(q, 0.015, 1e-12);                   // |d| - Fc/kn
  EXPECT_NEAR(dissipated, 5.0 * 0.015, 1e-12);    // Fc q
  const Crushing hard{1000.0, 5.0, 0.2};
  double qh = 0.0, wh = 0.0;
  for (int n = 1; n <= 1000; n++) wh += crushing_flow(hard, -0.02 * n / 1000, qh).dissipated;
  // int_0^q (Fc + H q') dq' = Fc q + H q^2 / 2, exact step by step
  EXPECT_NEAR(wh, 5.0 * qh + 0.5 * hardening_modulus(1000.0, 0.2) * qh * qh, 1e-12);
}

// ---- one bond under its laws (evaluate_inelastic) ---------------------------

namespace {

// Work done on the spring along a path of deformations (trapezoid rule),
// compared with what the law stores plus what it says it dissipated. The
// tangential force is the force on j along t, fs = -ks us: the work done
// on the spring is -fs dus (sign = -1), the normal one +fn dd.
struct Balance {
  double work = 0.0, dissipated = 0.0, energy = 0.0;
};

template <typename Step>
Balance balance_along(const std::vector<double> &path, Step step, double sign = 1.0)
{
  Balance b;
  double previous_force = 0.0, previous = path.front();
  for (double x : path) {
    const LawPart part = step(x);
    b.work += sign * 0.5 * (part.force + previous_force) * (x - previous);
    b.dissipated += part.dissipated;
    b.energy = part.energy;
    previous_force = part.force;
    previous = x;
  }
  return b;
}

// A path 0 -> a -> b -> c in n steps per leg.
std::vector<double> legs(std::initializer_list<double> ends, int n)
{
  std::vector<double> path{0.0};
  for (double end : ends) {
    const double start = path.back();
    for (int k = 1; k <= n; k++) path.push_back(start + (end - start) * k / n);
  }
  return path;
}

}    // namespace

TEST(Laws, BrittleStepIsBitIdenticalToTheSeedLaw)
{
  const Springs k{1200.0, 700.0, 3.0, 2.0};
  const Strength s{5.0, 4.0, 0.3};
  const Laws brittle;
  for (int n = 0; n < 200; n++) {
    const Kinematics q{1.0 + 0.01 * std::sin(n), 0.02 * std::cos(3.0 * n), 0.3 * std::sin(7.0 * n),
                       -0.2 * std::cos(n), 0.5 * std::sin(2.0 * n), -0.4, 0.5, 0.5};
    State a{0.999, 1e-3 * std::sin(5.0 * n)}, b = a;
    InelasticState h;
    double dissipated = -1.0;
    const Result ra = evaluate_at<true>(q, 0.5, a, k, s, 1e-3);
    const Result rb = evaluate_inelastic<true>(q, 0.5, b, h, k, s, brittle, 1e-3);
    dissipated = rb.dissipated;
    EXPECT_EQ(ra.fx, rb.fx);
    EXPECT_EQ(ra.fy, rb.fy);
    EXPECT_EQ(ra.ti, rb.ti);
    EXPECT_EQ(ra.tj, rb.tj);
    EXPECT_EQ(ra.energy, rb.energy);
    EXPECT_EQ(static_cast<int>(ra.failure), static_cast<int>(rb.failure));
    EXPECT_EQ(a.us, b.us);
    double stored[kInelasticValues];
    store_inelastic(h, stored);
    EXPECT_FALSE(inelastic_state_set(stored));
    EXPECT_EQ(dissipated, ra.failure == Failure::none ? 0.0 : ra.energy);
  }
}

TEST(Laws, NormalSofteningBalanceAndSeparation)
{
  Laws laws;
  laws.normal = NormalLaw::softening;
  laws.gn = 0.01;
  const Springs k{1000.0, 500.0, 0.0, 0.0};
  const Strength s{2.0, kInfinity, 0.0};
  InelasticState h;
  // load into softening, unload into compression, reload to separation
  const Balance b = balance_along(legs({0.006, -0.001, 0.0101}, 4000), [&](double d) {
    return normal_part(laws, k, s, d, 1.0, h);
  });
  EXPECT_NEAR(b.dissipated, laws.gn, 1e-12);    // all of G once separated
  EXPECT_NEAR(b.work, b.energy + b.dissipated, 1e-6 * laws.gn);
  EXPECT_TRUE(normal_part(laws, k, s, 0.0101, 1.0, h).broken);
}

TEST(Laws, BilinearSofteningBalanceUnloadAndSeparation)
{
  Laws laws;
  laws.normal = NormalLaw::softening;
  laws.gn = 0.01;
  laws.knee = 0.2;
  laws.knee_open = 0.2;
  const Springs k{1000.0, 500.0, 0.0, 0.0};
  const Strength s{2.0, kInfinity, 0.0};
  InelasticState h;
  // load before the knee, unload into compression, reload beyond it,
  // unload, reload to separation
  const Balance b = balance_along(legs({0.005, -0.001, 0.012, 0.0, 0.0221}, 4000), [&](double d) {
    return normal_part(laws, k, s, d, 1.0, h);
  });
  EXPECT_NEAR(b.dissipated, laws.gn, 1e-12);
  EXPECT_NEAR(b.work, b.energy + b.dissipated, 1e-6 * laws.gn);
  EXPECT_TRUE(normal_part(laws, k, s, 0.0221, 1.0, h).broken);
  // the secant after the knee: F(0.006) = 0.4 reached, half of it at half the opening
  InelasticState at;
  EXPECT_NEAR(normal_part(laws, k, s, 0.006, 1.0, at).force, 0.4, 1e-12);
  EXPECT_NEAR(normal_part(laws, k, s, 0.003, 1.0, at).force, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(normal_part(laws, k, s, -0.001, 1.0, at).force, -1.0);    // closure: kn
}

TEST(Laws, CrushingThenCrackingFromTheShortenedLength)
{
  Laws laws;
  laws.normal = NormalLaw::crushing;
  laws.gn = 0.01;
  laws.crush = 5.0;
  laws.crush_slope = 0.2;
  const Springs k{1000.0, 500.0, 0.0, 0.0};
  const Strength s{2.0, kInfinity, 0.0};
  InelasticState h;
  // crush, open into softening (d + q = 0.006), crush further, unload
  const Balance b = balance_along(legs({-0.02, -0.006, -0.03, -0.024}, 4000), [&](double d) {
    return normal_part(laws, k, s, d, 1.0, h);
  });
  EXPECT_NEAR(b.work, b.energy + b.dissipated, 1e-6 * b.work);
  EXPECT_NEAR(h.normal_b, 0.025 * 0.8, 1e-12);    // (0.03 - dc) (1 - h)
  EXPECT_NEAR(h.normal_a, 0.006, 1e-12);           // the opening reached, from the crushed length
  // a bond crushed once (q = 0.012): the softening law at d + q, with its
  // peak Ft at d = d0 - q and the separation at du - q
  InelasticState once;
  normal_part(laws, k, s, -0.02, 1.0, once);
  const double q = once.normal_b;
  EXPECT_NEAR(q, 0.012, 1e-12);
  InelasticState at = once;
  EXPECT_NEAR(normal_part(laws, k, s, 0.002 - q, 1.0, at).force, 2.0, 1e-9);
  EXPECT_FALSE(normal_part(laws, k, s, 0.0099 - q, 1.0, at).broken);
  EXPECT_TRUE(normal_part(laws, k, s, 0.0101 - q, 1.0, at).broken);
  // without crush the same keywords are the softening law, bit for bit
  Laws soft = laws;
  soft.normal = NormalLaw::softening;
  Laws unlimited = laws;
  unlimited.crush = kInfinity;
  for (double d : {-0.05, -0.001, 0.0, 0.001, 0.004, 0.02}) {
    InelasticState ha, hb;
    const LawPart a = normal_part(soft, k, s, d, 1.0, ha);
    const LawPart c = normal_part(unlimited, k, s, d, 1.0, hb);
    EXPECT_EQ(a.force, c.force) << d;
    EXPECT_EQ(a.energy, c.energy) << d;
    EXPECT_EQ(a.dissipated, c.dissipated) << d;
    EXPECT_EQ(hb.normal_b, 0.0) << d;
  }
}

TEST(Laws, SteelBalanceOverACycle)
{
  Laws laws;
  laws.normal = NormalLaw::steel;
  laws.fy = 1.0;
  laws.harden = 0.1;
  laws.rupture = 0.05;
  const Springs k{1000.0, 500.0, 0.0, 0.0};
  const Strength s;
  InelasticState h;
  const Balance b = balance_along(legs({0.011, -0.004, 0.02}, 4000), [&](double d) {
    return normal_part(laws, k, s, d, 1.0, h);
  });
  EXPECT_GT(b.dissipated, 0.0);
  EXPECT_NEAR(b.work, b.energy + b.dissipated, 1e-6 * b.work);
  // the plastic elongation at the end: on the hardening line f = Fy + H dp
  const double f = normal_part(laws, k, s, 0.02, 1.0, h).force;
  EXPECT_NEAR(f, 1000.0 * (0.02 - h.normal_a), 1e-12);
  EXPECT_NEAR(f - h.normal_b, 1.0, 1e-9);    // on the yield surface
}

TEST(Laws, ShearSofteningBalanceUnderCompression)
{
  Laws laws;
  laws.shear = ShearLaw::softening;
  laws.gs = 0.005;
  const Springs k{1000.0, 500.0, 0.0, 0.0};
  const Strength s{kInfinity, 1.0, 0.5};
  InelasticState h;
  const double fn = -0.6;    // compression: capacity c_now + 0.3
  const Balance b = balance_along(legs({-0.006, -0.002, -0.012}, 4000), [&](double u) {
    return shear_part(laws, k, s, u, fn, h);
  }, -1.0);
  EXPECT_NEAR(b.work, b.energy + b.dissipated, 1e-6 * b.work);
  EXPECT_GT(b.dissipated, laws.gs);    // friction adds to the cohesion's G
}

TEST(Laws, BondSlipBalanceConvergesAtFirstOrder)
{
  Laws laws;
  laws.shear = ShearLaw::bond_slip;
  laws.slip = BondSlip{0.0, 10.0, 1.0, 2.0, 5.0, 4.0, 0.4};
  const Springs k{1000.0, 100.0, 0.0, 0.0};
  const Strength s;
  double error[2];
  for (int pass = 0; pass < 2; pass++) {
    InelasticState h;
    const Balance b = balance_along(legs({-3.5, -3.0, -6.0}, 2000 * (1 + pass)), [&](double u) {
      return shear_part(laws, k, s, u, 0.0, h);
    }, -1.0);
    error[pass] = std::fabs(b.work - b.energy - b.dissipated) / b.work;
  }
  EXPECT_LT(error[0], 2e-3);
  EXPECT_NEAR(error[1] / error[0], 0.5, 0.1);    // halves with the step
}

TEST(Laws, SteelRupturesAtItsStrainAndCountsAsTension)
{
  Laws laws;
  laws.normal = NormalLaw::steel;
  laws.fy = 1.0;
  laws.rupture = 0.05;
  const Springs k{1000.0, 500.0, 0.0, 0.0};
  const Strength s;
  InelasticState h;
  const Kinematics q{2.0 * 1.0499, 0.0, 0, 0, 0, 0, 0.5, 0.5};
  State st{2.0, 0.0};
  double dissipated = 0.0;
  Result r = evaluate_inelastic<false>(q, 0.5, st, h, k, s, laws, 0.0);
  EXPECT_EQ(static_cast<int>(r.failure), static_cast<int>(Failure::none));
  EXPECT_NEAR(r.fn_elastic, 1.0, 1e-12);
  const Kinematics q2{2.0 * 1.05, 0.0, 0, 0, 0, 0, 0.5, 0.5};
  r = evaluate_inelastic<false>(q2, 0.5, st, h, k, s, laws, 0.0);
  dissipated = r.dissipated;
  EXPECT_EQ(static_cast<int>(r.failure), static_cast<int>(Failure::tension));
  EXPECT_EQ(r.fx, 0.0);
  EXPECT_NEAR(dissipated, r.energy + 1.0 * (2.0 * 0.05 - 2.0 * 0.0499), 1e-12);
}

// The force loops' elastic pre-pass (law_step's ELASTIC) must give the full
// step's results bit for bit whenever it reports the bond elastic (a bond
// with no history), and must report a bond that yields, softens, slips or
// passes the peak as not elastic.
template <NormalLaw N, ShearLaw S> void check_elastic_lane(const Laws &laws)
{
  const Springs k{100.0, 33.0, 0.0, 0.0};
  const Strength s{10.0, 10.0, 0.5};
  int elastic_seen = 0, inelastic_seen = 0;
  for (int n = 0; n < 4000; n++) {
    // openings and slips from well inside to well beyond the elastic range
    const double scale = 1e-4 * std::pow(1.004, n);
    const Kinematics q{1.0 + scale * std::sin(0.7 * n), scale * std::cos(1.3 * n),
                       0.3 * std::sin(7.0 * n), -0.2 * std::cos(n), 0.5 * std::sin(2.0 * n),
                       -0.4, 0.5, 0.5};
    State a{1.0, scale * std::sin(5.0 * n)}, b = a;
    InelasticState ha, hb;
    LaneFlag elastic = -1;
    const LawStep full = law_step<false, N, S>(q, 0.5, a, ha, k, s, laws, 1e-3);
    const LawStep fast = law_step<false, N, S, true, true>(q, 0.5, b, hb, k, s, laws, 1e-3, &elastic);
    double stored[kInelasticValues];
    store_inelastic(ha, stored);
    const bool changed = inelastic_state_set(stored);
    if (!elastic) {
      inelastic_seen++;
      continue;
    }
    elastic_seen++;
    EXPECT_FALSE(changed) << n;    // an elastic step leaves no history
    EXPECT_EQ(full.fn, fast.fn) << n;
    EXPECT_EQ(full.fs, fast.fs) << n;
    EXPECT_EQ(full.fn_elastic, fast.fn_elastic) << n;
    EXPECT_EQ(full.fs_elastic, fast.fs_elastic) << n;
    EXPECT_EQ(full.energy, fast.energy) << n;
    EXPECT_EQ(full.dissipated, fast.dissipated) << n;
    EXPECT_EQ(full.failure, fast.failure) << n;
    EXPECT_EQ(a.us, b.us) << n;
  }
  EXPECT_GT(elastic_seen, 100);
  EXPECT_GT(inelastic_seen, 100);
}

Laws both_with(Laws laws)
{
  laws.shear = ShearLaw::softening;
  laws.gs = 10.0;
  return laws;
}

TEST(Laws, ElasticLaneIsTheFullStepWhileElastic)
{
  Laws soft;
  soft.normal = NormalLaw::softening;
  soft.gn = 10.0;
  check_elastic_lane<NormalLaw::softening, ShearLaw::brittle>(soft);
  Laws shear;
  shear.shear = ShearLaw::softening;
  shear.gs = 10.0;
  check_elastic_lane<NormalLaw::brittle, ShearLaw::softening>(shear);
  Laws both = soft;
  both.shear = ShearLaw::softening;
  both.gs = 10.0;
  check_elastic_lane<NormalLaw::softening, ShearLaw::softening>(both);
  Laws steel;
  steel.normal = NormalLaw::steel;
  steel.fy = 10.0;
  steel.harden = 0.05;
  check_elastic_lane<NormalLaw::steel, ShearLaw::brittle>(steel);
  Laws crush = soft;
  crush.normal = NormalLaw::crushing;
  crush.crush = 30.0;
  crush.crush_slope = 0.1;
  check_elastic_lane<NormalLaw::crushing, ShearLaw::brittle>(crush);
  check_elastic_lane<NormalLaw::crushing, ShearLaw::softening>(both_with(crush));
  Laws knee = crush;
  knee.knee = 0.2;
  knee.knee_open = 0.2;
  check_elastic_lane<NormalLaw::crushing, ShearLaw::brittle>(knee);
  knee.normal = NormalLaw::softening;
  check_elastic_lane<NormalLaw::softening, ShearLaw::softening>(both_with(knee));
  Laws slip;
  slip.shear = ShearLaw::bond_slip;
  slip.slip = BondSlip{0.0, 10.0, 0.1, 0.2, 0.5, 4.0, 0.4};
  check_elastic_lane<NormalLaw::brittle, ShearLaw::bond_slip>(slip);
}
