/* fix viscous/sphere: rotational viscous damping of finite-size particles,
   torque = -gamma omega (the seed's eq. 2 D_i; with the syntax and meaning
   of LAMMPS's EXTRA-FIX fix of that name, which Debian's LAMMPS builds do
   not have). Registered only where the engine lacks the style. The law is
   src_extension/law/mortar_damping.h. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(viscous/sphere,MortarFixViscousSphere);
// clang-format on
#else

#ifndef LMP_MORTAR_FIX_VISCOUS_SPHERE_H
#define LMP_MORTAR_FIX_VISCOUS_SPHERE_H

#include "damping_scale.h"

namespace LAMMPS_NS {

// Not FixViscousSphere: liblammps builds with EXTRA-FIX export that name.
class MortarFixViscousSphere : public MortarParticleDamping {
 public:
  MortarFixViscousSphere(class LAMMPS *, int, char **);
  void post_force(int) override;

 private:
  double gamma;    // torque / angular velocity
};

}    // namespace LAMMPS_NS

#endif
#endif
