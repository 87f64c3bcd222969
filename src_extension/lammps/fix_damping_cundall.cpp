/* fix damping/cundall: see fix_damping_cundall.h and docs/damping.md. */

#include "fix_damping_cundall.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "modify.h"
#include "mortar_damping.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

MortarFixDampingCundall::MortarFixDampingCundall(LAMMPS *lmp, int narg, char **arg) :
    MortarParticleDamping(lmp, narg, arg, "damping/cundall"), gamma_l(0.0), gamma_a(0.0)
{
  if (narg < 5)
    error->all(FLERR, "fix {} damping/cundall: expected 'fix ID group damping/cundall gamma_l "
                      "gamma_a [scale type ratio | scale v_name]'", id);
  if (!atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "fix {} damping/cundall needs per-atom omega and torque (atom_style "
                      "sphere)", id);
  const char *names[2] = {"gamma_l", "gamma_a"};
  double *values[2] = {&gamma_l, &gamma_a};
  for (int k = 0; k < 2; k++) {
    *values[k] = utils::numeric(FLERR, arg[3 + k], false, lmp);
    if (!(*values[k] >= 0.0 && *values[k] <= 1.0))
      error->all(FLERR, "fix {} damping/cundall: {} must be in [0, 1] (a fraction of the "
                        "force), got {}", id, names[k], arg[3 + k]);
  }
  scale.parse(narg, arg, 5);
}

/* The damping scales the force present when it runs: a force added later
   in the step is not damped. */

void MortarFixDampingCundall::init()
{
  MortarParticleDamping::init();
  bool after = false;
  for (int i = 0; i < modify->nfix; i++) {
    Fix *other = modify->fix[i];
    if (after && (other->setmask() & POST_FORCE) && comm->me == 0)
      error->warning(FLERR, "fix {} damping/cundall: fix {} changes forces after it; those "
                            "forces are not damped", id, other->id);
    if (other == this) after = true;
  }
}

void MortarFixDampingCundall::post_force(int)
{
  const int *mask = atom->mask;
  scale.compute(igroup);
  mortar::apply_cundall(
      atom->nlocal, gamma_l, gamma_a, atom->v, atom->f, atom->omega, atom->torque,
      [&](int i) { return (mask[i] & groupbit) != 0; }, [&](int i) { return scale.of(i); });
}

