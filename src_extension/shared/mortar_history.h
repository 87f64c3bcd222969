// The per-bond history of the mortar model as both adapters store it with
// the atoms: the layout of one bond's record, the rule that matches the
// records of an atom to its current bond list, and the check that no pair
// of discs is bonded twice. Engine-independent: plain C++ and MPI.
//
// A record belongs to the bond of its owner atom whose partner has the ID
// in PARTNER; PARTNER = 0 marks a free record. Engines store the records
// of an atom in the order of its bond list, but commands that edit bond
// lists (delete_bonds remove, delete_atoms ... bond yes, fix bond/create)
// reorder them without telling anyone, so records are matched by partner,
// not by position (match_records).
#ifndef MORTAR_HISTORY_H
#define MORTAR_HISTORY_H

#include "mortar_inelastic.h"

#include <mpi.h>

#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

namespace mortar {

// One bond's record. R0: reference length; US: accumulated tangential
// displacement; DX, DY: the centre-to-centre vector x_j - x_i when the
// record was last written outside the time integration (end of a run,
// restart and data files), so that a move of the atoms between runs
// (displace_atoms, set) reaches the tangential spring at the next setup;
// from INELASTIC on, the kInelasticValues history values of the inelastic
// laws (mortar_inelastic.h: damage, plastic elongation and back force,
// plastic slip, ...), zero for a brittle bond.
enum HistoryField {
  PARTNER = 0, R0 = 1, US = 2, DX = 3, DY = 4, INELASTIC = 5,
  kHistoryFields = INELASTIC + kInelasticValues
};

// The values of a record a data-file line carries, after the two atom IDs:
// r0 us dx dy and the inelastic values, in this order.
constexpr int kSectionValues = kHistoryFields - 1;
constexpr const char *kSectionColumns = "id1 id2 r0 us dx dy n1 n2 s1 s2";

// The rows of the bond listing (fix mortar ... bonds N, both engines):
// id1 id2 xmid ymid fn fs type, then the inelastic history n1 n2 s1 s2
// (mortar_inelastic.h: InelasticValue).
constexpr int kBondColumns = 7 + kInelasticValues;

inline void fill_bond_row(double *row, double id1, double id2, double xmid, double ymid,
                          double fn, double fs, int type, const double *inelastic)
{
  row[0] = id1;
  row[1] = id2;
  row[2] = xmid;
  row[3] = ymid;
  row[4] = fn;
  row[5] = fs;
  row[6] = type;
  for (int k = 0; k < kInelasticValues; k++) row[7 + k] = inelastic[k];
}

// Match the records of one atom to its bond partners. `partners[m]` (m <
// nbond) are the partner IDs of its bond list, `records` holds `capacity`
// records of kHistoryFields values. Afterwards record m belongs to bond m:
// the record whose PARTNER equals partners[m] if there was one, otherwise a
// free record (a bond new to the history); records beyond nbond are free.
// Returns the number of bonds that found their record. `scratch` is reused
// storage. A pair bonded twice must have been rejected before
// (find_duplicate_pair): the second bond would find no record.
template <typename Tag>
int match_records(const Tag *partners, int nbond, double *records, int capacity,
                  std::vector<double> &scratch)
{
  constexpr int F = kHistoryFields;
  bool in_place = true;
  for (int m = 0; m < nbond && in_place; m++)
    in_place = records[m * F + PARTNER] == static_cast<double>(partners[m]);
  if (in_place) {
    for (int m = nbond; m < capacity; m++) std::fill(records + m * F, records + (m + 1) * F, 0.0);
    return nbond;
  }
  scratch.assign(records, records + capacity * F);
  std::fill(records, records + capacity * F, 0.0);
  int found = 0;
  for (int m = 0; m < nbond; m++) {
    const double want = static_cast<double>(partners[m]);
    for (int k = 0; k < capacity; k++) {
      double *old = scratch.data() + k * F;
      if (old[PARTNER] != want || want == 0.0) continue;
      std::copy(old, old + F, records + m * F);
      old[PARTNER] = 0.0;    // taken
      found++;
      break;
    }
  }
  return found;
}

// Replace the partner IDs of records after the atom IDs were renumbered
// (reset_atom_ids): `renumber(old_id)` gives the new ID or 0 if unknown.
template <typename Renumber>
void renumber_partners(double *records, int capacity, Renumber renumber)
{
  for (int k = 0; k < capacity; k++) {
    double &p = records[k * kHistoryFields + PARTNER];
    if (p != 0.0) p = static_cast<double>(renumber(static_cast<long long>(p)));
  }
}

// A pair of atom IDs bonded more than once on any rank, or (0, 0)
// (collective). `pairs` holds this rank's bonds as (smaller ID, larger
// ID); the bonds of one pair may be owned by different ranks, so each pair
// is sent to the rank (smaller ID mod ranks) and checked there.
inline std::pair<long long, long long> find_duplicate_pair(
    std::vector<std::pair<long long, long long>> pairs, MPI_Comm world)
{
  int nprocs = 1;
  MPI_Comm_size(world, &nprocs);
  std::vector<int> send_counts(nprocs, 0), recv_counts(nprocs, 0);
  for (const auto &p : pairs) send_counts[p.first % nprocs] += 2;
  std::sort(pairs.begin(), pairs.end(), [nprocs](const std::pair<long long, long long> &a,
                                                 const std::pair<long long, long long> &b) {
    const long long ra = a.first % nprocs, rb = b.first % nprocs;
    return ra != rb ? ra < rb : a < b;
  });
  std::vector<long long> send;
  send.reserve(2 * pairs.size());
  for (const auto &p : pairs) {
    send.push_back(p.first);
    send.push_back(p.second);
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, world);
  std::vector<int> send_offsets(nprocs, 0), recv_offsets(nprocs, 0);
  for (int r = 1; r < nprocs; r++) {
    send_offsets[r] = send_offsets[r - 1] + send_counts[r - 1];
    recv_offsets[r] = recv_offsets[r - 1] + recv_counts[r - 1];
  }
  std::vector<long long> recv(std::max(1, recv_offsets.back() + recv_counts.back()));
  send.resize(std::max<size_t>(1, send.size()));
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), MPI_LONG_LONG, recv.data(),
                recv_counts.data(), recv_offsets.data(), MPI_LONG_LONG, world);
  std::vector<std::pair<long long, long long>> mine;
  const int nrecv = recv_offsets.back() + recv_counts.back();
  for (int k = 0; k < nrecv; k += 2) mine.emplace_back(recv[k], recv[k + 1]);
  std::sort(mine.begin(), mine.end());
  long long local[2] = {0, 0}, any[2] = {0, 0};
  for (size_t k = 1; k < mine.size(); k++)
    if (mine[k] == mine[k - 1]) {
      local[0] = mine[k].first;
      local[1] = mine[k].second;
      break;
    }
  // the smallest duplicate of all ranks, so that every rank reports the same one
  constexpr long long none = 0x7fffffffffffffffLL;
  long long first = local[0] > 0 ? local[0] : none, smallest = none;
  MPI_Allreduce(&first, &smallest, 1, MPI_LONG_LONG, MPI_MIN, world);
  if (smallest == none) return {0, 0};
  long long second = local[0] == smallest ? local[1] : none;
  MPI_Allreduce(&second, &any[1], 1, MPI_LONG_LONG, MPI_MIN, world);
  return {smallest, any[1]};
}

}    // namespace mortar

#endif
