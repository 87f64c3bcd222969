/* fix mortar: see fix_mortar.h and docs/fix_mortar.md. */

#include "fix_mortar.h"

#include "atom.h"
#include "atom_vec.h"
#include "bond_mortar.h"
#include "fix_mortar_history.h"
#include "mortar_history.h"
#include "mortar_timestep.h"
#include "neighbor.h"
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
    Fix(lmp, narg, arg), history(nullptr), dtcheck(mortar::DtCheck::warn), breaks_every(0),
    bonds_every(0), check_every(100), coordination(nullptr), max_coordination(0),
    vector_step(-1)
{
  if (igroup != 0)
    error->all(FLERR, "fix {} mortar: the group must be 'all' (the fix keeps the history of "
                      "every mortar bond), got '{}'", id, arg[1]);
  // A fix being replaced (same ID given again) is already gone: its slot is null.
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i] && strcmp(modify->fix[i]->style, "mortar") == 0 &&
        strcmp(modify->fix[i]->id, id) != 0)
      error->all(FLERR, "fix {} mortar: fix mortar is already defined (ID {}); define it once",
                 id, modify->fix[i]->id);
  if (!atom->avec->bonds_allow)
    error->all(FLERR, "fix {} mortar: the atom style has no bonds: use 'atom_style hybrid "
                      "sphere bond'", id);

  mortar::FixOptions options;
  try {
    options = mortar::parse_fix_options(std::vector<std::string>(arg + 3, arg + narg),
                                        fmt::format("fix {} mortar", id), {"data"});
  } catch (mortar::InputError &e) {
    error->all(FLERR, e.what());
  }
  dtcheck = options.dtcheck;
  breaks_every = options.breaks_every;
  bonds_every = options.bonds_every;
  check_every = options.check_every;
  wd_section = options.data ? 1 : 0;    // the MortarHistory section in data files

  vector_flag = 1;
  size_vector = kVectorSize;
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
  std::fill(vector_cache, vector_cache + kVectorSize, 0.0);

  breaks.keep_rows(breaks_every > 0);
  if (!options.log.empty()) {
    const std::string problem = breaks.log_to(options.log, options.append, comm->me == 0);
    if (!problem.empty())
      error->one(FLERR, "fix {} mortar: cannot open breakage log '{}': {}", id, options.log,
                 problem);
  }
}

FixMortar::~FixMortar()
{
  if (bonds_every > 0 && modify) {
    const int ibonds = modify->find_fix(std::string(id) + "_bonds");
    if (ibonds >= 0) modify->delete_fix(ibonds);
  }
  memory->destroy(coordination);
}

int FixMortar::setmask()
{
  return END_OF_STEP | POST_RUN;
}

void FixMortar::post_constructor()
{
  history = FixMortarHistory::instance(lmp);
  if (bonds_every > 0)
    modify->add_fix(fmt::format("{}_bonds all MORTAR_BONDS {} {}", id, bonds_every, id));
}

void FixMortar::init()
{
  if (!force->bond || strcmp(force->bond_style, "mortar") != 0)
    error->all(FLERR, "fix {} mortar requires bond_style mortar", id);
  if (force->special_lj[1] != 1.0 && comm->me == 0)
    error->warning(FLERR,
                   "fix {} mortar: special_bonds lj 1-2 weight is {}, not 1: a pair style "
                   "that honours it would not let broken pairs touch",
                   id, force->special_lj[1]);
  history = FixMortarHistory::instance(lmp);
}

/* ---------------------------------------------------------------------- */

void FixMortar::setup(int)
{
  process_breaks();
  if (breaks_every > 0 && update->ntimestep % breaks_every == 0) refresh_local_array();
  report_fresh_bonds();
  refresh_vector();
  check_timestep();
  check_reach();
}

/* Breaks are reduced over the ranks only when someone looks: at output
   steps (thermo bonds, dumps, restarts), local-array refreshes, the end of
   the run, and whenever the global vector is read (fix halt, variables);
   each rank keeps its records until then, so nothing is lost and there is
   no global synchronisation on the other steps. */

void FixMortar::end_of_step()
{
  if (history->last_compute_setup) {    // no step since the setup: rerun
    history->rerun_detected = true;
    history->check_run();
  }
  const bigint step = update->ntimestep;
  if (check_every > 0 && step % check_every == 0) check_finite();
  const bool refresh = breaks_every > 0 && step % breaks_every == 0;
  if (refresh || step == output->next || step == update->laststep) process_breaks();
  if (refresh) refresh_local_array();
}

/* Stop at the first atom whose position, velocity, force, angular velocity
   or torque is NaN or infinite, naming it, rather than carry on silently. */

void FixMortar::check_finite()
{
  double **const states[mortar::kCheckedStates] = {atom->x, atom->v, atom->f, atom->omega,
                                                   atom->torque};
  int which = 0;
  const int i = mortar::first_nonfinite_atom(atom->nlocal, states, which);
  if (i >= 0)
    error->one(FLERR, mortar::nonfinite_atom_message(id, atom->tag[i], which, states[which][i],
                                                     update->ntimestep, vector_cache[4]));
}

void FixMortar::post_run()
{
  process_breaks();
  refresh_vector();
  vector_cache[4] = critical_timestep();
}

/* ---------------------------------------------------------------------- */

void FixMortar::record_break(int i, int j, int type, int mode, double fn, double fs)
{
  double **x = atom->x;
  double mid[3] = {0.5 * (x[i][0] + x[j][0]), 0.5 * (x[i][1] + x[j][1]), 0.5 * (x[i][2] + x[j][2])};
  domain->remap(mid);
  breaks.record({update->ntimestep, atom->tag[i], atom->tag[j], mid[0], mid[1], mode, fn, fs,
                 type});
}

/* Counts, log and local array of the breaks of this step (collective). */

void FixMortar::process_breaks()
{
  long long all[2];
  breaks.process(world, all);
  atom->nbonds -= all[0] + all[1];
  history->broken_tension += all[0];
  history->broken_shear += all[1];
}

void FixMortar::refresh_local_array()
{
  array_local = breaks.refresh_rows(size_local_rows);
}

/* The global vector, as of now (collective). Bonds of a type != 0 are
   intact (a bond turned off by delete_bonds is intact, and LAMMPS counts
   it in thermo `bonds` too). */

void FixMortar::refresh_vector()
{
  bigint mine[3] = {0, 0, history->inelastic_bonds()}, all[3] = {0, 0, 0};
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      const int type = atom->bond_type[i][m];
      if (type != 0) mine[0]++;
      if (type < 0) mine[1]++;
    }
  MPI_Allreduce(mine, all, 3, MPI_LMP_BIGINT, MPI_SUM, world);
  double dissipated = 0.0;
  MPI_Allreduce(&history->dissipated, &dissipated, 1, MPI_DOUBLE, MPI_SUM, world);
  vector_cache[0] = static_cast<double>(all[0]);
  vector_cache[1] = static_cast<double>(history->broken_tension + history->broken_shear);
  vector_cache[2] = static_cast<double>(history->broken_tension);
  vector_cache[3] = static_cast<double>(history->broken_shear);
  vector_cache[5] = static_cast<double>(all[1]);
  vector_cache[6] = dissipated;
  vector_cache[7] = static_cast<double>(all[2]);
  vector_step = update->ntimestep;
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
  auto each_bond = [&](auto visit) {
    for (int i = 0; i < nlocal; i++)
      for (int m = 0; m < atom->num_bond[i]; m++) {
        const int type = atom->bond_type[i][m];
        if (type <= 0) continue;
        int j = atom->map(atom->bond_atom[i][m]);
        if (j < 0) continue;
        j = domain->closest_image(i, j);
        const double *h = history->record(i, m);
        double r0 = h[mortar::R0];
        if (h[mortar::PARTNER] != static_cast<double>(atom->bond_atom[i][m])) {
          const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
          r0 = sqrt(dx * dx + dy * dy);    // not seen yet: its length now
        }
        visit(i, j, r0, bond->springs_of(type, i, j, r0));
      }
  };
  const double omega2 =
      mortar::max_bond_omega_squared(each_bond, atom->rmass, atom->radius, coordination);
  double all = 0.0;
  MPI_Allreduce(&omega2, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  return mortar::critical_timestep_of(all);
}

void FixMortar::check_timestep()
{
  const double dtc = critical_timestep();
  vector_cache[4] = dtc;

  const BondMortar *bond = static_cast<BondMortar *>(force->bond);
  std::vector<mortar::BondCoeff> coeffs(atom->nbondtypes + 1);
  for (int t = 1; t <= atom->nbondtypes; t++) coeffs[t] = bond->coeff_of(t);
  const mortar::TimestepVerdict v = mortar::judge_timestep(
      id, static_cast<long long>(vector_cache[0]), static_cast<long long>(vector_cache[1]),
      update->dt, dtc, coeffs, atom->radius, atom->nlocal, dtcheck, world);
  if (comm->me == 0) utils::logmesg(lmp, v.report + "\n");
  if (v.stop) error->all(FLERR, v.problem);
  if (!v.problem.empty() && comm->me == 0) error->warning(FLERR, v.problem);
}

/* A bond whose partner is beyond the ghost cutoff cannot be computed:
   LAMMPS stops with "Bond atoms missing". Check the longest bond (with the
   skin it may still grow by before the next reneighbouring) once per run. */

void FixMortar::check_reach()
{
  double longest[2] = {0.0, 0.0};    // length, and the owner's ID of that bond
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      if (atom->bond_type[i][m] == 0) continue;
      int j = atom->map(atom->bond_atom[i][m]);
      if (j < 0) continue;
      j = domain->closest_image(i, j);
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      const double r = sqrt(dx * dx + dy * dy);
      if (r > longest[0]) {
        longest[0] = r;
        longest[1] = static_cast<double>(atom->tag[i]);
      }
    }
  struct { double value; int rank; } mine = {longest[0], comm->me}, all;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE_INT, MPI_MAXLOC, world);
  MPI_Bcast(longest, 2, MPI_DOUBLE, all.rank, world);
  const double cutoff = comm->cutghostuser > neighbor->cutneighmax ? comm->cutghostuser
                                                                   : neighbor->cutneighmax;
  const double reach = longest[0] + neighbor->skin;
  if (reach > cutoff && comm->me == 0)
    error->warning(FLERR,
                   "fix {} mortar: the longest mortar bond (owned by atom {}) is {:.6g} long; "
                   "with the neighbour skin {:.6g} it may reach {:.6g}, beyond the ghost cutoff "
                   "{:.6g}, and LAMMPS would lose its partner (\"Bond atoms missing\"): raise "
                   "it with 'comm_modify cutoff {:.6g}'",
                   id, static_cast<tagint>(longest[1]), longest[0], neighbor->skin, reach,
                   cutoff, 1.1 * reach);
}

/* Bonds with no history start stress-free at their current length. That is
   the intended start for bonds from create_bonds or a packing builder, and
   a silent loss for bonds read back from a run: say so when bonds read by
   read_data carried no MortarHistory section. */

void FixMortar::report_fresh_bonds()
{
  bigint counts[2] = {history->fresh_bonds, history->atoms_from_data}, all[2] = {0, 0};
  MPI_Allreduce(counts, all, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (all[0] > 0 && all[1] > 0 && !history->history_section_read && comm->me == 0)
    error->warning(FLERR,
                   "fix {} mortar: {} bonds start stress-free (reference length = their current "
                   "length): read_data gave them without a MortarHistory section. Right for a new "
                   "specimen (a packing builder's file); to continue a run from a data file, "
                   "write it with write_data under 'fix ... mortar data yes' and read it with "
                   "'read_data FILE ... fix {} NULL {}'",
                   id, all[0], id, kSection);
  else if (all[0] > 0 && comm->me == 0)
    utils::logmesg(lmp, fmt::format("fix {} mortar: {} new bonds (stress-free at their current "
                                    "length)\n", id, all[0]));
  history->fresh_bonds = 0;
  history->atoms_from_data = 0;
  history->history_section_read = false;
}

/* Collective during a run, where every rank reads the vector (thermo, fix
   halt, variables), at most once per step. Outside a run the values of the
   end of the last run (or of its setup), so that reading it on one rank
   alone (python3-lammps) is safe. */

double FixMortar::compute_vector(int n)
{
  if (update->whichflag != 0 && vector_step != update->ntimestep) {
    process_breaks();
    refresh_vector();
    vector_cache[4] = critical_timestep();
  }
  return n >= 0 && n < kVectorSize ? vector_cache[n] : 0.0;
}

/* ---- data file: the MortarHistory section ------------------------------ */

void FixMortar::write_data_section_size(int, int &nx, int &ny)
{
  nx = history->section_rows();
  ny = 2 + mortar::kSectionValues;
  // called on every rank, the keyword line on rank 0 only
  MPI_Allreduce(&history->dissipated, &section_dissipated, 1, MPI_DOUBLE, MPI_SUM, world);
}

void FixMortar::write_data_section_pack(int, double **buf)
{
  history->pack_section(buf);
}

void FixMortar::write_data_section_keyword(int, FILE *fp)
{
  fmt::print(fp, "\n{}\n\n", kSection);
  fmt::print(fp, "counters {} {} {:.17g}\n", history->broken_tension, history->broken_shear,
             section_dissipated);
}

void FixMortar::write_data_section(int, FILE *fp, int n, double **buf, int)
{
  for (int k = 0; k < n; k++) {
    fmt::print(fp, "{} {}", static_cast<tagint>(buf[k][0]), static_cast<tagint>(buf[k][1]));
    for (int v = 0; v < mortar::kSectionValues; v++) fmt::print(fp, " {:.17g}", buf[k][2 + v]);
    fmt::print(fp, "\n");
  }
}

bigint FixMortar::read_data_skip_lines(char *keyword)
{
  if (strcmp(keyword, kSection) != 0)
    error->all(FLERR, "fix {} mortar reads the data-file section {}, not '{}'", id, kSection,
               keyword);
  history->begin_section();
  return atom->nbonds + 1;
}

void FixMortar::read_data_section(char *keyword, int n, char *buf, tagint id_offset)
{
  if (id_offset != 0)
    error->all(FLERR, "fix {} mortar: read_data add with an ID offset cannot restore the {} "
                      "section", id, kSection);
  history->read_section(n, buf);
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
  return breaks.memory_usage() +
         static_cast<double>(max_coordination) * sizeof(double);
}
