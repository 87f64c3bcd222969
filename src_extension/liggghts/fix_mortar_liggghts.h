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
#include "mortar_law.h"

#include <cstdio>
#include <string>
#include <vector>

namespace mortar_liggghts {

using LAMMPS_NS::bigint;

class FixMortar : public LAMMPS_NS::Fix {
 public:
  // One bond slot: partner ID, bond type, reference length, tangential
  // displacement, then the bond's spring and dashpot constants (a cache:
  // they depend on the masses and r0 when given by vp/vs; refreshed at every
  // setup, so that fix_modify bond_coeff or set mass between runs apply).
  enum { PARTNER = 0, TYPE = 1, R0 = 2, US = 3, KN = 4, KS = 5, CN = 6, CS = 7, NSLOT = 8 };
  enum class DtCheck { off, warn, error };

  // Coefficients of one bond type: the keywords of LAMMPS's bond_coeff
  // mortar, parsed by the shared code (mortar_coeff.h).
  using Coeff = mortar::BondCoeff;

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
  int pack_comm(int, int *, double *, int, int *);
  void unpack_comm(int, int, double *);
  int pack_reverse_comm(int, int, double *);
  void unpack_reverse_comm(int, int *, double *);
  double memory_usage();

  // For the ID_bonds local array and the tests (the slots are up to date
  // after sync()).
  void sync() { write_back(); }
  int bonds_of(int i) const { return nbond_[i]; }
  const double *slot(int i, int m) const { return bonds_[i] + m * NSLOT; }
  mortar::Springs springs_of(int type, double mi, double mj, double r0) const;
  int bond_types() const { return nbondtypes; }

 private:
  int nbondtypes;
  std::vector<Coeff> coeff;    // 1..nbondtypes

  // per-atom bonds (owned by the atom of the smaller ID)
  int *nbond_;
  double **bonds_;
  int maxbond;                 // slots per atom, the same on every rank
  int nmax_;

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

  DtCheck dtcheck;
  int breaks_every, bonds_every;
  int check_every;             // steps between checks for non-finite atom state (0 = off)

  mortar::BreakBook breaks;
  bigint broken_tension, broken_shear;

  bigint dtcrit_step;
  double dtcrit_value;
  std::string last_setup_message;

  void parse_bond_coeff(int narg, char **arg);
  void add_create_request(int narg, char **arg);
  void create_bonds();
  void refresh_springs();
  void grow_slots(int newmax);
  // The bonds in the layout of LAMMPS's bond list (see build_store).
  struct Store {
    std::vector<int> rows;    // owner, partner (closest image), type; 3 per bond
    std::vector<int> slot;    // the owner's slot, -1 once broken
    std::vector<double> r0, us, fraction, kn, ks, cn, cs, tension, cohesion, friction;
    bigint ncalls = -1;
    bool valid = false, advanced = false;
    int size() const { return static_cast<int>(slot.size()); }
    void clear()
    {
      rows.clear();
      slot.clear();
      for (std::vector<double> *v : {&r0, &us, &fraction, &kn, &ks, &cn, &cs, &tension,
                                     &cohesion, &friction})
        v->clear();
    }
    void add(int i, int j, int type, int m, double r0_, double us_, double fraction_,
             double kn_, double ks_, double cn_, double cs_, const mortar::Strength &s)
    {
      rows.insert(rows.end(), {i, j, type});
      slot.push_back(m);
      r0.push_back(r0_);
      us.push_back(us_);
      fraction.push_back(fraction_);
      kn.push_back(kn_);
      ks.push_back(ks_);
      cn.push_back(cn_);
      cs.push_back(cs_);
      tension.push_back(s.tension);
      cohesion.push_back(s.cohesion);
      friction.push_back(s.friction);
    }
  };
  Store store;
  void build_store();
  void write_back();
  void remove_broken();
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
