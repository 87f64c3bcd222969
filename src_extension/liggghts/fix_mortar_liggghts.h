/* fix mortar for LIGGGHTS 3.8 (Debian's LIGGGHTS-PUBLIC): the breakable
   normal + tangential mortar springs of the modified DEM between 2D discs.

   LIGGGHTS has no breakable bond style and no create_bonds, and its bond
   styles are registered at compile time, so this fix does what bond_style
   mortar + create_bonds + fix mortar do in LAMMPS:
     - it creates the bonds (fix_modify ID create_bonds many G1 G2 type rmin rmax)
       between neighbours within a distance at the next setup,
     - it holds each bond with the atom of the smaller ID (partner ID, type,
       r0, us) in its own per-atom arrays, which migrate with the atoms and
       are written to restart files,
     - it applies the forces and torques of the engine-independent law
       (src_extension/law/mortar_law.h, unchanged) in post_force, the
       contributions to ghost atoms summed back to their owners by a reverse
       communication of its own (works with newton on or off),
     - it breaks bonds with the same criteria and reports the same global
       vector and breakage log as the LAMMPS fix.
   See docs/liggghts.md. */

#ifndef MORTAR_FIX_MORTAR_LIGGGHTS_H
#define MORTAR_FIX_MORTAR_LIGGGHTS_H

#include "fix.h"
#include "mortar_breaks.h"
#include "mortar_coeff.h"
#include "mortar_fix_options.h"
#include "fix_mortar_history_liggghts.h"
#include "mortar_law.h"

#include <cstdio>
#include <string>
#include <vector>

namespace mortar_liggghts {

using LAMMPS_NS::bigint;

class FixMortar : public LAMMPS_NS::Fix {
 public:
  // The slot layout of fix MORTAR_HISTORY, which holds the bonds.
  enum {
    PARTNER = FixMortarHistory::PARTNER, TYPE = FixMortarHistory::TYPE, R0 = FixMortarHistory::R0,
    US = FixMortarHistory::US, KN = FixMortarHistory::KN, KS = FixMortarHistory::KS,
    CN = FixMortarHistory::CN, CS = FixMortarHistory::CS,
    INELASTIC = FixMortarHistory::INELASTIC, NSLOT = FixMortarHistory::NSLOT
  };

  // Coefficients of one bond type: the keywords of LAMMPS's bond_coeff
  // mortar, parsed by the shared code (mortar_coeff.h).
  using Coeff = mortar::BondCoeff;
  const Coeff &coeff_of(int type) const { return coeff[type]; }

  FixMortar(LAMMPS_NS::LAMMPS *, int, char **);
  ~FixMortar();
  int setmask();
  void post_create();
  int modify_param(int, char **);
  void init();
  void setup(int);
  void min_setup(int);
  void post_force(int);
  void min_post_force(int);
  void end_of_step();
  void post_run();
  double compute_scalar();
  double compute_vector(int);
  double extend_cut_ghost();

  void write_restart(FILE *);
  void restart(char *);
  int pack_comm(int, int *, double *, int, int *);
  void unpack_comm(int, int, double *);
  int pack_reverse_comm(int, int, double *);
  void unpack_reverse_comm(int, int *, double *);
  double memory_usage();

  // For the ID_bonds local array and the tests (the slots are up to date
  // after sync()).
  void sync() { h->write_back(); }
  int bonds_of(int i) const { return h->bonds_of(i); }
  const double *slot(int i, int m) const { return h->slot(i, m); }
  mortar::Springs springs_of(int type, double mi, double mj, double r0) const;
  int bond_types() const { return nbondtypes; }

 private:
  int nbondtypes;
  std::vector<Coeff> coeff;    // 1..nbondtypes

  // per-atom bonds (owned by the atom of the smaller ID)
  FixMortarHistory *h;         // holds the bonds (outlives this fix)

  struct CreateRequest {
    int group1bit, group2bit, type;
    double rmin, rmax;
    std::string group1, group2;
  };
  std::vector<CreateRequest> requests;
  double reach_;               // longest bond the ghost shell must cover

  // force communication buffer (local + ghost), coordination counts
  double **fbuf;
  int maxfbuf;
  double *coordination;
  int maxcoord;
  enum { COMM_FORCE, COMM_COORD } commflag;

  double energy_;              // bond energy of this rank's bonds, last evaluation
  bigint energy_step;

  mortar::DtCheck dtcheck;
  int breaks_every, bonds_every;
  int check_every;             // steps between checks for non-finite atom state (0 = off)

  mortar::BreakBook breaks;

  bigint dtcrit_step;
  double dtcrit_value;
  std::string last_setup_message;

  void parse_bond_coeff(int narg, char **arg);
  void add_create_request(int narg, char **arg);
  void adopt_data_file_bonds();
  void drop_separated_histories();
  void create_bonds();
  void refresh_springs();
  void build_store();
  void compute_bonds(bool setup_call, int vflag);
  template <bool DAMPED> void eval_bonds(double dt, int vflag);
  void process_breaks();
  void refresh_local_array();
  void check_timestep();
  void check_finite();
  void report_nonfinite(int i, int j, double r0, double us);
  double critical_timestep();
  bigint count_intact() const;
  void message(const std::string &text) const;
  [[noreturn]] void fail_all(const std::string &text);
  [[noreturn]] void fail_one(const std::string &text);
};

}    // namespace mortar_liggghts

#endif
