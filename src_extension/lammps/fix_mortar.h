/* fix mortar: processes and logs the failures of mortar bonds, reports the
   bond network's counts and critical time step, and writes and reads the
   bonds' history as a data-file section. Required by bond_style mortar.
   The history itself is owned by fix MORTAR_HISTORY (fix_mortar_history.h),
   which outlives this fix, so that `unfix` and a new `fix ... mortar` lose
   nothing. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(mortar,FixMortar);
// clang-format on
#else

#ifndef LMP_FIX_MORTAR_H
#define LMP_FIX_MORTAR_H

#include "fix.h"
#include "mortar_breaks.h"
#include "mortar_fix_options.h"

#include <cstdio>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixMortarHistory;

class FixMortar : public Fix {
 public:
  static constexpr const char *kSection = "MortarHistory";

  FixMortar(class LAMMPS *, int, char **);
  ~FixMortar() override;
  int setmask() override;
  void post_constructor() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;

  // data file: the MortarHistory section
  void write_data_section_size(int, int &, int &) override;
  void write_data_section_pack(int, double **) override;
  void write_data_section_keyword(int, FILE *) override;
  void write_data_section(int, FILE *, int, double **, int) override;
  bigint read_data_skip_lines(char *) override;
  void read_data_section(char *, int, char *, tagint) override;

  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // Called by bond_style mortar when a bond fails (i = owner, j = partner).
  void record_break(int i, int j, int type, int mode, double fn, double fs);
  // Critical time step of the current bond network (collective).
  double critical_timestep();

 private:
  FixMortarHistory *history;
  mortar::DtCheck dtcheck;
  int breaks_every, bonds_every;
  int check_every;    // steps between checks for non-finite atom state (0 = off)
  mortar::BreakBook breaks;

  double *coordination;    // intact bonds per atom, for dt_crit
  int max_coordination;
  // The global vector as of the last collective update (readable on any
  // rank at any time, e.g. by python3-lammps on rank 0 alone).
  static constexpr int kVectorSize = 8;
  double vector_cache[kVectorSize];
  bigint vector_step;
  double section_dissipated = 0.0;    // for the data-file section's counters line

  void check_finite();
  void process_breaks();
  void refresh_local_array();
  void refresh_vector();
  void check_timestep();
  void check_reach();
  void report_fresh_bonds();
};

}    // namespace LAMMPS_NS

#endif
#endif
