"""Energy bookkeeping of bond_style mortar.

* An undamped bonded patch with random velocities and spins conserves
  ke + rotational ke (disc inertia m R^2/2) + ebond, and linear and angular
  momentum (the law's forces act at one contact point).
* `damp Z`: the logarithmic decrement of the normal mode gives Z, the one of
  the tangential mode gives Z*sqrt(m*/M_eff) (cs = 2 Z sqrt(ks m*), while the
  tangential mode's inertia is M_eff, 1/M_eff = 1/m1+1/m2+l1^2/I1+l2^2/I2).
* The per-atom bond energy (compute pe/atom bond) sums to ebond, also when
  bonds cross a periodic boundary.
"""
import math

import numpy as np
import pytest

import mortar_testlib as mt

R = 0.45


def patch(nx=5, ny=4, periodic=False):
    pos = mt.hex_lattice(nx, ny, 1.0)
    Lx = float(nx) if periodic else None
    bonds = mt.neighbour_bonds(pos, 1.01, period_x=Lx)
    if periodic:
        box = ((-0.25, nx - 0.25), (-2.0, ny + 1.0), (-0.5, 0.5))
    else:
        box = ((-2.0, nx + 2.0), (-2.0, ny + 1.0), (-0.5, 0.5))
    return pos, bonds, box


ENERGY_DECK = mt.header("{boundary}") + """
read_data       patch.data
pair_style      zero 2.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 {coeff}
fix             m all mortar
fix             1 all nve/sphere disc
fix             2 all enforce2d
compute         pa all property/atom radius omegaz
variable        er atom 0.25*mass*c_pa[1]^2*c_pa[2]^2
compute         erot all reduce sum v_er
variable        lz atom mass*(x*vy-y*vx)+0.5*mass*c_pa[1]^2*c_pa[2]
compute         lz all reduce sum v_lz
variable        px atom mass*vx
compute         px all reduce sum v_px
compute         peb all pe/atom bond
compute         sumpeb all reduce sum c_peb
variable        etot equal ke+c_erot+ebond
timestep        ${{dt}}
thermo          {every}
thermo_style    custom step ke c_erot ebond v_etot c_lz c_px c_sumpeb f_m[1] f_m[5]
thermo_modify   norm no format float %.17g
run             {nsteps}
"""


def dtcrit(wd, files, boundary, coeff="kn 100.0 ks 40.0"):
    deck = ENERGY_DECK.format(boundary=boundary, every=1, nsteps=0, coeff=coeff)
    run = mt.run_lammps(deck, wd / "dtcrit", files=files, variables={"dt": 1e-4})
    return run.col("f_m[5]")[0]


@pytest.mark.parametrize("coeff,unequal", [("kn 100.0 ks 40.0", False), ("vp 10.0 vs 6.0", True)])
def test_energy_and_momentum_conserved(wd, coeff, unequal):
    """Equal masses with kn/ks; random masses and radii with vp/vs (per-bond springs)."""
    pos, bonds, box = patch()
    rng = np.random.default_rng(5)
    masses = rng.uniform(0.5, 2.0, len(pos)) if unequal else np.ones(len(pos))
    radii = rng.uniform(0.35, 0.45, len(pos)) if unequal else R
    vel = mt.random_velocities(len(pos), 0.05, 0.2, seed=1, masses=masses)
    files = {"patch.data": mt.lattice_data(pos, radii, masses, bonds, box, velocities=vel)}
    dtc = dtcrit(wd, files, "f f p", coeff)
    dt = 0.02 * dtc
    run = mt.run_lammps(ENERGY_DECK.format(boundary="f f p", every=10, nsteps=4000, coeff=coeff),
                        wd, files=files, variables={"dt": dt})
    assert run.col("f_m[1]")[-1] == len(bonds)
    E = run.col("v_etot")
    erot = run.col("c_erot")
    eb = run.col("ebond")
    assert erot.max() > 0.05 * E[0] and eb.max() > 0.05 * E[0]     # all three terms matter
    dev = np.max(np.abs(E - E[0])) / E[0]
    assert dev < 2e-4, dev
    # angular momentum about the origin (orbital + spin, I = m R^2/2) and momentum
    L = run.col("c_lz")
    assert np.max(np.abs(L - L[0])) < 1e-8 * max(1.0, np.max(np.abs(L))) + 1e-10, (L[0], L[-1])
    assert np.max(np.abs(run.col("c_px"))) < 1e-12
    # per-atom bond energy sums to the global one
    worst = np.max(np.abs(run.col("c_sumpeb") - eb) / np.maximum(eb, 1e-30))
    assert worst < 1e-10, worst


def test_energy_conserved_periodic(wd):
    """Same with bonds across a periodic boundary (partner atom is a ghost)."""
    pos, bonds, box = patch(6, 4, periodic=True)
    vel = mt.random_velocities(len(pos), 0.05, 0.2, seed=2)
    files = {"patch.data": mt.lattice_data(pos, R, 1.0, bonds, box, velocities=vel)}
    dt = 0.02 * dtcrit(wd, files, "p f p")
    run = mt.run_lammps(ENERGY_DECK.format(boundary="p f p", every=10, nsteps=3000,
                                           coeff="kn 100.0 ks 40.0"), wd,
                        files=files, variables={"dt": dt})
    E = run.col("v_etot")
    assert np.max(np.abs(E - E[0])) / E[0] < 2e-4
    eb, peb = run.col("ebond"), run.col("c_sumpeb")
    worst = np.max(np.abs(peb - eb) / np.maximum(eb, 1e-30))
    assert worst < 1e-10, f"sum of pe/atom bond differs from ebond by up to {worst:.3g} (relative)"


DAMP_DECK = mt.header() + """
read_data       two.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn {kn} ks {ks} damp {Z}
fix             m all mortar
fix             1 all nve/sphere disc
fix             2 all enforce2d
compute         pa all property/atom tqz
variable        dx equal x[2]-x[1]
variable        tq1 equal C_pa[1]
timestep        {dt}
thermo          1
thermo_style    custom step v_dx v_tq1
thermo_modify   norm no format float %.17g
run             {nsteps}
"""


def log_decrement_ratio(t, y):
    tp, yp = mt.peaks(t, y)
    yp = yp[yp > 0]
    assert len(yp) >= 4, "too few peaks"
    delta = np.mean(np.log(yp[:-1] / yp[1:]))
    return delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)


@pytest.mark.parametrize("Z", [0.03, 0.1])
def test_damping_normal_log_decrement(wd, Z):
    m1, m2, r0, kn = 1.0, 2.0, 1.0, 100.0
    omega = math.sqrt(kn * (1 / m1 + 1 / m2))
    dt = 2 * math.pi / omega / 400
    v0 = 1e-3
    vel = {1: (-v0 * m2 / (m1 + m2), 0.0, 0.0), 2: (v0 * m1 / (m1 + m2), 0.0, 0.0)}
    files = {"two.data": mt.data_text([(1, 1, 0.0, 0.0, 0.4, m1), (2, 1, r0, 0.0, 0.4, m2)],
                                      [(1, 1, 1, 2)], box=((-3, 4), (-3, 3), (-0.5, 0.5)),
                                      velocities=vel)}
    run = mt.run_lammps(DAMP_DECK.format(kn=kn, ks=10.0, Z=Z, dt=dt, nsteps=400 * 6), wd,
                        files=files)
    t = run.col("step") * dt
    z_est = log_decrement_ratio(t, run.col("v_dx") - r0)
    assert mt.rel(z_est, Z) < 0.03, (z_est, Z)


def test_damping_tangential_log_decrement(wd):
    m, R2, r0, ks, Z = 1.0, 0.5, 1.0, 50.0, 0.05
    I = 0.5 * m * R2 ** 2
    l = r0 / 2
    inv_meff = 2 / m + 2 * l ** 2 / I        # = 6/m for touching equal discs
    omega = math.sqrt(ks * inv_meff)
    mstar = m / 2
    zeta = Z * math.sqrt(mstar * inv_meff)   # = Z sqrt(3)
    dt = 2 * math.pi / omega / 400
    a = 1e-4
    vel = {1: (0.0, -a / m, -a * l / I), 2: (0.0, a / m, -a * l / I)}
    files = {"two.data": mt.data_text([(1, 1, 0.0, 0.0, R2, m), (2, 1, r0, 0.0, R2, m)],
                                      [(1, 1, 1, 2)], box=((-3, 4), (-3, 3), (-0.5, 0.5)),
                                      velocities=vel)}
    run = mt.run_lammps(DAMP_DECK.format(kn=300.0, ks=ks, Z=Z, dt=dt, nsteps=400 * 5), wd,
                        files=files)
    t = run.col("step") * dt
    z_est = log_decrement_ratio(t, run.col("v_tq1"))
    assert mt.rel(z_est, zeta) < 0.03, (z_est, zeta)
