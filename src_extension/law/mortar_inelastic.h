// Inelastic laws of one mortar bond (issue 11), engine-independent: what
// the bond's springs do beyond the seed's brittle limit. Each law is a
// function of the spring's deformation and a few history values, checked
// alone against its closed form (tests/unit/test_mortar_inelastic.cpp)
// before any engine uses it.
//
// Sign conventions as in mortar_law.h: normal opening d = r - r0 (> 0
// tension), normal force fn > 0 in tension; tangential slip us and force
// fs = -ks (us - plastic slip) (the force on j along t).
//
// Units: any consistent set: forces [force], openings and slips
// [distance], stiffnesses [force/distance], works of separation G
// [force x distance].
#ifndef MORTAR_INELASTIC_H
#define MORTAR_INELASTIC_H

#include "mortar_law.h"

#include <cmath>
#include <type_traits>

namespace mortar {

// ---------------------------------------------------------------------------
// 1. Normal softening (bond_coeff ... tension Ft gn G).
//
// Linear up to Ft at the opening d0 = Ft/kn, then a linear envelope down to
// zero at d_u = 2 G / Ft, so that the whole work of separation is
//   int_0^d_u F dd = Ft d_u / 2 = G
// (fib Model Code 2010 eq. 5.1-9 gives G_F for concrete; per bond it is G_F
// times the bond's share of the crack area). Needs d_u >= d0, i.e.
// G >= Ft^2 / (2 kn). History: the largest opening reached, dmax (scalar
// damage, never healing). Unloading and reloading follow the secant to the
// origin, F = F_env(dmax) d / dmax; in compression (d < 0) the undamaged kn
// acts (crack closure). The bond is broken once dmax >= d_u.
//
// Bilinear envelope (bond_coeff ... gn G knee R kneeopen X): the falling
// branch has a knee of force R Ft at the fraction X of its length,
//   d_k = d0 + X (d_u - d0),  F(d_k) = R Ft,   0 < R, X and R + X < 1
// (the knee below the straight line: the branch steepens first, then a
// long tail; R + X = 1 would be the linear law). With the same G the
// branch is longer: the work beyond the peak W = G - Ft d0 / 2 is
// Ft (d_u - d0) (R + X) / 2, so d_u - d0 = 2 W / (Ft (R + X)). R = X = 0.2
// is the shape of fib Model Code 2010 eq. 5.1-10 (sigma = fctm (1 - 0.8
// w/w1) down to 0.2 fctm at w1 = G_F/fctm, then to zero at wc = 5 w1),
// with the opening beyond the peak d - d0 for the crack opening w (they
// differ by the elastic recovery (Ft - F)/kn, small against d_u - d0 for
// the bonds of docs/materials.md). The steep part lets a crack localise,
// the tail keeps it bridged (Hillerborg-type bilinear softening of
// Petersson 1981). R = 0 (the default): the linear law.
struct NormalSoftening {
  double kn = 0.0;    // force/distance
  double ft = 0.0;    // peak force
  double g = 0.0;     // work of separation, force x distance
  double knee = 0.0;       // R: force at the knee / Ft (0: linear)
  double knee_open = 0.2;  // X: where the knee lies along the falling branch
};

// G below which the softening branch would rise (snap-back): an input error.
inline double smallest_work_of_separation(double kn, double ft) { return ft * ft / (2.0 * kn); }

// The laws below are written with selects rather than branches, so that
// the engines' force loops can evaluate them for many bonds at once (one
// vector lane per bond); results are the same either way.

// The constants of a softening law (per type where the springs are: the
// force loops compute them once per type, out of the lanes).
struct SofteningConstants {
  double kn, ft, g;
  double d0, du, slope;    // peak opening, ultimate opening, slope of the tail (to du)
  double steep, d1;        // the first segment: its slope and its zero (d1 = du when linear)
  double dk, fk;           // the knee: opening and force (du and 0 when linear)
  double peak_work;        // Ft d0 / 2, the work up to the peak
  double knee_work;        // the work from d0 to the knee under the first segment
};

MORTAR_INLINE SofteningConstants softening_constants(const NormalSoftening &p)
{
  // selects rather than a branch on the law's shape: the force loops call
  // this in their lanes (kn is per bond); the per-type ratios below are
  // hoisted out of the loops, and each bond pays one more division
  const bool bilinear = p.knee > 0.0;
  const double ratio_steep = (1.0 - p.knee) / p.knee_open;    // steep = ratio Ft / length
  const double ratio_tail = p.knee / (1.0 - p.knee_open);      // slope = ratio Ft / length
  SofteningConstants c;
  c.kn = p.kn;
  c.ft = p.ft;
  c.g = p.g;
  c.d0 = p.ft / p.kn;
  c.peak_work = 0.5 * p.ft * c.d0;
  // bilinear: the branch's length from the work beyond the peak
  const double length = (p.g - c.peak_work) * (2.0 / (p.ft * (p.knee + p.knee_open)));
  const double per_length = p.ft / length;
  // linear: as before the knee existed, bit for bit (both segments the one line)
  const double linear_du = 2.0 * p.g / p.ft;
  const double linear_slope = p.ft / (linear_du - c.d0);
  c.du = bilinear ? c.d0 + length : linear_du;
  c.dk = bilinear ? c.d0 + p.knee_open * length : linear_du;
  c.fk = bilinear ? p.knee * p.ft : 0.0;
  c.steep = bilinear ? ratio_steep * per_length : linear_slope;
  c.d1 = bilinear ? c.d0 + length * (1.0 / ratio_steep) : linear_du;
  c.slope = bilinear ? ratio_tail * per_length : linear_slope;
  c.knee_work = bilinear ? 0.5 * (p.ft + c.fk) * (c.dk - c.d0) : p.g - c.peak_work;
  return c;
}

// The envelope beyond the peak opening d0 (up to du): the knee lies below
// the straight line, so the envelope is the larger of its two segments
// (one select, no test of which segment: the same for the linear law).
MORTAR_INLINE double falling_branch(const SofteningConstants &p, double d)
{
  const double first = p.steep * (p.d1 - d), tail = p.slope * (p.du - d);
  return first > tail ? first : tail;
}

MORTAR_INLINE double softening_envelope(const NormalSoftening &p, double d)
{
  const SofteningConstants c = softening_constants(p);
  return d <= c.d0 ? p.kn * d : (d >= c.du ? 0.0 : falling_branch(c, d));
}


// The flags of these results are 64-bit ints, not bools: GCC 12 keeps a
// struct with a bool member in memory, which stops the force loops'
// vectoriser, and a 32-bit int in a lane doubles the lanes per iteration
// (16 with AVX-512: every double then takes two registers, and the lane
// spills).
using LaneFlag = long long;

struct SofteningResult {
  double fn;            // normal force
  LaneFlag broken;      // the opening reached d_u
};

// Normal force at opening d; dmax is advanced (history).
MORTAR_INLINE SofteningResult softening_normal(const NormalSoftening &p, double d, double &dmax)
{
  const double reached = d > dmax ? d : dmax;
  dmax = reached;
  const double d0 = p.ft / p.kn;
  const double secant = reached <= d0 ? p.kn : softening_envelope(p, reached) / reached;
  return {d <= 0.0 ? p.kn * d : secant * d, reached >= softening_constants(p).du};
}

// ---------------------------------------------------------------------------
// 2. Shear softening (bond_coeff ... cohesion c friction mu gs G).
//
// Elastic with ks from the plastic slip sp; the capacity is the seed's
// eq. (4) with a cohesion that softens with the accumulated plastic slip
// kappa,
//   |fs| <= c (1 - kappa/kappa_u) + mu max(0, -fn),   kappa_u = 2 G / c.
// Under zero normal force the force then rises with ks to c and falls
// linearly to zero at the total slip 2 G / c, enclosing the work G
// (a triangle of base 2G/c and height c: the softening in kappa is exactly
// linear in the total slip too). Needs G > c^2 / (2 ks). Unloading is
// elastic with ks from the plastic slip; the cohesion never heals. The
// bond's cohesion is exhausted (the bond breaks in shear) once kappa >=
// kappa_u; the contact pair style carries friction from then on.
struct ShearSoftening {
  double ks = 0.0;          // force/distance
  double cohesion = 0.0;    // force
  double friction = 0.0;    // -
  double g = 0.0;           // force x distance
};

struct ShearState {
  double sp = 0.0;       // plastic slip, distance
  double kappa = 0.0;    // accumulated |plastic slip|, distance
};

struct ShearResult {
  double fs;             // tangential force (on j along t)
  LaneFlag broken;       // cohesion exhausted
};

MORTAR_INLINE double softened_cohesion(const ShearSoftening &p, double kappa)
{
  const double ku = 2.0 * p.g / p.cohesion;
  const double rate = p.cohesion / ku;    // cohesion lost per unit of kappa (per type)
  return kappa >= ku ? 0.0 : p.cohesion - rate * kappa;
}

// Tangential force at slip us under normal force fn; the state advances
// (return mapping of the linear softening: the trial force beyond the
// capacity flows back onto it with the plastic modulus -c/kappa_u; a flow
// that would pass exhaustion ends on the pure friction capacity).
// flow = false: the trial force only, no flow (a setup's recomputation of
// a step already taken, where the state is on or inside the capacity: the
// trial is then the step's force bit for bit, so a restart continues as if
// uninterrupted).
MORTAR_INLINE ShearResult softening_shear(const ShearSoftening &p, double us, double fn,
                                          ShearState &s, bool flow_allowed = true)
{
  const double ku = 2.0 * p.g / p.cohesion;
  const double compression = fn < 0.0 ? -fn : 0.0;
  const double trial = -p.ks * (us - s.sp);
  const double size = std::fabs(trial);
  const double capacity = softened_cohesion(p, s.kappa) + p.friction * compression;
  const double excess = size - capacity;
  const bool flows = flow_allowed && excess > 0.0;
  // reciprocals of per-type constants: multiplications in the force loops
  const double inv_modulus = 1.0 / (p.ks - p.cohesion / ku), inv_ks = 1.0 / p.ks;
  const double softening_flow = excess * inv_modulus;
  const bool exhausts = s.kappa + softening_flow > ku;
  const double flow = exhausts ? (size - p.friction * compression) * inv_ks : softening_flow;
  const double direction = trial > 0.0 ? 1.0 : -1.0;    // of the force
  s.kappa = flows ? (exhausts ? ku : s.kappa + softening_flow) : s.kappa;
  s.sp = flows ? s.sp - direction * flow : s.sp;    // fs = -ks (us - sp)
  return {flows ? -p.ks * (us - s.sp) : trial, s.kappa >= ku};
}

// ---------------------------------------------------------------------------
// 3. Steel (bond_coeff ... yield Fy harden h rupture e).
//
// Elastic with kn up to |fn| = Fy, then the tangent slope h kn (linear
// kinematic hardening, 0 <= h < 1); elastic unloading with kn; the plastic
// elongation dp and the back force alpha in the history. With the plastic
// modulus H = kn h / (1 - h), the return mapping of 1D kinematic hardening
// (Simo & Hughes, Computational Inelasticity, box 1.4):
//   trial f = kn (d - dp), xi = f - alpha;
//   if |xi| > Fy: dl = (|xi| - Fy)/(kn + H), dp += dl sign xi,
//                 alpha += H dl sign xi, f = kn (d - dp).
// The bond ruptures (breaks in tension) when its strain d/r0 reaches e.
struct Steel {
  double kn = 0.0;                     // force/distance
  double fy = 0.0;                     // yield force
  double harden = 0.0;                 // h: tangent slope / kn, in [0, 1)
  double rupture = HUGE_VAL;           // strain at rupture
};

struct SteelState {
  double dp = 0.0;       // plastic elongation, distance
  double alpha = 0.0;    // back force, force
};

struct SteelResult {
  double fn;
  LaneFlag ruptured;
};

// flow = false: the trial force only (as for softening_shear).
MORTAR_INLINE SteelResult steel_normal(const Steel &p, double d, double r0, SteelState &s,
                                       bool flow_allowed = true)
{
  const double plastic_modulus = p.kn * p.harden / (1.0 - p.harden);
  const double trial = p.kn * (d - s.dp);
  const double xi = trial - s.alpha;
  const double excess = std::fabs(xi) - p.fy;
  const bool yields = flow_allowed && excess > 0.0;
  const double direction = xi > 0.0 ? 1.0 : -1.0;
  const double dl = excess * (1.0 / (p.kn + plastic_modulus));    // a per-type reciprocal
  s.dp = yields ? s.dp + direction * dl : s.dp;
  s.alpha = yields ? s.alpha + direction * plastic_modulus * dl : s.alpha;
  return {p.kn * (d - s.dp), d >= p.rupture * r0};    // strain d / r0 >= e
}

// ---------------------------------------------------------------------------
// 4. Bar-concrete bond-slip (bond_coeff ... bondslip Fmax s1 s2 s3 Fres alpha).
//
// The shape of fib Model Code 2010's bond stress-slip curve (Table 6.1-1,
// eq. 6.1-5 to 6.1-8) in force and slip units, for the monotonic envelope
//   F(s) = Fmax (s/s1)^alpha                  0 <= s <= s1
//        = Fmax                               s1 <= s <= s2
//        = Fmax - (Fmax - Fres)(s - s2)/(s3 - s2)   s2 <= s <= s3
//        = Fres                               s >= s3
// (good bond: Fmax = 2.5 sqrt(fcm) x the bar surface of the bond, s1 =
// 1 mm, s2 = 2 mm, s3 = clear rib spacing, Fres = 0.4 Fmax, alpha = 0.4).
// The bond's elastic spring ks bounds the rising branch: monotonic loading
// follows min(ks s, F(s)). Plastic slip sp and the largest slip reached
// smax are the history: unloading and reloading are elastic with ks from
// sp, the capacity at slip s is F(|s|) capped by F(smax) once smax has
// passed s2 (the damage of the decay is kept in both directions). Never
// breaks: beyond s3 the residual friction Fres remains.
struct BondSlip {
  double ks = 0.0;
  double fmax = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, fres = 0.0, alpha = 0.4;
};

struct BondSlipState {
  double sp = 0.0;      // plastic slip
  double smax = 0.0;    // largest |slip| reached
};

inline double bond_slip_envelope(const BondSlip &p, double s)
{
  if (s <= p.s1) return p.fmax * std::pow(s / p.s1, p.alpha);
  if (s <= p.s2) return p.fmax;
  if (s <= p.s3) return p.fmax - (p.fmax - p.fres) * (s - p.s2) / (p.s3 - p.s2);
  return p.fres;
}

// Tangential force at slip us (fs = -ks (us - sp)); the state advances
// (flow = false: the trial force only, as for softening_shear).
inline double bond_slip_shear(const BondSlip &p, double us, BondSlipState &s,
                              bool flow_allowed = true)
{
  const double slip = std::fabs(us);
  if (slip > s.smax) s.smax = slip;
  double capacity = bond_slip_envelope(p, slip);
  if (s.smax > p.s2) {
    const double damaged = bond_slip_envelope(p, s.smax);
    capacity = capacity < damaged ? capacity : damaged;
  }
  const double trial = -p.ks * (us - s.sp);
  if (!flow_allowed || std::fabs(trial) <= capacity) return trial;
  const double direction = trial > 0.0 ? 1.0 : -1.0;
  s.sp = us + direction * capacity / p.ks;    // -ks (us - sp) = direction x capacity
  return -p.ks * (us - s.sp);
}

// ---------------------------------------------------------------------------
// 5. Crushing (bond_coeff ... tension Ft gn G crush Fc crushslope h).
//
// The normal softening of 1. in tension, and in compression a plastic
// shortening q >= 0 of the bond: elastic with kn up to the crushing force
// |fn| = Fc, then the tangent slope h kn (linear isotropic hardening,
// 0 <= h < 1, plastic modulus H = kn h / (1 - h); h = 0 is perfectly
// plastic). Return mapping of 1D isotropic hardening (Simo & Hughes,
// Computational Inelasticity, box 1.3):
//   trial f = kn (d + q);  if -f > Fc + H q:  dq = (-f - Fc - H q)/(kn + H),
//   q += dq, f = kn (d + q).
// Unloading is elastic with kn from the shortened length; the opening of
// the softening law is measured from there (d + q), so a crushed bond
// cracks at its own Ft and G. The plastic work (Fc + H (q + dq/2)) dq is
// dissipated (isotropic hardening stores nothing). A mesoscale stand-in for
// the compressive damage of the mortar between two aggregates, as the
// compressive boundary of the facets of Cusatis et al.'s lattice discrete
// particle model (Cem. Concr. Compos. 33 (2011) 881-890): it is what bends
// a bonded packing's compression curve before its peak (docs/materials.md).
struct Crushing {
  double kn = 0.0;       // force/distance
  double fc = 0.0;       // crushing force, > 0
  double slope = 0.0;    // h: hardening tangent / kn, in [0, 1)
};

struct CrushResult {
  double dq;             // this step's plastic shortening
  double dissipated;     // its plastic work
};

inline double hardening_modulus(double kn, double h) { return kn * h / (1.0 - h); }

// Advances the plastic shortening q at opening d (flow = false: no flow,
// the trial state, as for softening_shear).
MORTAR_INLINE CrushResult crushing_flow(const Crushing &p, double d, double &q,
                                        bool flow_allowed = true)
{
  const double H = hardening_modulus(p.kn, p.slope);
  const double trial = p.kn * (d + q);
  const double capacity = p.fc + H * q;
  const double excess = -trial - capacity;
  const bool flows = flow_allowed && excess > 0.0;
  const double dq = flows ? excess * (1.0 / (p.kn + H)) : 0.0;    // a per-type reciprocal
  q = q + dq;
  return {dq, flows ? (capacity + 0.5 * H * dq) * dq : 0.0};
}

// ---------------------------------------------------------------------------
// Dissipation of the laws (energy taken out of a bond irreversibly, for
// the energy balance work = stored + dissipated; dashpots not included).

// Normal softening with the largest opening dmax: the area under the
// envelope up to dmax less the energy the secant still stores there
// (damage dissipates only while dmax grows, so this is path-independent).
// softening_normal_dissipation at dmax, with fall = falling_branch(p, dmax)
// given (the envelope there when d0 < dmax < du): the area under the
// envelope up to dmax (the trapezoids of the segments) less the secant's
// stored energy fall dmax / 2.
MORTAR_INLINE double softening_dissipation(const SofteningConstants &p, double dmax, double fall)
{
  const double before_knee =
      p.peak_work + 0.5 * (p.ft + fall) * (dmax - p.d0) - 0.5 * fall * dmax;
  const double beyond_knee =
      p.peak_work + p.knee_work + 0.5 * (p.fk + fall) * (dmax - p.dk) - 0.5 * fall * dmax;
  const double partial = dmax <= p.dk ? before_knee : beyond_knee;
  return dmax <= p.d0 ? 0.0 : (dmax >= p.du ? p.g : partial);
}

MORTAR_INLINE double softening_normal_dissipation(const NormalSoftening &p, double dmax)
{
  const SofteningConstants c = softening_constants(p);
  return softening_dissipation(c, dmax, softening_envelope(p, dmax));
}

// ---------------------------------------------------------------------------
// The laws of one bond type, as bond_coeff's keywords choose them, and one
// step of a bond under them (the engines' path for the types that use any).

enum class NormalLaw : int { brittle = 0, softening = 1, steel = 2, crushing = 3 };
enum class ShearLaw : int { brittle = 0, softening = 1, bond_slip = 2 };

struct Laws {
  NormalLaw normal = NormalLaw::brittle;
  ShearLaw shear = ShearLaw::brittle;
  double gn = 0.0;                     // normal work of separation (softening)
  double knee = 0.0, knee_open = 0.2;  // softening: bilinear knee (force / Ft, place; knee 0: linear)
  double fy = 0.0, harden = 0.0;       // steel: yield force, tangent slope / kn
  double rupture = HUGE_VAL;           // steel: rupture strain
  double crush = HUGE_VAL;             // crushing: compressive yield force
  double crush_slope = 0.0;            // crushing: hardening tangent / kn
  double gs = 0.0;                     // shear work of separation (softening)
  BondSlip slip;                       // bond-slip envelope (its ks is the bond's)
  bool inelastic() const { return normal != NormalLaw::brittle || shear != ShearLaw::brittle; }
};

// The four history values of a bond beyond r0 and us, by law:
//   normal softening: NORMAL_A = largest opening dmax
//   crushing:         NORMAL_A = dmax (of the opening from the crushed
//                     length), NORMAL_B = plastic shortening q
//   steel:            NORMAL_A = plastic elongation dp, NORMAL_B = back force
//   shear softening:  SHEAR_A = plastic slip sp, SHEAR_B = accumulated |slip| kappa
//   bond-slip:        SHEAR_A = plastic slip sp, SHEAR_B = largest |slip| smax
//                     once it passed s2 (before, the law does not use it)
// All zero for a brittle bond and for a bond that has not left its
// elastic range (f_m[8] counts the bonds with any non-zero): dmax is kept
// only beyond the peak opening Ft/kn, where the secant starts to fall.
enum InelasticValue { NORMAL_A = 0, NORMAL_B = 1, SHEAR_A = 2, SHEAR_B = 3, kInelasticValues = 4 };

// The four values of one bond as the laws use them (a struct rather than an
// array, so that the force loops keep them in registers).
struct InelasticState {
  double normal_a = 0.0, normal_b = 0.0, shear_a = 0.0, shear_b = 0.0;
};

// From and to storage that holds the values in InelasticValue order.
inline InelasticState load_inelastic(const double *h)
{
  return {h[NORMAL_A], h[NORMAL_B], h[SHEAR_A], h[SHEAR_B]};
}

inline void store_inelastic(const InelasticState &h, double *out)
{
  out[NORMAL_A] = h.normal_a;
  out[NORMAL_B] = h.normal_b;
  out[SHEAR_A] = h.shear_a;
  out[SHEAR_B] = h.shear_b;
}

inline bool inelastic_state_set(const double *h)
{
  return h[NORMAL_A] != 0.0 || h[NORMAL_B] != 0.0 || h[SHEAR_A] != 0.0 || h[SHEAR_B] != 0.0;
}

// Elastic (and hardening) normal force, stored energy and dissipation of
// one step; `broken` when the law says the bond is gone. The law is a
// template argument, so that a force loop over bonds of one type has no
// branch on it (normal_part, shear_part: the same for a law chosen at run
// time).
struct LawPart {
  double force = 0.0, energy = 0.0, dissipated = 0.0;
  LaneFlag broken = 0;    // 0 or 1 (see SofteningResult)
};

template <NormalLaw N, bool FLOW = true>
MORTAR_INLINE LawPart normal_part_of(const Laws &laws, const Springs &k, const Strength &s, double d,
                              double r0, InelasticState &h)
{
  LawPart out;
  if (N == NormalLaw::softening || N == NormalLaw::crushing) {
    // crushing first: the softening then sees the opening from the
    // shortened length (d itself without crushing)
    double crushed = 0.0;
    if (N == NormalLaw::crushing) {
      double q = h.normal_b;
      crushed = crushing_flow(Crushing{k.kn, laws.crush, laws.crush_slope}, d, q, FLOW).dissipated;
      h.normal_b = q;
      d = d + q;
    }
    // softening_normal and softening_normal_dissipation with their shared
    // terms computed once (the falling branch at the opening reached is the
    // force's secant and the dissipation's envelope) and no nested selects:
    // the same arithmetic, bit for bit
    const SofteningConstants p = softening_constants(
        NormalSoftening{k.kn, s.tension, laws.gn, laws.knee, laws.knee_open});
    const double before = softening_dissipation(p, h.normal_a, falling_branch(p, h.normal_a));
    const double reached = d > h.normal_a ? d : h.normal_a;
    const double fall = falling_branch(p, reached);    // the envelope beyond d0, up to du
    // (the selects test doubles: a select on an int's value between doubles
    // stops GCC 12's vectoriser)
    const double secant = reached <= p.d0 ? p.kn : (reached >= p.du ? 0.0 : fall) / reached;
    const double fn = d <= 0.0 ? p.kn * d : secant * d;
    // below the peak opening the secant is kn: no damage to remember (and
    // the bond is not counted as damaged); the dissipation there is 0
    h.normal_a = reached <= p.d0 ? 0.0 : reached;
    out.force = fn;
    out.energy = 0.5 * fn * d;    // secant (or kn in compression): F d / 2
    out.dissipated = softening_dissipation(p, reached, fall) - before + crushed;
    out.broken = reached >= p.du;
  } else if (N == NormalLaw::steel) {
    const Steel p{k.kn, laws.fy, laws.harden, laws.rupture};
    SteelState st{h.normal_a, h.normal_b};
    const double dp_before = st.dp;
    const SteelResult r = steel_normal(p, d, r0, st, FLOW);
    h.normal_a = st.dp;
    h.normal_b = st.alpha;
    const double elastic = d - st.dp;
    // 1 / H, the plastic modulus H = kn h / (1 - h) (infinite for h = 0,
    // where the back force stays 0)
    const double compliance = (1.0 - p.harden) / (p.kn * p.harden);
    out.force = r.fn;
    // the back force's energy alpha^2 / (2 H) is stored (kinematic
    // hardening gives it back on reversal); Fy |d dp| is dissipated
    out.energy = 0.5 * k.kn * elastic * elastic +
                 (p.harden > 0.0 ? 0.5 * st.alpha * st.alpha * compliance : 0.0);
    out.dissipated = p.fy * std::fabs(st.dp - dp_before);
    out.broken = r.ruptured;
  } else {
    out.force = k.kn * d;
    out.energy = 0.5 * k.kn * d * d;
    out.broken = out.force > s.tension;
  }
  return out;
}

template <ShearLaw S, bool FLOW = true>
MORTAR_INLINE LawPart shear_part_of(const Laws &laws, const Springs &k, const Strength &s, double us,
                             double fn, InelasticState &h)
{
  LawPart out;
  const double compression = fn < 0.0 ? -fn : 0.0;
  if (S == ShearLaw::softening) {
    const ShearSoftening p{k.ks, s.cohesion, s.friction, laws.gs};
    ShearState st{h.shear_a, h.shear_b};
    const ShearState before = st;
    const ShearResult r = softening_shear(p, us, fn, st, FLOW);
    h.shear_a = st.sp;
    h.shear_b = st.kappa;
    out.force = r.fs;
    out.energy = 0.5 * k.ks * (us - st.sp) * (us - st.sp);
    // friction on the whole plastic slip, the cohesion (linear in kappa)
    // on the part that softened it: exact for the step's return mapping
    out.dissipated = s.friction * compression * std::fabs(st.sp - before.sp) +
                     0.5 * (softened_cohesion(p, before.kappa) + softened_cohesion(p, st.kappa)) *
                         (st.kappa - before.kappa);
    out.broken = r.broken;
  } else if (S == ShearLaw::bond_slip) {
    BondSlip p = laws.slip;
    p.ks = k.ks;
    BondSlipState st{h.shear_a, h.shear_b};
    const double sp_before = st.sp;
    out.force = bond_slip_shear(p, us, st, FLOW);
    h.shear_a = st.sp;
    // the largest slip matters once it passes s2 (the decay's damage)
    h.shear_b = st.smax > p.s2 ? st.smax : 0.0;
    out.energy = 0.5 * k.ks * (us - st.sp) * (us - st.sp);
    // the force at the end of the step on the step's plastic slip: first
    // order in the slip increment (exact on the plateau and the residual)
    out.dissipated = std::fabs(out.force) * std::fabs(st.sp - sp_before);
  } else {
    out.force = -k.ks * us;
    out.energy = 0.5 * k.ks * us * us;
    out.broken = std::fabs(out.force) > s.cohesion + s.friction * compression;
  }
  return out;
}

// The laws' parts for a bond with no history (all kInelasticValues zero)
// that stays in its elastic range this step: what normal_part_of and
// shear_part_of give then, bit for bit (the same expressions with the
// history's zeros), without the softening's secant division, its
// dissipation or the return mappings. `elastic` is 0 when the step leaves
// the elastic range (the force loops then take the full laws).
template <NormalLaw N>
MORTAR_INLINE LawPart normal_elastic_of(const Laws &laws, const Springs &k, const Strength &s,
                                        double d, double r0, LaneFlag &elastic)
{
  if (N == NormalLaw::softening || N == NormalLaw::crushing) {
    const SofteningConstants p = softening_constants(
        NormalSoftening{k.kn, s.tension, laws.gn, laws.knee, laws.knee_open});
    LawPart out;
    // dmax 0: the opening reached is max(d, 0), at most d0 and short of du
    elastic = (d <= p.d0) & (d < p.du) & (0.0 < p.du);
    // q 0: crushing_flow's test, -kn d - Fc > 0 (infinite Fc of softening: never)
    if (N == NormalLaw::crushing) elastic = elastic & !(-(p.kn * d) - laws.crush > 0.0);
    out.force = p.kn * d;           // the secant is kn below d0 (and in compression)
    out.energy = 0.5 * out.force * d;
    out.dissipated = 0.0;           // D(0) - D(0)
    out.broken = 0;
    return out;
  } else if (N == NormalLaw::steel) {
    InelasticState zero;
    const LawPart out = normal_part_of<N, false>(laws, k, s, d, r0, zero);
    // steel_normal's yield test with dp = alpha = 0
    elastic = !(std::fabs(k.kn * d) - laws.fy > 0.0);
    return out;
  } else {
    InelasticState zero;
    elastic = 1;
    return normal_part_of<N, false>(laws, k, s, d, r0, zero);
  }
}

template <ShearLaw S>
MORTAR_INLINE LawPart shear_elastic_of(const Laws &laws, const Springs &k, const Strength &s,
                                       double us, double fn, LaneFlag &elastic)
{
  InelasticState zero;
  LawPart out;
  if (S != ShearLaw::bond_slip) {
    out = shear_part_of<S, false>(laws, k, s, us, fn, zero);
  } else {    // shear_part_of's bond-slip with sp = 0 and the trial force (no pow)
    const double sp = 0.0;
    out.force = -k.ks * (us - sp);
    out.energy = 0.5 * k.ks * (us - sp) * (us - sp);
    out.dissipated = std::fabs(out.force) * std::fabs(sp - sp);
  }
  if (S == ShearLaw::softening) {
    // softening_shear's flow test with sp = kappa = 0
    const ShearSoftening p{k.ks, s.cohesion, s.friction, laws.gs};
    const double compression = fn < 0.0 ? -fn : 0.0;
    const double capacity = softened_cohesion(p, 0.0) + p.friction * compression;
    elastic = !(std::fabs(out.force) - capacity > 0.0);
  } else if (S == ShearLaw::bond_slip) {
    // bond_slip_shear's test |trial| <= F(slip) on the rising branch
    // without its pow: for x = slip/s1 in [0, 1] and 0 <= alpha <= 1,
    // x^alpha >= x, so a trial within Fmax x (less a margin far above pow's
    // rounding) is within the capacity; smax stays below s2 (not stored).
    // Otherwise (or for alpha > 1) the bond takes the full law.
    const BondSlip &p = laws.slip;
    const double slip = std::fabs(us);
    const double bound = p.fmax * (slip / p.s1) * (1.0 - 1e-12);
    // (s1 <= s2 and 0 < alpha <= 1 hold: parse_bond_coeff checks them)
    elastic = (slip <= p.s1) & (std::fabs(out.force) <= bound);
  } else {
    elastic = 1;
  }
  return out;
}


// One step of a bond under the laws N and S (the brittle parts as in
// evaluate_at, and bit for bit the same when both parts are brittle). `h`
// holds the kInelasticValues history values and advances; the result's
// `dissipated` is this step's dissipation, including the energy the bond
// still stored if it fails now (it is removed with the bond).
// The step's raw outcome (LawStep): the frame, the elastic and total
// forces, the energies and the failure code, with no selects on the
// failure yet. The force loops' lanes apply the failure and the bond's
// activity in one select per output (a chain of selects on related
// conditions makes GCC 12 split the lane into paths, each with its own
// masked stores).
struct LawStep {
  Frame g;
  double fn_elastic, fs_elastic, fn, fs, energy, dissipated;
  LaneFlag failure;    // Failure as a number: 0 none, 1 tension, 2 shear
};

// ELASTIC: the bond has no history and `elastic` tells whether it stayed
// elastic (normal_elastic_of); `h` is then not used.
template <bool DAMPED, NormalLaw N, ShearLaw S, bool FLOW = true, bool ELASTIC = false>
MORTAR_INLINE LawStep law_step(const Kinematics &q, double fraction, State &state,
                               InelasticState &h, const Springs &k, const Strength &s,
                               const Laws &laws, double dt, LaneFlag *elastic = nullptr)
{
  LawStep out;
  out.g = advance(q, fraction, state, dt);
  LaneFlag normal_elastic = 1, shear_elastic = 1;
  const LawPart normal =
      ELASTIC ? normal_elastic_of<N>(laws, k, s, out.g.stretch, state.r0, normal_elastic)
              : normal_part_of<N, FLOW>(laws, k, s, out.g.stretch, state.r0, h);
  const LawPart shear =
      ELASTIC ? shear_elastic_of<S>(laws, k, s, state.us, normal.force, shear_elastic)
              : shear_part_of<S, FLOW>(laws, k, s, state.us, normal.force, h);
  if (ELASTIC) *elastic = normal_elastic & shear_elastic;
  out.fn_elastic = normal.force;
  out.fs_elastic = shear.force;
  out.energy = normal.energy + shear.energy;
  // tension wins: 1 if the normal part broke, else 2 if the shear part did
  const LaneFlag nb = normal.broken, sb = shear.broken;
  out.failure = (nb | (sb << 1)) & ~(nb << 1);
  out.fn = out.fn_elastic;
  out.fs = out.fs_elastic;
  if (DAMPED) {    // as apply_forces
    out.fn += k.cn * out.g.vn;
    out.fs -= k.cs * out.g.vt;
  }
  out.dissipated = normal.dissipated + shear.dissipated + (out.failure != 0 ? out.energy : 0.0);
  return out;
}

// One step of a bond under the laws N and S (the brittle parts as in
// evaluate_at, and bit for bit the same when both parts are brittle). `h`
// holds the kInelasticValues history values and advances; the result's
// `dissipated` is this step's dissipation, including the energy the bond
// still stored if it fails now (it is removed with the bond).
template <bool DAMPED, NormalLaw N, ShearLaw S, bool FLOW = true>
MORTAR_INLINE Result evaluate_laws(const Kinematics &q, double fraction, State &state,
                                   InelasticState &h,
                            const Springs &k, const Strength &s, const Laws &laws, double dt)
{
  const LawStep st = law_step<DAMPED, N, S, FLOW>(q, fraction, state, h, k, s, laws, dt);
  Result out;
  out.fn_elastic = st.fn_elastic;
  out.fs_elastic = st.fs_elastic;
  out.energy = st.energy;
  out.failure = static_cast<Failure>(static_cast<int>(st.failure));
  out.fn = st.fn;
  out.fs = st.fs;
  const bool holds = st.failure == 0;    // a failed bond carries no force (apply_forces)
  out.fx = holds ? st.fn * st.g.nx - st.fs * st.g.tx : 0.0;
  out.fy = holds ? st.fn * st.g.ny - st.fs * st.g.ty : 0.0;
  out.ti = holds ? -st.g.li * st.fs : 0.0;
  out.tj = holds ? -st.g.lj * st.fs : 0.0;
  out.dissipated = st.dissipated;
  return out;
}

// Call f(NormalTag<N>(), ShearTag<S>()) with the laws chosen at run time,
// so that code templated on the laws (evaluate_laws, the engines' passes)
// is picked once per type or chunk, not per bond. With SLIP false the
// bond-slip law is left out (for passes that do not instantiate it): its
// types must not come here.
template <NormalLaw N> using NormalTag = std::integral_constant<NormalLaw, N>;
template <ShearLaw S> using ShearTag = std::integral_constant<ShearLaw, S>;

template <bool SLIP = true, typename F>
inline auto dispatch_laws(const Laws &laws, F f)
    -> decltype(f(NormalTag<NormalLaw::brittle>(), ShearTag<ShearLaw::brittle>()))
{
  auto with_normal = [&](auto normal) {
    if (laws.shear == ShearLaw::softening) return f(normal, ShearTag<ShearLaw::softening>());
    if (SLIP && laws.shear == ShearLaw::bond_slip)
      return f(normal, ShearTag<SLIP ? ShearLaw::bond_slip : ShearLaw::brittle>());
    return f(normal, ShearTag<ShearLaw::brittle>());
  };
  if (laws.normal == NormalLaw::softening) return with_normal(NormalTag<NormalLaw::softening>());
  if (laws.normal == NormalLaw::steel) return with_normal(NormalTag<NormalLaw::steel>());
  if (laws.normal == NormalLaw::crushing) return with_normal(NormalTag<NormalLaw::crushing>());
  return with_normal(NormalTag<NormalLaw::brittle>());
}

// One part with its law chosen at run time (the unit tests drive the parts
// alone; the engines pick the laws once per chunk with dispatch_laws).
inline LawPart normal_part(const Laws &laws, const Springs &k, const Strength &s, double d,
                           double r0, InelasticState &h)
{
  return dispatch_laws(laws, [&](auto normal, auto) {
    return normal_part_of<decltype(normal)::value>(laws, k, s, d, r0, h);
  });
}

inline LawPart shear_part(const Laws &laws, const Springs &k, const Strength &s, double us,
                          double fn, InelasticState &h)
{
  return dispatch_laws(laws, [&](auto, auto shear) {
    return shear_part_of<decltype(shear)::value>(laws, k, s, us, fn, h);
  });
}

// One step of a bond with the laws chosen at run time (laws.normal, laws.shear).
template <bool DAMPED = true>
inline Result evaluate_inelastic(const Kinematics &q, double fraction, State &state,
                                 InelasticState &h,
                                 const Springs &k, const Strength &s, const Laws &laws,
                                 double dt)
{
  return dispatch_laws(laws, [&](auto normal, auto shear) {
    return evaluate_laws<DAMPED, decltype(normal)::value, decltype(shear)::value>(
        q, fraction, state, h, k, s, laws, dt);
  });
}

// The bond's elastic forces and energy in its present state under its
// laws, without advancing it (no velocities, no time step, the history
// copied): what the bond reports between steps. With a history that the
// last step left, the laws' return mappings have nothing to do.
inline Result evaluate_static(double dx, double dy, double fraction, const State &state,
                              const double *h, const Springs &k, const Strength &s,
                              const Laws &laws)
{
  if (!laws.inelastic()) return evaluate_static(dx, dy, fraction, state, k, Strength());
  Kinematics q;
  q.dx = dx;
  q.dy = dy;
  State copy = state;
  InelasticState history = load_inelastic(h);
  return evaluate_inelastic<false>(q, fraction, copy, history, k, s, laws, 0.0);
}

}    // namespace mortar

#endif
