"""Two bonded discs without contact: normal and tangential eigenfrequencies,
the vp/vs calibration and the critical time step f_m[5] against closed forms.

Discs: mass m, radius R, disc inertia I = m R^2/2 (fix nve/sphere disc).
Normal mode:      omega^2 = kn (1/m1 + 1/m2)
Tangential mode:  omega^2 = ks (1/m1 + 1/m2 + l1^2/I1 + l2^2/I2), l1 = r0 R1/(R1+R2)
The radii are smaller than half the spacing and pair_style zero gives the
ghost cutoff, so there is no contact force.
"""
import math
import re

import numpy as np
import pytest

import mortar_testlib as mt


def two_disc_deck(coeff, dt, nsteps, every=1, fix_opts=""):
    """Deck for two.data: thermo every step with the pair's distance,
    torque and spin of disc 1, energies and f_m[1], f_m[5]."""
    return mt.header() + f"""
read_data       two.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 {coeff}
fix             m all mortar {fix_opts}
fix             1 all nve/sphere disc
fix             2 all enforce2d
compute         pa all property/atom tqz omegaz
variable        dx equal x[2]-x[1]
variable        dy equal y[2]-y[1]
variable        tq1 equal C_pa[1][1]
variable        w1 equal C_pa[1][2]
timestep        {dt}
thermo          {every}
thermo_style    custom step v_dx v_dy v_tq1 v_w1 ke ebond f_m[1] f_m[5]
thermo_modify   norm no format float %.17g
run             {nsteps}
"""


def two_disc_data(m1, m2, R1, R2, r0, vel):
    return {"two.data": mt.data_text([(1, 1, 0.0, 0.0, R1, m1), (2, 1, r0, 0.0, R2, m2)],
                                     [(1, 1, 1, 2)], box=((-3.0, 3.0 + r0), (-3.0, 3.0), (-0.5, 0.5)),
                                     velocities=vel)}


def normal_velocities(m1, m2, v0):
    """Relative normal velocity v0, zero total momentum."""
    return {1: (-v0 * m2 / (m1 + m2), 0.0, 0.0), 2: (v0 * m1 / (m1 + m2), 0.0, 0.0)}


def run_two(wd, m1, m2, R1, R2, r0, coeff, vel, omega_expected, fix_opts="", periods=3.0):
    dt = (2 * math.pi / omega_expected) / 250.0      # 250 steps per period
    nsteps = int(periods * 250)
    files = two_disc_data(m1, m2, R1, R2, r0, vel)
    run = mt.run_lammps(two_disc_deck(coeff, dt, nsteps, fix_opts=fix_opts), wd, files=files)
    return run, dt


@pytest.mark.parametrize("m1,m2,R1,R2,r0,kn", [
    (1.0, 1.0, 0.4, 0.4, 1.0, 100.0),
    (1.0, 3.0, 0.3, 0.45, 1.2, 250.0),
])
def test_normal_period(wd, m1, m2, R1, R2, r0, kn):
    omega = math.sqrt(kn * (1 / m1 + 1 / m2))
    v0 = 1e-3
    run, dt = run_two(wd, m1, m2, R1, R2, r0, f"kn {kn} ks {kn / 3}",
                      normal_velocities(m1, m2, v0), omega)
    t = run.col("step") * dt
    s = run.col("v_dx") - r0
    period = mt.period_from_crossings(t, s)
    assert mt.rel(period, 2 * math.pi / omega) < 5e-3, (period, 2 * math.pi / omega)
    # amplitude v0/omega of the relative coordinate (energy of the mode)
    amp = 0.5 * (s.max() - s.min())
    assert mt.rel(amp, v0 / omega) < 1e-2, (amp, v0 / omega)
    # a purely normal motion must not spin the discs nor move them sideways
    assert np.max(np.abs(run.col("v_dy"))) < 1e-12
    assert np.max(np.abs(run.col("v_w1"))) < 1e-12


@pytest.mark.parametrize("m1,m2,R1,R2,r0,ks", [
    (1.0, 1.0, 0.5, 0.5, 1.0, 60.0),      # touching equal discs: omega^2 = 6 ks/m
    (1.0, 2.5, 0.3, 0.45, 1.1, 80.0),     # gap, unequal radii and masses
])
def test_tangential_period_pure_mode(wd, m1, m2, R1, R2, r0, ks):
    I1, I2 = 0.5 * m1 * R1 ** 2, 0.5 * m2 * R2 ** 2
    l1 = r0 * R1 / (R1 + R2)
    l2 = r0 - l1
    omega = math.sqrt(ks * (1 / m1 + 1 / m2 + l1 ** 2 / I1 + l2 ** 2 / I2))
    if R1 == R2 == 0.5 and m1 == m2:
        assert mt.rel(omega ** 2, 6 * ks / m1) < 1e-12
    a = 1e-4     # eigenvector: no linear and no angular momentum
    vel = {1: (0.0, -a / m1, -a * l1 / I1), 2: (0.0, a / m2, -a * l2 / I2)}
    run, dt = run_two(wd, m1, m2, R1, R2, r0, f"kn {ks * 5} ks {ks}", vel, omega)
    t = run.col("step") * dt
    period = mt.period_from_crossings(t, run.col("v_tq1"))
    assert mt.rel(period, 2 * math.pi / omega) < 5e-3, (period, 2 * math.pi / omega)
    # the spin of disc 1 oscillates with the same period
    period_w = mt.period_from_crossings(t, run.col("v_w1"))
    assert mt.rel(period_w, 2 * math.pi / omega) < 5e-3


def test_tangential_period_opposite_velocities(wd):
    """Equal and opposite perpendicular velocities, no initial spin: the
    tangential spring oscillates at omega^2 = ks (2/m + 2 l^2/I), on top of
    a slow rigid rotation of the pair that does not load it."""
    m, R, r0, ks = 2.0, 0.4, 1.0, 50.0
    I = 0.5 * m * R ** 2
    l = r0 / 2
    omega = math.sqrt(ks * (2 / m + 2 * l ** 2 / I))
    u = 1e-4
    vel = {1: (0.0, -u, 0.0), 2: (0.0, u, 0.0)}
    run, dt = run_two(wd, m, m, R, R, r0, f"kn 200 ks {ks}", vel, omega, periods=4)
    t = run.col("step") * dt
    period = mt.period_from_crossings(t, run.col("v_tq1"))
    assert mt.rel(period, 2 * math.pi / omega) < 5e-3, (period, 2 * math.pi / omega)
    # a sphere inertia (0.4 m R^2) would give a period 5.6% shorter
    I_sphere = 0.4 * m * R ** 2
    omega_sphere = math.sqrt(ks * (2 / m + 2 * l ** 2 / I_sphere))
    assert mt.rel(period, 2 * math.pi / omega_sphere) > 2e-2


def test_wave_speed_calibration(wd):
    """vp/vs: kn = m_h vp^2/r0^2, ks = m_h vs^2/r0^2, m_h = 2 m1 m2/(m1+m2)."""
    m1, m2, R1, R2, r0 = 1.0, 3.0, 0.4, 0.4, 1.2
    vp, vs = 10.0, 6.0
    mh = 2 * m1 * m2 / (m1 + m2)
    kn = mh * vp ** 2 / r0 ** 2
    ks = mh * vs ** 2 / r0 ** 2
    omega_n = math.sqrt(kn * (1 / m1 + 1 / m2))
    run, dt = run_two(wd, m1, m2, R1, R2, r0, f"vp {vp} vs {vs}",
                      normal_velocities(m1, m2, 1e-3), omega_n)
    t = run.col("step") * dt
    period = mt.period_from_crossings(t, run.col("v_dx") - r0)
    assert mt.rel(period, 2 * math.pi / omega_n) < 5e-3, (period, 2 * math.pi / omega_n)
    # (the reduced mass m* instead of the harmonic mean would be off by sqrt(2))
    # setup prints the seed's eq. (3) bound Dmin/Vp
    assert "Dmin/Vp" in run.log
    dmin_vp = 2 * min(R1, R2) / vp
    m = re.search(r"Dmin/Vp\s*=\s*([0-9.eE+-]+)", run.log)
    assert m and mt.rel(float(m.group(1)), dmin_vp) < 1e-4, m and m.group(0)

    # tangential mode from vs
    I1, I2 = 0.5 * m1 * R1 ** 2, 0.5 * m2 * R2 ** 2
    l1 = r0 * R1 / (R1 + R2)
    l2 = r0 - l1
    omega_s = math.sqrt(ks * (1 / m1 + 1 / m2 + l1 ** 2 / I1 + l2 ** 2 / I2))
    a = 1e-4
    vel = {1: (0.0, -a / m1, -a * l1 / I1), 2: (0.0, a / m2, -a * l2 / I2)}
    run, dt = run_two(wd / "shear", m1, m2, R1, R2, r0, f"vp {vp} vs {vs}", vel, omega_s)
    t = run.col("step") * dt
    period = mt.period_from_crossings(t, run.col("v_tq1"))
    assert mt.rel(period, 2 * math.pi / omega_s) < 5e-3, (period, 2 * math.pi / omega_s)


def test_dtcrit_normal_dominated(wd):
    """f_m[5] = 2/sqrt(kn (1/m1 + 1/m2)) for one bond whose normal mode is the fastest."""
    m1, m2, R1, R2, r0, kn, ks = 1.0, 3.0, 0.4, 0.4, 1.0, 1000.0, 1.0
    run, dt = run_two(wd, m1, m2, R1, R2, r0, f"kn {kn} ks {ks}",
                      normal_velocities(m1, m2, 0.0), 10.0, periods=0.2)
    expected = 2.0 / math.sqrt(kn * (1 / m1 + 1 / m2))
    assert mt.rel(run.col("f_m[5]")[0], expected) < 1e-9, (run.col("f_m[5]")[0], expected)


def test_dtcrit_tangential_dominated(wd):
    """f_m[5] = 2/sqrt(ks (1/m1+1/m2+l1^2/I1+l2^2/I2)) when the tangential
    mode is the fastest, with the sphere inertia I = 0.4 m R^2: smaller than a
    disc's, so the bound is safe whether or not nve/sphere uses 'disc'
    (docs/fix_mortar.md)."""
    m1, m2, R1, R2, r0, kn, ks = 1.0, 3.0, 0.4, 0.4, 1.0, 1.0, 50.0
    I1, I2 = 0.4 * m1 * R1 ** 2, 0.4 * m2 * R2 ** 2
    l1 = l2 = 0.5
    w2 = ks * (1 / m1 + 1 / m2 + l1 ** 2 / I1 + l2 ** 2 / I2)
    run, dt = run_two(wd, m1, m2, R1, R2, r0, f"kn {kn} ks {ks}",
                      normal_velocities(m1, m2, 0.0), 10.0, periods=0.2)
    expected = 2.0 / math.sqrt(w2)
    assert mt.rel(run.col("f_m[5]")[0], expected) < 1e-9, (run.col("f_m[5]")[0], expected)
    # and it is below the true (disc-inertia) limit of the pair
    I1d, I2d = 0.5 * m1 * R1 ** 2, 0.5 * m2 * R2 ** 2
    disc_limit = 2.0 / math.sqrt(ks * (1 / m1 + 1 / m2 + l1 ** 2 / I1d + l2 ** 2 / I2d))
    assert run.col("f_m[5]")[0] < disc_limit


def test_dtcrit_shares_mass_among_bonds(wd):
    """Chain 1-2-3 of equal discs: disc 2 has two bonds, so each bond sees
    masses m and m/2: f_m[5] = 2/sqrt(kn (1/m + 2/m)). Breaking nothing, the
    value stays; the fastest true mode (sqrt(3 kn/m)) is bounded by it."""
    m, R, kn, ks = 2.0, 0.4, 500.0, 1.0
    atoms = [(1, 1, 0.0, 0.0, R, m), (2, 1, 1.0, 0.0, R, m), (3, 1, 2.0, 0.0, R, m)]
    mt.write_data(wd / "three.data", atoms, [(1, 1, 1, 2), (2, 1, 2, 3)],
                  box=((-3.0, 5.0), (-3.0, 3.0), (-0.5, 0.5)))
    deck = two_disc_deck(f"kn {kn} ks {ks}", 0.001, 10).replace("two.data", "three.data")
    run = mt.run_lammps(deck, wd)
    expected = 2.0 / math.sqrt(kn * (1 / m + 2 / m))
    assert mt.rel(run.col("f_m[5]")[0], expected) < 1e-9, (run.col("f_m[5]")[0], expected)
    assert run.col("f_m[1]")[-1] == 2
    assert expected <= 2.0 / math.sqrt(3 * kn / m) * (1 + 1e-12)
