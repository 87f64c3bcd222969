// The chunked force loop of the mortar bonds, shared by the engines: the
// law for a chunk of bonds vectorised across bonds (law_pass), then the
// chunk's forces and torques scattered onto the atoms in bond order
// (add_forces). Input: flat per-atom arrays of 3 doubles per atom (x, v,
// omega) and bond-list rows (i, j, type) of 3 ints, as LAMMPS keeps them.
// Engine-independent: plain C++, no engine types.
//
// Build with -fno-trapping-math -fopenmp-simd -ffp-contract=off (see
// CMakeLists.txt): the first two let the loop vectorise, the last keeps
// the vector copies rounding exactly as the scalar code.
#ifndef MORTAR_FORCE_LOOP_H
#define MORTAR_FORCE_LOOP_H

#include "mortar_inelastic.h"
#include "mortar_law.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mortar {

// Bonds per chunk of the two-pass force loop (law, then scatter).
constexpr int kChunkSize = 256;

// The portable build (MORTAR_ARCH empty) carries copies of the law pass
// for AVX-512 and AVX2, chosen at load time from the CPU (function
// multi-versioning); compiled with generic tuning, they load the atoms'
// state with scalar loads and inserts rather than gather instructions,
// which is faster on the development machine (docs/benchmarks.md).
#if defined(MORTAR_TARGET_CLONES)
#define MORTAR_LAW_PASS_TARGETS \
  __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define MORTAR_LAW_PASS_TARGETS
#endif


// The law's results for a chunk of the bond list, one lane per bond.
struct LawChunk {
  enum Flags : int { broken = 1, nonfinite = 2 };
  static constexpr int size = kChunkSize;
  alignas(64) double fx[size], fy[size], ti[size], tj[size];
  alignas(64) double fn_el[size], fs_el[size], energy[size];
  alignas(64) int failure[size];
  alignas(64) double dissipated[size];    // by each bond this step (the passes of the laws)
  // the passes of the laws: each bond's failure | Flags << 2, 64 bits (no
  // 32-bit values in their lanes, see LaneFlag)
  alignas(64) LaneFlag lane[size];
  // the passes of the laws: the bonds' atom state, gathered first
  struct Gathered {
    alignas(64) double dx[size], dy[size], dvx[size], dvy[size], wi[size], wj[size];
    alignas(64) double active[size];    // 1 for a bond of type > 0, else 0
    alignas(64) double us_new[size];    // the elastic lanes' us
  } gathered;
  static constexpr int lane_shift = 2;
  static constexpr LaneFlag not_elastic = 1 << 8;    // see evaluate_lane_laws
  // The chunk's dissipation, summed in bond order (the same whatever the
  // vector width).
  double dissipated_sum(int count) const
  {
    double sum = 0.0;
    for (int c = 0; c < count; c++) sum += dissipated[c];
    return sum;
  }
};

// What the law reads for a chunk: LAMMPS's flat per-atom arrays, the bond
// list and the bond-ordered working arrays of the adapter.
struct LawInput {
  const double *x, *v, *omega;
  const int *rows;    // bond list rows (i, j, type) of the chunk
  double *us;         // of the chunk, advanced in place
  const double *r0, *fraction, *kn_bond, *ks_bond, *cn_bond, *cs_bond;    // of the chunk
  const double *tension_bond, *cohesion_bond, *friction_bond;    // of a mixed chunk
  const double *kn_type, *ks_type;
  const Strength *strength_type;
  double dt;
  // for the passes of the laws: the chunk's history values (one array per
  // value of InelasticValue, advanced in place) and the laws per type
  double *inelastic[kInelasticValues];
  const Laws *laws_type;
};

// One bond of a chunk: scalars in, arrays out, so that the calling
// `omp simd` loop has no struct locals of its own to privatise and
// vectorises across bonds. An inactive entry (type <= 0) keeps its us and
// gets no force. Returns LawChunk::Flags.
template <bool DAMPED, bool EVFLAG>
inline int evaluate_lane(LawChunk &out, int c, bool active, double dx, double dy, double dvx,
                         double dvy, double wi, double wj, double fraction, double r0, double &us,
                         double kn, double ks, double cn, double cs, double tension,
                         double cohesion, double friction, double dt)
{
  const Strength strength{tension, cohesion, friction};
  const mortar::Kinematics q{dx, dy, dvx, dvy, wi, wj};
  const mortar::Springs k{kn, ks, cn, cs};
  mortar::State s{r0, us};
  const mortar::Result r = mortar::evaluate_at<DAMPED>(q, fraction, s, k, strength, dt);
  const bool fails = active && r.failure != mortar::Failure::none;
  us = active ? s.us : us;
  out.fx[c] = active ? r.fx : 0.0;
  out.fy[c] = active ? r.fy : 0.0;
  out.ti[c] = active ? r.ti : 0.0;
  out.tj[c] = active ? r.tj : 0.0;
  out.fn_el[c] = r.fn_elastic;
  out.fs_el[c] = r.fs_elastic;
  out.failure[c] = fails ? static_cast<int>(r.failure) : 0;
  if (EVFLAG) out.energy[c] = active ? r.energy : 0.0;
  const bool finite = std::fabs(r.fn + r.fs) <= std::numeric_limits<double>::max();
  return (fails ? LawChunk::broken : 0) | (active && !finite ? LawChunk::nonfinite : 0);
}

// The law for `count` bonds, vectorised across bonds (gathers of the
// atoms' state). UNIFORM: every active bond of the chunk has type
// `uniform_type`, whose constants are broadcast (springs per bond only
// with PERBOND); otherwise every bond's constants come from the
// bond-ordered arrays. Returns the union of the lanes' LawChunk::Flags.
template <bool DAMPED, bool PERBOND, bool EVFLAG, bool UNIFORM>
MORTAR_LAW_PASS_TARGETS int law_pass(const LawInput &in, int count, int uniform_type,
                                     LawChunk &out)
{
  const double *__restrict x = in.x;
  const double *__restrict v = in.v;
  const double *__restrict omega = in.omega;
  const int *__restrict rows = in.rows;
  double *__restrict us = in.us;
  const double *__restrict r0 = in.r0;
  const double *__restrict fraction = in.fraction;
  const double *__restrict kn_bond = in.kn_bond, *__restrict ks_bond = in.ks_bond;
  const double *__restrict cn_bond = in.cn_bond, *__restrict cs_bond = in.cs_bond;
  const double *__restrict tension_bond = in.tension_bond;
  const double *__restrict cohesion_bond = in.cohesion_bond;
  const double *__restrict friction_bond = in.friction_bond;
  const Strength uniform = in.strength_type[uniform_type];
  const double uniform_kn = in.kn_type[uniform_type], uniform_ks = in.ks_type[uniform_type];
  constexpr bool springs_per_bond = PERBOND || !UNIFORM;
  const double dt = in.dt;
  int flags = 0;

#pragma omp simd reduction(| : flags)
  for (int c = 0; c < count; c++) {
    const int i3 = 3 * rows[3 * c], j3 = 3 * rows[3 * c + 1];
    flags |= evaluate_lane<DAMPED, EVFLAG>(
        out, c, rows[3 * c + 2] > 0, x[j3] - x[i3], x[j3 + 1] - x[i3 + 1], v[j3] - v[i3],
        v[j3 + 1] - v[i3 + 1], omega[i3 + 2], omega[j3 + 2], fraction[c], r0[c], us[c],
        springs_per_bond ? kn_bond[c] : uniform_kn, springs_per_bond ? ks_bond[c] : uniform_ks,
        DAMPED ? cn_bond[c] : 0.0, DAMPED ? cs_bond[c] : 0.0,
        UNIFORM ? uniform.tension : tension_bond[c], UNIFORM ? uniform.cohesion : cohesion_bond[c],
        UNIFORM ? uniform.friction : friction_bond[c], dt);
  }
  return flags;
}

// One bond of a chunk under the laws N, S (the lane of law_pass_laws and
// the step of inelastic_pass). A setup (dt = 0) recomputes the forces of a
// step already taken: the plastic laws then give their trial forces and the
// history is not committed (COMMIT false), so that a restart's setup has
// the forces of the step it continues, bit for bit (a return mapping of a
// state already on the capacity can flow by round-off); only the energy of
// a bond that fails counts. (A
// template argument: a run-time test of dt in the lane stops GCC 12 from
// vectorising the loop.)
// ELASTIC: the elastic lane (law_step's ELASTIC): no history written, and
// LawChunk::not_elastic set for an active bond that has history or leaves
// its elastic range (its chunk then takes the full lanes).
template <bool DAMPED, NormalLaw N, ShearLaw S, bool COMMIT = true, bool ELASTIC = false>
MORTAR_INLINE LaneFlag evaluate_lane_laws(LawChunk &out, int c, bool active, double dx, double dy,
                              double dvx, double dvy, double wi, double wj, double fraction,
                              double r0, double &us, double kn, double ks, double cn, double cs,
                              const Strength &strength, const Laws &laws, double &h0, double &h1,
                              double &h2, double &h3, double dt)
{
  // each history value read once (a second read after the stores to `out`
  // would be a second access of the element, which stops the vectoriser)
  const double us0 = us;
  const InelasticState h_in{h0, h1, h2, h3};
  const mortar::Kinematics q{dx, dy, dvx, dvy, wi, wj};
  const mortar::Springs k{kn, ks, cn, cs};
  mortar::State s{r0, us0};
  InelasticState h = h_in;
  LaneFlag elastic = 1;
  const LawStep r =
      law_step<DAMPED, N, S, COMMIT, ELASTIC>(q, fraction, s, h, k, strength, laws, dt, &elastic);
  // The failure and the activity combined once, in one 64-bit value: -1
  // for an inactive bond, else the failure code; every output is one select
  // on a test of it (bools combined as values, or selects of 32-bit values,
  // stop GCC 12's vectoriser).
  const LaneFlag state = active ? r.failure : -1;
  const bool fails = state > 0;
  const bool keep = state == 0;    // a failed bond carries no force
  const bool commit = COMMIT && state >= 0;
  us = state >= 0 ? s.us : us0;
  // only the values the laws use are written (compile-time choices: a
  // store of an unchanged value also stops the vectoriser)
  if (!ELASTIC) {
    if (N != NormalLaw::brittle) h0 = commit ? h.normal_a : h_in.normal_a;
    if (N == NormalLaw::steel || N == NormalLaw::crushing) h1 = commit ? h.normal_b : h_in.normal_b;
    if (S != ShearLaw::brittle) {
      h2 = commit ? h.shear_a : h_in.shear_a;
      h3 = commit ? h.shear_b : h_in.shear_b;
    }
  }
  out.fx[c] = keep ? r.fn * r.g.nx - r.fs * r.g.tx : 0.0;
  out.fy[c] = keep ? r.fn * r.g.ny - r.fs * r.g.ty : 0.0;
  out.ti[c] = keep ? -r.g.li * r.fs : 0.0;
  out.tj[c] = keep ? -r.g.lj * r.fs : 0.0;
  out.fn_el[c] = r.fn_elastic;
  out.fs_el[c] = r.fs_elastic;
  out.energy[c] = state >= 0 ? r.energy : 0.0;
  out.dissipated[c] = commit ? r.dissipated : (fails ? r.energy : 0.0);
  const bool finite = std::fabs(r.fn + r.fs) <= std::numeric_limits<double>::max();
  // the failure (for out.failure) and the Flags
  LaneFlag code = fails ? state | LaneFlag(LawChunk::broken) << LawChunk::lane_shift : 0;
  code |= finite ? 0 : (state >= 0 ? LaneFlag(LawChunk::nonfinite) << LawChunk::lane_shift : 0);
  if (ELASTIC) {
    // the history the laws use is zero (the elastic lane assumes it)
    const bool no_history = (N == NormalLaw::brittle || h_in.normal_a == 0.0) &
                            ((N != NormalLaw::steel && N != NormalLaw::crushing) || h_in.normal_b == 0.0) &
                            (S == ShearLaw::brittle || (h_in.shear_a == 0.0) & (h_in.shear_b == 0.0));
    const LaneFlag leaves = no_history ? (elastic != 0 ? 0 : LawChunk::not_elastic) : LawChunk::not_elastic;
    code |= state >= 0 ? leaves : 0;
  }
  return code;
}

// The laws for `count` bonds of mixed types, one bond after the other, each
// by its type's laws (brittle types as the vectorised pass gives them), and
// for the bond-slip chunks that leave the elastic range (the envelope's
// rising branch needs pow, which does not vectorise). Springs per bond when the adapter keeps them (kn_bond
// non-null), otherwise per type; dashpots per bond with DAMPED.
template <bool DAMPED>
int inelastic_pass(const LawInput &in, int count, LawChunk &out)
{
  int flags = 0;
  for (int c = 0; c < count; c++) {
    const int i3 = 3 * in.rows[3 * c], j3 = 3 * in.rows[3 * c + 1], type = in.rows[3 * c + 2];
    const bool active = type > 0;
    const int t = active ? type : 0;
    const double kn = in.kn_bond ? in.kn_bond[c] : in.kn_type[t];
    const double ks = in.kn_bond ? in.ks_bond[c] : in.ks_type[t];
    const Laws &laws = in.laws_type[t];
    auto lane = [&](auto normal, auto shear) {
      constexpr NormalLaw n = decltype(normal)::value;
      constexpr ShearLaw s = decltype(shear)::value;
      auto step = in.dt != 0.0 ? evaluate_lane_laws<DAMPED, n, s, true>
                               : evaluate_lane_laws<DAMPED, n, s, false>;
      return step(
          out, c, active, in.x[j3] - in.x[i3], in.x[j3 + 1] - in.x[i3 + 1], in.v[j3] - in.v[i3],
          in.v[j3 + 1] - in.v[i3 + 1], in.omega[i3 + 2], in.omega[j3 + 2], in.fraction[c],
          in.r0[c], in.us[c], kn, ks, DAMPED ? in.cn_bond[c] : 0.0, DAMPED ? in.cs_bond[c] : 0.0,
          in.strength_type[t], laws, in.inelastic[0][c], in.inelastic[1][c], in.inelastic[2][c],
          in.inelastic[3][c], in.dt);
    };
    const LaneFlag code = dispatch_laws(laws, lane);
    out.failure[c] = static_cast<int>(code & ((1 << LawChunk::lane_shift) - 1));
    flags |= static_cast<int>(code >> LawChunk::lane_shift);
  }
  return flags;
}

// The laws N, S for `count` bonds of one type, vectorised across bonds as
// law_pass is (springs per bond with PERBOND).
template <bool DAMPED, bool PERBOND, NormalLaw N, ShearLaw S>
MORTAR_LAW_PASS_TARGETS int law_pass_laws(const LawInput &in, int count, int type,
                                          LawChunk &out)
{
  const double *__restrict x = in.x;
  const double *__restrict v = in.v;
  const double *__restrict omega = in.omega;
  const int *__restrict rows = in.rows;
  double *__restrict us = in.us;
  const double *__restrict r0 = in.r0;
  const double *__restrict fraction = in.fraction;
  const double *__restrict kn_bond = in.kn_bond, *__restrict ks_bond = in.ks_bond;
  const double *__restrict cn_bond = in.cn_bond, *__restrict cs_bond = in.cs_bond;
  double *__restrict h0 = in.inelastic[0], *__restrict h1 = in.inelastic[1];
  double *__restrict h2 = in.inelastic[2], *__restrict h3 = in.inelastic[3];
  const Strength strength = in.strength_type[type];
  const Laws laws = in.laws_type[type];
  const double kn = in.kn_type[type], ks = in.ks_type[type];
  const double dt = in.dt;
  LaneFlag *__restrict lane = out.lane;
  if (dt == 0.0) return inelastic_pass<DAMPED>(in, count, out);    // a setup

  // (the flags go through an array, `lane`: GCC 12 does not vectorise these
  // loops with an `omp simd reduction`, the privatised reduction array
  // defeats its analysis of the lane index)
  // First the atoms' state of each bond, into bond-ordered arrays (the
  // row's ints, gathers): the lanes of the laws then hold no 32-bit value
  // (see LaneFlag) and read their inputs with unit stride.
  LawChunk::Gathered &in_c = out.gathered;
#pragma omp simd
  for (int c = 0; c < count; c++) {
    const int i3 = 3 * rows[3 * c], j3 = 3 * rows[3 * c + 1];
    in_c.dx[c] = x[j3] - x[i3];
    in_c.dy[c] = x[j3 + 1] - x[i3 + 1];
    in_c.dvx[c] = v[j3] - v[i3];
    in_c.dvy[c] = v[j3 + 1] - v[i3 + 1];
    in_c.wi[c] = omega[i3 + 2];
    in_c.wj[c] = omega[j3 + 2];
    in_c.active[c] = rows[3 * c + 2] > 0 ? 1.0 : 0.0;
  }
  const double *__restrict gdx = in_c.dx, *__restrict gdy = in_c.dy;
  const double *__restrict gdvx = in_c.dvx, *__restrict gdvy = in_c.dvy;
  const double *__restrict gwi = in_c.wi, *__restrict gwj = in_c.wj;
  const double *__restrict gactive = in_c.active;
  // First every bond as if elastic with no history (the common case: the
  // bonds away from a crack), which is much shorter than the laws' full
  // step; its results are the full step's bit for bit when it holds. The
  // tangential displacements go to a scratch array until it is known to
  // hold for the whole chunk; otherwise the chunk takes the full lanes.
  double *__restrict us_new = in_c.us_new;
  LaneFlag not_elastic = 0;
  // (for steel too: its elastic lane is hardly shorter than the full one,
  // but it writes no history, which saves more than the pre-pass costs in
  // a large run; bond-slip's full step is the scalar one, inelastic_pass)
  constexpr bool elastic_first = true;
  if (elastic_first) {
#pragma omp simd
    for (int c = 0; c < count; c++) {
      us_new[c] = us[c];
      lane[c] = evaluate_lane_laws<DAMPED, N, S, true, true>(
          out, c, gactive[c] != 0.0, gdx[c], gdy[c], gdvx[c], gdvy[c], gwi[c], gwj[c],
          fraction[c], r0[c], us_new[c], PERBOND ? kn_bond[c] : kn, PERBOND ? ks_bond[c] : ks,
          DAMPED ? cn_bond[c] : 0.0, DAMPED ? cs_bond[c] : 0.0, strength, laws, h0[c], h1[c],
          h2[c], h3[c], dt);
    }
    for (int c = 0; c < count; c++) not_elastic |= lane[c];
    not_elastic &= LawChunk::not_elastic;
    if (!not_elastic)
      for (int c = 0; c < count; c++) us[c] = us_new[c];
  }
  if (S == ShearLaw::bond_slip) {
    // the envelope's pow does not vectorise: bond by bond
    if (not_elastic) return inelastic_pass<DAMPED>(in, count, out);
  } else if (!elastic_first || not_elastic) {
#pragma omp simd
    for (int c = 0; c < count; c++)
      lane[c] = evaluate_lane_laws<DAMPED, N, S>(
          out, c, gactive[c] != 0.0, gdx[c], gdy[c], gdvx[c], gdvy[c], gwi[c], gwj[c],
          fraction[c], r0[c], us[c], PERBOND ? kn_bond[c] : kn, PERBOND ? ks_bond[c] : ks,
          DAMPED ? cn_bond[c] : 0.0, DAMPED ? cs_bond[c] : 0.0, strength, laws, h0[c], h1[c],
          h2[c], h3[c], dt);
  }
  LaneFlag flags = 0;
  for (int c = 0; c < count; c++) {
    out.failure[c] = static_cast<int>(lane[c] & ((1 << LawChunk::lane_shift) - 1));
    flags |= lane[c];
  }
  return static_cast<int>(flags >> LawChunk::lane_shift) & (LawChunk::broken | LawChunk::nonfinite);
}

// The passes of one chunk whose bonds include a type with an inelastic law:
// vectorised when the chunk has one type (uniform_type > 0; bond-slip only
// while the chunk stays elastic), otherwise bond by bond.
template <bool DAMPED, bool PERBOND>
int laws_pass(const LawInput &in, int count, int uniform_type, LawChunk &out)
{
  if (uniform_type > 0) {
    auto pass = [&](auto normal, auto shear) {
      return law_pass_laws<DAMPED, PERBOND, decltype(normal)::value, decltype(shear)::value>(
          in, count, uniform_type, out);
    };
    return dispatch_laws(in.laws_type[uniform_type], pass);
  }
  return inelastic_pass<DAMPED>(in, count, out);
}

// Energy a brittle bond held when it broke, from its elastic forces (what
// the vectorised pass reports at failure): it leaves with the bond.
inline double brittle_release(double fn_el, double fs_el, double kn, double ks)
{
  return 0.5 * (fn_el * fn_el / kn + fs_el * fs_el / ks);
}

// Second pass: the chunk's forces and torques onto the atoms, in bond
// order. Owner atoms come in runs (the list is ordered by owner): their
// force and torque are summed in registers over the run.
inline void add_forces(const int *rows, int count, const LawChunk &out, double *__restrict f,
                double *__restrict torque)
{
  int owner3 = 3 * rows[0];
  double fxi = 0.0, fyi = 0.0, tzi = 0.0;
  for (int c = 0; c < count; c++) {
    const int i3 = 3 * rows[3 * c], j3 = 3 * rows[3 * c + 1];
    if (i3 != owner3) {
      f[owner3] += fxi;
      f[owner3 + 1] += fyi;
      torque[owner3 + 2] += tzi;
      owner3 = i3;
      fxi = fyi = tzi = 0.0;
    }
    fxi += out.fx[c];
    fyi += out.fy[c];
    tzi += out.ti[c];
    f[j3] -= out.fx[c];
    f[j3 + 1] -= out.fy[c];
    torque[j3 + 2] += out.tj[c];
  }
  f[owner3] += fxi;
  f[owner3 + 1] += fyi;
  torque[owner3 + 2] += tzi;
}

}    // namespace mortar

#endif
