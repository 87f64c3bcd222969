/* fix MORTAR_HISTORY: see fix_mortar_history.h and docs/fix_mortar.md. */

#include "fix_mortar_history.h"
#include "mortar_law.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lammps_compat.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "tokenizer.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <unordered_map>

using namespace LAMMPS_NS;
using namespace FixConst;
using mortar::DX;
using mortar::DY;
using mortar::INELASTIC;
using mortar::PARTNER;
using mortar::R0;
using mortar::US;

FixMortarHistory::FixMortarHistory(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), records_(nullptr), capacity(std::max(1, atom->bond_per_atom)),
    advanced(false), positions_fresh(false), section_line(0), nbonds_seen(0)
{
  if (narg != 3 || strcmp(id, kId) != 0)
    error->all(FLERR, "fix {} is internal to the mortar styles and created by them; do not "
                      "define it by hand", style);
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  comm_forward = 1;
  maxexchange = width();
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nmax; i++) set_arrays(i);
}

FixMortarHistory::~FixMortarHistory()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(records_);
}

FixMortarHistory *FixMortarHistory::instance(LAMMPS *lmp)
{
  Modify *modify = lmp->modify;
  int ifix = modify->find_fix(kId);
  if (ifix < 0) {
    modify->add_fix(fmt::format("{} all {}", kId, kId));
    ifix = modify->find_fix(kId);
  }
  return static_cast<FixMortarHistory *>(modify->fix[ifix]);
}

int FixMortarHistory::setmask()
{
  return PRE_EXCHANGE | MIN_PRE_EXCHANGE | POST_NEIGHBOR | POST_RUN;
}

/* Runs whose positions do not come from this history's time integration
   cannot keep it; say so rather than produce wrong forces. */

void FixMortarHistory::fail_on_unusable_run() const
{
  if (update->whichflag == 2)
    error->all(FLERR,
               "bond_style mortar cannot be minimized: its tangential spring accumulates the "
               "relative motion of the discs along their path (seed model), so its force is not "
               "the gradient of an energy and a line search or FIRE would advance it along "
               "trial moves; relax with a damped run instead (fix viscous, fix mortar's decks)");
  if (rerun_detected)
    error->all(FLERR,
               "bond_style mortar cannot be used with rerun: the bond history (tangential "
               "displacement, breaks) is built step by step from the velocities of a run and "
               "cannot be recovered from dump snapshots; use bond_style zero for a rerun, or "
               "dump the bond forces during the run (fix mortar ... bonds N)");
}

void FixMortarHistory::init()
{
  fail_on_unusable_run();
  ensure_capacity();
  maxexchange = width();
}

/* ---- capacity: records per atom follow atom->bond_per_atom ------------ */

void FixMortarHistory::ensure_capacity()
{
  const int want = std::max(1, atom->bond_per_atom);
  if (want <= capacity) return;
  write_back();
  const int old_width = width(), nmax = atom->nmax;
  double **grown = nullptr;
  capacity = want;
  memory->create(grown, std::max(1, nmax), width(), "mortar/history:records");
  for (int i = 0; i < nmax; i++) {
    std::fill(grown[i], grown[i] + width(), 0.0);
    std::copy(records_[i], records_[i] + old_width, grown[i]);
  }
  memory->destroy(records_);
  records_ = grown;
  maxexchange = width();
  store_.valid = false;
}

/* ---- the bond-ordered store ------------------------------------------- */

FixMortarHistory::Store &FixMortarHistory::store()
{
  if (!store_.valid || store_.ncalls != neighbor->ncalls ||
      static_cast<int>(store_.slot.size()) != neighbor->nbondlist)
    build_store();
  return store_;
}

int FixMortarHistory::find_slot(int i, tagint partner) const
{
  const int nb = atom->num_bond[i];
  const tagint *bonded = atom->bond_atom[i];
  for (int m = 0; m < nb; m++)
    if (bonded[m] == partner) return m;
  return -1;
}

/* Gather the records of the bonds in neighbor->bondlist; a bond without a
   record is new: its reference length is its current length. */

void FixMortarHistory::build_store()
{
  write_back();
  ensure_capacity();
  const int nbondlist = neighbor->nbondlist;
  int **bondlist = neighbor->bondlist;
  double **x = atom->x;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  store_.r0.assign(nbondlist, 0.0);
  store_.us.assign(nbondlist, 0.0);
  for (std::vector<double> &h : store_.inelastic) h.assign(nbondlist, 0.0);
  store_.slot.assign(nbondlist, -1);
  fresh_bonds = 0;
  for (int n = 0; n < nbondlist; n++) {
    if (bondlist[n][2] <= 0) continue;
    const int i = bondlist[n][0], j = bondlist[n][1];
    const int m = find_slot(i, tag[j]);
    if (m < 0)
      error->one(FLERR, "bond_style mortar: bond {}-{} of the bond list is not in the bonds of "
                        "atom {}", tag[i], tag[j], tag[i]);
    double *rec = records_of(i) + m * F;
    if (rec[PARTNER] != static_cast<double>(tag[j])) {
      // the bond list was edited during the run (e.g. fix bond/create)
      mortar::match_records(atom->bond_atom[i], atom->num_bond[i], records_of(i), capacity,
                            scratch);
    }
    if (rec[PARTNER] != static_cast<double>(tag[j])) {
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      const double r0 = sqrt(dx * dx + dy * dy);
      if (!(r0 > 1e-12 * (radius[i] + radius[j])))
        error->one(FLERR,
                   "bond_style mortar: bonded atoms {} and {} coincide (r0 = {}); a bond needs "
                   "distinct centres",
                   tag[i], tag[j], r0);
      std::fill(rec, rec + F, 0.0);
      rec[PARTNER] = static_cast<double>(tag[j]);
      rec[R0] = r0;
      fresh_bonds++;
    }
    store_.r0[n] = rec[R0];
    store_.us[n] = rec[US];
    for (int k = 0; k < mortar::kInelasticValues; k++) store_.inelastic[k][n] = rec[INELASTIC + k];
    store_.slot[n] = m;
  }
  store_.valid = true;
  store_.ncalls = neighbor->ncalls;
  store_.generation++;
  advanced = false;
}

void FixMortarHistory::write_back()
{
  if (advanced) write_back_impl(false);
}

/* Store -> records. With positions (outside the time integration), also
   the current centre-to-centre vectors, from which the next setup measures
   moves made in between. */

void FixMortarHistory::write_back_impl(bool with_positions)
{
  if (!store_.valid) return;
  int **bondlist = neighbor->bondlist;
  double **x = atom->x;
  const int n_store = static_cast<int>(store_.slot.size());
  for (int n = 0; n < n_store; n++) {
    const int m = store_.slot[n];
    if (m < 0) continue;
    const int i = bondlist[n][0], j = bondlist[n][1];
    double *rec = records_of(i) + m * F;
    rec[US] = store_.us[n];
    for (int k = 0; k < mortar::kInelasticValues; k++) rec[INELASTIC + k] = store_.inelastic[k][n];
    if (with_positions) {
      rec[DX] = x[j][0] - x[i][0];
      rec[DY] = x[j][1] - x[i][1];
    }
  }
  advanced = false;
}

const double *FixMortarHistory::record(int i, int m)
{
  write_back();
  return records_of(i) + m * F;
}

/* ---- bond lists: broken bonds leave, records follow their bonds -------- */

/* A broken bond has type 0 from the step it breaks (a bond turned off by
   delete_bonds has a negative type and keeps its record for `undo`).
   Before the next neighbour build, and at the end of a run so that stock
   commands never see them, broken bonds leave their owner's bond list and
   their records leave with them. */

void FixMortarHistory::compact()
{
  write_back();
  int *num_bond = atom->num_bond;
  int **bond_type = atom->bond_type;
  tagint **bond_atom = atom->bond_atom;
  bool changed = false;
  for (int i = 0; i < atom->nlocal; i++) {
    double *rec = records_of(i);
    int kept = 0;
    for (int m = 0; m < num_bond[i]; m++) {
      if (bond_type[i][m] == 0) continue;
      if (kept != m) {
        bond_type[i][kept] = bond_type[i][m];
        bond_atom[i][kept] = bond_atom[i][m];
        std::copy(rec + m * F, rec + (m + 1) * F, rec + kept * F);
      }
      kept++;
    }
    if (kept == num_bond[i]) continue;
    changed = true;
    std::fill(rec + kept * F, rec + capacity * F, 0.0);
    num_bond[i] = kept;
  }
  if (changed) store_.valid = false;
}

void FixMortarHistory::setup_pre_exchange()
{
  ensure_capacity();
  compact();
}

void FixMortarHistory::pre_exchange()
{
  compact();
}

void FixMortarHistory::min_pre_exchange()
{
  compact();
}

void FixMortarHistory::post_run()
{
  // Ghost positions are as of the last force computation; a fix that
  // changed the box since (fix deform at end_of_step) left the periodic
  // images behind. The next setup measures moves against ghosts made with
  // the current box, so refresh them first.
  comm->forward_comm();
  write_back_impl(true);
  positions_fresh = store_.valid;
  compact();
  nbonds_seen = atom->nbonds;
}

/* After the setup's neighbour build, with ghosts in place: make the
   records match the bond lists as the commands since the last run left
   them (IDs renumbered, bonds removed or moved between slots, atoms
   moved), and reject pairs bonded twice. */

void FixMortarHistory::setup_post_neighbor()
{
  fail_on_unusable_run();
  write_back();
  renumber_if_ids_changed();
  apply_section();
  match_all();
  check_duplicates();
  apply_moves();
  store_.valid = false;
  nbonds_seen = atom->nbonds;
}

void FixMortarHistory::match_all()
{
  for (int i = 0; i < atom->nlocal; i++)
    mortar::match_records(atom->bond_atom[i], atom->num_bond[i], records_of(i), capacity,
                          scratch);
}

/* reset_atom_ids gives atoms new IDs and rewrites the bond lists, not our
   records: each atom remembers its ID of the last setup, ghosts bring the
   old IDs of the partners, and the records' partners are renumbered. */

void FixMortarHistory::renumber_if_ids_changed()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  tagint *tag = atom->tag;
  int changed = 0, any = 0;
  for (int i = 0; i < nlocal; i++)
    if (records_[i][0] != 0.0 && records_[i][0] != static_cast<double>(tag[i])) changed = 1;
  MPI_Allreduce(&changed, &any, 1, MPI_INT, MPI_MAX, world);
  if (any) {
    mortar_compat::forward_comm(comm, this);
    std::unordered_map<long long, tagint> renumbered;
    for (int i = 0; i < nall; i++)
      if (records_[i][0] != 0.0) renumbered[static_cast<long long>(records_[i][0])] = tag[i];
    for (int i = 0; i < nlocal; i++)
      mortar::renumber_partners(records_of(i), capacity, [&](long long old_id) -> long long {
        const auto it = renumbered.find(old_id);
        return it == renumbered.end() ? 0 : static_cast<long long>(it->second);
      });
  }
  for (int i = 0; i < nlocal; i++) records_[i][0] = static_cast<double>(tag[i]);
}

void FixMortarHistory::check_duplicates()
{
  std::vector<std::pair<long long, long long>> pairs;
  tagint *tag = atom->tag;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      if (atom->bond_type[i][m] == 0) continue;
      const long long a = tag[i], b = atom->bond_atom[i][m];
      pairs.emplace_back(std::min(a, b), std::max(a, b));
    }
  const auto twice = mortar::find_duplicate_pair(std::move(pairs), world);
  if (twice.first != 0)
    error->all(FLERR,
               "bond_style mortar: atoms {} and {} are bonded more than once; a pair of discs "
               "carries one mortar bond (one normal and one tangential spring): remove the "
               "duplicate (create_bonds run twice, or a data file listing the pair twice)",
               twice.first, twice.second);
}

/* Atoms moved between runs without velocities (displace_atoms, set): the
   tangential springs take the straight-line move of each bond's
   centre-to-centre vector since the records were last written with
   positions (mortar::tangential_move). */

void FixMortarHistory::apply_moves()
{
  if (!positions_fresh) return;
  positions_fresh = false;
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++) {
    double *rec = records_of(i);
    for (int m = 0; m < atom->num_bond[i]; m++) {
      double *r = rec + m * F;
      if (r[PARTNER] == 0.0 || (r[DX] == 0.0 && r[DY] == 0.0)) continue;
      int j = atom->map(atom->bond_atom[i][m]);
      if (j < 0) continue;
      j = domain->closest_image(i, j);
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1];
      if (dx == r[DX] && dy == r[DY]) continue;
      r[US] += mortar::tangential_move(r[DX], r[DY], dx, dy);
      r[DX] = dx;
      r[DY] = dy;
    }
  }
}

/* ---- per-atom records: grow, copy, migrate, restart -------------------- */

void FixMortarHistory::grow_arrays(int nmax)
{
  memory->grow(records_, std::max(1, nmax), width(), "mortar/history:records");
}

void FixMortarHistory::copy_arrays(int i, int j, int)
{
  write_back();    // the store addresses atoms by index
  store_.valid = false;
  std::copy(records_[i], records_[i] + width(), records_[j]);
}

void FixMortarHistory::set_arrays(int i)
{
  std::fill(records_[i], records_[i] + width(), 0.0);
  if (update->whichflag == 0 && atom->nbonds > nbonds_seen) atoms_from_data++;
}

int FixMortarHistory::pack_exchange(int i, double *buf)
{
  write_back();
  std::copy(records_[i], records_[i] + width(), buf);
  return width();
}

int FixMortarHistory::unpack_exchange(int nlocal, double *buf)
{
  std::copy(buf, buf + width(), records_[nlocal]);
  return width();
}

int FixMortarHistory::pack_restart(int i, double *buf)
{
  write_back();    // a restart written during a run: the records of this step
  buf[0] = width() + 1;    // other fixes skip this record by its length
  std::copy(records_[i], records_[i] + width(), buf + 1);
  return width() + 1;
}

void FixMortarHistory::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  const int stored = static_cast<int>(extra[nlocal][m]) - 1;
  const int stored_capacity = (stored - 1) / F;
  if (stored < 1 || 1 + stored_capacity * F != stored)
    error->one(FLERR, "fix {}: the restart file has {} history values per atom, which is not "
                      "1 + a multiple of {}; it was written by another version of the mortar "
                      "styles", id, stored, F);
  if (stored_capacity > capacity)
    error->one(FLERR, "fix {}: the restart file has {} bond records per atom, more than the {} "
                      "bonds per atom of the atom style", id, stored_capacity, capacity);
  std::fill(records_[nlocal], records_[nlocal] + width(), 0.0);
  std::copy(&extra[nlocal][m + 1], &extra[nlocal][m + 1] + stored, records_[nlocal]);
}

int FixMortarHistory::size_restart(int)
{
  return width() + 1;
}

int FixMortarHistory::maxsize_restart()
{
  return width() + 1;
}

/* Global record: the layout tag, the break counters, whether the records'
   DX, DY are current, and the energy dissipated (summed over the ranks). */

static constexpr double kRestartFormat = -11.0;    // counters come first in older files

void FixMortarHistory::write_restart(FILE *fp)
{
  double all_dissipated = 0.0;
  MPI_Allreduce(&dissipated, &all_dissipated, 1, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me != 0) return;
  // Between runs the records' DX, DY are those of the current positions; a
  // restart written during a run continues without a move to measure.
  const bool fresh = update->whichflag == 0 && positions_fresh;
  const double values[5] = {kRestartFormat, static_cast<double>(broken_tension),
                            static_cast<double>(broken_shear), fresh ? 1.0 : 0.0,
                            all_dissipated};
  const int size = sizeof(values);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(values, sizeof(double), 5, fp);
}

void FixMortarHistory::restart(char *buf)
{
  const double *values = reinterpret_cast<double *>(buf);
  if (values[0] != kRestartFormat)
    error->all(FLERR, "read_restart: the mortar bond history in this restart file was written "
                      "by an older version of the mortar styles (before the inelastic laws), "
                      "whose records have another layout; continue from a data file written "
                      "with 'fix ... mortar data yes', or rerun");
  broken_tension = static_cast<bigint>(values[1]);
  broken_shear = static_cast<bigint>(values[2]);
  positions_fresh = values[3] != 0.0;
  dissipated = comm->me == 0 ? values[4] : 0.0;    // the sum is what counts
}

bigint FixMortarHistory::inelastic_bonds()
{
  write_back();
  bigint n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      const double *r = records_of(i) + m * F;
      if (atom->bond_type[i][m] != 0 && r[PARTNER] == static_cast<double>(atom->bond_atom[i][m]) &&
          mortar::inelastic_state_set(r + INELASTIC))
        n++;
    }
  return n;
}

int FixMortarHistory::pack_forward_comm(int n, int *list, double *buf, int, int *)
{
  for (int k = 0; k < n; k++) buf[k] = records_[list[k]][0];
  return n;
}

void FixMortarHistory::unpack_forward_comm(int n, int first, double *buf)
{
  for (int k = 0; k < n; k++) records_[first + k][0] = buf[k];
}

/* ---- data-file section ------------------------------------------------- */

/* One line per bond (of a type != 0) of this rank:
   id1 id2 r0 us dx dy, r0 = 0 for a bond never seen by a run. */

int FixMortarHistory::section_rows() const
{
  int n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++)
      if (atom->bond_type[i][m] != 0) n++;
  return n;
}

void FixMortarHistory::pack_section(double **rows) const
{
  const_cast<FixMortarHistory *>(this)->write_back();
  int n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    for (int m = 0; m < atom->num_bond[i]; m++) {
      if (atom->bond_type[i][m] == 0) continue;
      const double *r = records_[i] + 1 + m * F;
      const bool seen = r[PARTNER] == static_cast<double>(atom->bond_atom[i][m]);
      double *row = rows[n++];
      row[0] = static_cast<double>(atom->tag[i]);
      row[1] = static_cast<double>(atom->bond_atom[i][m]);
      row[2] = seen ? r[R0] : 0.0;
      row[3] = seen ? r[US] : 0.0;
      row[4] = seen && positions_fresh ? r[DX] : 0.0;
      row[5] = seen && positions_fresh ? r[DY] : 0.0;
      for (int k = 0; k < mortar::kInelasticValues; k++) row[6 + k] = seen ? r[INELASTIC + k] : 0.0;
    }
}

/* Lines of the section: first "counters <tension> <shear>", then one line
   per bond as pack_section writes them. read_data reads fix sections
   before the bonds (its first pass), so the lines are kept, on every rank,
   until the next setup gives them to the bonds (apply_section). */

void FixMortarHistory::read_section(int nlines, char *buf)
{
  for (int k = 0; k < nlines; k++) {
    char *next = strchr(buf, '\n');
    if (next) *next = '\0';
    const std::string line = utils::trim(buf);
    buf = next ? next + 1 : buf + strlen(buf);
    section_line++;
    try {
      ValueTokenizer words(line);
      if (section_line == 1) {
        if (words.next_string() != "counters")
          throw TokenizerException("the first line must be 'counters <tension> <shear> [<dissipated>]'", "");
        broken_tension = words.next_bigint();
        broken_shear = words.next_bigint();
        // the energy dissipated so far (files before the inelastic laws: none)
        dissipated = words.has_next() && comm->me == 0 ? words.next_double() : 0.0;
        positions_fresh = true;
        continue;
      }
      SectionEntry e;
      e.line = section_line;
      e.id1 = words.next_tagint();
      e.id2 = words.next_tagint();
      // files written before the inelastic laws have r0 us dx dy only
      std::fill(e.values, e.values + mortar::kSectionValues, 0.0);
      for (int k = 0; k < 4; k++) e.values[k] = words.next_double();
      if (words.has_next())
        for (int k = 4; k < mortar::kSectionValues; k++) e.values[k] = words.next_double();
      if (words.has_next())
        throw TokenizerException(fmt::format("more than {} values", 2 + mortar::kSectionValues),
                                 "");
      section_entries.push_back(e);
    } catch (TokenizerException &e) {
      error->all(FLERR, "read_data: line {} of the MortarHistory section, '{}': expected "
                        "'{}' ({})", section_line, line, mortar::kSectionColumns, e.what());
    }
  }
  history_section_read = true;
}

/* The records of the bonds read with a MortarHistory section. Every line
   must find its bond on exactly one rank. */

void FixMortarHistory::apply_section()
{
  int pending = section_entries.empty() ? 0 : 1, any = 0;
  MPI_Allreduce(&pending, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;
  std::unordered_map<long long, std::vector<int>> by_atom;    // atom ID -> entries
  const int n = static_cast<int>(section_entries.size());
  for (int k = 0; k < n; k++) {
    by_atom[section_entries[k].id1].push_back(k);
    by_atom[section_entries[k].id2].push_back(k);
  }
  std::vector<int> used(n, 0), used_all(n, 0);
  for (int i = 0; i < atom->nlocal; i++) {
    const auto it = by_atom.find(atom->tag[i]);
    if (it == by_atom.end()) continue;
    for (int k : it->second) {
      const SectionEntry &e = section_entries[k];
      const bool owner_first = e.id1 == atom->tag[i];
      const tagint partner = owner_first ? e.id2 : e.id1;
      const int m = find_slot(i, partner);
      if (m < 0) continue;
      double *r = records_of(i) + m * F;
      std::fill(r, r + F, 0.0);
      used[k] = 1;
      if (!(e.values[0] > 0.0)) continue;    // never seen by a run: stays new
      const double sign = owner_first ? 1.0 : -1.0;
      r[PARTNER] = static_cast<double>(partner);
      r[R0] = e.values[0];
      r[US] = e.values[1];
      r[DX] = sign * e.values[2];
      r[DY] = sign * e.values[3];
      // the inelastic values are scalars of the bond, whoever owns it
      std::copy(e.values + 4, e.values + mortar::kSectionValues, r + INELASTIC);
    }
  }
  MPI_Allreduce(used.data(), used_all.data(), n, MPI_INT, MPI_SUM, world);
  for (int k = 0; k < n; k++)
    if (used_all[k] != 1)
      error->all(FLERR, "read_data: line {} of the MortarHistory section ({} {} ...) names a "
                        "bond that is {} in the bond lists; the section must come with the "
                        "Bonds it was written with",
                 section_entries[k].line, section_entries[k].id1, section_entries[k].id2,
                 used_all[k] == 0 ? "not" : "twice");
  section_entries.clear();
  section_entries.shrink_to_fit();
}

double FixMortarHistory::memory_usage()
{
  return static_cast<double>(atom->nmax) * width() * sizeof(double) +
         static_cast<double>(store_.slot.capacity()) * ((2 + mortar::kInelasticValues) * sizeof(double) + sizeof(int));
}
