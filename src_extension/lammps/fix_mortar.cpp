/* fix mortar: see fix_mortar.h and docs/fix_mortar.md. */

#include "fix_mortar.h"

#include "atom.h"
#include "atom_vec.h"
#include "bond_mortar.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lammps_compat.h"
#include "memory.h"
#include "modify.h"
#include "output.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int BREAK_COLUMNS = mortar::kBreakColumns;

FixMortar::FixMortar(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), history_stale(false), history_(nullptr), width(0), dtcheck(DtCheck::warn), log_file(nullptr),
    breaks_every(0), bonds_every(0), check_every(100), compact_pending(true), broken_tension(0), broken_shear(0), local_rows(nullptr),
    max_local_rows(0), coordination(nullptr), max_coordination(0), dtcrit_step(-1),
    dtcrit_value(0.0)
{
  if (igroup != 0)
    error->all(FLERR, "fix {} mortar: the group must be 'all' (the fix keeps the history of "
                      "every mortar bond), got '{}'", id, arg[1]);
  for (int i = 0; i < modify->nfix; i++)
    if (strcmp(modify->fix[i]->style, "mortar") == 0 && strcmp(modify->fix[i]->id, id) != 0)
      error->all(FLERR, "fix {} mortar: fix mortar is already defined (ID {}); define it once",
                 id, modify->fix[i]->id);
  if (!atom->avec->bonds_allow)
    error->all(FLERR, "fix {} mortar: the atom style has no bonds: use 'atom_style hybrid "
                      "sphere bond'", id);

  bool append = false;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg)
      error->all(FLERR, "fix {} mortar: keyword '{}' needs a value", id, arg[iarg]);
    const char *key = arg[iarg], *val = arg[iarg + 1];
    if (strcmp(key, "dtcheck") == 0) {
      if (strcmp(val, "warn") == 0) dtcheck = DtCheck::warn;
      else if (strcmp(val, "error") == 0) dtcheck = DtCheck::error;
      else if (strcmp(val, "off") == 0) dtcheck = DtCheck::off;
      else error->all(FLERR, "fix {} mortar: dtcheck must be warn, error or off, got '{}'", id, val);
    } else if (strcmp(key, "log") == 0) {
      log_path = val;
    } else if (strcmp(key, "append") == 0) {
      if (strcmp(val, "yes") == 0) append = true;
      else if (strcmp(val, "no") == 0) append = false;
      else error->all(FLERR, "fix {} mortar: append must be yes or no, got '{}'", id, val);
    } else if (strcmp(key, "breaks") == 0 || strcmp(key, "bonds") == 0) {
      const int every = utils::inumeric(FLERR, val, false, lmp);
      if (every <= 0)
        error->all(FLERR, "fix {} mortar: {} needs a positive number of steps, got {}", id, key,
                   val);
      (strcmp(key, "breaks") == 0 ? breaks_every : bonds_every) = every;
    } else if (strcmp(key, "check") == 0) {
      check_every = utils::inumeric(FLERR, val, false, lmp);
      if (check_every < 0)
        error->all(FLERR, "fix {} mortar: check needs a number of steps >= 0 (0 = off), got {}",
                   id, val);
    } else
      error->all(FLERR, "fix {} mortar: unknown keyword '{}' (expected dtcheck, log, append, "
                        "breaks, bonds, check)", id, key);
  }

  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extvector = 0;
  nevery = 1;
  comm_forward = 1;
  comm_reverse = 1;
  if (breaks_every > 0) {
    local_flag = 1;
    size_local_cols = BREAK_COLUMNS;
    size_local_rows = 0;
    local_freq = breaks_every;
  }

  width = std::max(1, atom->bond_per_atom) * NHISTORY;
  maxexchange = width;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);

  if (!log_path.empty() && comm->me == 0) {
    log_file = fopen(log_path.c_str(), append ? "a" : "w");
    if (!log_file)
      error->one(FLERR, "fix {} mortar: cannot open breakage log '{}': {}", id, log_path,
                 utils::getsyserror());
    if (!append) fputs(mortar::kBreakLogHeader, log_file);
  }
}

FixMortar::~FixMortar()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  if (bonds_every > 0) {
    const int ibonds = modify->find_fix(std::string(id) + "_bonds");
    if (ibonds >= 0) modify->delete_fix(ibonds);
  }
  memory->destroy(history_);
  memory->destroy(local_rows);
  memory->destroy(coordination);
  if (log_file) fclose(log_file);
}

int FixMortar::setmask()
{
  return PRE_EXCHANGE | MIN_PRE_EXCHANGE | END_OF_STEP | MIN_POST_FORCE | POST_RUN;
}

void FixMortar::post_constructor()
{
  if (bonds_every > 0)
    modify->add_fix(fmt::format("{}_bonds all MORTAR_BONDS {} {}", id, bonds_every, id));
}

void FixMortar::init()
{
  if (!force->bond || strcmp(force->bond_style, "mortar") != 0)
    error->all(FLERR, "fix {} mortar requires bond_style mortar", id);
  if (std::max(1, atom->bond_per_atom) * NHISTORY != width)
    error->all(FLERR, "fix {} mortar: bonds per atom changed since the fix was defined", id);
  if (force->special_lj[1] != 1.0 && comm->me == 0)
    error->warning(FLERR,
                   "fix {} mortar: special_bonds lj 1-2 weight is {}, not 1: a pair style "
                   "that honours it would not let broken pairs touch",
                   id, force->special_lj[1]);
  static_cast<BondMortar *>(force->bond)->invalidate_cache();
}

/* ---------------------------------------------------------------------- */

void FixMortar::setup(int)
{
  process_breaks();
  if (breaks_every > 0 && update->ntimestep % breaks_every == 0) refresh_local_array();
  check_timestep();
}

void FixMortar::min_setup(int vflag)
{
  setup(vflag);
}

/* Breaks are reduced over the ranks only when someone looks: at output
   steps (thermo bonds, dumps, restarts), local-array refreshes, the end of
   the run, and whenever the global vector is read (fix halt, variables);
   each rank keeps its records until then, so nothing is lost and there is
   no global synchronisation on the other steps. */

void FixMortar::end_of_step()
{
  const bigint step = update->ntimestep;
  if (check_every > 0 && step % check_every == 0) check_finite();
  const bool refresh = breaks_every > 0 && step % breaks_every == 0;
  if (refresh || step == output->next || step == update->laststep) process_breaks();
  if (refresh) refresh_local_array();
}

void FixMortar::min_post_force(int)
{
  process_breaks();
}

/* Stop at the first atom whose position, velocity, force, angular velocity
   or torque is NaN or infinite, naming it, rather than carry on silently. */

void FixMortar::check_finite()
{
  const int nlocal = atom->nlocal;
  double **arrays[5] = {atom->x, atom->v, atom->f, atom->omega, atom->torque};
  const char *names[5] = {"position", "velocity", "force", "angular velocity", "torque"};
  for (int i = 0; i < nlocal; i++)
    for (int a = 0; a < 5; a++) {
      const double *q = arrays[a][i];
      if (std::isfinite(q[0] + q[1] + q[2])) continue;
      error->one(FLERR,
                 "fix {} mortar: atom {} has a non-finite {} ({}, {}, {}) at step {}; the time "
                 "step may be too large (critical {:.6g}) or a force diverged",
                 id, atom->tag[i], names[a], q[0], q[1], q[2], update->ntimestep, dtcrit_value);
    }
}

/* ---------------------------------------------------------------------- */

void FixMortar::sync_history()
{
  if (!history_stale) return;
  history_stale = false;
  if (force->bond && strcmp(force->bond_style, "mortar") == 0)
    static_cast<BondMortar *>(force->bond)->sync_history();
}

void FixMortar::setup_pre_exchange()
{
  sync_history();
  compact_pending = true;    // bonds of type 0 may come from a data or restart file
  remove_broken_bonds();
}

void FixMortar::pre_exchange()
{
  sync_history();
  remove_broken_bonds();
}

void FixMortar::min_pre_exchange()
{
  sync_history();
  remove_broken_bonds();
}

/* A broken bond has type 0 from the step it breaks. Before the next
   neighbour build it leaves its owner's bond list altogether (history
   slots shift with it): LAMMPS's bond-list builder would otherwise still
   look up the partner, which may have flown out of reach, and stop with
   "Bond atoms missing". Called only where the bond list is rebuilt next. */

void FixMortar::remove_broken_bonds()
{
  if (!compact_pending) return;
  compact_pending = false;
  int *num_bond = atom->num_bond;
  int **bond_type = atom->bond_type;
  tagint **bond_atom = atom->bond_atom;
  for (int i = 0; i < atom->nlocal; i++) {
    int kept = 0;
    for (int m = 0; m < num_bond[i]; m++) {
      if (bond_type[i][m] <= 0) continue;
      if (kept != m) {
        bond_type[i][kept] = bond_type[i][m];
        bond_atom[i][kept] = bond_atom[i][m];
        memcpy(history(i, kept), history(i, m), sizeof(double) * NHISTORY);
      }
      kept++;
    }
    for (int m = kept; m < num_bond[i]; m++) history(i, m)[PARTNER] = 0.0;
    num_bond[i] = kept;
  }
}

void FixMortar::post_run()
{
  sync_history();
  process_breaks();
}

/* ---------------------------------------------------------------------- */

int FixMortar::find_slot(int i, tagint partner) const
{
  const int nb = atom->num_bond[i];
  const tagint *bonded = atom->bond_atom[i];
  for (int m = 0; m < nb; m++)
    if (bonded[m] == partner) return m;
  return -1;
}

void FixMortar::record_break(int i, int j, int slot, int type, int mode, double fn, double fs)
{
  double **x = atom->x;
  double mid[3] = {0.5 * (x[i][0] + x[j][0]), 0.5 * (x[i][1] + x[j][1]), 0.5 * (x[i][2] + x[j][2])};
  domain->remap(mid);
  pending.push_back({update->ntimestep, atom->tag[i], atom->tag[j], mid[0], mid[1], mode, fn, fs,
                     type});
  history(i, slot)[PARTNER] = 0.0;    // a later bond in this slot starts afresh
  compact_pending = true;
}

/* Counts, log and local array of the breaks of this step (collective). */

void FixMortar::process_breaks()
{
  long long all[2];
  mortar::count_modes(pending, world, all);
  if (all[0] + all[1] == 0) return;

  atom->nbonds -= all[0] + all[1];
  broken_tension += all[0];
  broken_shear += all[1];
  if (!log_path.empty()) mortar::write_break_log(log_file, pending, world);
  if (breaks_every > 0) window.insert(window.end(), pending.begin(), pending.end());
  pending.clear();
}

void FixMortar::refresh_local_array()
{
  const int n = static_cast<int>(window.size());
  if (n > max_local_rows) {
    max_local_rows = n;
    memory->destroy(local_rows);
    memory->create(local_rows, max_local_rows, BREAK_COLUMNS, "mortar:local_rows");
  }
  for (int r = 0; r < n; r++) mortar::to_row(window[r], local_rows[r]);
  array_local = local_rows;
  size_local_rows = n;
  window.clear();
}

/* ---------------------------------------------------------------------- */

bigint FixMortar::count_intact() const
{
  bigint mine = 0, all = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (atom->bond_type[i][m] > 0) mine++;
  MPI_Allreduce(&mine, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return all;
}

/* Element-by-element bound on the network's highest frequency: each disc's
   mass and inertia are shared among its intact bonds, and the largest bond
   frequency then bounds the whole network's (docs/theory.md). */

double FixMortar::critical_timestep()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  if (atom->nmax > max_coordination) {
    max_coordination = atom->nmax;
    memory->destroy(coordination);
    memory->create(coordination, max_coordination, "mortar:coordination");
  }
  std::fill(coordination, coordination + nall, 0.0);
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      if (atom->bond_type[i][m] <= 0) continue;
      const int j = atom->map(atom->bond_atom[i][m]);
      if (j < 0) continue;
      coordination[i] += 1.0;
      coordination[j] += 1.0;
    }
  mortar_compat::reverse_comm(comm, this);
  mortar_compat::forward_comm(comm, this);

  const BondMortar *bond = static_cast<BondMortar *>(force->bond);
  double **x = atom->x;
  double *radius = atom->radius, *rmass = atom->rmass;
  // Sphere inertia 0.4 m R^2: smaller than a disc's, so the bound stays safe.
  const double inertia = 0.4;
  double omega2 = 0.0;
  for (int i = 0; i < nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      const int type = atom->bond_type[i][m];
      if (type <= 0) continue;
      int j = atom->map(atom->bond_atom[i][m]);
      if (j < 0) continue;
      j = domain->closest_image(i, j);
      const double *h = history_[i] + m * NHISTORY;
      double r0 = h[R0];
      if (h[PARTNER] != static_cast<double>(atom->bond_atom[i][m])) {
        const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
        r0 = sqrt(dx * dx + dy * dy);
      }
      if (!(r0 > 0.0)) continue;
      const mortar::Springs k = bond->springs_of(type, i, j, r0);
      omega2 = std::max(omega2, mortar::bond_omega_squared(k, rmass[i], rmass[j], radius[i],
                                                           radius[j], coordination[i],
                                                           coordination[j], r0, inertia));
    }
  double all = 0.0;
  MPI_Allreduce(&omega2, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return all > 0.0 ? 2.0 / sqrt(all) : std::numeric_limits<double>::infinity();
}

void FixMortar::check_timestep()
{
  const double dtc = critical_timestep();
  dtcrit_value = dtc;
  dtcrit_step = update->ntimestep;

  // The seed's eq. (3): dt < Dmin / Vp, for bond types given by wave speed.
  const BondMortar *bond = static_cast<BondMortar *>(force->bond);
  double vpmax = 0.0;
  for (int t = 1; t <= atom->nbondtypes; t++)
    if (bond->uses_wave_speeds(t)) vpmax = std::max(vpmax, bond->p_wave_speed(t));
  double dmin = std::numeric_limits<double>::infinity(), dmin_all;
  for (int i = 0; i < atom->nlocal; i++) dmin = std::min(dmin, 2.0 * atom->radius[i]);
  MPI_Allreduce(&dmin, &dmin_all, 1, MPI_DOUBLE, MPI_MIN, world);

  const double dt = update->dt;
  const bigint intact = count_intact();
  if (comm->me == 0) {
    std::string msg = fmt::format("fix {} mortar: {} intact bonds, {} broken; dt = {:.6g}, "
                                  "critical dt (stiffest bond, rotations included) = {:.6g}",
                                  id, intact, broken_tension + broken_shear, dt, dtc);
    if (vpmax > 0.0) msg += fmt::format(", seed eq. (3) Dmin/Vp = {:.6g}", dmin_all / vpmax);
    utils::logmesg(lmp, msg + "\n");
  }
  if (dtcheck == DtCheck::off || !(dt > dtc)) return;
  const std::string problem = fmt::format(
      "fix {} mortar: timestep {:.6g} exceeds the critical time step {:.6g} of the bond network "
      "(ratio {:.3g}); reduce the timestep", id, dt, dtc, dt / dtc);
  if (dtcheck == DtCheck::error) error->all(FLERR, problem);
  if (comm->me == 0) error->warning(FLERR, problem);
}

double FixMortar::compute_vector(int n)
{
  process_breaks();    // collective, like every caller of compute_vector
  switch (n) {
    case 0: return static_cast<double>(count_intact());
    case 1: return static_cast<double>(broken_tension + broken_shear);
    case 2: return static_cast<double>(broken_tension);
    case 3: return static_cast<double>(broken_shear);
    case 4:
      if (dtcrit_step != update->ntimestep) {
        dtcrit_value = critical_timestep();
        dtcrit_step = update->ntimestep;
      }
      return dtcrit_value;
  }
  return 0.0;
}

/* ---- per-atom history: grow, copy, migrate, restart ------------------- */

void FixMortar::grow_arrays(int nmax)
{
  sync_history();    // the bond style points into the rows about to move
  memory->grow(history_, nmax, width, "mortar:history");
}

void FixMortar::copy_arrays(int i, int j, int)
{
  sync_history();
  memcpy(history_[j], history_[i], sizeof(double) * width);
}

void FixMortar::set_arrays(int i)
{
  std::fill(history_[i], history_[i] + width, 0.0);
}

int FixMortar::pack_exchange(int i, double *buf)
{
  sync_history();
  memcpy(buf, history_[i], sizeof(double) * width);
  return width;
}

int FixMortar::unpack_exchange(int nlocal, double *buf)
{
  memcpy(history_[nlocal], buf, sizeof(double) * width);
  return width;
}

int FixMortar::pack_restart(int i, double *buf)
{
  sync_history();
  buf[0] = width + 1;    // other fixes skip this record by its length
  memcpy(buf + 1, history_[i], sizeof(double) * width);
  return width + 1;
}

void FixMortar::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  if (static_cast<int>(extra[nlocal][m]) != width + 1)
    error->one(FLERR, "fix {} mortar: restart file has {} history values per atom, expected {}",
               id, static_cast<int>(extra[nlocal][m]) - 1, width);
  memcpy(history_[nlocal], &extra[nlocal][m + 1], sizeof(double) * width);
}

int FixMortar::size_restart(int)
{
  return width + 1;
}

int FixMortar::maxsize_restart()
{
  return width + 1;
}

void FixMortar::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double counts[2] = {(double) broken_tension, (double) broken_shear};
  const int size = sizeof(counts);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(counts, sizeof(double), 2, fp);
}

void FixMortar::restart(char *buf)
{
  const double *counts = reinterpret_cast<double *>(buf);
  broken_tension = static_cast<bigint>(counts[0]);
  broken_shear = static_cast<bigint>(counts[1]);
}

/* ---- coordination counts for dt_crit ---------------------------------- */

int FixMortar::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = coordination[list[k]];
  return n;
}

void FixMortar::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) coordination[first + k] = buf[k];
}

int FixMortar::pack_reverse_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) buf[k] = coordination[first + k];
  return n;
}

void FixMortar::unpack_reverse_comm(int n, int *list, double *buf)
{
  for (int k = 0; k < n; k++) coordination[list[k]] += buf[k];
}

double FixMortar::memory_usage()
{
  return static_cast<double>(atom->nmax) * width * sizeof(double) +
         static_cast<double>(max_local_rows) * BREAK_COLUMNS * sizeof(double) +
         static_cast<double>(max_coordination) * sizeof(double);
}
