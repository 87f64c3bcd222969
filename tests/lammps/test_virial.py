"""The virial of bond_style mortar includes the tangential force.

A: exact identities on a non-periodic bonded patch sheared by fix move (the
   per-atom forces stay in f): for bond forces only, the virial is
   W_ab = sum_i a_i f_i,b (a, b in x, y) with W_xy = sum_bonds del_x f_y as in
   LAMMPS's granular styles; sum of compute stress/atom = -W; thermo pxy of
   compute pressure NULL virial times the area = W_xy. Also the law's angular
   momentum balance sum_i (x f_y - y f_x) + sum_i torque_z = 0.
B: quasi-static simple shear of a periodic-in-x strip (bottom row at rest,
   top row at constant velocity, both free to rotate, interior started on the
   linear velocity profile): W_xy = height * (x force on the top row).
Each is run with ordinary springs and with only the tangential spring (kn
tiny), where a virial without the tangential force would be ~0.
"""
import numpy as np
import pytest

import mortar_testlib as mt

R = 0.45
NX, NY = 10, 7


def strip(periodic):
    pos = mt.hex_lattice(NX, NY, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01, period_x=float(NX) if periodic else None)
    H = pos[:, 1].max()
    if periodic:
        box = ((-0.25, NX - 0.25), (-1.5, H + 1.5), (-0.5, 0.5))
    else:
        box = ((-2.0, NX + 2.0), (-1.5, H + 1.5), (-0.5, 0.5))
    return pos, bonds, box, H


COMMON = """
read_data       strip.data
pair_style      zero 2.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn {kn} ks {ks} damp {damp}
fix             m all mortar dtcheck off
group           bottom id 1:{nx}
group           top id {top0}:{top1}
group           mobile subtract all bottom top
compute         sa all stress/atom NULL virial
compute         ssum all reduce sum c_sa[1] c_sa[2] c_sa[4]
compute         pv all pressure NULL virial
compute         pa all property/atom tqz
"""


def common(kn, ks, damp):
    return COMMON.format(kn=kn, ks=ks, damp=damp, nx=NX, top0=NX * (NY - 1) + 1, top1=NX * NY)


@pytest.mark.parametrize("kn,ks", [(100.0, 40.0), (1e-6, 100.0)])
def test_virial_identities(wd, kn, ks):
    pos, bonds, box, H = strip(periodic=False)
    rng = np.random.default_rng(11)
    vel = {k + 1: (0.0, 0.0, float(w)) for k, w in enumerate(rng.normal(0, 0.05, len(pos)))}
    files = {"strip.data": mt.lattice_data(pos, R, 1.0, bonds, box, velocities=vel)}
    deck = mt.header("f f p") + common(kn, ks, 0.3) + """
fix             mvb bottom move linear 0 0 0
fix             mvt top move linear 0.02 0 0
fix             1 mobile nve/sphere disc
fix             2 all enforce2d
variable        xfx atom x*fx
variable        yfy atom y*fy
variable        xfy atom x*fy
variable        yfx atom y*fx
compute         w all reduce sum v_xfx v_yfy v_xfy v_yfx c_pa
variable        pxyv equal c_pv[4]*vol
variable        pxxv equal c_pv[1]*vol
variable        pyyv equal c_pv[2]*vol
timestep        0.002
thermo          50
thermo_style    custom step c_ssum[1] c_ssum[2] c_ssum[3] v_pxxv v_pyyv v_pxyv c_w[1] c_w[2] c_w[3] c_w[4] c_w[5]
thermo_modify   norm no format float %.17g
run             1000
"""
    run = mt.run_lammps(deck, wd, files=files)
    b = slice(1, None)     # skip step 0
    Wxx, Wyy, Wxy, Wyx, tq = (run.col(f"c_w[{k}]")[b] for k in range(1, 6))
    scale = np.max(np.abs(np.concatenate([Wxx, Wyy, Wxy, Wyx])))
    assert scale > 1e-3      # the strip is loaded
    if kn < 1e-3:
        # only the tangential spring carries load: what is measured below is tangential
        assert np.max(np.abs(Wxy)) > 0.1 * scale

    def close(a, b_, what):
        err = float(np.max(np.abs(a - b_)))
        assert err < 1e-9 * scale, f"{what}: max difference {err:.3g} (scale {scale:.3g})"

    close(run.col("v_pxxv")[b], Wxx, "pxx*area vs sum x fx")
    close(run.col("v_pyyv")[b], Wyy, "pyy*area vs sum y fy")
    close(run.col("v_pxyv")[b], Wxy, "pxy*area vs sum x fy")
    close(-run.col("c_ssum[1]")[b], Wxx, "-sum stress/atom xx vs sum x fx")
    close(-run.col("c_ssum[2]")[b], Wyy, "-sum stress/atom yy vs sum y fy")
    close(-run.col("c_ssum[3]")[b], Wxy, "-sum stress/atom xy vs sum x fy")
    close(Wxy - Wyx + tq, 0.0 * tq, "angular momentum: sum(x fy - y fx) + sum torque")


@pytest.mark.parametrize("kn,ks", [(100.0, 40.0), (1e-6, 100.0)])
def test_simple_shear_boundary_force(wd, kn, ks):
    pos, bonds, box, H = strip(periodic=True)
    v = 0.01
    files = {"strip.data": mt.lattice_data(pos, R, 1.0, bonds, box)}
    deck = mt.header("p f p") + common(kn, ks, 0.7) + f"""
velocity        top set {v} 0 0
velocity        mobile ramp vx 0 {v} y 0 {float(H)!r}
fix             sb bottom setforce 0 0 0
fix             st top setforce 0 0 0
fix             1 all nve/sphere disc
fix             2 all enforce2d
variable        pxyv equal c_pv[4]*vol
variable        FH equal f_st[1]*{float(H)!r}
variable        Fsum equal f_st[1]+f_sb[1]
timestep        0.005
thermo          100
thermo_style    custom step c_ssum[3] v_pxyv v_FH v_Fsum
thermo_modify   norm no format float %.17g
run             4000
"""
    run = mt.run_lammps(deck, wd, files=files)
    late = run.col("step") >= 2000
    FH = run.col("v_FH")[late]
    Wxy_atom = -run.col("c_ssum[3]")[late]
    Wxy = run.col("v_pxyv")[late]
    assert np.all(np.abs(FH) > 1e-3), FH           # the strip carries shear
    # top and bottom forces balance (quasi-static)
    assert np.max(np.abs(run.col("v_Fsum")[late])) < 0.02 * np.max(np.abs(FH))
    assert np.allclose(Wxy, Wxy_atom, rtol=1e-9, atol=0)
    err = np.max(np.abs(Wxy - FH) / np.abs(FH))
    assert err < 1e-3, (err, Wxy[-1], FH[-1])
