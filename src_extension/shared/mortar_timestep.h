// The time-step report of fix mortar, the same words in both engines: the
// bond counts, the critical time step of the bond network (element-by-
// element bound, mortar::bond_omega_squared, docs/theory.md) and the
// seed's eq. (3), dt < Dmin/Vp. Engine-independent: plain C++.
#ifndef MORTAR_TIMESTEP_H
#define MORTAR_TIMESTEP_H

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
