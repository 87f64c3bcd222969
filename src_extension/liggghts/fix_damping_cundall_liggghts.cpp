/* fix damping/cundall (LIGGGHTS): see fix_damping_cundall_liggghts.h. */

#include "fix_damping_cundall_liggghts.h"

#include "atom.h"
#include "error.h"
#include "mortar_damping.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace mortar_liggghts {

FixDampingCundall::FixDampingCundall(LAMMPS *lmp, int narg, char **arg) :
    FixParticleDamping(lmp, narg, arg, 2,
                       "fix ID group damping/cundall gamma_l gamma_a [scale type ratio | scale "
                       "v_name]")
{
  const char *names[2] = {"gamma_l", "gamma_a"};
  for (int k = 0; k < 2; k++)
    if (!(coeff[k] >= 0.0 && coeff[k] <= 1.0))
      error->all(FLERR, (where + ": " + names[k] + " must be in [0, 1] (a fraction of the "
                                 "force), got " + arg[3 + k]).c_str());
}

void FixDampingCundall::post_force(int)
{
  const int *mask = atom->mask;
  scale.compute(igroup);
  mortar::apply_cundall(
      atom->nlocal, coeff[0], coeff[1], atom->v, atom->f, atom->omega, atom->torque,
      [&](int i) { return (mask[i] & groupbit) != 0; }, [&](int i) { return scale.of(i); });
}

}    // namespace mortar_liggghts
