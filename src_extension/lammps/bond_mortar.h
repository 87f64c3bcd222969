/* bond_style mortar: breakable normal + tangential mortar springs between
   2D discs (modified DEM). The physics is in src_extension/law/mortar_law.h,
   the coefficients and the chunked force loop in src_extension/shared/;
   this class adapts them to LAMMPS's bond list, forces, torques and virial.
   The per-bond history is owned by fix MORTAR_HISTORY (bond-ordered store +
   per-atom records); breaks are logged by fix mortar. */

#ifdef BOND_CLASS
// clang-format off
BondStyle(mortar,BondMortar);
// clang-format on
#else

#ifndef LMP_BOND_MORTAR_H
#define LMP_BOND_MORTAR_H

#include "bond.h"
#include "mortar_coeff.h"
#include "mortar_force_loop.h"
#include "mortar_law.h"

#include <vector>

namespace LAMMPS_NS {

class FixMortar;
class FixMortarHistory;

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
  const mortar::BondCoeff &coeff_of(int type) const { return coeffs[type]; }
  // Elastic forces and energy of bond slot m of local atom i with its
  // partner j (local or ghost), from the law; r0 = current length if the
  // bond has no history yet.
  mortar::Result state_of(int i, int m, int j);

 private:
  std::vector<mortar::BondCoeff> coeffs;    // per type, as given in bond_coeff
  // per type, flat, for the force loop
  std::vector<double> kn_type, ks_type;
  std::vector<mortar::Strength> strength_type;
  std::vector<mortar::Laws> laws_type;
  std::vector<double> r0_max;    // largest reference length seen, per type

  // Per-bond constants in bond-list order, rebuilt with the history store.
  std::vector<double> fraction_;
  std::vector<double> kn_, ks_, cn_, cs_;                // per bond only when needed
  std::vector<double> tension_, cohesion_, friction_;    // per bond if types mix in a chunk
  std::vector<int> chunk_type_;                          // per chunk: its one bond type, or 0
  std::vector<char> chunk_inelastic_;    // per chunk: a bond of a type with an inelastic law
  bool per_bond_springs, any_damping, any_inelastic;
  bool constants_valid;
  long constants_generation;
  FixMortar *fix;
  FixMortarHistory *history;

  void allocate();
  void refresh_type_arrays();
  void rebuild_constants();
  template <bool DAMPED, bool PERBOND, bool EVFLAG> void eval();
  void tally(int i, int j, int nlocal, double energy, double fx, double fy, double delx,
             double dely);
  void break_bonds(int start, int count, const mortar::LawChunk &out, bool inelastic_chunk);
  void check_laws_per_bond(int n, int type, const mortar::Springs &k);
  void report_nonfinite_in(int start, int count, const double *fx, const double *fy);
  void report_nonfinite(int i, int j, double r0, double us);
};

}    // namespace LAMMPS_NS

#endif
#endif
