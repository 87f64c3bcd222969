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
  double dissipated;    // by the chunk's bonds this step (inelastic_pass only)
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
  // for inelastic_pass: the chunk's history values (kInelasticValues per
  // bond, advanced in place) and the laws per type
  double *inelastic;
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

// The law for `count` bonds of which some have a type with an inelastic
// law (mortar_inelastic.h): one bond after the other, each by its type's
// laws (brittle types as the vectorised pass gives them). Springs per bond
// when the adapter keeps them (kn_bond non-null), otherwise per type;
// dashpots per bond with DAMPED. out.dissipated gets the chunk's sum.
template <bool DAMPED>
int inelastic_pass(const LawInput &in, int count, LawChunk &out)
{
  int flags = 0;
  out.dissipated = 0.0;
  for (int c = 0; c < count; c++) {
    const int i3 = 3 * in.rows[3 * c], j3 = 3 * in.rows[3 * c + 1], type = in.rows[3 * c + 2];
    if (type <= 0) {
      out.fx[c] = out.fy[c] = out.ti[c] = out.tj[c] = out.energy[c] = 0.0;
      out.fn_el[c] = out.fs_el[c] = 0.0;
      out.failure[c] = 0;
      continue;
    }
    const Kinematics q{in.x[j3] - in.x[i3], in.x[j3 + 1] - in.x[i3 + 1], in.v[j3] - in.v[i3],
                       in.v[j3 + 1] - in.v[i3 + 1], in.omega[i3 + 2], in.omega[j3 + 2]};
    const Springs k{in.kn_bond ? in.kn_bond[c] : in.kn_type[type],
                    in.kn_bond ? in.ks_bond[c] : in.ks_type[type], DAMPED ? in.cn_bond[c] : 0.0,
                    DAMPED ? in.cs_bond[c] : 0.0};
    State state{in.r0[c], in.us[c]};
    // A setup (dt = 0) recomputes the forces of a step already taken: the
    // laws act on a copy of the history, so that a restart's setup cannot
    // add round-off flow that the uninterrupted run would not have.
    double *h = in.inelastic + c * kInelasticValues, copy[kInelasticValues];
    if (in.dt == 0.0) h = std::copy(h, h + kInelasticValues, copy) - kInelasticValues;
    double dissipated = 0.0;
    const Result r = evaluate_inelastic<DAMPED>(q, in.fraction[c], state, h, k,
                                                in.strength_type[type], in.laws_type[type], in.dt,
                                                dissipated);
    if (in.dt == 0.0) dissipated = r.failure != Failure::none ? r.energy : 0.0;
    in.us[c] = state.us;
    out.fx[c] = r.fx;
    out.fy[c] = r.fy;
    out.ti[c] = r.ti;
    out.tj[c] = r.tj;
    out.fn_el[c] = r.fn_elastic;
    out.fs_el[c] = r.fs_elastic;
    out.energy[c] = r.energy;
    out.failure[c] = static_cast<int>(r.failure);
    out.dissipated += dissipated;
    if (r.failure != Failure::none) flags |= LawChunk::broken;
    if (!(std::fabs(r.fn + r.fs) <= std::numeric_limits<double>::max()))
      flags |= LawChunk::nonfinite;
  }
  return flags;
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
