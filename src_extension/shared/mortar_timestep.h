// The time-step report of fix mortar, the same words in both engines: the
// bond counts, the critical time step of the bond network (element-by-
// element bound, mortar::bond_omega_squared, docs/theory.md) and the
// seed's eq. (3), dt < Dmin/Vp. Engine-independent: plain C++.
#ifndef MORTAR_TIMESTEP_H
#define MORTAR_TIMESTEP_H

#include "mortar_coeff.h"
#include "mortar_fix_options.h"
#include "mortar_law.h"

#include <mpi.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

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

// What fix mortar says at setup about the time step (collective: the
// smallest disc of all ranks): the report line, and the problem when dt
// exceeds the critical time step, which `dtcheck` makes a warning or an
// error (`stop`). The seed's eq. (3) Dmin/Vp is added for the bond types
// given by wave speeds (coeffs[1..]).
struct TimestepVerdict {
  std::string report, problem;
  bool stop = false;
};

inline TimestepVerdict judge_timestep(const std::string &fix_id, long long intact, long long broken,
                                      double dt, double dt_crit,
                                      const std::vector<BondCoeff> &coeffs, const double *radius,
                                      int nlocal, DtCheck dtcheck, MPI_Comm world)
{
  double vpmax = 0.0;
  for (size_t t = 1; t < coeffs.size(); t++)
    if (coeffs[t].speeds && coeffs[t].vp > vpmax) vpmax = coeffs[t].vp;
  double dmin = std::numeric_limits<double>::infinity(), dmin_all = dmin;
  for (int i = 0; i < nlocal; i++) dmin = 2.0 * radius[i] < dmin ? 2.0 * radius[i] : dmin;
  MPI_Allreduce(&dmin, &dmin_all, 1, MPI_DOUBLE, MPI_MIN, world);
  TimestepVerdict v;
  v.report = timestep_report(fix_id, intact, broken, dt, dt_crit);
  if (vpmax > 0.0) v.report += seed_bound_text(dmin_all / vpmax);
  if (dtcheck != DtCheck::off && dt > dt_crit) {
    v.problem = timestep_problem(fix_id, dt, dt_crit);
    v.stop = dtcheck == DtCheck::error;
  }
  return v;
}

}    // namespace mortar

#endif
