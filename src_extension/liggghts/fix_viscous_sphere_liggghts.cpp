/* fix viscous/sphere (LIGGGHTS): see fix_viscous_sphere_liggghts.h. */

#include "fix_viscous_sphere_liggghts.h"

#include "atom.h"
#include "error.h"
#include "mortar_damping.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace mortar_liggghts {

FixViscousSphere::FixViscousSphere(LAMMPS *lmp, int narg, char **arg) :
    FixParticleDamping(lmp, narg, arg, 1,
                       "fix ID group viscous/sphere gamma [scale type ratio | scale v_name]")
{
  if (!(coeff[0] >= 0.0))
    error->all(FLERR, (where + ": gamma must be a finite number >= 0 (torque per angular "
                               "velocity), got " + arg[3]).c_str());
}

void FixViscousSphere::post_force(int)
{
  const int *mask = atom->mask;
  scale.compute(igroup);
  mortar::apply_viscous_torque(
      atom->nlocal, coeff[0], atom->omega, atom->torque,
      [&](int i) { return (mask[i] & groupbit) != 0; }, [&](int i) { return scale.of(i); });
}

}    // namespace mortar_liggghts
