/* fix mortar: keeps the history of every mortar bond (partner tag, r0, us)
   with the atoms, processes and logs bond failures, and reports the bond
   network's counts and critical time step. Required by bond_style mortar. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(mortar,FixMortar);
// clang-format on
#else

#ifndef LMP_FIX_MORTAR_H
#define LMP_FIX_MORTAR_H

#include "fix.h"
#include "mortar_breaks.h"

#include <cstdio>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixMortar : public Fix {
 public:
  // Per-bond history slot: partner tag (as double), reference length, us.
  enum { PARTNER = 0, R0 = 1, US = 2, NHISTORY = 3 };
  enum class DtCheck { off, warn, error };

  FixMortar(class LAMMPS *, int, char **);
  ~FixMortar() override;
  int setmask() override;
  void post_constructor() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void end_of_step() override;
  void min_post_force(int) override;
  double compute_vector(int) override;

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
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // Set by bond_style mortar when its working copy of the history is newer
  // than the atoms'; sync_history() brings the atoms' copy up to date.
  bool history_stale;
  void sync_history();
  void setup_pre_exchange() override;
  void pre_exchange() override;
  void min_pre_exchange() override;
  void post_run() override;

  // History of slot m of local atom i (owner of the bond).
  double *history(int i, int m) { return history_[i] + m * NHISTORY; }
  // Slot of the bond of local atom i with the atom tagged `partner`, or -1.
  int find_slot(int i, tagint partner) const;
  // Called by bond_style mortar when a bond fails (i = owner, j = partner).
  void record_break(int i, int j, int slot, int type, int mode, double fn, double fs);
  // Critical time step of the current bond network (collective).
  double critical_timestep();

 private:
  double **history_;
  int width;    // doubles per atom: bond_per_atom * NHISTORY
  DtCheck dtcheck;
  std::string log_path;
  FILE *log_file;
  int breaks_every, bonds_every;
  int check_every;    // steps between checks for non-finite atom state (0 = off)
  void check_finite();
  bool compact_pending;    // a bond of this rank broke since the last compaction
  void remove_broken_bonds();

  using BreakRecord = mortar::BreakRecord;
  std::vector<BreakRecord> pending;    // this rank's breaks not yet processed
  std::vector<BreakRecord> window;     // breaks since the last local-array refresh
  bigint broken_tension, broken_shear;

  double **local_rows;
  int max_local_rows;

  double *coordination;    // intact bonds per atom, for dt_crit
  int max_coordination;
  bigint dtcrit_step;
  double dtcrit_value;

  void process_breaks();
  void refresh_local_array();
  void check_timestep();
  bigint count_intact() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
