/* fix damping/cundall for LIGGGHTS 3.8, which lacks it: Cundall's local
   non-viscous damping of force and torque, component by component, with the
   syntax and meaning of the LAMMPS adapter's fix (docs/damping.md). */

#ifndef MORTAR_FIX_DAMPING_CUNDALL_LIGGGHTS_H
#define MORTAR_FIX_DAMPING_CUNDALL_LIGGGHTS_H

#include "particle_damping_liggghts.h"

namespace mortar_liggghts {

class FixDampingCundall : public FixParticleDamping {
 public:
  FixDampingCundall(LAMMPS_NS::LAMMPS *, int, char **);
  void post_force(int);
};

}    // namespace mortar_liggghts

#endif
