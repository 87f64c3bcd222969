/* bond_style mortar: breakable normal + tangential mortar springs between
   2D discs (modified DEM). The physics is in src_extension/law/mortar_law.h;
   this class adapts it to LAMMPS's bond list, forces, torques and virial.
   The per-bond history lives in fix mortar, with the atoms. */

#ifdef BOND_CLASS
// clang-format off
BondStyle(mortar,BondMortar);
// clang-format on
#else

#ifndef LMP_BOND_MORTAR_H
#define LMP_BOND_MORTAR_H

#include "bond.h"
#include "mortar_law.h"

#include <vector>

namespace LAMMPS_NS {

class FixMortar;

class BondMortar : public Bond {
 public:
  BondMortar(class LAMMPS *);
  ~BondMortar() override;
  void init_style() override;
  void compute(int, int) override;
  void coeff(int, char **) override;
  double equilibrium_distance(int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  double single(int, double, int, int, double &) override;
  double memory_usage() override;

  // Spring and dashpot constants of one bond of type `type` between
  // local/ghost atoms i and j with reference length r0.
  mortar::Springs springs_of(int type, int i, int j, double r0) const;
  const mortar::Strength &strength_of(int type) const { return strength[type]; }
  bool uses_wave_speeds(int type) const { return speed_given[type]; }
  double p_wave_speed(int type) const { return vp[type]; }
  void invalidate_cache() { cache_valid = false; }
  // Bonds per chunk of the two-pass force loop (law, then scatter).
  static constexpr int chunk_size = 256;
  // Write the working copy of us back to the atoms' history, if stale.
  void sync_history();

 private:
  // Per-type coefficients as given in bond_coeff.
  std::vector<double> kn, ks, vp, vs, damp;
  std::vector<char> speed_given;
  std::vector<mortar::Strength> strength;
  std::vector<double> r0_max;    // largest reference length seen, per type

  // Bond-ordered working copy of the history and the per-bond constants,
  // gathered from fix mortar after each neighbour build so the per-step
  // loop streams through contiguous arrays. us is written back to the
  // atoms' history (sync_history) before anything reads or moves it.
  std::vector<double> r0_, us_, fraction_;   // hot: every step
  std::vector<double> kn_, ks_, cn_, cs_;     // per bond only when needed
  std::vector<double> tension_, cohesion_, friction_;    // per bond if types mix in a chunk
  std::vector<double *> history_of_;         // cold: write-back targets
  std::vector<int> chunk_type_;              // per chunk: its one bond type, or 0
  bool per_bond_springs;                     // some type uses vp/vs
  bool cache_valid;
  bigint cache_ncalls;
  bool any_damping;
  bool history_dirty;
  FixMortar *fix;

  void allocate();
  void rebuild_cache();
  template <bool DAMPED, bool PERBOND, bool EVFLAG> void eval();
  void tally(int i, int j, int nlocal, double energy, double fx, double fy, double delx,
             double dely);
  void break_bonds(int start, int count, const int *failure, const double *fn_el,
                   const double *fs_el);
  void report_nonfinite_in(int start, int count, const double *fx, const double *fy);
  void report_nonfinite(int i, int j, double r0, double us);
  bool parse_strength(const char *keyword, const char *value, double &out);
};

}    // namespace LAMMPS_NS

#endif
#endif
