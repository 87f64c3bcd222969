// The mortar-spring force law of the modified Distinct Element Method
// (seed paper: "Fracture tests of masonry concrete elements by granular
// assembly simulation"), independent of any MD engine.
//
// A bond joins disc i and disc j in the xy-plane. It carries
//   - a normal spring on the change of centre distance r - r0, and
//   - a tangential spring on the accumulated relative tangential
//     displacement us at the contact point (rotations included),
// each with an optional dashpot. Sign conventions:
//   n = (x_j - x_i)/r, t = n rotated by +90 degrees (t = z x n),
//   fn > 0 is tension (the bond pulls i towards j),
//   fs is the tangential force on j along t (i gets -fs t).
// The contact point splits r in proportion to the radii, so a rigid
// rotation of the pair produces no tangential displacement and the two
// forces act at one point (angular momentum is conserved).
//
// Failure (seed eq. 4 for shear) is checked on the elastic forces;
// the dashpots are numerical dissipation, not strength:
//   tension: fn_el > Ft
//   shear:   |fs_el| > c + mu * max(0, -fn_el)
// Tension wins when both hold in the same step.
//
// Units: any consistent set (forces in force, lengths in distance, ...).
#ifndef MORTAR_LAW_H
#define MORTAR_LAW_H

#include <cmath>
#include <limits>

// Force-inlined: the engines' force loops vectorise across bonds only when
// the whole step of one bond is inlined into them (GCC's size heuristics
// stop short of that for the inelastic laws).
#if defined(__GNUC__)
#define MORTAR_INLINE inline __attribute__((always_inline))
#else
#define MORTAR_INLINE inline
#endif

namespace mortar {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Failure thresholds of one bond type. Infinity = unbreakable in that mode.
struct Strength {
  double tension = kInfinity;    // Ft, force
  double cohesion = kInfinity;   // c, force
  double friction = 0.0;         // mu, dimensionless
};

// Spring and dashpot coefficients of one bond.
struct Springs {
  double kn = 0.0;   // normal stiffness, force/distance
  double ks = 0.0;   // tangential stiffness, force/distance
  double cn = 0.0;   // normal dashpot, force*time/distance
  double cs = 0.0;   // tangential dashpot, force*time/distance
};

// History carried by a bond from step to step.
struct State {
  double r0 = 0.0;   // reference length: centre distance when first seen
  double us = 0.0;   // accumulated tangential displacement at the contact
};

// Geometry and relative kinematics of the two discs at this step.
struct Kinematics {
  double dx = 0.0, dy = 0.0;     // x_j - x_i (closest image)
  double dvx = 0.0, dvy = 0.0;   // v_j - v_i
  double wi = 0.0, wj = 0.0;     // angular velocities about z
  double ri = 0.0, rj = 0.0;     // radii
};

enum class Failure : int { none = 0, tension = 1, shear = 2 };

struct Result {
  double fx = 0.0, fy = 0.0;   // force on i; j gets (-fx, -fy)
  double ti = 0.0, tj = 0.0;   // torques about z on i and on j
  double fn = 0.0, fs = 0.0;   // normal and tangential force (with dashpots)
  double fn_elastic = 0.0, fs_elastic = 0.0;
  double energy = 0.0;         // elastic energy stored in the two springs
  double dissipated = 0.0;     // by the inelastic laws this step (mortar_inelastic.h)
  Failure failure = Failure::none;
};

// Harmonic mean of two masses, the mass of the 1D chain relation.
inline double harmonic_mean(double mi, double mj) { return 2.0 * mi * mj / (mi + mj); }

// Spring constant from a wave speed by the 1D-chain relation
// V = r0 sqrt(k/m)  =>  k = m V^2 / r0^2, m = harmonic mean of the masses.
inline double stiffness_from_speed(double speed, double mi, double mj, double r0) {
  return harmonic_mean(mi, mj) * speed * speed / (r0 * r0);
}

// Dashpot for a critical damping ratio zeta of the two-body mode with
// reduced mass m* = mi mj / (mi + mj):  c = 2 zeta sqrt(k m*).
inline double dashpot(double zeta, double k, double mi, double mj) {
  return 2.0 * zeta * std::sqrt(k * mi * mj / (mi + mj));
}

// Branch-free (selects only), so that engines can vectorise over bonds.
inline Failure failure_of(double fn_elastic, double fs_elastic, const Strength &s) {
  const bool tension = fn_elastic > s.tension;
  const double compression = fn_elastic < 0.0 ? -fn_elastic : 0.0;
  const bool shear = std::fabs(fs_elastic) > s.cohesion + s.friction * compression;
  return tension ? Failure::tension : (shear ? Failure::shear : Failure::none);
}

// Angular frequency squared of the bond's fastest mode when the discs
// carry the masses mi, mj and moments of inertia Ii, Ij given. With each
// disc's mass and inertia divided by its number of bonds, the largest of
// these over all bonds bounds the network's highest frequency from above
// (element-by-element bound), so dt_crit = 2 / sqrt(max) is safe for
// velocity Verlet.
inline double max_omega_squared(const Springs &k, double mi, double mj, double Ii, double Ij,
                                double li, double lj) {
  const double normal = k.kn * (1.0 / mi + 1.0 / mj);
  const double tangential = k.ks * (1.0 / mi + 1.0 / mj + li * li / Ii + lj * lj / Ij);
  return normal > tangential ? normal : tangential;
}

// The same for one bond of a network: each disc's mass and rotational
// inertia (inertia_factor m R^2, 0.4 for a sphere) divided by its number
// of bonds zi, zj, lever arms from the radii split of r0.
inline double bond_omega_squared(const Springs &k, double mi, double mj, double Ri, double Rj,
                                 double zi, double zj, double r0, double inertia_factor) {
  const double li = r0 * Ri / (Ri + Rj);
  return max_omega_squared(k, mi / zi, mj / zj, inertia_factor * mi * Ri * Ri / zi,
                           inertia_factor * mj * Rj * Rj / zj, li, r0 - li);
}

// Where the contact point sits on the centre line, as a fraction of r
// measured from disc i: the radii split the distance.
inline double contact_fraction(double ri, double rj) { return ri / (ri + rj); }

// The bond's frame at this step: unit normal n and tangent t, lever arms,
// normal stretch r - r0 and relative velocities (for the dashpots).
struct Frame {
  double nx, ny, tx, ty;    // n and t = z x n
  double li, lj;            // contact point from disc i and from disc j
  double stretch;           // r - r0
  double vn, vt;            // relative normal and tangential velocity
};

// Advance the bond's tangential displacement by one step and return its
// frame (the part of the step every law shares). `state.us` is advanced by
// the relative tangential velocity at the contact point times dt, with the
// bond direction and lever arms of the middle of the step (velocities at
// the half step in velocity Verlet give the exact translational increment).
MORTAR_INLINE Frame advance(const Kinematics &q, double fraction, State &state, double dt)
{
  Frame g;
  const double r = std::sqrt(q.dx * q.dx + q.dy * q.dy);
  const double inv_r = 1.0 / r;
  g.nx = q.dx * inv_r;
  g.ny = q.dy * inv_r;
  g.tx = -g.ny;
  g.ty = g.nx;
  g.li = r * fraction;
  g.lj = r - g.li;

  // Tangential increment by the midpoint rule: direction and lever arms at
  // the middle of the step, d_mid = d - dv dt/2 (velocity Verlet's drift is
  // exact for translation). Taking them at the end of the step instead makes
  // the energy drift without bound at finite amplitude (docs/verification.md).
  // d x dv is unchanged by the shift, and r_mid = r sqrt(1 + eps) is expanded
  // to second order in eps (the step's strain increment, tiny), so no second
  // square root is needed; the neglected terms are O(eps^3).
  const double cross = q.dvy * q.dx - q.dvx * q.dy;    // (dv . t) r
  const double spin = q.wi * fraction + q.wj * (1.0 - fraction);
  const double eps = (0.25 * dt * (q.dvx * q.dvx + q.dvy * q.dvy) - (q.dx * q.dvx + q.dy * q.dvy)) *
                     dt * inv_r * inv_r;
  const double grow = 1.0 + eps * (0.5 - 0.125 * eps);      // r_mid / r
  const double shrink = 1.0 - eps * (0.5 - 0.375 * eps);    // r / r_mid
  const double vt_mid = cross * inv_r * shrink - spin * r * grow;
  state.us += vt_mid * dt;

  g.stretch = r - state.r0;
  g.vn = q.dvx * g.nx + q.dvy * g.ny;
  g.vt = cross * inv_r - spin * r;    // at the current geometry
  return g;
}

// Forces and torques of a bond from its elastic forces in `out` (set by
// the law), with the dashpots added; a failed bond carries no force: selects
// rather than an early return, so that the law stays branch-free.
template <bool DAMPED>
MORTAR_INLINE void apply_forces(const Frame &g, const Springs &k, Result &out)
{
  out.fn = out.fn_elastic;
  out.fs = out.fs_elastic;
  if (DAMPED) {
    out.fn += k.cn * g.vn;
    out.fs -= k.cs * g.vt;
  }
  const bool holds = out.failure == Failure::none;
  out.fx = holds ? out.fn * g.nx - out.fs * g.tx : 0.0;
  out.fy = holds ? out.fn * g.ny - out.fs * g.ty : 0.0;
  out.ti = holds ? -g.li * out.fs : 0.0;
  out.tj = holds ? -g.lj * out.fs : 0.0;
}

// One step of the seed's brittle law, with the contact fraction given
// (engines cache it per bond). On failure the bond carries no force this
// step; the forces at failure are reported in fn, fs and the elastic parts.
template <bool DAMPED = true>
inline Result evaluate_at(const Kinematics &q, double fraction, State &state, const Springs &k,
                          const Strength &s, double dt) {
  Result out;
  const Frame g = advance(q, fraction, state, dt);
  out.fn_elastic = k.kn * g.stretch;
  out.fs_elastic = -k.ks * state.us;
  out.energy = 0.5 * (k.kn * g.stretch * g.stretch + k.ks * state.us * state.us);
  out.failure = failure_of(out.fn_elastic, out.fs_elastic, s);
  apply_forces<DAMPED>(g, k, out);
  return out;
}

// The bond's elastic forces and energy in its present state, without
// advancing it (no velocities, no time step): what the bond reports between
// steps (compute bond/local, bond listings).
inline Result evaluate_static(double dx, double dy, double fraction, const State &state,
                              const Springs &k, const Strength &s)
{
  Kinematics q;
  q.dx = dx;
  q.dy = dy;
  State copy = state;
  return evaluate_at<false>(q, fraction, copy, k, s, 0.0);
}

// Tangential displacement at the contact made by moving the centre-to-
// centre vector d = x_j - x_i in a straight line from (x0, y0) to (x1, y1)
// without rotating the discs: the integral of (d x d')/|d| along the path,
// to which the law's per-step increments converge. For moves made between
// runs (displace_atoms, set), which carry no velocities. With
// e = d1 - d0, a s^2 + 2 b s + c = |d0 + s e|^2 and a c - b^2 = (d0 x e)^2:
//   int_0^1 (d0 x e) / |d0 + s e| ds
//     = (d0 x e) / sqrt(a) [asinh((a s + b) / |d0 x e|)]_0^1.
inline double tangential_move(double x0, double y0, double x1, double y1)
{
  const double ex = x1 - x0, ey = y1 - y0;
  const double cross = x0 * ey - y0 * ex;
  const double a = ex * ex + ey * ey;
  if (cross == 0.0 || a == 0.0) return 0.0;
  const double b = x0 * ex + y0 * ey;
  const double h = std::fabs(cross);
  return cross / std::sqrt(a) * (std::asinh((a + b) / h) - std::asinh(b / h));
}

// One step of the law with the contact point from the radii in q.
template <bool DAMPED = true>
inline Result evaluate(const Kinematics &q, State &state, const Springs &k, const Strength &s,
                       double dt) {
  return evaluate_at<DAMPED>(q, contact_fraction(q.ri, q.rj), state, k, s, dt);
}

}  // namespace mortar

#endif
