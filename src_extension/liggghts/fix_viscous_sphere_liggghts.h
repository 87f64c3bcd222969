/* fix viscous/sphere for LIGGGHTS 3.8, which lacks it: rotational viscous
   damping, torque = -gamma omega (the seed's eq. 2 D_i), with the syntax and
   meaning of the LAMMPS adapter's fix (docs/damping.md). */

#ifndef MORTAR_FIX_VISCOUS_SPHERE_LIGGGHTS_H
#define MORTAR_FIX_VISCOUS_SPHERE_LIGGGHTS_H

#include "particle_damping_liggghts.h"

namespace mortar_liggghts {

class FixViscousSphere : public FixParticleDamping {
 public:
  FixViscousSphere(LAMMPS_NS::LAMMPS *, int, char **);
  void post_force(int);
};

}    // namespace mortar_liggghts

#endif
