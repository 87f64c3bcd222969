/* Internal fix MORTAR_HISTORY: the one owner of the mortar bonds' history.

   Created once (ID MORTAR_HISTORY) by bond_style mortar or fix mortar,
   whichever comes first, and kept when either is replaced or removed, so
   that `unfix`, a second `fix ... mortar`, a change of fix ID across a
   restart or a change of bond style lose nothing.

   The pattern of LAMMPS BPM's fix bond/history: per-atom records (one per
   bond slot, mortar_history.h) that the engine grows, sorts, migrates and
   writes to restart files, plus a bond-ordered store that the force loop
   streams through. The store is built from the records after each
   neighbour build and written back to them before atoms migrate or are
   written out, and at the end of every run, so that between runs the
   records are the whole truth for every command that edits atoms and
   bonds. Not meant to be defined by hand. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(MORTAR_HISTORY,FixMortarHistory);
// clang-format on
#else

#ifndef LMP_FIX_MORTAR_HISTORY_H
#define LMP_FIX_MORTAR_HISTORY_H

#include "fix.h"
#include "mortar_history.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixMortarHistory : public Fix {
 public:
  static constexpr const char *kId = "MORTAR_HISTORY";
  static constexpr int F = mortar::kHistoryFields;

  // History of the bonds of neighbor->bondlist, in its order.
  struct Store {
    std::vector<double> r0, us;
    std::vector<double> inelastic[mortar::kInelasticValues];    // one array per value
    std::vector<int> slot;    // bond slot of the owner; -1: inactive or broken
    bool valid = false;
    bigint ncalls = -1;       // neighbor->ncalls it was built for
    long generation = 0;      // bumped at every build (per-bond caches key on it)
  };

  FixMortarHistory(class LAMMPS *, int, char **);
  ~FixMortarHistory() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void setup_post_neighbor() override;
  void pre_exchange() override;
  void min_pre_exchange() override;
  void post_run() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

  // The fix, created if it does not exist yet.
  static FixMortarHistory *instance(class LAMMPS *);

  // The store for the current bond list (built if stale).
  Store &store();
  // Called after the force loop advanced the store.
  void mark_advanced() { advanced = true; }
  // Bring the per-atom records up to date with the store (no-op if they are).
  void write_back();
  // A bond of the store broke this step: its record is dropped with it.
  void drop(int n) { store_.slot[n] = -1; }

  // Record of bond slot m of local atom i; the store is written back first.
  const double *record(int i, int m);
  int find_slot(int i, tagint partner) const;

  // Counters of broken bonds (kept across fix mortar's lifetime and restarts).
  bigint broken_tension = 0, broken_shear = 0;
  // Energy the bonds of this rank dissipated (inelastic laws, and the
  // energy of bonds removed when they broke) since the history was made;
  // the sum over the ranks is fix mortar's f_m[7] (restarts keep it).
  double dissipated = 0.0;
  // Intact bonds of this rank with inelastic history (damaged, yielded,
  // slipped): f_m[8] sums them.
  bigint inelastic_bonds() ;
  // Bonds found new (no record) when the store was last built, on this rank.
  bigint fresh_bonds = 0;
  // Atoms read by read_data together with bonds since the last setup, on
  // this rank (read_data raises atom->nbonds before it reads the atoms;
  // create_atoms does not, and create_bonds comes after its atoms).
  bigint atoms_from_data = 0;
  bool history_section_read = false;

  // Data-file section (fix mortar forwards write_data and read_data to these).
  int section_rows() const;
  void pack_section(double **rows) const;
  void begin_section() { section_line = 0; }
  void read_section(int nlines, char *buf);

 private:
  double **records_;    // per atom: [own ID at the last setup, capacity records]
  int capacity;         // records per atom
  Store store_;
  bool advanced;        // store newer than the records
  bool positions_fresh; // DX, DY of the records match the current positions
  std::vector<double> scratch;
  int section_line;     // line of the data-file section being read (1-based)
  // atom->nbonds at the last setup or run end (0 at creation: bonds that
  // exist before the history does came from a data file or a restart)
  bigint nbonds_seen;
  struct SectionEntry {
    int line;
    tagint id1, id2;
    double values[mortar::kSectionValues];    // r0 us dx dy n1 n2 s1 s2
  };
  std::vector<SectionEntry> section_entries;    // read, not yet given to the bonds

  int width() const { return 1 + capacity * F; }
  double *records_of(int i) { return records_[i] + 1; }
  void ensure_capacity();
  void build_store();
  void write_back_impl(bool with_positions);
  void compact();
  void renumber_if_ids_changed();
  void match_all();
  void check_duplicates();
  void apply_moves();
  void apply_section();
  void fail_on_unusable_run() const;

 public:
  // Set by fix mortar when end_of_step follows a setup force computation
  // directly: only rerun does that.
  bool rerun_detected = false;
  bool last_compute_setup = false;    // the last force computation was a setup's
  void check_run() const { fail_on_unusable_run(); }
};

}    // namespace LAMMPS_NS

#endif
#endif
