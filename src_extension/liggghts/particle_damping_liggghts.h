/* What fix viscous/sphere and fix damping/cundall of the LIGGGHTS adapter
   share (not a style): the coefficients, the `scale` keyword (parsed by
   src_extension/shared/mortar_damping_scale.h) and the calls at setup and
   minimisation. The laws are src_extension/law/mortar_damping.h;
   docs/damping.md. */

#ifndef MORTAR_PARTICLE_DAMPING_LIGGGHTS_H
#define MORTAR_PARTICLE_DAMPING_LIGGGHTS_H

#include "fix.h"
#include "mortar_damping_scale.h"

#include <string>
#include <vector>

namespace mortar_liggghts {

// Per-atom factors of the `scale` keyword.
class DampingScale : protected LAMMPS_NS::Pointers {
 public:
  explicit DampingScale(LAMMPS_NS::LAMMPS *lmp) : Pointers(lmp) {}
  void parse(const std::vector<std::string> &args, const std::string &where);
  void init(const std::string &where);
  void compute(int igroup);
  double of(int i) const;

 private:
  mortar::DampingScaleSpec spec;
  int ivariable = -1;
  std::vector<double> per_atom;
};

// Common part: the coefficients, the scale, the calls at setup and minimisation.
class FixParticleDamping : public LAMMPS_NS::Fix {
 public:
  FixParticleDamping(LAMMPS_NS::LAMMPS *, int, char **, int ncoeff, const char *usage);
  int setmask();
  void init();
  void setup(int vflag) { post_force(vflag); }
  void min_setup(int vflag) { post_force(vflag); }
  void min_post_force(int vflag) { post_force(vflag); }

 protected:
  std::string where;          // "fix ID style", for the messages
  std::vector<double> coeff;  // the numbers after the style name
  DampingScale scale;
};

}    // namespace mortar_liggghts

#endif
