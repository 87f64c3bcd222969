"""Helpers shared by the verification, hard-case and cross-check tests
(test_verify_*.py, test_hard_cases.py, test_crosscheck.py).

Only what mortar_testlib does not already provide: bonds of a lattice that
is periodic in x and/or y, triclinic data files, the closed-form constants of
the bonded triangular lattice (docs/verification.md), the highest frequency
of a linearised bond network (to judge f_m[5] against the true Verlet limit),
the disc-inertia energy computes, and checks on thermo output.
"""
import math

import numpy as np

import mortar_testlib as mt

SQRT3 = math.sqrt(3.0)
ROW = SQRT3 / 2.0          # row spacing of the triangular lattice, in units of L


# ---------------------------------------------------------------------------
# lattice geometry


def periodic_bonds(pos, cutoff, Lx=None, Ly=None):
    """0-based pairs (i < j) closer than cutoff, with the closest periodic
    image in x (period Lx) and/or y (period Ly)."""
    pairs = []
    pos = np.asarray(pos, float)
    for i in range(len(pos)):
        d = mt.minimum_image(pos[i + 1:] - pos[i], (Lx or 0.0, Ly or 0.0), (bool(Lx), bool(Ly)))
        r = np.hypot(d[:, 0], d[:, 1])
        pairs += [(i, i + 1 + int(k)) for k in np.nonzero(r < cutoff)[0]]
    return pairs


def triclinic(data_text):
    """Make a data file (text) triclinic with zero tilt."""
    return data_text.replace("zlo zhi", "zlo zhi\n0.0 0.0 0.0 xy xz yz", 1)


def hex_constants(kn, ks):
    """Closed-form plane elastic constants per unit thickness of the bonded
    triangular lattice with free disc rotations (docs/verification.md):
    dict with lam, mu, C11 = lam + 2 mu, C12 = lam, E, nu, and the simple-shear
    stresses with the rotations held: sxy_held, syx_held (per unit shear)."""
    lam = SQRT3 / 4.0 * (kn - ks)
    mu = SQRT3 / 4.0 * (kn + ks)
    return dict(lam=lam, mu=mu, C11=lam + 2 * mu, C12=lam,
                E=2 * SQRT3 * kn * (kn + ks) / (3 * kn + ks), nu=(kn - ks) / (3 * kn + ks),
                sxy_held=SQRT3 / 4.0 * (kn - ks), syx_held=SQRT3 / 4.0 * (kn + 3 * ks))


def plane_E_nu(C11, C12):
    """2D Young's modulus and Poisson's ratio from C11 = lam + 2 mu, C12 = lam."""
    return (C11 ** 2 - C12 ** 2) / C11, C12 / C11


# ---------------------------------------------------------------------------
# linearised bond network


def max_frequency(pos, radii, masses, bonds, kn, ks, inertia=0.5):
    """Highest angular frequency of the linearised network of mortar bonds
    (theory.md section 2 assembled over the bonds): K = sum kn a a^T + ks g g^T,
    M = diag(m, m, inertia m R^2) per disc. kn, ks: scalars or one per bond."""
    n = len(pos)
    radii = np.broadcast_to(np.asarray(radii, float), (n,))
    masses = np.broadcast_to(np.asarray(masses, float), (n,))
    kn = np.broadcast_to(np.asarray(kn, float), (len(bonds),))
    ks = np.broadcast_to(np.asarray(ks, float), (len(bonds),))
    K = np.zeros((3 * n, 3 * n))
    for b, (i, j) in enumerate(bonds):
        d = pos[j] - pos[i]
        r = math.hypot(d[0], d[1])
        nn = d / r
        t = np.array([-nn[1], nn[0]])
        li = r * radii[i] / (radii[i] + radii[j])
        a = np.zeros(3 * n)
        g = np.zeros(3 * n)
        a[3 * i:3 * i + 2], a[3 * j:3 * j + 2] = -nn, nn
        g[3 * i:3 * i + 2], g[3 * j:3 * j + 2] = -t, t
        g[3 * i + 2], g[3 * j + 2] = -li, -(r - li)
        K += kn[b] * np.outer(a, a) + ks[b] * np.outer(g, g)
    mdiag = np.ravel([[m, m, inertia * m * R * R] for m, R in zip(masses, radii)])
    s = 1.0 / np.sqrt(mdiag)
    return math.sqrt(max(0.0, np.linalg.eigvalsh(K * s[:, None] * s[None, :]).max()))


# ---------------------------------------------------------------------------
# deck pieces and checks

# Translational + rotational (disc inertia m R^2/2, as fix nve/sphere disc)
# kinetic energy + bond energy. thermo_style must contain `ke` before v_etot.
ENERGY_COMPUTES = """
compute         vl_pa all property/atom radius omegaz
variable        vl_er atom 0.25*mass*c_vl_pa[1]^2*c_vl_pa[2]^2
compute         erot all reduce sum v_vl_er
variable        etot equal ke+c_erot+ebond
"""


def window_deviation(E, windows=4):
    """max |E - E[0]|/|E[0]| in each of `windows` consecutive equal windows."""
    E = np.asarray(E, float)
    m = len(E) // windows
    return [float(np.max(np.abs(E[k * m:(k + 1) * m] - E[0])) / abs(E[0])) for k in range(windows)]


def assert_finite_thermo(run):
    """No thermo value is NaN or infinite (a run that did not stop with an
    ERROR must not carry non-finite numbers)."""
    for b, block in enumerate(run.thermo):
        for name, col in block.items():
            bad = ~np.isfinite(col)
            assert not bad.any(), f"thermo block {b} column {name} is not finite at rows {np.nonzero(bad)[0][:5]}"


# ---------------------------------------------------------------------------
# independent reference integrator


def reference_energy(pos, bonds, vel, radius, mass, kn, ks, dt, nsteps, every=1, midpoint=False):
    """Energy series (translational + rotational with disc inertia + bond)
    of equal discs joined by undamped mortar bonds, integrated in numpy with
    velocity Verlet exactly as docs/bond_mortar.md describes the law
    (us += vt dt with vt from the half-step velocities and the bond
    direction and lever arms after the drift, x(n+1)).

    midpoint=True instead takes the bond direction and lever arms for the us
    increment at (x(n) + x(n+1))/2 (a time-symmetric update; not what the
    extension does), to show where the long-time energy drift comes from.
    vel: {id: (vx, vy, wz)} with ids 1..N in the order of pos."""
    x = np.array(pos, float)
    v = np.array([vel[k + 1][:2] for k in range(len(x))], float)
    w = np.array([vel[k + 1][2] for k in range(len(x))], float)
    bi = np.array([b[0] for b in bonds])
    bj = np.array([b[1] for b in bonds])
    inertia = 0.5 * mass * radius * radius

    def geometry(xx):
        d = xx[bj] - xx[bi]
        r = np.hypot(d[:, 0], d[:, 1])
        n = d / r[:, None]
        return r, n, np.stack([-n[:, 1], n[:, 0]], 1)

    r0 = geometry(x)[0]
    us = np.zeros(len(bonds))

    def forces(xx, us):
        r, n, t = geometry(xx)
        fn, fs = kn * (r - r0), -ks * us
        F = fn[:, None] * n - fs[:, None] * t
        f = np.zeros_like(xx)
        tq = np.zeros(len(xx))
        np.add.at(f, bi, F)
        np.add.at(f, bj, -F)
        np.add.at(tq, bi, -0.5 * r * fs)
        np.add.at(tq, bj, -0.5 * r * fs)
        return f, tq, 0.5 * np.sum(kn * (r - r0) ** 2 + ks * us ** 2)

    f, tq, e = forces(x, us)
    out = []
    for step in range(nsteps + 1):
        if step % every == 0:
            out.append(0.5 * mass * np.sum(v ** 2) + 0.5 * inertia * np.sum(w ** 2) + e)
        if step == nsteps:
            break
        v += 0.5 * dt * f / mass
        w += 0.5 * dt * tq / inertia
        x_old = x.copy()
        x += dt * v
        r, n, t = geometry(0.5 * (x + x_old) if midpoint else x)
        us = us + dt * (np.sum((v[bj] - v[bi]) * t, 1) - 0.5 * r * (w[bi] + w[bj]))
        f, tq, e = forces(x, us)
        v += 0.5 * dt * f / mass
        w += 0.5 * dt * tq / inertia
    return np.array(out)


def full_text(run):
    """stdout, log and stderr of a Run, for messages."""
    return run.stdout + "\n" + run.log + "\n" + run.stderr
