/* bond_style mortar: see bond_mortar.h and docs/bond_mortar.md. */

#include "bond_mortar.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_mortar.h"
#include "force.h"
#include "lammps_compat.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <limits>
#if defined(__AVX__)
#include <immintrin.h>
#endif

using namespace LAMMPS_NS;

BondMortar::BondMortar(LAMMPS *lmp) :
    Bond(lmp), per_bond_springs(false), cache_valid(false), cache_ncalls(-1), any_damping(false),
    history_dirty(false), fix(nullptr)
{
  writedata = 1;
}

BondMortar::~BondMortar()
{
  // Keep the latest history if the fix outlives this style.
  if (fix && mortar_compat::find_fix_by_style(modify, "^mortar$") >= 0) sync_history();
  if (allocated) memory->destroy(setflag);
}

void BondMortar::allocate()
{
  allocated = 1;
  const int n = atom->nbondtypes + 1;
  memory->create(setflag, n, "bond:setflag");
  for (int i = 0; i < n; i++) setflag[i] = 0;
  kn.assign(n, 0.0);
  ks.assign(n, 0.0);
  vp.assign(n, 0.0);
  vs.assign(n, 0.0);
  damp.assign(n, 0.0);
  speed_given.assign(n, 0);
  strength.assign(n, mortar::Strength());
  r0_max.assign(n, 0.0);
}

/* ---------------------------------------------------------------------- */

bool BondMortar::parse_strength(const char *keyword, const char *value, double &out)
{
  if (strcmp(value, "inf") == 0 || strcmp(value, "INF") == 0) {
    out = mortar::kInfinity;
    return true;
  }
  out = utils::numeric(FLERR, value, false, lmp);
  if (!(out >= 0.0))
    error->all(FLERR, "bond_coeff mortar: {} must be >= 0 or inf, got {}", keyword, value);
  return true;
}

/* bond_coeff N keyword value ... */

void BondMortar::coeff(int narg, char **arg)
{
  if (narg < 3 || narg % 2 == 0)
    error->all(FLERR, "bond_coeff mortar: expected 'N keyword value ...', got {} arguments",
               narg);
  if (!allocated) allocate();

  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);

  double kn_ = -1, ks_ = -1, vp_ = -1, vs_ = -1, damp_ = 0.0;
  mortar::Strength s;
  for (int iarg = 1; iarg < narg; iarg += 2) {
    const char *key = arg[iarg];
    const char *val = arg[iarg + 1];
    auto positive = [&](const char *name) {
      double v = utils::numeric(FLERR, val, false, lmp);
      if (!(v > 0.0) || !std::isfinite(v))
        error->all(FLERR, "bond_coeff mortar: {} must be a finite number > 0, got {}", name, val);
      return v;
    };
    auto nonnegative = [&](const char *name) {
      double v = utils::numeric(FLERR, val, false, lmp);
      if (!(v >= 0.0) || !std::isfinite(v))
        error->all(FLERR, "bond_coeff mortar: {} must be a finite number >= 0, got {}", name, val);
      return v;
    };
    if (strcmp(key, "kn") == 0) kn_ = positive("kn");
    else if (strcmp(key, "ks") == 0) ks_ = positive("ks");
    else if (strcmp(key, "vp") == 0) vp_ = positive("vp");
    else if (strcmp(key, "vs") == 0) vs_ = positive("vs");
    else if (strcmp(key, "tension") == 0) parse_strength("tension", val, s.tension);
    else if (strcmp(key, "cohesion") == 0) parse_strength("cohesion", val, s.cohesion);
    else if (strcmp(key, "friction") == 0) s.friction = nonnegative("friction");
    else if (strcmp(key, "damp") == 0) damp_ = nonnegative("damp");
    else
      error->all(FLERR,
                 "bond_coeff mortar: unknown keyword '{}' (expected kn ks vp vs tension "
                 "cohesion friction damp)",
                 key);
  }

  const bool springs = kn_ > 0 || ks_ > 0;
  const bool speeds = vp_ > 0 || vs_ > 0;
  if (springs && speeds)
    error->all(FLERR, "bond_coeff mortar: give either 'kn K ks K' or 'vp V vs V', not both");
  if (springs && (kn_ < 0 || ks_ < 0))
    error->all(FLERR, "bond_coeff mortar: kn and ks must be given together");
  if (speeds && (vp_ < 0 || vs_ < 0))
    error->all(FLERR, "bond_coeff mortar: vp and vs must be given together");
  if (!springs && !speeds)
    error->all(FLERR, "bond_coeff mortar: a stiffness pair is required: 'kn K ks K' or 'vp V vs V'");

  for (int i = ilo; i <= ihi; i++) {
    kn[i] = springs ? kn_ : 0.0;
    ks[i] = springs ? ks_ : 0.0;
    vp[i] = speeds ? vp_ : 0.0;
    vs[i] = speeds ? vs_ : 0.0;
    speed_given[i] = speeds ? 1 : 0;
    damp[i] = damp_;
    strength[i] = s;
    setflag[i] = 1;
  }
}

/* ---------------------------------------------------------------------- */

void BondMortar::init_style()
{
  if (domain->dimension != 2)
    error->all(FLERR, "bond_style mortar is 2D only (dimension 2); this input is 3D");
  if (!force->newton_bond)
    error->all(FLERR, "bond_style mortar requires newton_bond on ('newton on' or 'newton on on')");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "bond_style mortar requires per-atom radius, mass, omega and torque: "
                      "use 'atom_style hybrid sphere bond'");
  if (!comm->ghost_velocity)
    error->all(FLERR, "bond_style mortar requires ghost velocities: use 'comm_modify vel yes'");

  fix = nullptr;
  int found = 0;
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "mortar") == 0) {
      fix = static_cast<FixMortar *>(modify->fix[i]);
      found++;
    }
  // Commands such as create_bonds initialise the styles outside a run;
  // the fix is only needed once forces are computed.
  if (found == 0 && update->whichflag != 0)
    error->all(FLERR, "bond_style mortar requires fix mortar: add 'fix ID all mortar' "
                      "before the run");
  if (found > 1) error->all(FLERR, "bond_style mortar: fix mortar is defined {} times", found);

  any_damping = per_bond_springs = false;
  for (int i = 1; i <= atom->nbondtypes; i++) {
    if (damp[i] > 0.0) any_damping = true;
    if (speed_given[i]) per_bond_springs = true;
  }
  sync_history();
  cache_valid = false;
}

/* ---------------------------------------------------------------------- */

mortar::Springs BondMortar::springs_of(int type, int i, int j, double r0) const
{
  const double mi = atom->rmass[i], mj = atom->rmass[j];
  mortar::Springs k;
  if (speed_given[type]) {
    k.kn = mortar::stiffness_from_speed(vp[type], mi, mj, r0);
    k.ks = mortar::stiffness_from_speed(vs[type], mi, mj, r0);
  } else {
    k.kn = kn[type];
    k.ks = ks[type];
  }
  if (damp[type] > 0.0) {
    k.cn = mortar::dashpot(damp[type], k.kn, mi, mj);
    k.cs = mortar::dashpot(damp[type], k.ks, mi, mj);
  }
  return k;
}

/* Gather, for every bond-list entry, its history and constants into
   bond-ordered arrays, and give a bond seen for the first time its
   reference length. Runs after each neighbour build. */

void BondMortar::rebuild_cache()
{
  sync_history();
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  double **x = atom->x;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  int **bond_type = atom->bond_type;

  // Chunks whose bonds all have one type get its constants broadcast; in
  // the others every bond reads its own from bond-ordered arrays (streamed
  // loads instead of gathers by type).
  chunk_type_.assign((nbondlist + chunk_size - 1) / chunk_size, 0);
  bool any_mixed = false;
  for (int chunk = 0, start = 0; start < nbondlist; chunk++, start += chunk_size) {
    const int end = std::min(start + chunk_size, nbondlist);
    int common = bondlist[start][2];
    for (int n = start; n < end && common > 0; n++)
      if (bondlist[n][2] != common) common = 0;
    chunk_type_[chunk] = common;
    if (common <= 0) any_mixed = true;
  }

  r0_.assign(nbondlist, 0.0);
  us_.assign(nbondlist, 0.0);
  fraction_.assign(nbondlist, 0.5);
  history_of_.assign(nbondlist, nullptr);
  tension_.assign(any_mixed ? nbondlist : 0, 0.0);
  cohesion_.assign(any_mixed ? nbondlist : 0, 0.0);
  friction_.assign(any_mixed ? nbondlist : 0, 0.0);
  const bool need_k = per_bond_springs || any_damping || any_mixed;
  kn_.assign(need_k ? nbondlist : 0, 0.0);
  ks_.assign(need_k ? nbondlist : 0, 0.0);
  cn_.assign(any_damping ? nbondlist : 0, 0.0);
  cs_.assign(any_damping ? nbondlist : 0, 0.0);

  for (int n = 0; n < nbondlist; n++) {
    const int type = bondlist[n][2];
    if (type <= 0) continue;
    const int i = bondlist[n][0], j = bondlist[n][1];
    const int m = fix->find_slot(i, tag[j]);
    if (m < 0 || bond_type[i][m] != type)
      error->one(FLERR, "bond_style mortar: bond {}-{} not found in the bond list of atom {}",
                 tag[i], tag[j], tag[i]);
    double *h = fix->history(i, m);
    if (h[FixMortar::PARTNER] != static_cast<double>(tag[j])) {
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      const double r0 = sqrt(dx * dx + dy * dy);
      if (!(r0 > 1e-12 * (radius[i] + radius[j])))
        error->one(FLERR,
                   "bond_style mortar: bonded atoms {} and {} coincide (r0 = {}); a bond needs "
                   "distinct centres",
                   tag[i], tag[j], r0);
      h[FixMortar::PARTNER] = static_cast<double>(tag[j]);
      h[FixMortar::R0] = r0;
      h[FixMortar::US] = 0.0;
    }
    if (h[FixMortar::R0] > r0_max[type]) r0_max[type] = h[FixMortar::R0];
    history_of_[n] = h;
    r0_[n] = h[FixMortar::R0];
    us_[n] = h[FixMortar::US];
    fraction_[n] = mortar::contact_fraction(radius[i], radius[j]);
    if (any_mixed) {
      tension_[n] = strength[type].tension;
      cohesion_[n] = strength[type].cohesion;
      friction_[n] = strength[type].friction;
    }
    if (need_k) {
      const mortar::Springs k = springs_of(type, i, j, r0_[n]);
      kn_[n] = k.kn;
      ks_[n] = k.ks;
      if (any_damping) {
        cn_[n] = k.cn;
        cs_[n] = k.cs;
      }
    }
  }
  cache_valid = true;
  cache_ncalls = neighbor->ncalls;
}

void BondMortar::sync_history()
{
  if (!history_dirty) return;
  const int n = static_cast<int>(history_of_.size());
  for (int b = 0; b < n; b++)
    if (history_of_[b]) history_of_[b][FixMortar::US] = us_[b];
  history_dirty = false;
}

/* ---------------------------------------------------------------------- */

/* Built with -march (MORTAR_ARCH), the vectorised loop may leave the upper
   halves of the vector registers dirty (GCC 12 does not always clear them
   after the damped loop); the SSE code of Debian's LAMMPS that runs next
   (fix nve/sphere, the pair style) then runs ~3.5 x slower. One vzeroupper
   per step clears them. (The multi-versioned law pass of the portable
   build returns through GCC's own vzeroupper.) */

static inline void clear_upper_vector_state()
{
#if defined(__AVX__)
  _mm256_zeroupper();
#endif
}

void BondMortar::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (!cache_valid || cache_ncalls != neighbor->ncalls ||
      static_cast<int>(r0_.size()) != neighbor->nbondlist)
    rebuild_cache();

  const bool perbond = per_bond_springs || any_damping;
  if (any_damping) {
    if (evflag) eval<true, true, true>();
    else eval<true, true, false>();
  } else if (perbond) {
    if (evflag) eval<false, true, true>();
    else eval<false, true, false>();
  } else {
    if (evflag) eval<false, false, true>();
    else eval<false, false, false>();
  }
  history_dirty = true;
  fix->history_stale = true;
  clear_upper_vector_state();
}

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

namespace {

using mortar::Strength;

// The law's results for a chunk of the bond list, one lane per bond.
struct LawChunk {
  enum Flags : int { broken = 1, nonfinite = 2 };
  static constexpr int size = BondMortar::chunk_size;
  alignas(64) double fx[size], fy[size], ti[size], tj[size];
  alignas(64) double fn_el[size], fs_el[size], energy[size];
  alignas(64) int failure[size];
};

// What the law reads for a chunk: LAMMPS's flat per-atom arrays, the bond
// list and the bond-ordered working arrays of BondMortar.
struct LawInput {
  const double *x, *v, *omega;
  const int *rows;    // bond list rows (i, j, type) of the chunk
  double *us;         // of the chunk, advanced in place
  const double *r0, *fraction, *kn_bond, *ks_bond, *cn_bond, *cs_bond;    // of the chunk
  const double *tension_bond, *cohesion_bond, *friction_bond;    // of a mixed chunk
  const double *kn_type, *ks_type;
  const Strength *strength_type;
  double dt;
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

// Second pass: the chunk's forces and torques onto the atoms, in bond
// order. Owner atoms come in runs (the list is ordered by owner): their
// force and torque are summed in registers over the run.
void add_forces(const int *rows, int count, const LawChunk &out, double *__restrict f,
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

}    // namespace

template <bool DAMPED, bool PERBOND, bool EVFLAG> void BondMortar::eval()
{
  double *f = atom->f[0];
  double *torque = atom->torque[0];
  const double *x = atom->x[0];
  int *bondlist = neighbor->nbondlist ? neighbor->bondlist[0] : nullptr;    // rows of 3
  const int nbondlist = neighbor->nbondlist;
  const int nlocal = atom->nlocal;

  LawInput in = LawInput();
  in.x = atom->x[0];    // flat views of LAMMPS's contiguous per-atom arrays
  in.v = atom->v[0];
  in.omega = atom->omega[0];
  in.kn_type = kn.data();
  in.ks_type = ks.data();
  in.strength_type = strength.data();
  // Setup recomputes forces at a step already taken: no new displacement.
  in.dt = update->setupflag ? 0.0 : update->dt;

  // Two passes over chunks of the bond list. The first evaluates the law
  // for every bond of the chunk with no writes to shared atoms, so the
  // compiler can vectorise it across bonds; the second adds the forces to
  // the atoms, which needs the bond order (two bonds may share an atom).
  // Chunks keep the intermediate forces in L1.
  LawChunk out;
  for (int start = 0, chunk = 0; start < nbondlist; start += chunk_size, chunk++) {
    const int count = std::min(chunk_size, nbondlist - start);
    const int *rows = bondlist + 3 * start;
    in.rows = rows;
    in.us = us_.data() + start;
    in.r0 = r0_.data() + start;
    in.fraction = fraction_.data() + start;
    if (!kn_.empty()) {
      in.kn_bond = kn_.data() + start;
      in.ks_bond = ks_.data() + start;
    }
    if (!tension_.empty()) {
      in.tension_bond = tension_.data() + start;
      in.cohesion_bond = cohesion_.data() + start;
      in.friction_bond = friction_.data() + start;
    }
    if (DAMPED) {
      in.cn_bond = cn_.data() + start;
      in.cs_bond = cs_.data() + start;
    }
    const int uniform_type = chunk_type_[chunk];
    const int flags = uniform_type > 0
        ? law_pass<DAMPED, PERBOND, EVFLAG, true>(in, count, uniform_type, out)
        : law_pass<DAMPED, PERBOND, EVFLAG, false>(in, count, 0, out);
    if (flags & LawChunk::nonfinite) report_nonfinite_in(start, count, out.fx, out.fy);
    if (flags & LawChunk::broken) break_bonds(start, count, out.failure, out.fn_el, out.fs_el);

    add_forces(rows, count, out, f, torque);
    if (EVFLAG)
      for (int c = 0; c < count; c++) {
        if (rows[3 * c + 2] <= 0) continue;
        const int i3 = 3 * rows[3 * c], j3 = 3 * rows[3 * c + 1];
        tally(i3 / 3, j3 / 3, nlocal, out.energy[c], out.fx[c], out.fy[c], x[i3] - x[j3],
              x[i3 + 1] - x[j3 + 1]);
      }
  }
}

/* A NaN or infinite bond force would spread silently through the system:
   stop with the two atoms, their positions and the bond's state. */

void BondMortar::report_nonfinite(int i, int j, double r0, double us)
{
  double **x = atom->x, **v = atom->v;
  error->one(FLERR,
             "bond_style mortar: non-finite force in bond {}-{} at step {}: x{} = ({}, {}), "
             "x{} = ({}, {}), v{} = ({}, {}), v{} = ({}, {}), r0 = {}, us = {}; the time step "
             "may be too large or the particles coincide",
             atom->tag[i], atom->tag[j], update->ntimestep, atom->tag[i], x[i][0], x[i][1],
             atom->tag[j], x[j][0], x[j][1], atom->tag[i], v[i][0], v[i][1], atom->tag[j],
             v[j][0], v[j][1], r0, us);
}

/* Bonds of one chunk that failed this step: off in the bond list and in
   the owner's bond slots, and logged by fix mortar. */

void BondMortar::break_bonds(int start, int count, const int *failure, const double *fn_el,
                             const double *fs_el)
{
  int *rows = neighbor->bondlist[0] + 3 * start;
  for (int c = 0; c < count; c++) {
    if (!failure[c]) continue;
    const int i = rows[3 * c], j = rows[3 * c + 1], type = rows[3 * c + 2];
    rows[3 * c + 2] = 0;
    history_of_[start + c] = nullptr;
    const int slot = fix->find_slot(i, atom->tag[j]);
    atom->bond_type[i][slot] = 0;
    fix->record_break(i, j, slot, type, failure[c], fn_el[c], fs_el[c]);
  }
}

/* Find the bond of a chunk whose force is not finite and stop there. A
   bond whose infinite force also broke it carries no force, so the atoms'
   state is checked as well. */

void BondMortar::report_nonfinite_in(int start, int count, const double *fx, const double *fy)
{
  const int *rows = neighbor->bondlist[0] + 3 * start;
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  auto finite_atom = [&](int i) {
    return std::isfinite(x[i][0] + x[i][1] + v[i][0] + v[i][1] + omega[i][2]);
  };
  for (int c = 0; c < count; c++) {
    const int i = rows[3 * c], j = rows[3 * c + 1];
    const double us = us_[start + c];
    if (rows[3 * c + 2] > 0 &&
        (!std::isfinite(fx[c] + fy[c] + us) || !finite_atom(i) || !finite_atom(j)))
      report_nonfinite(i, j, r0_[start + c], us);
  }
  error->one(FLERR, "bond_style mortar: non-finite bond force at step {} in bond list entries "
                    "{}-{}, but no bond or atom state there is non-finite",
             update->ntimestep, start, start + count - 1);
}

/* Energy and virial of a non-central pair force (fx, fy) on i, with
   del = x_i - x_j; the convention of LAMMPS's granular pair styles. */

void BondMortar::tally(int i, int j, int nlocal, double ebond, double fx, double fy, double delx,
                       double dely)
{
  if (eflag_either) {
    if (eflag_global) energy += ebond;
    if (eflag_atom) {    // ghost halves are summed back by the reverse communication
      eatom[i] += 0.5 * ebond;
      eatom[j] += 0.5 * ebond;
    }
  }
  if (vflag_either) {
    const double v0 = delx * fx, v1 = dely * fy, v3 = delx * fy;
    if (vflag_global) {
      virial[0] += v0;
      virial[1] += v1;
      virial[3] += v3;
    }
    if (vflag_atom) {
      vatom[i][0] += 0.5 * v0;
      vatom[i][1] += 0.5 * v1;
      vatom[i][3] += 0.5 * v3;
      vatom[j][0] += 0.5 * v0;
      vatom[j][1] += 0.5 * v1;
      vatom[j][3] += 0.5 * v3;
    }
  }
}

/* ---------------------------------------------------------------------- */

/* LAMMPS sizes the ghost cutoff from 1.5 x this value + skin, a margin
   meant for angles and dihedrals; a mortar bond only needs its partner
   within r0 + skin, so report 2/3 of the largest r0 seen. */

double BondMortar::equilibrium_distance(int type)
{
  if (!allocated || type >= static_cast<int>(r0_max.size())) return 0.0;
  return r0_max[type] / 1.5;
}

void BondMortar::write_restart(FILE *fp)
{
  const int n = atom->nbondtypes;
  fwrite(&kn[1], sizeof(double), n, fp);
  fwrite(&ks[1], sizeof(double), n, fp);
  fwrite(&vp[1], sizeof(double), n, fp);
  fwrite(&vs[1], sizeof(double), n, fp);
  fwrite(&damp[1], sizeof(double), n, fp);
  for (int i = 1; i <= n; i++) {
    const double values[3] = {strength[i].tension, strength[i].cohesion, strength[i].friction};
    fwrite(values, sizeof(double), 3, fp);
  }
}

void BondMortar::read_restart(FILE *fp)
{
  allocate();
  const int n = atom->nbondtypes;
  std::vector<double> buf(8 * n);
  if (comm->me == 0) {
    for (int k = 0; k < 5; k++)
      utils::sfread(FLERR, &buf[k * n], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &buf[5 * n], sizeof(double), 3 * n, fp, nullptr, error);
  }
  MPI_Bcast(buf.data(), 8 * n, MPI_DOUBLE, 0, world);
  for (int i = 1; i <= n; i++) {
    kn[i] = buf[i - 1];
    ks[i] = buf[n + i - 1];
    vp[i] = buf[2 * n + i - 1];
    vs[i] = buf[3 * n + i - 1];
    damp[i] = buf[4 * n + i - 1];
    speed_given[i] = vp[i] > 0.0 ? 1 : 0;
    strength[i].tension = buf[5 * n + 3 * (i - 1)];
    strength[i].cohesion = buf[5 * n + 3 * (i - 1) + 1];
    strength[i].friction = buf[5 * n + 3 * (i - 1) + 2];
    setflag[i] = 1;
  }
}

static std::string strength_text(double value)
{
  return std::isinf(value) ? std::string("inf") : fmt::format("{:.17g}", value);
}

void BondMortar::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->nbondtypes; i++) {
    std::string line = speed_given[i] ? fmt::format("{} vp {:.17g} vs {:.17g}", i, vp[i], vs[i])
                                      : fmt::format("{} kn {:.17g} ks {:.17g}", i, kn[i], ks[i]);
    line += fmt::format(" tension {} cohesion {} friction {:.17g} damp {:.17g}\n",
                        strength_text(strength[i].tension), strength_text(strength[i].cohesion),
                        strength[i].friction, damp[i]);
    fputs(line.c_str(), fp);
  }
}

/* Energy and radial force of the bond between local atoms i and j, for
   compute bond/local. fforce * (x_i - x_j) is the normal force on i. */

double BondMortar::single(int type, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  if (!fix || type <= 0) return 0.0;
  sync_history();
  tagint *tag = atom->tag;
  int owner = i, partner = j;
  int m = (i < atom->nlocal) ? fix->find_slot(i, tag[j]) : -1;
  if (m < 0 && j < atom->nlocal) {
    owner = j;
    partner = i;
    m = fix->find_slot(j, tag[i]);
  }
  const double r = sqrt(rsq);
  if (m < 0) return 0.0;
  const double *h = fix->history(owner, m);
  if (h[FixMortar::PARTNER] != static_cast<double>(tag[partner])) return 0.0;    // not yet seen
  const mortar::Springs k = springs_of(type, owner, partner, h[FixMortar::R0]);
  const double stretch = r - h[FixMortar::R0];
  if (r > 0.0) fforce = -k.kn * stretch / r;
  return 0.5 * (k.kn * stretch * stretch + k.ks * h[FixMortar::US] * h[FixMortar::US]);
}

double BondMortar::memory_usage()
{
  const double per_bond = r0_.capacity() + us_.capacity() + fraction_.capacity() +
                         0.5 * chunk_type_.capacity() + tension_.capacity() +
                         cohesion_.capacity() + friction_.capacity() +
                         kn_.capacity() + ks_.capacity() + cn_.capacity() + cs_.capacity() +
                         history_of_.capacity();
  return Bond::memory_usage() + per_bond * sizeof(double);
}
