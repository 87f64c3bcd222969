// The time-step report of fix mortar, the same words in both engines: the
// bond counts, the critical time step of the bond network (element-by-
// element bound, mortar::bond_omega_squared, docs/theory.md) and the
// seed's eq. (3), dt < Dmin/Vp. Engine-independent: plain C++.
#ifndef MORTAR_TIMESTEP_H
#define MORTAR_TIMESTEP_H

#include "mortar_law.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace mortar {

// Critical time step of velocity Verlet for the largest bond frequency
// squared of the network (infinite without bonds).
inline double critical_timestep_of(double max_omega2)
{
  return max_omega2 > 0.0 ? 2.0 / std::sqrt(max_omega2) : std::numeric_limits<double>::infinity();
}

// The inertia factor of the bound: the sphere's 0.4 m R^2, smaller than a
// disc's 0.5 m R^2, so that the bound holds whether or not the integrator
// treats the particles as discs.
constexpr double kBoundInertia = 0.4;

// The largest bond frequency squared of this rank's bonds (the element-by-
// element bound, docs/theory.md). `each_bond(visit)` calls visit(i, j, r0,
// springs) for every intact bond, j the partner's closest image;
// `coordination` holds the intact bonds of every local and ghost atom.
template <typename EachBond>
double max_bond_omega_squared(EachBond each_bond, const double *rmass, const double *radius,
                              const double *coordination)
{
  double omega2 = 0.0;
  each_bond([&](int i, int j, double r0, const Springs &k) {
    if (!(r0 > 0.0)) return;
    const double w2 = bond_omega_squared(k, rmass[i], rmass[j], radius[i], radius[j],
                                         coordination[i], coordination[j], r0, kBoundInertia);
    omega2 = w2 > omega2 ? w2 : omega2;
  });
  return omega2;
}

namespace detail {
template <typename... Args> std::string text(const char *format, Args... args)
{
  char buf[512];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}
}    // namespace detail

inline std::string timestep_report(const std::string &fix_id, long long intact, long long broken,
                                   double dt, double dt_crit)
{
  return "fix " + fix_id +
         detail::text(" mortar: %lld intact bonds, %lld broken; dt = %.6g, critical dt "
                      "(stiffest bond, rotations included) = %.6g",
                      intact, broken, dt, dt_crit);
}

// Appended to timestep_report when bond types are given by wave speeds.
inline std::string seed_bound_text(double dmin_over_vp)
{
  return detail::text(", seed eq. (3) Dmin/Vp = %.6g", dmin_over_vp);
}

inline std::string timestep_problem(const std::string &fix_id, double dt, double dt_crit)
{
  return "fix " + fix_id +
         detail::text(" mortar: timestep %.6g exceeds the critical time step %.6g of the bond "
                      "network (ratio %.3g); reduce the timestep",
                      dt, dt_crit, dt / dt_crit);
}

}    // namespace mortar

#endif
