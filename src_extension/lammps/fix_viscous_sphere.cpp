/* fix viscous/sphere: see fix_viscous_sphere.h and docs/damping.md. */

#include "fix_viscous_sphere.h"

#include "atom.h"
#include "error.h"
#include "mortar_damping.h"
#include "utils.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;

MortarFixViscousSphere::MortarFixViscousSphere(LAMMPS *lmp, int narg, char **arg) :
    MortarParticleDamping(lmp, narg, arg, "viscous/sphere"), gamma(0.0)
{
  if (narg < 4) error->all(FLERR, "fix {} viscous/sphere: expected 'fix ID group viscous/sphere "
                                  "gamma [scale type ratio | scale v_name]'", id);
  if (!atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix {} viscous/sphere needs per-atom omega and torque (atom_style "
                      "sphere)", id);
  gamma = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(gamma >= 0.0) || !std::isfinite(gamma))
    error->all(FLERR, "fix {} viscous/sphere: gamma must be a finite number >= 0 (torque per "
                      "angular velocity), got {}", id, arg[3]);
  scale.parse(narg, arg, 4);
}

void MortarFixViscousSphere::post_force(int)
{
  const int *mask = atom->mask;
  scale.compute(igroup);
  mortar::apply_viscous_torque(
      atom->nlocal, gamma, atom->omega, atom->torque,
      [&](int i) { return (mask[i] & groupbit) != 0; }, [&](int i) { return scale.of(i); });
}

