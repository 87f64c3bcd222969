// Unit tests of the engine-independent mortar force law (src_extension/law/mortar_law.h).
//
// Every test checks a property that a wrong sign, a wrong lever arm, a wrong
// mass or a wrong comparison in the kernel would break. The dynamic tests use
// a small velocity-Verlet integrator that calls the kernel the way LAMMPS does
// (fix nve/sphere + bond compute): half kick, drift, forces evaluated with the
// half-step velocities, half kick.

#include "mortar_damping.h"
#include "mortar_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using mortar::Failure;
using mortar::Kinematics;
using mortar::Result;
using mortar::Springs;
using mortar::State;
using mortar::Strength;

namespace {

const double kPi = 3.14159265358979323846;
const double kInf = std::numeric_limits<double>::infinity();

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

// Kinematics of a pair from absolute positions and velocities.
Kinematics pair(double xi, double yi, double xj, double yj, double vxi, double vyi, double vxj,
                double vyj, double wi, double wj, double ri, double rj) {
  Kinematics q;
  q.dx = xj - xi;
  q.dy = yj - yi;
  q.dvx = vxj - vxi;
  q.dvy = vyj - vyi;
  q.wi = wi;
  q.wj = wj;
  q.ri = ri;
  q.rj = rj;
  return q;
}

// Static pair along direction theta at centre distance r.
Kinematics oriented(double theta, double r, double ri, double rj) {
  return pair(0.0, 0.0, r * std::cos(theta), r * std::sin(theta), 0, 0, 0, 0, 0, 0, ri, rj);
}

Springs springs(double kn, double ks, double cn = 0.0, double cs = 0.0) {
  Springs k;
  k.kn = kn;
  k.ks = ks;
  k.cn = cn;
  k.cs = cs;
  return k;
}

Strength strength(double ft, double c, double mu) {
  Strength s;
  s.tension = ft;
  s.cohesion = c;
  s.friction = mu;
  return s;
}

// ---------------------------------------------------------------------------
// A minimal 2D disc simulator driven by the kernel.
struct Disc {
  double x = 0, y = 0, vx = 0, vy = 0, w = 0;
  double m = 1, I = 0.5, R = 1;
  double fx = 0, fy = 0, t = 0;
};

struct Bond {
  int i = 0, j = 0;
  State st;
  Springs k;
  Strength s;
};

struct Sim {
  std::vector<Disc> d;
  std::vector<Bond> b;
  double period_x = 0.0;   // > 0: periodic in x with this box length
  bool lock_rotation = false;
  double bond_energy = 0.0;

  void add_bond(int i, int j, const Springs &k) {
    Bond bd;
    bd.i = i;
    bd.j = j;
    bd.k = k;
    double dx, dy;
    delta(i, j, dx, dy);
    bd.st.r0 = std::sqrt(dx * dx + dy * dy);
    b.push_back(bd);
  }

  void delta(int i, int j, double &dx, double &dy) const {
    dx = d[j].x - d[i].x;
    dy = d[j].y - d[i].y;
    if (period_x > 0.0) dx -= period_x * std::round(dx / period_x);
  }

  // Forces with the current velocities; us advances by vt*dt.
  void forces(double dt) {
    for (auto &p : d) p.fx = p.fy = p.t = 0.0;
    bond_energy = 0.0;
    for (auto &bd : b) {
      const Disc &a = d[bd.i], &c = d[bd.j];
      Kinematics q;
      delta(bd.i, bd.j, q.dx, q.dy);
      q.dvx = c.vx - a.vx;
      q.dvy = c.vy - a.vy;
      q.wi = a.w;
      q.wj = c.w;
      q.ri = a.R;
      q.rj = c.R;
      const Result f = mortar::evaluate<true>(q, bd.st, bd.k, bd.s, dt);
      bond_energy += f.energy;
      d[bd.i].fx += f.fx;
      d[bd.i].fy += f.fy;
      d[bd.j].fx -= f.fx;
      d[bd.j].fy -= f.fy;
      d[bd.i].t += f.ti;
      d[bd.j].t += f.tj;
    }
  }

  void setup() { forces(0.0); }

  void step(double dt) {
    for (auto &p : d) {
      p.vx += 0.5 * dt * p.fx / p.m;
      p.vy += 0.5 * dt * p.fy / p.m;
      if (!lock_rotation) p.w += 0.5 * dt * p.t / p.I;
      p.x += dt * p.vx;
      p.y += dt * p.vy;
    }
    forces(dt);
    for (auto &p : d) {
      p.vx += 0.5 * dt * p.fx / p.m;
      p.vy += 0.5 * dt * p.fy / p.m;
      if (!lock_rotation) p.w += 0.5 * dt * p.t / p.I;
    }
  }

  double kinetic() const {
    double e = 0.0;
    for (const auto &p : d) e += 0.5 * p.m * (p.vx * p.vx + p.vy * p.vy) + 0.5 * p.I * p.w * p.w;
    return e;
  }
  double energy() const { return kinetic() + bond_energy; }

  double stretch(int n) const {
    double dx, dy;
    delta(b[n].i, b[n].j, dx, dy);
    return std::sqrt(dx * dx + dy * dy) - b[n].st.r0;
  }
};

Disc disc(double x, double y, double R, double density = 1.0) {
  Disc p;
  p.x = x;
  p.y = y;
  p.R = R;
  p.m = density * kPi * R * R;
  p.I = 0.5 * p.m * R * R;
  return p;
}

// Two touching discs along direction theta, bonded.
Sim two_discs(double Ri, double Rj, const Springs &k, double theta = 0.3) {
  Sim s;
  const double r = Ri + Rj;
  s.d.push_back(disc(0.0, 0.0, Ri));
  s.d.push_back(disc(r * std::cos(theta), r * std::sin(theta), Rj));
  s.add_bond(0, 1, k);
  return s;
}

// Mean angular frequency from the zero crossings (linear interpolation) of a signal.
double frequency_from_crossings(const std::vector<double> &sig, double dt) {
  std::vector<double> tz;
  for (size_t n = 1; n < sig.size(); ++n) {
    if ((sig[n - 1] < 0.0) != (sig[n] < 0.0) && sig[n] != sig[n - 1]) {
      tz.push_back(dt * ((n - 1) + sig[n - 1] / (sig[n - 1] - sig[n])));
    }
  }
  if (tz.size() < 3) return 0.0;
  const double half_period = (tz.back() - tz.front()) / (tz.size() - 1);
  return kPi / half_period;
}

// Interpolated heights of the local maxima of a signal (parabola through 3 samples).
std::vector<double> peaks(const std::vector<double> &sig) {
  std::vector<double> p;
  for (size_t n = 1; n + 1 < sig.size(); ++n) {
    if (sig[n] > sig[n - 1] && sig[n] >= sig[n + 1] && sig[n] > 0.0) {
      const double a = sig[n - 1], bb = sig[n], c = sig[n + 1];
      const double den = a - 2 * bb + c;
      const double off = den != 0.0 ? 0.5 * (a - c) / den : 0.0;
      p.push_back(bb - 0.25 * (a - c) * off);
    }
  }
  return p;
}

double zeta_from_peaks(const std::vector<double> &p, int first, int count) {
  const double delta = std::log(p[first] / p[first + count]) / count;   // log decrement
  return delta / std::sqrt(4.0 * kPi * kPi + delta * delta);
}

// Largest eigenvalue of a symmetric matrix (cyclic Jacobi).
double max_eigenvalue(std::vector<std::vector<double>> a) {
  const int n = static_cast<int>(a.size());
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0.0;
    for (int p = 0; p < n; ++p)
      for (int q = p + 1; q < n; ++q) off += a[p][q] * a[p][q];
    if (off < 1e-30) break;
    for (int p = 0; p < n; ++p) {
      for (int q = p + 1; q < n; ++q) {
        if (std::fabs(a[p][q]) < 1e-300) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < n; ++k) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < n; ++k) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
    }
  }
  double mx = a[0][0];
  for (int i = 1; i < n; ++i) mx = std::max(mx, a[i][i]);
  return mx;
}

// Stiffness matrix of a bonded network about its reference state (r = r0, us = 0),
// by central differences of the kernel's forces and torques. DOFs (x, y, theta) per disc.
// A displacement h of DOF k is applied as unit velocity of that DOF over a step dt = h,
// so the kernel's own us increment is used.
std::vector<std::vector<double>> kernel_stiffness(const Sim &s0, double h) {
  const int nd = static_cast<int>(s0.d.size());
  const int n = 3 * nd;
  std::vector<std::vector<double>> K(n, std::vector<double>(n, 0.0));
  for (int col = 0; col < n; ++col) {
    std::vector<double> fp(n), fm(n);
    for (int sign = -1; sign <= 1; sign += 2) {
      Sim s = s0;
      for (auto &p : s.d) p.vx = p.vy = p.w = 0.0;
      const int disc_k = col / 3, dof = col % 3;
      double *vel = dof == 0 ? &s.d[disc_k].vx : dof == 1 ? &s.d[disc_k].vy : &s.d[disc_k].w;
      *vel = sign;
      if (dof == 0) s.d[disc_k].x += sign * h;
      if (dof == 1) s.d[disc_k].y += sign * h;
      for (auto &bd : s.b) bd.st.us = 0.0;
      s.forces(h);
      std::vector<double> &f = sign > 0 ? fp : fm;
      for (int i = 0; i < nd; ++i) {
        f[3 * i] = s.d[i].fx;
        f[3 * i + 1] = s.d[i].fy;
        f[3 * i + 2] = s.d[i].t;
      }
    }
    for (int row = 0; row < n; ++row) K[row][col] = -(fp[row] - fm[row]) / (2.0 * h);
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) K[i][j] = K[j][i] = 0.5 * (K[i][j] + K[j][i]);
  return K;
}

// Highest omega^2 of the network's linearised dynamics: max eig of M^-1/2 K M^-1/2.
double network_max_omega_squared(const Sim &s) {
  std::vector<std::vector<double>> K = kernel_stiffness(s, 1e-6);
  const int n = static_cast<int>(K.size());
  std::vector<double> minv(n);
  for (size_t i = 0; i < s.d.size(); ++i) {
    minv[3 * i] = minv[3 * i + 1] = 1.0 / std::sqrt(s.d[i].m);
    minv[3 * i + 2] = 1.0 / std::sqrt(s.d[i].I);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) K[i][j] *= minv[i] * minv[j];
  return max_eigenvalue(K);
}

// Element-by-element bound: each disc's mass and inertia shared by its bonds.
double element_bound(const Sim &s) {
  std::vector<int> z(s.d.size(), 0);
  for (const auto &bd : s.b) {
    z[bd.i]++;
    z[bd.j]++;
  }
  double mx = 0.0;
  for (const auto &bd : s.b) {
    const Disc &a = s.d[bd.i], &c = s.d[bd.j];
    const double li = bd.st.r0 * a.R / (a.R + c.R), lj = bd.st.r0 - li;
    mx = std::max(mx, mortar::max_omega_squared(bd.k, a.m / z[bd.i], c.m / z[bd.j], a.I / z[bd.i],
                                                c.I / z[bd.j], li, lj));
  }
  return mx;
}

// Largest |displacement| from the reference after running n steps.
double run_amplitude(Sim s, double dt, int steps) {
  s.setup();
  double amp = 0.0;
  for (int n = 0; n < steps; ++n) {
    s.step(dt);
    for (const auto &bd : s.b) amp = std::max(amp, std::fabs(bd.st.us));
    for (size_t k = 0; k < s.b.size(); ++k) amp = std::max(amp, std::fabs(s.stretch(static_cast<int>(k))));
    if (!(amp < 1e30)) break;
  }
  return amp;
}

}  // namespace

// ===========================================================================
// Elastic forces: hand values, arbitrary orientations.

// Exact midpoint-rule tangential increment the law approximates: direction
// and lever arms at d_mid = d - dv dt/2 (the middle of a velocity-Verlet drift).
static double midpoint_increment(const Kinematics &q, double dt) {
  const double mx = q.dx - 0.5 * dt * q.dvx, my = q.dy - 0.5 * dt * q.dvy;
  const double rm = std::hypot(mx, my), tx = -my / rm, ty = mx / rm;
  const double li = rm * q.ri / (q.ri + q.rj), lj = rm - li;
  return (q.dvx * tx + q.dvy * ty - (q.wi * li + q.wj * lj)) * dt;
}

TEST(Elastic, NormalForceHandValues) {
  const double kn = 250.0, ks = 90.0, r0 = 1.7, ri = 1.0, rj = 0.7;
  for (double theta : {0.0, 0.4, 1.3, 2.2, -2.9, 4.0}) {
    for (double delta : {0.01, -0.02}) {
      State st;
      st.r0 = r0;
      const Result f = mortar::evaluate(oriented(theta, r0 + delta, ri, rj), st, springs(kn, ks),
                                        Strength(), 1e-3);
      const double nx = std::cos(theta), ny = std::sin(theta);
      EXPECT_NEAR(f.fn, kn * delta, 1e-10);
      EXPECT_NEAR(f.fn_elastic, kn * delta, 1e-10);
      EXPECT_NEAR(f.fs, 0.0, 1e-12);
      // tension (delta > 0) pulls i towards j, i.e. along +n
      EXPECT_NEAR(f.fx, kn * delta * nx, 1e-10);
      EXPECT_NEAR(f.fy, kn * delta * ny, 1e-10);
      EXPECT_NEAR(f.ti, 0.0, 1e-12);
      EXPECT_NEAR(f.tj, 0.0, 1e-12);
      EXPECT_NEAR(f.energy, 0.5 * kn * delta * delta, 1e-12);
      EXPECT_EQ(f.failure, Failure::none);
    }
  }
}

TEST(Elastic, TangentialForceFromStoredDisplacement) {
  const double kn = 250.0, ks = 90.0, r = 1.7, ri = 1.0, rj = 0.7;
  const double li = r * ri / (ri + rj), lj = r - li;
  for (double theta : {0.0, 0.7, 1.9, -1.1, 3.0}) {
    for (double us : {0.003, -0.005}) {
      State st;
      st.r0 = r;
      st.us = us;
      const Result f = mortar::evaluate(oriented(theta, r, ri, rj), st, springs(kn, ks), Strength(), 1e-3);
      const double tx = -std::sin(theta), ty = std::cos(theta);
      const double fs = -ks * us;   // on j along t
      EXPECT_NEAR(st.us, us, 1e-15);   // static: no increment
      EXPECT_NEAR(f.fs, fs, 1e-12);
      EXPECT_NEAR(f.fn, 0.0, 1e-10);
      EXPECT_NEAR(f.fx, -fs * tx, 1e-10);   // force on i = -fs t
      EXPECT_NEAR(f.fy, -fs * ty, 1e-10);
      EXPECT_NEAR(f.ti, -li * fs, 1e-12);
      EXPECT_NEAR(f.tj, -lj * fs, 1e-12);
      EXPECT_NEAR(f.energy, 0.5 * ks * us * us, 1e-14);
    }
  }
}

TEST(Elastic, TangentialIncrementFromSlidingAndRolling) {
  const double ks = 40.0, r = 2.0, ri = 1.5, rj = 0.5, dt = 1e-3;
  const double li = r * ri / (ri + rj), lj = r - li;   // 1.5, 0.5
  const double theta = 2.5, nx = std::cos(theta), ny = std::sin(theta), tx = -ny, ty = nx;
  // j slides along +t relative to i at speed v, discs spin at wi, wj, plus a normal
  // velocity that must not enter us.
  const double v = 0.3, vn = 0.2, wi = 0.4, wj = -1.1;
  Kinematics q = pair(0, 0, r * nx, r * ny, 0.1, -0.2, 0.1 + v * tx + vn * nx, -0.2 + v * ty + vn * ny,
                      wi, wj, ri, rj);
  State st;
  st.r0 = r;
  const Result f = mortar::evaluate<false>(q, st, springs(0.0, ks), Strength(), dt);
  // At the end of the step the increment would be (v - (wi li + wj lj)) dt; the law
  // takes direction and lever arms at mid-step, which the normal velocity moves.
  const double us = midpoint_increment(q, dt);
  EXPECT_NEAR(st.us, us, 1e-15);
  EXPECT_NEAR(us, (v - (wi * li + wj * lj)) * dt, 1e-7);   // differs at O(dt^2)
  EXPECT_NEAR(f.fs, -ks * us, 1e-13);
  // Positive us (j displaced along +t at the contact): restoring force on j along -t.
  State st2;
  st2.r0 = r;
  mortar::evaluate<false>(pair(0, 0, r * nx, r * ny, 0, 0, tx, ty, 0, 0, ri, rj), st2,
                          springs(0.0, ks), Strength(), dt);
  EXPECT_GT(st2.us, 0.0);
}

TEST(Elastic, LeverArmsSplitCentreDistanceByRadii) {
  // Pure rotation of i alone: contact point on i moves by wi*li along t, so us = -wi li dt.
  const double r = 3.0, ri = 2.0, rj = 1.0, dt = 0.01, ks = 10.0;
  State st;
  st.r0 = r;
  Kinematics q = oriented(0.0, r, ri, rj);
  q.wi = 1.0;
  mortar::evaluate(q, st, springs(0.0, ks), Strength(), dt);
  EXPECT_NEAR(st.us, -2.0 * dt, 1e-15);
  State st2;
  st2.r0 = r;
  q.wi = 0.0;
  q.wj = 1.0;
  mortar::evaluate(q, st2, springs(0.0, ks), Strength(), dt);
  EXPECT_NEAR(st2.us, -1.0 * dt, 1e-15);
  // Separated (non-touching) discs: the split is still in proportion to the radii.
  State st3;
  st3.r0 = 6.0;
  Kinematics q3 = oriented(0.0, 6.0, ri, rj);
  q3.wi = 1.0;
  mortar::evaluate(q3, st3, springs(0.0, ks), Strength(), dt);
  EXPECT_NEAR(st3.us, -4.0 * dt, 1e-15);
}

TEST(Elastic, ContactFractionAndEvaluateAt) {
  EXPECT_DOUBLE_EQ(mortar::contact_fraction(2.0, 1.0), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(mortar::contact_fraction(0.7, 0.7), 0.5);
  // evaluate() is evaluate_at() with the fraction from the radii, bit for bit.
  std::mt19937 gen(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Springs k = springs(300.0, 120.0, 4.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    Kinematics q = pair(0, 0, 2 + 0.1 * u(gen), 0.5 * u(gen), u(gen), u(gen), u(gen), u(gen), u(gen), u(gen),
                        1.0 + 0.4 * u(gen), 1.0 + 0.4 * u(gen));
    State a, b;
    a.r0 = b.r0 = 2.0;
    a.us = b.us = 0.01 * u(gen);
    const Result fa = mortar::evaluate(q, a, k, Strength(), 1e-3);
    const Result fb = mortar::evaluate_at(q, mortar::contact_fraction(q.ri, q.rj), b, k, Strength(), 1e-3);
    EXPECT_EQ(a.us, b.us);
    EXPECT_EQ(fa.fx, fb.fx);
    EXPECT_EQ(fa.fy, fb.fy);
    EXPECT_EQ(fa.ti, fb.ti);
    EXPECT_EQ(fa.tj, fb.tj);
    EXPECT_EQ(fa.energy, fb.energy);
  }
  // A cached fraction sets the lever arms li = r f, lj = r (1 - f), whatever the radii in q.
  Kinematics q = oriented(0.0, 4.0, 1.0, 1.0);
  q.wi = 1.0;
  q.wj = 1.0;
  State st;
  st.r0 = 4.0;
  st.us = 0.01;
  const Result f = mortar::evaluate_at(q, 0.25, st, springs(0.0, 10.0), Strength(), 0.0);
  EXPECT_NEAR(f.ti, -1.0 * f.fs, 1e-15);
  EXPECT_NEAR(f.tj, -3.0 * f.fs, 1e-15);
}

// ===========================================================================
// Sign conventions, balance laws, invariance.

TEST(Conventions, TensionIsPositiveAndPullsTogether) {
  State st;
  st.r0 = 2.0;
  const Result f = mortar::evaluate(oriented(0.0, 2.1, 1.0, 1.0), st, springs(100.0, 0.0), Strength(), 0.0);
  EXPECT_GT(f.fn, 0.0);
  EXPECT_GT(f.fx, 0.0);   // i (at origin) pulled towards j (at +x)
  State st2;
  st2.r0 = 2.0;
  const Result g = mortar::evaluate(oriented(0.0, 1.9, 1.0, 1.0), st2, springs(100.0, 0.0), Strength(), 0.0);
  EXPECT_LT(g.fn, 0.0);
  EXPECT_LT(g.fx, 0.0);   // compression pushes i away
}

TEST(Conventions, ForceOnIAndTorquesGeneralState) {
  // General state: stretch, stored us, sliding, spin, dashpots.
  const double ri = 0.8, rj = 1.3, r0 = 2.05;
  Kinematics q = pair(0.3, -0.4, 0.3 + 1.2, -0.4 + 1.7, 0.2, 0.1, -0.3, 0.5, 0.7, -0.2, ri, rj);
  State st;
  st.r0 = r0;
  st.us = 0.01;
  const Springs k = springs(300.0, 120.0, 4.0, 3.0);
  const double dt = 2e-3;
  const double r = std::hypot(q.dx, q.dy), nx = q.dx / r, ny = q.dy / r, tx = -ny, ty = nx;
  const double li = r * ri / (ri + rj), lj = r - li;
  const double vn = q.dvx * nx + q.dvy * ny;
  const double vt = q.dvx * tx + q.dvy * ty - (q.wi * li + q.wj * lj);   // dashpot: now
  const double us = 0.01 + midpoint_increment(q, dt);                     // spring: mid-step
  const double fn = 300.0 * (r - r0) + 4.0 * vn;
  const double fs = -120.0 * us - 3.0 * vt;
  const Result f = mortar::evaluate(q, st, k, Strength(), dt);
  EXPECT_NEAR(st.us, us, 1e-15);
  EXPECT_NEAR(f.fn, fn, 1e-12);
  EXPECT_NEAR(f.fs, fs, 1e-12);
  EXPECT_NEAR(f.fn_elastic, 300.0 * (r - r0), 1e-12);
  EXPECT_NEAR(f.fs_elastic, -120.0 * us, 1e-12);
  EXPECT_NEAR(f.fx, fn * nx - fs * tx, 1e-12);
  EXPECT_NEAR(f.fy, fn * ny - fs * ty, 1e-12);
  EXPECT_NEAR(f.ti, -li * fs, 1e-12);
  EXPECT_NEAR(f.tj, -lj * fs, 1e-12);
  EXPECT_NEAR(f.energy, 0.5 * 300.0 * (r - r0) * (r - r0) + 0.5 * 120.0 * us * us, 1e-13);
}

TEST(Conventions, DashpotsOpposeRelativeMotion) {
  const Springs k = springs(0.0, 0.0, 5.0, 7.0);
  // j separating from i along n: fn > 0 (pulls back), i pulled towards j.
  State st;
  st.r0 = 2.0;
  Result f = mortar::evaluate(pair(0, 0, 2, 0, 0, 0, 0.1, 0, 0, 0, 1, 1), st, k, Strength(), 1e-3);
  EXPECT_NEAR(f.fn, 0.5, 1e-14);
  EXPECT_GT(f.fx, 0.0);
  // j sliding along +t: fs on j is along -t.
  State st2;
  st2.r0 = 2.0;
  f = mortar::evaluate(pair(0, 0, 2, 0, 0, 0, 0, 0.1, 0, 0, 1, 1), st2, k, Strength(), 1e-3);
  EXPECT_NEAR(f.fs, -0.7, 1e-14);
  EXPECT_LT(-f.fy, 0.0);   // force on j along y (= t) is negative
}

TEST(Conventions, RigidRotationGivesNoTangentialIncrement) {
  const double ri = 1.2, rj = 0.5;
  for (double theta : {0.0, 0.9, 2.7, -1.4}) {
    for (double W : {0.5, -3.0}) {
      const double r = 1.9, dx = r * std::cos(theta), dy = r * std::sin(theta);
      // vj - vi = W z x (xj - xi), both discs spin at W
      Kinematics q = pair(0.4, 0.2, 0.4 + dx, 0.2 + dy, 0.1, 0.3, 0.1 - W * dy, 0.3 + W * dx, W, W, ri, rj);
      State st;
      st.r0 = r;
      const double dt = 0.01;
      const Result f = mortar::evaluate(q, st, springs(100.0, 100.0, 3.0, 3.0), Strength(), dt);
      // A drift along the instantaneous rigid velocities moves the pair apart at
      // O(dt^2), so the midpoint increment is -W^3 r^2 dt^3 / (4 r_mid): third order.
      // (the two terms of the increment, ~W r dt each, cancel: the O(eps^3) of the
      // expansion shows at 1e-11 of them)
      EXPECT_NEAR(st.us, midpoint_increment(q, dt), 1e-11 * std::fabs(W) * r * dt);
      EXPECT_NEAR(st.us, -W * W * W * r * dt * dt * dt / 4.0, 1e-3 * std::fabs(W * W * W) * r * 1e-6);
      EXPECT_NEAR(f.fs, -100.0 * st.us, 1e-13);   // no dashpot force: vt = 0 now
      EXPECT_NEAR(f.fn, 0.0, 1e-12);
    }
  }
}

TEST(Conventions, FiniteRigidRotationErrorIsSecondOrder) {
  // A pair driven through one full rigid revolution in N steps, velocities taken as
  // (x(n+1) - x(n))/dt as in velocity Verlet: the residual us is the midpoint
  // rule's chord error, O(dphi^3) per step, O(dphi^2) after one revolution.
  auto residual = [](int N) {
    const double r = 2.0, ri = 1.0, rj = 1.0, dphi = 2.0 * kPi / N, dt = 1.0 / N, W = dphi / dt;
    State st;
    st.r0 = r;
    for (int n = 0; n < N; ++n) {
      const double a0 = n * dphi, a1 = (n + 1) * dphi;
      // i and j on opposite sides of the origin
      const double xi0 = -0.5 * r * std::cos(a0), yi0 = -0.5 * r * std::sin(a0);
      const double xi1 = -0.5 * r * std::cos(a1), yi1 = -0.5 * r * std::sin(a1);
      Kinematics q = pair(xi1, yi1, -xi1, -yi1, (xi1 - xi0) / dt, (yi1 - yi0) / dt, -(xi1 - xi0) / dt,
                          -(yi1 - yi0) / dt, W, W, ri, rj);
      mortar::evaluate(q, st, springs(1.0, 1.0), Strength(), dt);
    }
    return std::fabs(st.us);
  };
  auto expected = [](int N) {
    // midpoint rule: per step r (2 sin(dphi/2) - dphi cos(dphi/2)) ~ r dphi^3 / 12
    const double dphi = 2.0 * kPi / N;
    return N * 2.0 * (2.0 * std::sin(0.5 * dphi) - dphi * std::cos(0.5 * dphi));
  };
  for (int N : {100, 200, 400}) EXPECT_NEAR(residual(N) / expected(N), 1.0, 1e-5) << "N " << N;
  EXPECT_NEAR(residual(200) / residual(400), 4.0, 0.01);
}

TEST(Conventions, TranslationAndGalileanInvariance) {
  const Springs k = springs(300.0, 120.0, 4.0, 3.0);
  auto run = [&](double ox, double oy, double ux, double uy) {
    Kinematics q = pair(0.3 + ox, -0.4 + oy, 1.5 + ox, 1.3 + oy, 0.2 + ux, 0.1 + uy, -0.3 + ux, 0.5 + uy,
                        0.7, -0.2, 0.8, 1.3);
    State st;
    st.r0 = 2.05;
    st.us = 0.01;
    Result f = mortar::evaluate(q, st, k, Strength(), 2e-3);
    return f;
  };
  const Result a = run(0, 0, 0, 0);
  const Result b = run(37.0, -12.5, 4.0, -9.0);
  EXPECT_NEAR(a.fx, b.fx, 1e-11);
  EXPECT_NEAR(a.fy, b.fy, 1e-11);
  EXPECT_NEAR(a.ti, b.ti, 1e-11);
  EXPECT_NEAR(a.tj, b.tj, 1e-11);
  EXPECT_NEAR(a.energy, b.energy, 1e-12);
}

TEST(Conventions, RotatingTheFrameRotatesTheForce) {
  const Springs k = springs(300.0, 120.0, 4.0, 3.0);
  auto run = [&](double phi) {
    const double c = std::cos(phi), s = std::sin(phi);
    auto rx = [&](double x, double y) { return c * x - s * y; };
    auto ry = [&](double x, double y) { return s * x + c * y; };
    Kinematics q = pair(0, 0, rx(1.2, 1.7), ry(1.2, 1.7), 0, 0, rx(-0.5, 0.4), ry(-0.5, 0.4), 0.7, -0.2, 0.8, 1.3);
    State st;
    st.r0 = 2.05;
    st.us = 0.01;
    return mortar::evaluate(q, st, k, Strength(), 2e-3);
  };
  const Result a = run(0.0);
  for (double phi : {0.6, 2.0, -2.5}) {
    const Result b = run(phi);
    EXPECT_NEAR(b.fx, std::cos(phi) * a.fx - std::sin(phi) * a.fy, 1e-11);
    EXPECT_NEAR(b.fy, std::sin(phi) * a.fx + std::cos(phi) * a.fy, 1e-11);
    EXPECT_NEAR(b.fn, a.fn, 1e-11);
    EXPECT_NEAR(b.fs, a.fs, 1e-11);
    EXPECT_NEAR(b.ti, a.ti, 1e-11);
    EXPECT_NEAR(b.tj, a.tj, 1e-11);
  }
}

TEST(Conventions, AngularMomentumBalanceAboutOrigin) {
  // The two forces act at one point (the contact point), equal and opposite:
  // sum of x x F plus the torques is zero about any origin.
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Springs k = springs(500.0, 200.0, 6.0, 4.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double xi = 10 * u(gen), yi = 10 * u(gen);
    const double ri = 0.5 + std::fabs(u(gen)), rj = 0.5 + std::fabs(u(gen));
    const double r = (ri + rj) * (1.0 + 0.05 * u(gen)), th = kPi * u(gen);
    const double xj = xi + r * std::cos(th), yj = yi + r * std::sin(th);
    Kinematics q = pair(xi, yi, xj, yj, u(gen), u(gen), u(gen), u(gen), u(gen), u(gen), ri, rj);
    State st;
    st.r0 = ri + rj;
    st.us = 0.02 * u(gen);
    const Result f = mortar::evaluate(q, st, k, Strength(), 1e-3);
    const double L = cross(xi, yi, f.fx, f.fy) + cross(xj, yj, -f.fx, -f.fy) + f.ti + f.tj;
    const double scale = std::fabs(f.fn) + std::fabs(f.fs) + 1.0;
    EXPECT_NEAR(L / (scale * 20.0), 0.0, 1e-13) << "trial " << trial;
  }
}

TEST(Conventions, UndampedEqualsDampedWithZeroDashpots) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Kinematics q = pair(0, 0, 2 + 0.1 * u(gen), 0.3 * u(gen), u(gen), u(gen), u(gen), u(gen), u(gen), u(gen),
                        1.0 + 0.3 * u(gen), 1.0 + 0.3 * u(gen));
    State a, b;
    a.r0 = b.r0 = 2.0;
    a.us = b.us = 0.01 * u(gen);
    const Springs k = springs(100.0, 40.0, 0.0, 0.0);
    const Strength s = strength(5.0, 1.0, 0.3);
    const Result fa = mortar::evaluate<true>(q, a, k, s, 1e-3);
    const Result fb = mortar::evaluate<false>(q, b, k, s, 1e-3);
    EXPECT_EQ(a.us, b.us);
    EXPECT_EQ(fa.fx, fb.fx);
    EXPECT_EQ(fa.fy, fb.fy);
    EXPECT_EQ(fa.ti, fb.ti);
    EXPECT_EQ(fa.tj, fb.tj);
    EXPECT_EQ(fa.fn, fb.fn);
    EXPECT_EQ(fa.fs, fb.fs);
    EXPECT_EQ(fa.energy, fb.energy);
    EXPECT_EQ(fa.failure, fb.failure);
  }
}

TEST(Conventions, UndampedTemplateIgnoresDashpots) {
  Kinematics q = pair(0, 0, 2.1, 0.2, 0, 0, 0.5, 0.7, 0.1, 0.2, 1, 1);
  State a, b;
  a.r0 = b.r0 = 2.0;
  const Result fd = mortar::evaluate<false>(q, a, springs(100, 40, 9, 9), Strength(), 1e-3);
  const Result f0 = mortar::evaluate<true>(q, b, springs(100, 40, 0, 0), Strength(), 1e-3);
  EXPECT_EQ(fd.fx, f0.fx);
  EXPECT_EQ(fd.fs, f0.fs);
}

// ===========================================================================
// Failure.

namespace {
// Probe the elastic forces of a configuration (no failure possible).
Result probe(const Kinematics &q, double r0, double us, const Springs &k) {
  State st;
  st.r0 = r0;
  st.us = us;
  return mortar::evaluate(q, st, k, Strength(), 0.0);
}
Result eval(const Kinematics &q, double r0, double us, const Springs &k, const Strength &s) {
  State st;
  st.r0 = r0;
  st.us = us;
  return mortar::evaluate(q, st, k, s, 0.0);
}
}  // namespace

TEST(Failure, TensionExactlyAtFt) {
  const Springs k = springs(1000.0, 300.0);
  const Kinematics q = oriented(0.8, 2.003, 1.0, 1.0);
  const double fn = probe(q, 2.0, 0.0, k).fn_elastic;
  ASSERT_NEAR(fn, 3.0, 1e-9);
  // fn > Ft breaks; fn == Ft does not.
  EXPECT_EQ(eval(q, 2.0, 0.0, k, strength(fn, kInf, 0)).failure, Failure::none);
  EXPECT_EQ(eval(q, 2.0, 0.0, k, strength(fn * (1 + 1e-9), kInf, 0)).failure, Failure::none);
  EXPECT_EQ(eval(q, 2.0, 0.0, k, strength(fn * (1 - 1e-9), kInf, 0)).failure, Failure::tension);
  EXPECT_EQ(eval(q, 2.0, 0.0, k, strength(std::nextafter(fn, 0.0), kInf, 0)).failure, Failure::tension);
  // Compression never breaks in tension, however small Ft.
  const Kinematics qc = oriented(0.8, 1.9, 1.0, 1.0);
  EXPECT_EQ(eval(qc, 2.0, 0.0, k, strength(1e-12, kInf, 0)).failure, Failure::none);
}

TEST(Failure, TensionUsesElasticForceNotDashpot) {
  // Elastic fn just below Ft, separating fast: the dashpot pushes fn above Ft, no break.
  const Springs k = springs(1000.0, 0.0, 50.0, 0.0);
  Kinematics q = oriented(0.0, 2.003, 1.0, 1.0);
  q.dvx = 1.0;
  State st;
  st.r0 = 2.0;
  const Result f = mortar::evaluate(q, st, k, strength(3.0 * (1 + 1e-6), kInf, 0), 0.0);
  EXPECT_GT(f.fn, 3.1);
  EXPECT_EQ(f.failure, Failure::none);
  // Elastic fn just above, approaching fast (dashpot pulls fn below): breaks.
  q.dvx = -1.0;
  State st2;
  st2.r0 = 2.0;
  const Result g = mortar::evaluate(q, st2, k, strength(3.0 * (1 - 1e-6), kInf, 0), 0.0);
  EXPECT_LT(g.fn, 3.0);
  EXPECT_EQ(g.failure, Failure::tension);
}

TEST(Failure, ShearThresholdCohesionPlusFrictionTimesCompression) {
  const Springs k = springs(1000.0, 400.0);
  const double c = 0.7, mu = 0.6;
  for (double stretch : {-0.0005, -0.002, -0.01, -0.03}) {
    const Kinematics q = oriented(1.1, 2.0 + stretch, 1.0, 1.0);
    const double fn = probe(q, 2.0, 0.0, k).fn_elastic;
    const double N = -fn;
    ASSERT_GT(N, 0.0);
    const double tau = c + mu * N;
    for (double sign : {1.0, -1.0}) {
      // fs_el = -ks us
      const double us_below = -sign * tau * (1 - 1e-9) / 400.0;
      const double us_above = -sign * tau * (1 + 1e-9) / 400.0;
      const Result below = eval(q, 2.0, us_below, k, strength(kInf, c, mu));
      const Result above = eval(q, 2.0, us_above, k, strength(kInf, c, mu));
      EXPECT_EQ(below.failure, Failure::none) << "N=" << N << " sign " << sign;
      EXPECT_EQ(above.failure, Failure::shear) << "N=" << N << " sign " << sign;
      EXPECT_NEAR(std::fabs(above.fs_elastic), tau, 2e-9 * tau);
    }
  }
}

TEST(Failure, ShearThresholdIsCohesionUnderTension) {
  // Tensile fn (below Ft) does not lower the shear threshold below c: max(0, -fn).
  const Springs k = springs(1000.0, 400.0);
  const double c = 0.7, mu = 0.6;
  const Kinematics q = oriented(-0.4, 2.004, 1.0, 1.0);   // fn = +4
  ASSERT_GT(probe(q, 2.0, 0.0, k).fn_elastic, 3.9);
  const Strength s = strength(10.0, c, mu);
  EXPECT_EQ(eval(q, 2.0, -c * (1 - 1e-9) / 400.0, k, s).failure, Failure::none);
  EXPECT_EQ(eval(q, 2.0, -c * (1 + 1e-9) / 400.0, k, s).failure, Failure::shear);
  EXPECT_EQ(eval(q, 2.0, c * (1 + 1e-9) / 400.0, k, s).failure, Failure::shear);
  // Zero cohesion, zero compression: any shear breaks, no shear does not.
  EXPECT_EQ(eval(q, 2.0, 1e-12, k, strength(10.0, 0.0, mu)).failure, Failure::shear);
  EXPECT_EQ(eval(q, 2.0, 0.0, k, strength(10.0, 0.0, mu)).failure, Failure::none);
}

TEST(Failure, ShearUsesElasticForceNotDashpot) {
  const Springs k = springs(1000.0, 400.0, 0.0, 80.0);
  Kinematics q = oriented(0.0, 2.0, 1.0, 1.0);
  q.dvy = -1.0;   // sliding: dashpot adds +80 to fs
  State st;
  st.r0 = 2.0;
  st.us = -0.5 * (1 - 1e-6) / 400.0;   // fs_el just below c = 0.5
  const Result f = mortar::evaluate(q, st, k, strength(kInf, 0.5, 0.0), 0.0);
  EXPECT_GT(std::fabs(f.fs), 50.0);
  EXPECT_EQ(f.failure, Failure::none);
}

TEST(Failure, TensionWinsWhenBoth) {
  const Springs k = springs(1000.0, 400.0);
  const Kinematics q = oriented(2.0, 2.01, 1.0, 1.0);   // fn = 10
  const Result f = eval(q, 2.0, 0.05, k, strength(5.0, 1.0, 0.5));   // |fs| = 20 > c
  EXPECT_EQ(f.failure, Failure::tension);
  EXPECT_EQ(static_cast<int>(Failure::tension), 1);
  EXPECT_EQ(static_cast<int>(Failure::shear), 2);
}

TEST(Failure, InfiniteStrengthsNeverBreak) {
  const Springs k = springs(1e6, 1e6);
  for (double stretch : {1e3, -1.5, 0.0}) {
    for (double us : {1e4, -1e4, 0.0}) {
      const Kinematics q = oriented(0.3, 2.0 + stretch, 1.0, 1.0);
      EXPECT_EQ(eval(q, 2.0, us, k, Strength()).failure, Failure::none);
      EXPECT_EQ(eval(q, 2.0, us, k, strength(kInf, kInf, 0.8)).failure, Failure::none);
    }
  }
  // Defaults of Strength are the documented ones.
  const Strength d;
  EXPECT_TRUE(std::isinf(d.tension) && d.tension > 0);
  EXPECT_TRUE(std::isinf(d.cohesion) && d.cohesion > 0);
  EXPECT_EQ(d.friction, 0.0);
}

TEST(Failure, BrokenBondCarriesNoForceButReportsIt) {
  const Springs k = springs(1000.0, 400.0);
  const Kinematics q = oriented(0.5, 2.01, 0.9, 1.1);
  const Result f = eval(q, 2.0, 0.01, k, strength(5.0, kInf, 0));
  ASSERT_EQ(f.failure, Failure::tension);
  EXPECT_EQ(f.fx, 0.0);
  EXPECT_EQ(f.fy, 0.0);
  EXPECT_EQ(f.ti, 0.0);
  EXPECT_EQ(f.tj, 0.0);
  EXPECT_NEAR(f.fn, 10.0, 1e-9);
  EXPECT_NEAR(f.fs, -4.0, 1e-12);
}

TEST(Failure, FailureOfDirect) {
  const Strength s = strength(2.0, 1.0, 0.5);
  EXPECT_EQ(mortar::failure_of(2.0, 0.0, s), Failure::none);
  EXPECT_EQ(mortar::failure_of(2.0000001, 0.0, s), Failure::tension);
  EXPECT_EQ(mortar::failure_of(-4.0, 3.0, s), Failure::none);        // tau = 1 + 0.5*4 = 3
  EXPECT_EQ(mortar::failure_of(-4.0, -3.0000001, s), Failure::shear);
  EXPECT_EQ(mortar::failure_of(1.5, 1.0, s), Failure::none);          // tau = c under tension
  EXPECT_EQ(mortar::failure_of(1.5, 1.0000001, s), Failure::shear);
  EXPECT_EQ(mortar::failure_of(3.0, 5.0, s), Failure::tension);
}

// ===========================================================================
// Parameter formulas.

TEST(Formulas, StiffnessFromSpeed) {
  EXPECT_DOUBLE_EQ(mortar::harmonic_mean(2.0, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(mortar::harmonic_mean(1.0, 3.0), 1.5);
  // kn = m Vp^2 / r0^2 with m = 2 mi mj / (mi + mj)
  EXPECT_DOUBLE_EQ(mortar::stiffness_from_speed(4000.0, 2.0, 2.0, 0.02), 2.0 * 4000.0 * 4000.0 / 0.0004);
  EXPECT_DOUBLE_EQ(mortar::stiffness_from_speed(10.0, 1.0, 3.0, 2.0), 1.5 * 100.0 / 4.0);
  // Two-body frequency of the bond is k (1/mi + 1/mj) = 2 V^2 / r0^2 for any masses.
  for (double mj : {0.1, 1.0, 7.0}) {
    const double k = mortar::stiffness_from_speed(3.0, 1.0, mj, 0.5);
    EXPECT_NEAR(k * (1.0 + 1.0 / mj), 2.0 * 9.0 / 0.25, 1e-10);
  }
}

TEST(Formulas, Dashpot) {
  // c = 2 zeta sqrt(k m*), m* = mi mj / (mi + mj)
  EXPECT_DOUBLE_EQ(mortar::dashpot(0.0, 100.0, 1.0, 1.0), 0.0);
  EXPECT_NEAR(mortar::dashpot(1.0, 100.0, 2.0, 2.0), 2.0 * std::sqrt(100.0), 1e-12);
  EXPECT_NEAR(mortar::dashpot(0.3, 50.0, 1.0, 3.0), 0.6 * std::sqrt(50.0 * 0.75), 1e-12);
}

TEST(Formulas, LongitudinalChainWaveSpeedMatchesVp) {
  // Periodic chain of N equal touching discs, standing wave of wavelength L/2:
  // omega = 2 sqrt(k/m) sin(q r0 / 2), so omega/q -> r0 sqrt(k/m) = Vp.
  const int N = 64;
  const double R = 0.5, r0 = 2 * R, vp = 3.0;
  Sim s;
  s.period_x = N * r0;
  for (int n = 0; n < N; ++n) s.d.push_back(disc(n * r0, 0.0, R));
  const double kn = mortar::stiffness_from_speed(vp, s.d[0].m, s.d[0].m, r0);
  for (int n = 0; n < N; ++n) s.add_bond(n, (n + 1) % N, springs(kn, 0.0));
  const double q = 2.0 * kPi * 2.0 / s.period_x;
  for (int n = 0; n < N; ++n) s.d[n].x += 1e-4 * std::cos(q * n * r0);
  const double dt = 0.02 * r0 / vp;
  s.setup();
  std::vector<double> sig;
  for (int step = 0; step < 40000; ++step) {
    s.step(dt);
    sig.push_back(s.d[0].x);
  }
  const double omega = frequency_from_crossings(sig, dt);
  const double exact = 2.0 * std::sqrt(kn / s.d[0].m) * std::sin(q * r0 / 2.0);
  EXPECT_NEAR(omega / exact, 1.0, 1e-3);
  EXPECT_NEAR(omega / q / vp, 1.0, 2e-3);   // dispersion correction ~ 6e-4 here
}

TEST(Formulas, TransverseChainWaveSpeedMatchesVsWithRotationsHeld) {
  // The same relation for the tangential spring holds when the discs do not rotate.
  const int N = 64;
  const double R = 0.5, r0 = 2 * R, vs = 1.7;
  Sim s;
  s.period_x = N * r0;
  s.lock_rotation = true;
  for (int n = 0; n < N; ++n) s.d.push_back(disc(n * r0, 0.0, R));
  const double ks = mortar::stiffness_from_speed(vs, s.d[0].m, s.d[0].m, r0);
  for (int n = 0; n < N; ++n) s.add_bond(n, (n + 1) % N, springs(100.0 * ks, ks));
  const double q = 2.0 * kPi * 2.0 / s.period_x;
  // us is history (zero at the start), so the wave is started by velocities
  for (int n = 0; n < N; ++n) s.d[n].vy = 1e-5 * std::cos(q * n * r0);
  const double dt = 0.002 * r0 / vs;
  s.setup();
  std::vector<double> sig;
  for (int step = 0; step < 300000; ++step) {
    s.step(dt);
    if (step % 10 == 0) sig.push_back(s.d[0].y);
  }
  const double omega = frequency_from_crossings(sig, 10 * dt);
  EXPECT_NEAR(omega / q / vs, 1.0, 3e-3);
}

// ===========================================================================
// Frequencies and the critical time step.

TEST(Frequencies, MaxOmegaSquaredHandValues) {
  // Equal touching discs: normal 2 kn/m, tangential+rotation 6 ks/m.
  const double m = 2.0, R = 0.5, I = 0.5 * m * R * R;
  EXPECT_NEAR(mortar::max_omega_squared(springs(100.0, 1.0), m, m, I, I, R, R), 100.0, 1e-12);
  EXPECT_NEAR(mortar::max_omega_squared(springs(1.0, 100.0), m, m, I, I, R, R), 300.0, 1e-12);
  EXPECT_NEAR(mortar::max_omega_squared(springs(300.0, 100.0), m, m, I, I, R, R), 300.0, 1e-12);
  // Unequal: ks (1/mi + 1/mj + li^2/Ii + lj^2/Ij)
  EXPECT_NEAR(mortar::max_omega_squared(springs(0.0, 10.0), 1.0, 4.0, 0.5, 3.0, 1.0, 2.0),
              10.0 * (1.0 + 0.25 + 2.0 + 4.0 / 3.0), 1e-12);
}

TEST(Frequencies, BondShareOfTheNetworkBound) {
  // Masses and inertias (0.4 m R^2) shared out over 3 and 6 bonds, lever
  // arms 1 * 0.2/0.5 and 1 * 0.3/0.5 of r0 = 1.
  const mortar::Springs k = springs(0.0, 10.0);
  const double mi = 1.0, mj = 4.0, Ri = 0.2, Rj = 0.3, zi = 3.0, zj = 6.0;
  const double expected = mortar::max_omega_squared(
      k, mi / zi, mj / zj, 0.4 * mi * Ri * Ri / zi, 0.4 * mj * Rj * Rj / zj, 0.4, 0.6);
  EXPECT_DOUBLE_EQ(mortar::bond_omega_squared(k, mi, mj, Ri, Rj, zi, zj, 1.0, 0.4), expected);
  EXPECT_NEAR(expected, 10.0 * (3.0 + 1.5 + 0.16 * 3.0 / 0.016 + 0.36 * 6.0 / 0.144), 1e-9);
}

TEST(Frequencies, SingleBondEigenvaluesFromKernelStiffness) {
  // The kernel's linearised stiffness for one bond has exactly the two nonzero
  // eigenvalues kn(1/mi+1/mj) and ks(1/mi+1/mj+li^2/Ii+lj^2/Ij).
  for (double ratio : {0.2, 1.0, 5.0}) {
    Sim s = two_discs(1.0, 0.6, springs(50.0, 50.0 * ratio), 0.7);
    const Disc &a = s.d[0], &b = s.d[1];
    const double normal = 50.0 * (1 / a.m + 1 / b.m);
    const double tang = 50.0 * ratio * (1 / a.m + 1 / b.m + 1.0 / a.I + 0.36 / b.I);
    EXPECT_NEAR(network_max_omega_squared(s) / std::max(normal, tang), 1.0, 1e-6);
    EXPECT_NEAR(mortar::max_omega_squared(s.b[0].k, a.m, b.m, a.I, b.I, 1.0, 0.6) / std::max(normal, tang),
                1.0, 1e-12);
  }
}

TEST(Frequencies, MeasuredNormalModeOfTwoDiscs) {
  Sim s = two_discs(1.0, 0.6, springs(80.0, 0.0), 1.2);
  const double w2 = mortar::max_omega_squared(s.b[0].k, s.d[0].m, s.d[1].m, s.d[0].I, s.d[1].I, 1.0, 0.6);
  const double dt = 2.0 * kPi / std::sqrt(w2) / 500.0;
  s.d[1].x += 0.01 * std::cos(1.2);
  s.d[1].y += 0.01 * std::sin(1.2);
  s.setup();
  std::vector<double> sig;
  for (int n = 0; n < 10000; ++n) {
    s.step(dt);
    sig.push_back(s.stretch(0));
  }
  EXPECT_NEAR(frequency_from_crossings(sig, dt) / std::sqrt(w2), 1.0, 1e-4);
}

TEST(Frequencies, MeasuredTangentialRotationModeOfTwoDiscs) {
  for (double Rj : {1.0, 0.6}) {
    const double Ri = 1.0, theta = -0.8;
    Sim s = two_discs(Ri, Rj, springs(1.0, 60.0), theta);
    Disc &a = s.d[0], &b = s.d[1];
    const double li = Ri, lj = Rj;
    const double w2 = mortar::max_omega_squared(s.b[0].k, a.m, b.m, a.I, b.I, li, lj);
    if (Rj == 1.0) {
      EXPECT_NEAR(w2, 6.0 * 60.0 / a.m, 1e-10);
    }
    // excite the mode shape M^-1 g, g = (-t, t, -li, -lj)
    const double tx = -std::sin(theta), ty = std::cos(theta), amp = 1e-4;
    a.vx = -amp * tx / a.m;
    a.vy = -amp * ty / a.m;
    b.vx = amp * tx / b.m;
    b.vy = amp * ty / b.m;
    a.w = -amp * li / a.I;
    b.w = -amp * lj / b.I;
    const double dt = 2.0 * kPi / std::sqrt(w2) / 500.0;
    s.setup();
    std::vector<double> sig;
    for (int n = 0; n < 10000; ++n) {
      s.step(dt);
      sig.push_back(s.b[0].st.us);
    }
    EXPECT_NEAR(frequency_from_crossings(sig, dt) / std::sqrt(w2), 1.0, 1e-4) << "Rj " << Rj;
  }
}

TEST(Frequencies, ElementBoundIsExactForThreeDiscChain) {
  // Chain of 3 equal discs with normal springs: omega_max^2 = 3 k/m; the middle disc's
  // mass shared by its 2 bonds gives the same bound k (1/m + 2/m).
  Sim s;
  for (int n = 0; n < 3; ++n) s.d.push_back(disc(n * 2.0, 0.0, 1.0));
  s.add_bond(0, 1, springs(10.0, 0.0));
  s.add_bond(1, 2, springs(10.0, 0.0));
  const double m = s.d[0].m;
  EXPECT_NEAR(element_bound(s), 30.0 / m, 1e-12);
  EXPECT_NEAR(network_max_omega_squared(s), 30.0 / m, 1e-6);
}

TEST(Frequencies, ElementBoundIsAnUpperBoundForRandomNetworks) {
  std::mt19937 gen(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    Sim s;
    // jittered triangular lattice 3 x 3 with random radii
    for (int iy = 0; iy < 3; ++iy)
      for (int ix = 0; ix < 3; ++ix) {
        const double x = ix * 2.0 + (iy % 2) + 0.1 * (u(gen) - 0.5);
        const double y = iy * std::sqrt(3.0) + 0.1 * (u(gen) - 0.5);
        s.d.push_back(disc(x, y, 0.6 + 0.5 * u(gen), 0.5 + u(gen)));
      }
    for (size_t i = 0; i < s.d.size(); ++i)
      for (size_t j = i + 1; j < s.d.size(); ++j) {
        const double r = std::hypot(s.d[j].x - s.d[i].x, s.d[j].y - s.d[i].y);
        if (r < 2.5 && u(gen) < 0.85)
          s.add_bond(static_cast<int>(i), static_cast<int>(j), springs(20.0 + 80.0 * u(gen), 5.0 + 60.0 * u(gen)));
      }
    const double exact = network_max_omega_squared(s);
    const double bound = element_bound(s);
    EXPECT_LE(exact, bound * (1 + 1e-6)) << "trial " << trial;
    EXPECT_GT(exact, 0.1 * bound) << "trial " << trial;   // not vacuous
  }
}

TEST(Frequencies, VelocityVerletStableJustBelowDtCritUnstableAbove) {
  for (double ratio : {0.2, 5.0}) {   // normal-dominated and tangential-dominated
    Sim s = two_discs(1.0, 0.6, springs(50.0, 50.0 * ratio), 0.4);
    const double dtc = 2.0 / std::sqrt(element_bound(s));
    s.d[1].x += 1e-4;
    s.d[1].vy = 1e-3;
    s.d[0].w = 2e-3;
    const double below = run_amplitude(s, 0.98 * dtc, 20000);
    const double above = run_amplitude(s, 1.02 * dtc, 20000);
    EXPECT_LT(below, 1e-2) << "ratio " << ratio;
    EXPECT_GT(above, 1.0) << "ratio " << ratio;
  }
}

TEST(Frequencies, DampedStabilityLimit) {
  // With dashpots evaluated at half-step velocities, velocity Verlet on the mode
  // x'' + 2 zeta w x' + w^2 x = 0 is stable for w dt < 2 (sqrt(1 + zeta^2) - zeta).
  const double zeta = 0.3;
  Sim s = two_discs(1.0, 1.0, springs(50.0, 0.0), 0.0);
  const double m = s.d[0].m;
  s.b[0].k.cn = mortar::dashpot(zeta, 50.0, m, m);
  const double w = std::sqrt(100.0 / m);
  const double dtl = 2.0 * (std::sqrt(1 + zeta * zeta) - zeta) / w;
  s.d[1].x += 1e-4;
  EXPECT_LT(run_amplitude(s, 0.98 * dtl, 20000), 2e-4);
  EXPECT_GT(run_amplitude(s, 1.02 * dtl, 20000), 1.0);
}

// ===========================================================================
// Dynamics: damping ratio, energy, momentum.

TEST(Dynamics, NormalDampingRatioFromLogDecrement) {
  for (double zeta : {0.02, 0.1, 0.3}) {
    Sim s = two_discs(1.0, 0.6, springs(80.0, 0.0), 0.5);   // unequal masses: reduced mass
    const Disc &a = s.d[0], &b = s.d[1];
    s.b[0].k.cn = mortar::dashpot(zeta, 80.0, a.m, b.m);
    const double w = std::sqrt(80.0 * (1 / a.m + 1 / b.m));
    const double dt = 2.0 * kPi / w / 400.0;
    s.d[1].x += 0.01 * std::cos(0.5);
    s.d[1].y += 0.01 * std::sin(0.5);
    s.setup();
    std::vector<double> sig;
    for (int n = 0; n < 400 * 8; ++n) {
      s.step(dt);
      sig.push_back(s.stretch(0));
    }
    const std::vector<double> p = peaks(sig);
    ASSERT_GE(p.size(), 5u);
    const double measured = zeta_from_peaks(p, 0, 4);
    EXPECT_NEAR(measured / zeta, 1.0, 0.02) << "zeta " << zeta;
  }
}

TEST(Dynamics, TangentialDampingRatioOfRotationMode) {
  // cs = 2 zeta sqrt(ks m*) with the reduced mass m*; the free pair's tangential
  // mode has the smaller effective mass 1/(1/mi+1/mj+li^2/Ii+lj^2/Ij), so its damping
  // ratio is zeta sqrt(m*/m_eff) (= sqrt(3) zeta for equal touching discs).
  const double zeta = 0.05, theta = 0.9;
  Sim s = two_discs(1.0, 1.0, springs(1.0, 60.0), theta);
  Disc &a = s.d[0], &b = s.d[1];
  s.b[0].k.cs = mortar::dashpot(zeta, 60.0, a.m, b.m);
  const double w = std::sqrt(6.0 * 60.0 / a.m);
  const double tx = -std::sin(theta), ty = std::cos(theta), amp = 1e-4;
  a.vx = -amp * tx / a.m;
  a.vy = -amp * ty / a.m;
  b.vx = amp * tx / b.m;
  b.vy = amp * ty / b.m;
  a.w = -amp / a.I;
  b.w = -amp / b.I;
  const double dt = 2.0 * kPi / w / 400.0;
  s.setup();
  std::vector<double> sig;
  for (int n = 0; n < 400 * 8; ++n) {
    s.step(dt);
    sig.push_back(s.b[0].st.us);
  }
  const std::vector<double> p = peaks(sig);
  ASSERT_GE(p.size(), 5u);
  EXPECT_NEAR(zeta_from_peaks(p, 0, 4) / (std::sqrt(3.0) * zeta), 1.0, 0.02);
}

TEST(Dynamics, UndampedEnergyErrorIsSecondOrderNormal) {
  auto max_error = [](double dt_fraction) {
    Sim s = two_discs(1.0, 0.6, springs(80.0, 0.0), 0.5);
    const double w = std::sqrt(80.0 * (1 / s.d[0].m + 1 / s.d[1].m));
    const double T = 2.0 * kPi / w, dt = T * dt_fraction;
    s.d[1].x += 0.02;
    s.setup();
    const double e0 = s.energy();
    double err = 0.0;
    const int steps = static_cast<int>(std::lround(10.0 * T / dt));
    for (int n = 0; n < steps; ++n) {
      s.step(dt);
      err = std::max(err, std::fabs(s.energy() - e0));
    }
    return err / e0;
  };
  const double e1 = max_error(1.0 / 50), e2 = max_error(1.0 / 100), e3 = max_error(1.0 / 200);
  EXPECT_LT(e1, 1e-2);
  EXPECT_NEAR(e1 / e2, 4.0, 0.4);
  EXPECT_NEAR(e2 / e3, 4.0, 0.4);
}

TEST(Dynamics, UndampedEnergyErrorIsSecondOrderNetworkWithRotation) {
  // Triangle of unequal discs, random velocities and spins: translation, rotation,
  // normal and tangential springs all exchange energy. A wrong torque sign or lever
  // arm would break energy conservation at O(1), not O(dt^2).
  auto max_error = [](double dt_fraction) {
    Sim s;
    s.d.push_back(disc(0.0, 0.0, 1.0));
    s.d.push_back(disc(1.8, 0.0, 0.8));
    s.d.push_back(disc(0.8, 1.6, 0.9, 1.5));
    s.add_bond(0, 1, springs(100.0, 40.0));
    s.add_bond(1, 2, springs(70.0, 90.0));
    s.add_bond(0, 2, springs(120.0, 25.0));
    std::mt19937 gen(99);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto &p : s.d) {
      p.vx = 0.05 * u(gen);
      p.vy = 0.05 * u(gen);
      p.w = 0.05 * u(gen);
    }
    const double dtc = 2.0 / std::sqrt(element_bound(s));
    const double dt = dtc * dt_fraction;
    s.setup();
    const double e0 = s.energy();
    double err = 0.0;
    const int steps = static_cast<int>(std::lround(200.0 * dtc / dt));
    for (int n = 0; n < steps; ++n) {
      s.step(dt);
      err = std::max(err, std::fabs(s.energy() - e0));
    }
    return err / e0;
  };
  const double e1 = max_error(0.1), e2 = max_error(0.05), e3 = max_error(0.025);
  EXPECT_LT(e1, 1e-2);
  EXPECT_NEAR(e1 / e2, 4.0, 0.6);
  EXPECT_NEAR(e2 / e3, 4.0, 0.6);
}

TEST(Dynamics, LinearAndAngularMomentumConservedByVerlet) {
  Sim s;
  s.d.push_back(disc(0.0, 0.0, 1.0));
  s.d.push_back(disc(1.8, 0.3, 0.8));
  s.d.push_back(disc(0.7, 1.7, 0.9, 1.5));
  s.add_bond(0, 1, springs(100.0, 40.0, 2.0, 1.0));
  s.add_bond(1, 2, springs(70.0, 90.0, 1.0, 3.0));
  s.add_bond(0, 2, springs(120.0, 25.0, 0.5, 0.5));
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto &p : s.d) {
    p.vx = 0.3 * u(gen);
    p.vy = 0.3 * u(gen);
    p.w = 0.5 * u(gen);
  }
  auto momenta = [&](double &px, double &py, double &L) {
    px = py = L = 0.0;
    for (const auto &p : s.d) {
      px += p.m * p.vx;
      py += p.m * p.vy;
      L += p.m * cross(p.x, p.y, p.vx, p.vy) + p.I * p.w;
    }
  };
  double px0, py0, L0, px, py, L;
  s.setup();
  momenta(px0, py0, L0);
  const double dt = 0.2 * 2.0 / std::sqrt(element_bound(s));
  for (int n = 0; n < 5000; ++n) s.step(dt);
  momenta(px, py, L);
  EXPECT_NEAR(px, px0, 1e-12);
  EXPECT_NEAR(py, py0, 1e-12);
  EXPECT_NEAR(L, L0, 1e-11);
  EXPECT_GT(std::fabs(L0), 1e-3);
}

// ---------------------------------------------------------------------------
// Moves between runs: tangential_move is the limit of the law's increments.

TEST(TangentialMove, MatchesTheLawsIncrementsAlongAStraightPath)
{
  // disc j moved from (1, 0) to (1.3, 0.4) relative to i, no spin: integrate
  // the law with small steps along the straight line and compare
  const double x0 = 1.0, y0 = 0.0, x1 = 1.3, y1 = 0.4;
  const int steps = 20000;
  const double dt = 1.0 / steps;
  mortar::State s{1.0, 0.0};
  mortar::Springs k{1.0, 1.0, 0.0, 0.0};
  mortar::Strength none;
  for (int n = 1; n <= steps; n++) {
    mortar::Kinematics q;
    q.dx = x0 + (x1 - x0) * n * dt;    // the end of the step, as at a force computation
    q.dy = y0 + (y1 - y0) * n * dt;
    q.dvx = x1 - x0;
    q.dvy = y1 - y0;
    q.ri = q.rj = 0.5;
    mortar::evaluate<false>(q, s, k, none, dt);
  }
  EXPECT_NEAR(mortar::tangential_move(x0, y0, x1, y1), s.us, 1e-9);
}

TEST(TangentialMove, RadialAndZeroMovesGiveNothing)
{
  EXPECT_EQ(mortar::tangential_move(1.0, 2.0, 2.0, 4.0), 0.0);
  EXPECT_EQ(mortar::tangential_move(1.0, 2.0, 1.0, 2.0), 0.0);
  // a perpendicular move h from (1, 0): asinh(h), sign of the cross product
  EXPECT_NEAR(mortar::tangential_move(1.0, 0.0, 1.0, 0.2), std::asinh(0.2), 1e-15);
  EXPECT_NEAR(mortar::tangential_move(1.0, 0.0, 1.0, -0.2), -std::asinh(0.2), 1e-15);
}

TEST(EvaluateStatic, ReportsTheStateWithoutAdvancingIt)
{
  mortar::State s{1.0, 0.01};
  mortar::Springs k{100.0, 40.0, 0.0, 0.0};
  const mortar::Result r =
      mortar::evaluate_static(1.02, 0.0, 0.5, s, k, mortar::Strength());
  EXPECT_NEAR(r.fn_elastic, 100.0 * 0.02, 1e-12);
  EXPECT_NEAR(r.fs_elastic, -40.0 * 0.01, 1e-15);
  EXPECT_NEAR(r.energy, 0.5 * (100.0 * 0.02 * 0.02 + 40.0 * 0.01 * 0.01), 1e-15);
  EXPECT_EQ(s.us, 0.01);
}

// ---------------------------------------------------------------------------
// Particle damping (mortar_damping.h).

TEST(CundallDamping, ReducesDrivingAndIncreasesResistingForces)
{
  EXPECT_DOUBLE_EQ(mortar::cundall_factor(0.3, 2.0, 1.0), 0.7);
  EXPECT_DOUBLE_EQ(mortar::cundall_factor(0.3, -2.0, -1.0), 0.7);
  EXPECT_DOUBLE_EQ(mortar::cundall_factor(0.3, 2.0, -1.0), 1.3);
  EXPECT_DOUBLE_EQ(mortar::cundall_factor(0.3, 2.0, 0.0), 0.7);    // sign(0) = +1
  // the added force -gamma F sign(F v) never does positive work
  for (double f : {-2.0, 3.0})
    for (double v : {-1.0, 0.5}) {
      const double added = f * (mortar::cundall_factor(0.4, f, v) - 1.0);
      EXPECT_LE(added * v, 0.0);
    }
}

TEST(ViscousTorque, OpposesTheSpin)
{
  EXPECT_DOUBLE_EQ(mortar::viscous_torque(0.5, 2.0), -1.0);
  EXPECT_DOUBLE_EQ(mortar::viscous_torque(0.5, -2.0), 1.0);
}
