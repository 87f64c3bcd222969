/* The `scale` keyword shared by fix viscous/sphere and fix damping/cundall
   (the syntax of LAMMPS's fixes of those names): `scale type ratio`
   (repeatable) or `scale v_name` (an atom-style variable), one style only.
   Not a style: a helper of the two fix adapters. */

#ifndef MORTAR_DAMPING_SCALE_H
#define MORTAR_DAMPING_SCALE_H

#include "fix.h"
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

// What fix viscous/sphere and fix damping/cundall share (not a style): the
// scale, and the damping at setup and during minimisation as in a step.
class MortarParticleDamping : public Fix {
 public:
  MortarParticleDamping(class LAMMPS *lmp, int narg, char **arg, const char *style) :
      Fix(lmp, narg, arg), scale(lmp, std::string(arg[0]) + " " + style)
  {
    dynamic_group_allow = 1;
  }
  int setmask() override;
  void init() override { scale.init(); }
  void setup(int vflag) override { post_force(vflag); }
  void min_setup(int vflag) override { post_force(vflag); }
  void min_post_force(int vflag) override { post_force(vflag); }

 protected:
  DampingScale scale;
};

}    // namespace LAMMPS_NS

#endif
