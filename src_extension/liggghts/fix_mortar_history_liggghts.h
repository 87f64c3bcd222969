/* Internal fix MORTAR_HISTORY of the LIGGGHTS adapter: the one owner of the
   mortar bonds and their history, as fix MORTAR_HISTORY is in the LAMMPS
   adapter (src_extension/lammps/fix_mortar_history.h). LIGGGHTS has no
   breakable bonds of its own, so the bonds themselves live here: each bond
   in a slot of the atom of the smaller ID (partner ID, type, r0, us and the
   bond's constants), slots that LIGGGHTS grows, sorts, migrates and writes
   to restart files, plus the bond-ordered store the force loop streams
   through, built from the slots after each neighbour build and written back
   before atoms move and at the end of a run.

   Created by fix mortar (ID MORTAR_HISTORY) and kept when fix mortar is
   removed or defined again, so that `unfix` and a new `fix ... mortar`
   lose no bond. Not meant to be defined by hand. */

#ifndef MORTAR_FIX_MORTAR_HISTORY_LIGGGHTS_H
#define MORTAR_FIX_MORTAR_HISTORY_LIGGGHTS_H

#include "fix.h"
#include "mortar_inelastic.h"
#include "mortar_law.h"

#include <algorithm>
#include <vector>

namespace mortar_liggghts {

using LAMMPS_NS::bigint;

class FixMortarHistory : public LAMMPS_NS::Fix {
 public:
  static constexpr const char *kId = "MORTAR_HISTORY";
  // One bond slot: partner ID, bond type, reference length, tangential
  // displacement, then the bond's spring and dashpot constants (a cache:
  // they depend on the masses and r0 when given by vp/vs; refreshed at every
  // setup, so that fix_modify bond_coeff or set mass between runs apply).
  // From INELASTIC on, the history values of the inelastic laws
  // (mortar_inelastic.h), as in the LAMMPS adapter's records.
  enum {
    PARTNER = 0, TYPE = 1, R0 = 2, US = 3, KN = 4, KS = 5, CN = 6, CS = 7, INELASTIC = 8,
    NSLOT = INELASTIC + mortar::kInelasticValues
  };

  // The bonds in the layout of LAMMPS's bond list.
  struct Store {
    std::vector<int> rows;    // owner, partner (closest image), type; 3 per bond
    std::vector<int> slot;    // the owner's slot, -1 once broken
    std::vector<double> r0, us, fraction, kn, ks, cn, cs, tension, cohesion, friction;
    std::vector<double> inelastic[mortar::kInelasticValues];    // one array per value
    std::vector<char> chunk_inelastic;    // per chunk: a bond of an inelastic type
    std::vector<int> chunk_type;          // per chunk: its one bond type, or 0
    bigint ncalls = -1;
    bool valid = false, advanced = false;
    int size() const { return static_cast<int>(slot.size()); }
    void clear();
    void add(int i, int j, int type, int m, const double *b, double fraction_,
             const mortar::Strength &s);
  };

  FixMortarHistory(LAMMPS_NS::LAMMPS *, int, char **);
  ~FixMortarHistory();
  int setmask();
  void pre_exchange();
  void post_run();

  void grow_arrays(int);
  void copy_arrays(int, int, int);
  void set_arrays(int);
  int pack_exchange(int, double *);
  int unpack_exchange(int, double *);
  int pack_restart(int, double *);
  void unpack_restart(int, int);
  int size_restart(int);
  int maxsize_restart();
  void write_restart(FILE *);
  void restart(char *);
  double memory_usage();

  // The fix, created if it does not exist yet.
  static FixMortarHistory *instance(LAMMPS_NS::LAMMPS *);

  int bonds_of(int i) const { return nbond[i]; }
  double *slot(int i, int m) { return bonds[i] + m * NSLOT; }
  // A new bond of local atom i in its next slot, zeroed (grow_slots first).
  double *add_slot(int i)
  {
    double *b = bonds[i] + NSLOT * nbond[i]++;
    std::fill(b, b + NSLOT, 0.0);
    return b;
  }
  int slots_per_atom() const { return maxbond; }
  void grow_slots(int newmax);

  // Store -> slots (no-op if the slots are up to date).
  void write_back();
  // Broken bonds (type 0 in their slot) leave the slots.
  void remove_broken();

  Store store;
  bigint broken_tension = 0, broken_shear = 0;
  // Energy the bonds of this rank dissipated (f_m[7] sums the ranks).
  double dissipated = 0.0;
  // Intact bonds of this rank with inelastic history (f_m[8] sums them).
  bigint inelastic_bonds();

 private:
  int *nbond;
  double **bonds;
  int maxbond;    // slots per atom, the same on every rank
  int nmax;
};

}    // namespace mortar_liggghts

#endif
