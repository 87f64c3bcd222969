/* fix damping/cundall: Cundall's local non-viscous damping of the force
   and torque of finite-size particles, component by component (the
   quasi-static damping of PFC, Yade and ESyS-Particle; with the syntax and
   meaning of LAMMPS 4Feb2025's GRANULAR fix of that name, which Debian 12's
   LAMMPS lacks). Registered only where the engine lacks the style. The law
   is src_extension/law/mortar_damping.h. */

#ifdef FIX_CLASS
// clang-format off
FixStyle(damping/cundall,MortarFixDampingCundall);
// clang-format on
#else

#ifndef LMP_MORTAR_FIX_DAMPING_CUNDALL_H
#define LMP_MORTAR_FIX_DAMPING_CUNDALL_H

#include "damping_scale.h"

namespace LAMMPS_NS {

// Not FixDampingCundall: LAMMPS 4Feb2025's liblammps exports that name.
class MortarFixDampingCundall : public MortarParticleDamping {
 public:
  MortarFixDampingCundall(class LAMMPS *, int, char **);
  void init() override;
  void post_force(int) override;

 private:
  double gamma_l, gamma_a;    // dimensionless, in [0, 1]
};

}    // namespace LAMMPS_NS

#endif
#endif
