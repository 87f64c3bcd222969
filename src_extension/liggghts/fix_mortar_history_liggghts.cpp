/* fix MORTAR_HISTORY (LIGGGHTS): see fix_mortar_history_liggghts.h. */

#include "fix_mortar_history_liggghts.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "modify.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace mortar_liggghts {

void FixMortarHistory::Store::clear()
{
  rows.clear();
  slot.clear();
  for (std::vector<double> *v :
       {&r0, &us, &fraction, &kn, &ks, &cn, &cs, &tension, &cohesion, &friction})
    v->clear();
  for (std::vector<double> &h : inelastic) h.clear();
  chunk_inelastic.clear();
  chunk_type.clear();
}

void FixMortarHistory::Store::add(int i, int j, int type, int m, const double *b,
                                  double fraction_, const mortar::Strength &s)
{
  rows.insert(rows.end(), {i, j, type});
  slot.push_back(m);
  r0.push_back(b[R0]);
  us.push_back(b[US]);
  fraction.push_back(fraction_);
  kn.push_back(b[KN]);
  ks.push_back(b[KS]);
  cn.push_back(b[CN]);
  cs.push_back(b[CS]);
  tension.push_back(s.tension);
  cohesion.push_back(s.cohesion);
  friction.push_back(s.friction);
  for (int k = 0; k < mortar::kInelasticValues; k++) inelastic[k].push_back(b[INELASTIC + k]);
}

FixMortarHistory::FixMortarHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nbond(NULL), bonds(NULL), maxbond(1), nmax(0)
{
  if (narg != 3 || strcmp(id, kId) != 0)
    error->all(FLERR, "fix MORTAR_HISTORY is internal to fix mortar, which creates it; do not "
                      "define it by hand");
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(0);    // grow
  atom->add_callback(1);    // restart
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, 1 + maxbond * NSLOT);
}

FixMortarHistory::~FixMortarHistory()
{
  atom->delete_callback(id, 0);
  atom->delete_callback(id, 1);
  memory->destroy(nbond);
  memory->destroy(bonds);
}

FixMortarHistory *FixMortarHistory::instance(LAMMPS *lmp)
{
  Modify *modify = lmp->modify;
  int ifix = modify->find_fix(kId);
  if (ifix < 0) {
    char *args[3] = {const_cast<char *>(kId), const_cast<char *>("all"),
                     const_cast<char *>(kId)};
    modify->add_fix(3, args);
    ifix = modify->find_fix(kId);
  }
  return static_cast<FixMortarHistory *>(modify->fix[ifix]);
}

int FixMortarHistory::setmask()
{
  return PRE_EXCHANGE | POST_RUN;
}

void FixMortarHistory::pre_exchange()
{
  write_back();
  store.valid = false;
}

void FixMortarHistory::post_run()
{
  write_back();
}

void FixMortarHistory::write_back()
{
  if (!store.valid || !store.advanced) return;
  const int n = store.size();
  for (int k = 0; k < n; k++) {
    if (store.slot[k] < 0) continue;
    double *b = bonds[store.rows[3 * k]] + store.slot[k] * NSLOT;
    b[US] = store.us[k];
    for (int v = 0; v < mortar::kInelasticValues; v++) b[INELASTIC + v] = store.inelastic[v][k];
  }
  store.advanced = false;
}

void FixMortarHistory::remove_broken()
{
  write_back();
  for (int i = 0; i < atom->nlocal; i++) {
    int kept = 0;
    for (int m = 0; m < nbond[i]; m++) {
      const double *b = bonds[i] + m * NSLOT;
      if (b[TYPE] == 0.0) continue;
      if (kept != m) memcpy(bonds[i] + kept * NSLOT, b, sizeof(double) * NSLOT);
      kept++;
    }
    nbond[i] = kept;
  }
  store.valid = false;
}

void FixMortarHistory::grow_slots(int newmax)
{
  if (newmax <= maxbond) return;
  double **fresh = NULL;
  memory->create(fresh, std::max(1, nmax), newmax * NSLOT, "mortar:bonds");
  for (int i = 0; i < atom->nlocal; i++)
    memcpy(fresh[i], bonds[i], sizeof(double) * nbond[i] * NSLOT);
  memory->destroy(bonds);
  bonds = fresh;
  maxbond = newmax;
  comm->maxexchange_fix = std::max(comm->maxexchange_fix, 1 + maxbond * NSLOT);
}

/* ---- per-atom bonds: grow, copy, migrate, restart ---------------------- */

void FixMortarHistory::grow_arrays(int nmax_new)
{
  if (nmax_new <= nmax && bonds) return;
  const int n = std::max(1, nmax_new);
  memory->grow(nbond, n, "mortar:nbond");
  memory->grow(bonds, n, maxbond * NSLOT, "mortar:bonds");
  for (int i = nmax; i < n; i++) nbond[i] = 0;
  nmax = n;
}

void FixMortarHistory::copy_arrays(int i, int j, int)
{
  write_back();    // the store addresses atoms by index
  store.valid = false;
  nbond[j] = nbond[i];
  memcpy(bonds[j], bonds[i], sizeof(double) * nbond[i] * NSLOT);
}

void FixMortarHistory::set_arrays(int i)
{
  nbond[i] = 0;
}

int FixMortarHistory::pack_exchange(int i, double *buf)
{
  write_back();
  store.valid = false;
  buf[0] = nbond[i];
  memcpy(buf + 1, bonds[i], sizeof(double) * nbond[i] * NSLOT);
  return 1 + nbond[i] * NSLOT;
}

int FixMortarHistory::unpack_exchange(int nlocal, double *buf)
{
  const int n = static_cast<int>(buf[0]);
  if (n > maxbond) {
    char msg[160];
    snprintf(msg, sizeof msg, "fix mortar: an arriving atom has %d bonds, more than the %d slots",
             n, maxbond);
    error->one(FLERR, msg);
  }
  nbond[nlocal] = n;
  memcpy(bonds[nlocal], buf + 1, sizeof(double) * n * NSLOT);
  return 1 + n * NSLOT;
}

int FixMortarHistory::pack_restart(int i, double *buf)
{
  write_back();
  const int n = 2 + nbond[i] * NSLOT;
  buf[0] = n;    // other fixes skip this record by its length
  buf[1] = nbond[i];
  memcpy(buf + 2, bonds[i], sizeof(double) * nbond[i] * NSLOT);
  return n;
}

void FixMortarHistory::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  const int n = static_cast<int>(extra[nlocal][m + 1]);
  if (n < 0 || n > maxbond || static_cast<int>(extra[nlocal][m]) != 2 + n * NSLOT) {
    char msg[200];
    snprintf(msg, sizeof msg, "fix mortar: the restart record of atom %d is not a fix mortar "
             "record (%d bonds, %d slots)", atom->tag[nlocal], n, maxbond);
    error->one(FLERR, msg);
  }
  nbond[nlocal] = n;
  memcpy(bonds[nlocal], &extra[nlocal][m + 2], sizeof(double) * n * NSLOT);
}

int FixMortarHistory::size_restart(int i)
{
  return 2 + nbond[i] * NSLOT;
}

int FixMortarHistory::maxsize_restart()
{
  return 2 + maxbond * NSLOT;
}

/* Global restart record: format version, slots per atom, counters. The
   slots come back before the per-atom records are read (restart() runs
   when the fix is created), so every atom's record fits. */

void FixMortarHistory::write_restart(FILE *fp)
{
  double all_dissipated = 0.0;
  MPI_Allreduce(&dissipated, &all_dissipated, 1, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  const double list[5] = {4.0, static_cast<double>(maxbond), static_cast<double>(broken_tension),
                          static_cast<double>(broken_shear), all_dissipated};
  const int size = static_cast<int>(sizeof(list));
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 5, fp);
}

void FixMortarHistory::restart(char *buf)
{
  const double *list = reinterpret_cast<double *>(buf);
  if (list[0] != 4.0)
    error->all(FLERR, "fix mortar: the restart file's bond record has an unknown format (written "
                      "by another version of liggghts-mortar; format 4 holds the inelastic "
                      "history)");
  grow_slots(static_cast<int>(list[1]));
  broken_tension = static_cast<bigint>(list[2]);
  broken_shear = static_cast<bigint>(list[3]);
  dissipated = comm->me == 0 ? list[4] : 0.0;    // the sum is what counts
}

bigint FixMortarHistory::inelastic_bonds()
{
  write_back();
  bigint n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < nbond[i]; m++) {
      const double *b = bonds[i] + m * NSLOT;
      if (b[TYPE] != 0.0 && mortar::inelastic_state_set(b + INELASTIC)) n++;
    }
  return n;
}

double FixMortarHistory::memory_usage()
{
  return static_cast<double>(nmax) * (maxbond * NSLOT * sizeof(double) + sizeof(int)) +
         static_cast<double>(store.slot.capacity()) * ((10 + mortar::kInelasticValues) * sizeof(double) + 4 * sizeof(int));
}

}    // namespace mortar_liggghts
