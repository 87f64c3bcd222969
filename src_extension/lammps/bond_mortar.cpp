/* bond_style mortar: see bond_mortar.h and docs/bond_mortar.md. */

#include "bond_mortar.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_mortar.h"
#include "fix_mortar_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "mortar_force_loop.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#if defined(__AVX__)
#include <immintrin.h>
#endif

using namespace LAMMPS_NS;
using mortar::LawChunk;
using mortar::LawInput;

static constexpr int chunk_size = mortar::kChunkSize;

BondMortar::BondMortar(LAMMPS *lmp) :
    Bond(lmp), per_bond_springs(false), any_damping(false), any_inelastic(false),
    constants_valid(false),
    constants_generation(-1), fix(nullptr), history(nullptr)
{
  writedata = 1;
}

BondMortar::~BondMortar()
{
  if (allocated) memory->destroy(setflag);
}

void BondMortar::allocate()
{
  allocated = 1;
  const int n = atom->nbondtypes + 1;
  memory->create(setflag, n, "bond:setflag");
  for (int i = 0; i < n; i++) setflag[i] = 0;
  coeffs.assign(n, mortar::BondCoeff());
  r0_max.assign(n, 0.0);
  refresh_type_arrays();
}

void BondMortar::refresh_type_arrays()
{
  const int n = static_cast<int>(coeffs.size());
  kn_type.assign(n, 0.0);
  ks_type.assign(n, 0.0);
  strength_type.assign(n, mortar::Strength());
  laws_type.assign(n, mortar::Laws());
  per_bond_springs = any_damping = any_inelastic = false;
  for (int t = 1; t < n; t++) {
    kn_type[t] = coeffs[t].kn;
    ks_type[t] = coeffs[t].ks;
    strength_type[t] = coeffs[t].strength;
    laws_type[t] = coeffs[t].laws;
    if (coeffs[t].laws.inelastic()) any_inelastic = true;
    if (coeffs[t].speeds) per_bond_springs = true;
    if (coeffs[t].damp > 0.0) any_damping = true;
  }
  constants_valid = false;    // applies at the next step, even after `run N pre no`
}

/* ---------------------------------------------------------------------- */

/* bond_coeff N keyword value ...  (mortar_coeff.h parses and validates) */

void BondMortar::coeff(int narg, char **arg)
{
  if (narg < 1) error->all(FLERR, "bond_coeff mortar: expected 'N keyword value ...'");
  if (!allocated) allocate();
  int ilo, ihi;
  utils::bounds(FLERR, arg[0], 1, atom->nbondtypes, ilo, ihi, error);
  mortar::BondCoeff c;
  try {
    c = mortar::parse_bond_coeff(std::vector<std::string>(arg + 1, arg + narg),
                                 "bond_coeff mortar");
  } catch (mortar::InputError &e) {
    error->all(FLERR, e.what());
  }
  for (int i = ilo; i <= ihi; i++) {
    coeffs[i] = c;
    setflag[i] = 1;
  }
  refresh_type_arrays();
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
    if (modify->fix[i] && strcmp(modify->fix[i]->style, "mortar") == 0) {
      fix = static_cast<FixMortar *>(modify->fix[i]);
      found++;
    }
  // Commands such as create_bonds initialise the styles outside a run;
  // the fix is only needed once forces are computed.
  if (found == 0 && update->whichflag != 0)
    error->all(FLERR, "bond_style mortar requires fix mortar: add 'fix ID all mortar' "
                      "before the run");
  if (found > 1) error->all(FLERR, "bond_style mortar: fix mortar is defined {} times", found);
  history = FixMortarHistory::instance(lmp);
  refresh_type_arrays();
}

/* ---------------------------------------------------------------------- */

mortar::Springs BondMortar::springs_of(int type, int i, int j, double r0) const
{
  return mortar::springs_for(coeffs[type], atom->rmass[i], atom->rmass[j], r0);
}

/* Per-bond constants for the bonds of the history store, in its order:
   contact fractions, springs (per bond when given by wave speeds or
   damped), strengths (when types mix in a chunk). */

void BondMortar::rebuild_constants()
{
  FixMortarHistory::Store &store = history->store();
  int **bondlist = neighbor->bondlist;
  const int nbondlist = neighbor->nbondlist;
  double *radius = atom->radius;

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
  // Chunks with a bond of an inelastic type take the scalar path of the
  // laws (mortar::inelastic_pass); the others keep the vectorised pass, so
  // that brittle bonds cost what they did whatever other types do.
  chunk_inelastic_.assign(chunk_type_.size(), 0);
  if (any_inelastic)
    for (int n = 0; n < nbondlist; n++)
      if (bondlist[n][2] > 0 && laws_type[bondlist[n][2]].inelastic())
        chunk_inelastic_[n / chunk_size] = 1;

  fraction_.assign(nbondlist, 0.5);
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
    if (store.r0[n] > r0_max[type]) r0_max[type] = store.r0[n];
    fraction_[n] = mortar::contact_fraction(radius[i], radius[j]);
    if (any_mixed) {
      tension_[n] = strength_type[type].tension;
      cohesion_[n] = strength_type[type].cohesion;
      friction_[n] = strength_type[type].friction;
    }
    if (need_k) {
      const mortar::Springs k = springs_of(type, i, j, store.r0[n]);
      if (coeffs[type].speeds && laws_type[type].inelastic()) check_laws_per_bond(n, type, k);
      kn_[n] = k.kn;
      ks_[n] = k.ks;
      if (any_damping) {
        cn_[n] = k.cn;
        cs_[n] = k.cs;
      }
    }
  }
  constants_valid = true;
  constants_generation = store.generation;
}

/* Springs from wave speeds differ from bond to bond, so the works of
   separation are checked against each bond's springs (mortar::law_problem). */

void BondMortar::check_laws_per_bond(int n, int type, const mortar::Springs &k)
{
  const std::string problem = mortar::law_problem(coeffs[type], k);
  if (problem.empty()) return;
  const int i = neighbor->bondlist[n][0], j = neighbor->bondlist[n][1];
  error->one(FLERR, "bond_coeff mortar {}: bond {}-{} (r0 = {}, springs from vp {} vs {}): {}",
             type, atom->tag[i], atom->tag[j], history->store().r0[n], coeffs[type].vp,
             coeffs[type].vs, problem);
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
  const FixMortarHistory::Store &store = history->store();
  if (!constants_valid || constants_generation != store.generation) rebuild_constants();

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
  history->mark_advanced();
  history->last_compute_setup = update->setupflag != 0;
  clear_upper_vector_state();
}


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
  in.kn_type = kn_type.data();
  in.ks_type = ks_type.data();
  in.strength_type = strength_type.data();
  FixMortarHistory::Store &store = history->store();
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
    in.us = store.us.data() + start;
    in.r0 = store.r0.data() + start;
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
    const bool inelastic = chunk_inelastic_[chunk] != 0;
    int flags;
    if (inelastic) {
      for (int k = 0; k < mortar::kInelasticValues; k++)
        in.inelastic[k] = store.inelastic[k].data() + start;
      in.laws_type = laws_type.data();
      flags = mortar::laws_pass<DAMPED, PERBOND>(in, count, uniform_type, out);
      history->dissipated += out.dissipated_sum(count);
    } else if (uniform_type > 0) {
      flags = mortar::law_pass<DAMPED, PERBOND, EVFLAG, true>(in, count, uniform_type, out);
    } else {
      flags = mortar::law_pass<DAMPED, PERBOND, EVFLAG, false>(in, count, 0, out);
    }
    if (flags & LawChunk::nonfinite) report_nonfinite_in(start, count, out.fx, out.fy);
    if (flags & LawChunk::broken) break_bonds(start, count, out, inelastic);

    mortar::add_forces(rows, count, out, f, torque);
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

void BondMortar::break_bonds(int start, int count, const LawChunk &out, bool inelastic_chunk)
{
  int *rows = neighbor->bondlist[0] + 3 * start;
  const std::vector<int> &slot = history->store().slot;
  for (int c = 0; c < count; c++) {
    if (!out.failure[c]) continue;
    const int i = rows[3 * c], j = rows[3 * c + 1], type = rows[3 * c + 2];
    const int m = slot[start + c];
    if (!inelastic_chunk) {    // the passes of the laws counted their breaks' energy already
      const int n = start + c;
      const double kn = kn_.empty() ? kn_type[type] : kn_[n];
      const double ks = ks_.empty() ? ks_type[type] : ks_[n];
      history->dissipated += mortar::brittle_release(out.fn_el[c], out.fs_el[c], kn, ks);
    }
    rows[3 * c + 2] = 0;
    atom->bond_type[i][m] = 0;
    history->drop(start + c);
    fix->record_break(i, j, type, out.failure[c], out.fn_el[c], out.fs_el[c]);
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
  const FixMortarHistory::Store &store = history->store();
  for (int c = 0; c < count; c++) {
    const int i = rows[3 * c], j = rows[3 * c + 1];
    const double us = store.us[start + c];
    if (rows[3 * c + 2] > 0 &&
        (!std::isfinite(fx[c] + fy[c] + us) || !finite_atom(i) || !finite_atom(j)))
      report_nonfinite(i, j, store.r0[start + c], us);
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
   within r0 + skin, so report 2/3 of the largest r0 seen. Where the value
   does not set the cutoff (a pair style or comm_modify cutoff is given),
   LAMMPS only compares it with the cutoff, at every reneighbouring; fix
   mortar checks the real bond lengths once per run instead (its setup), so
   the value is reported during setup only and the warning is not repeated. */

double BondMortar::equilibrium_distance(int type)
{
  if (!allocated || type >= static_cast<int>(r0_max.size())) return 0.0;
  const bool sets_cutoff = !force->pair && comm->cutghostuser == 0.0;
  if (!sets_cutoff && !update->setupflag) return 0.0;
  return r0_max[type] / 1.5;
}

void BondMortar::write_restart(FILE *fp)
{
  std::vector<double> buf(mortar::kCoeffDoubles * atom->nbondtypes);
  for (int i = 1; i <= atom->nbondtypes; i++)
    mortar::pack_coeff(coeffs[i], &buf[mortar::kCoeffDoubles * (i - 1)]);
  fwrite(buf.data(), sizeof(double), buf.size(), fp);
}

void BondMortar::read_restart(FILE *fp)
{
  allocate();
  const int n = atom->nbondtypes;
  std::vector<double> buf(mortar::kCoeffDoubles * n);
  if (comm->me == 0) utils::sfread(FLERR, buf.data(), sizeof(double), buf.size(), fp, nullptr, error);
  MPI_Bcast(buf.data(), static_cast<int>(buf.size()), MPI_DOUBLE, 0, world);
  try {
    for (int i = 1; i <= n; i++) {
      coeffs[i] = mortar::unpack_coeff(&buf[mortar::kCoeffDoubles * (i - 1)]);
      setflag[i] = coeffs[i].set ? 1 : 0;
    }
  } catch (mortar::InputError &e) {
    error->all(FLERR, "read_restart: bond_style mortar: {}", e.what());
  }
  refresh_type_arrays();
}

void BondMortar::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->nbondtypes; i++)
    fmt::print(fp, "{} {}\n", i, mortar::coeff_text(coeffs[i]));
}

/* The bond's elastic forces and energy from the law, without advancing it. */

mortar::Result BondMortar::state_of(int i, int m, int j)
{
  const int type = atom->bond_type[i][m];
  double **x = atom->x;
  const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
  const double *rec = history->record(i, m);
  mortar::State state;
  const bool seen = rec[mortar::PARTNER] == static_cast<double>(atom->tag[j]);
  state.r0 = seen ? rec[mortar::R0] : sqrt(dx * dx + dy * dy);
  state.us = seen ? rec[mortar::US] : 0.0;
  const mortar::Springs k = springs_of(type, i, j, state.r0);
  const double none[mortar::kInelasticValues] = {0.0, 0.0, 0.0, 0.0};
  return mortar::evaluate_static(dx, dy, mortar::contact_fraction(atom->radius[i], atom->radius[j]),
                                 state, seen ? rec + mortar::INELASTIC : none, k,
                                 strength_type[type], laws_type[type]);
}

/* Energy and radial force of the bond between atoms i and j, for compute
   bond/local. fforce * (x_i - x_j) is the normal force on i. */

double BondMortar::single(int type, double rsq, int i, int j, double &fforce)
{
  fforce = 0.0;
  if (!history || type <= 0) return 0.0;
  tagint *tag = atom->tag;
  int owner = i, partner = j;
  int m = (i < atom->nlocal) ? history->find_slot(i, tag[j]) : -1;
  if (m < 0 && j < atom->nlocal) {
    owner = j;
    partner = i;
    m = history->find_slot(j, tag[i]);
  }
  if (m < 0) return 0.0;
  const mortar::Result r = state_of(owner, m, partner);
  const double dist = sqrt(rsq);
  if (dist > 0.0) fforce = -r.fn_elastic / dist;
  return r.energy;
}

double BondMortar::memory_usage()
{
  const double per_bond = fraction_.capacity() + 0.5 * chunk_type_.capacity() +
                          tension_.capacity() + cohesion_.capacity() + friction_.capacity() +
                          kn_.capacity() + ks_.capacity() + cn_.capacity() + cs_.capacity();
  return Bond::memory_usage() + per_bond * sizeof(double);
}
