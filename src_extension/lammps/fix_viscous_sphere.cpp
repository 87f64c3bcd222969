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
    Fix(lmp, narg, arg), gamma(0.0), scale(lmp, std::string(arg[0]) + " viscous/sphere")
{
  dynamic_group_allow = 1;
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

int MortarFixViscousSphere::setmask()
{
  return POST_FORCE | MIN_POST_FORCE;
}

void MortarFixViscousSphere::init()
{
  scale.init();
}

void MortarFixViscousSphere::setup(int vflag)
{
  post_force(vflag);
}

void MortarFixViscousSphere::min_setup(int vflag)
{
  post_force(vflag);
}

void MortarFixViscousSphere::post_force(int)
{
  const int *mask = atom->mask;
  scale.compute(igroup);
  mortar::apply_viscous_torque(
      atom->nlocal, gamma, atom->omega, atom->torque,
      [&](int i) { return (mask[i] & groupbit) != 0; }, [&](int i) { return scale.of(i); });
}

void MortarFixViscousSphere::min_post_force(int vflag)
{
  post_force(vflag);
}
