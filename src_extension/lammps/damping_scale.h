/* The `scale` keyword shared by fix viscous/sphere and fix damping/cundall
   (the syntax of LAMMPS's fixes of those names): `scale type ratio`
   (repeatable) or `scale v_name` (an atom-style variable), one style only.
   Not a style: a helper of the two fix adapters. */

#ifndef MORTAR_DAMPING_SCALE_H
#define MORTAR_DAMPING_SCALE_H

#include "mortar_damping_scale.h"
#include "pointers.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class DampingScale : protected Pointers {
 public:
  DampingScale(class LAMMPS *lmp, const std::string &fix_name) : Pointers(lmp), name(fix_name) {}
  // Parse the keywords from arg[first]; stops with an error naming the fix.
  void parse(int narg, char **arg, int first);
  // Check the variable again before a run (it may have been redefined).
  void init();
  // Evaluate per-atom factors for this step (variable style only).
  void compute(int igroup);
  double of(int i) const;

 private:
  std::string name;
  mortar::DampingScaleSpec spec;
  int ivariable = -1;
  std::vector<double> per_atom;
};

}    // namespace LAMMPS_NS

#endif
