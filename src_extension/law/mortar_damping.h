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

// The laws applied to the atoms of a group, on the engines' per-atom arrays
// of 3 values: `in_group(i)` selects, `scale(i)` multiplies the coefficients.
template <typename InGroup, typename Scale>
void apply_viscous_torque(int nlocal, double gamma, double **omega, double **torque,
                          InGroup in_group, Scale scale)
{
  for (int i = 0; i < nlocal; i++) {
    if (!in_group(i)) continue;
    const double g = gamma * scale(i);
    for (int k = 0; k < 3; k++) torque[i][k] += viscous_torque(g, omega[i][k]);
  }
}

template <typename InGroup, typename Scale>
void apply_cundall(int nlocal, double gamma_l, double gamma_a, double **v, double **f,
                   double **omega, double **torque, InGroup in_group, Scale scale)
{
  for (int i = 0; i < nlocal; i++) {
    if (!in_group(i)) continue;
    const double s = scale(i), gl = gamma_l * s, ga = gamma_a * s;
    for (int k = 0; k < 3; k++) {
      f[i][k] *= cundall_factor(gl, f[i][k], v[i][k]);
      torque[i][k] *= cundall_factor(ga, torque[i][k], omega[i][k]);
    }
  }
}

}    // namespace mortar

#endif
