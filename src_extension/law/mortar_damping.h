// Particle damping of the seed's equations of motion (1) and (2):
//   m u'' + C u' + F = 0,   I phi'' + D phi' + M = 0.
// C u' is stock `fix viscous` (force = -gamma v). This header has the two
// other laws the adapters offer, engine-independent:
//   - rotational viscous damping, D phi': torque = -gamma omega
//     [gamma: torque / angular velocity] (the meaning of LAMMPS's
//     EXTRA-FIX `fix viscous/sphere`);
//   - Cundall's local non-viscous damping (Cundall 1987, "Distinct element
//     models of rock and soil structure"; the quasi-static damping of PFC,
//     Yade and ESyS-Particle; LAMMPS 4Feb2025 GRANULAR `fix
//     damping/cundall`): each component of a particle's force F_k (torque
//     T_k) becomes F_k (1 - gamma sign(F_k v_k)), sign(0) = +1, gamma in
//     [0, 1] dimensionless. The added force -gamma F_k sign(F_k v_k) has
//     negative power whenever the particle moves, vanishes with the force
//     (steady motion is not damped), and does not depend on the speed, so
//     all frequencies are damped alike. A linear oscillator (stiffness k)
//     moves out against k (1 + gamma) and back with k (1 - gamma), so each
//     half cycle keeps the fraction (1 - gamma)/(1 + gamma) of its energy,
//     and lasts pi/2 (1/w+ + 1/w-), w+- = sqrt(k (1 +- gamma)/m)
//     (docs/damping.md).
#ifndef MORTAR_DAMPING_H
#define MORTAR_DAMPING_H

namespace mortar {

// Factor by which Cundall damping scales one component of a force (or
// torque) f acting on a particle moving with velocity (angular velocity) v.
inline double cundall_factor(double gamma, double f, double v)
{
  return f * v >= 0.0 ? 1.0 - gamma : 1.0 + gamma;
}

// Rotational viscous damping torque for angular velocity omega.
inline double viscous_torque(double gamma, double omega)
{
  return -gamma * omega;
}

}    // namespace mortar

#endif
