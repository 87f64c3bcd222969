"""Elastic constants of the bonded triangular lattice against the closed form.

Equal discs at spacing L = 1 (touching, R = 1/2), every nearest-neighbour pair
bonded with kn, ks, no contacts (pair_style zero). Per unit thickness
(docs/verification.md):

    lambda = (sqrt3/4)(kn - ks),  mu = (sqrt3/4)(kn + ks)
    C11 = lambda + 2 mu,  C12 = lambda
    E = 2 sqrt3 kn (kn + ks)/(3 kn + ks),  nu = (kn - ks)/(3 kn + ks)

The strain is applied by motion, not by moving atoms statically: the
tangential spring integrates the relative velocity, so a `change_box ...
remap` would load only the normal springs. Every disc starts on the affine
velocity field; in a Bravais lattice every disc with a full ring of
neighbours then feels zero force and zero torque, so the motion stays affine
and the strain is exact. Final strain 1e-4 in 1000 steps.

* uniaxial strain, lateral held, fully periodic box (fix deform remap v):
  C11 and C12 from the virial (compute pressure NULL virial), along x and
  along y (isotropy), for ks < kn, ks = 0 and ks > kn (auxetic, nu < 0).
* uniaxial strain along x, walls at the x ends, periodic (held) in y: C11 from
  the wall forces and from the interior discs' stress/atom, C12 from stress/atom.
* uniaxial strain along x, periodic x (fix deform), walls at the top and
  bottom held in y: C12 from the wall forces, C11 from stress/atom.
* simple shear, free rotations: sigma_xy = sigma_yx = mu gamma and every disc
  spins with the material, omega = -gamma_dot/2.
* simple shear, rotations held (fix nve: omega stays 0): the stress is not
  symmetric, sigma_xy = (sqrt3/4)(kn - ks) gamma (LAMMPS pxy, sum dx fy) and
  sigma_yx = (sqrt3/4)(kn + 3 ks) gamma (traction on a y face, sum dy fx =
  sum dx fy + sum torque): the closed form needs free rotations once the
  deformation has a rotational part.
"""
import math

import numpy as np
import pytest

import mortar_testlib as mt
import verify_lib as vl

DT = 0.01
NSTEPS = 1000
STRAIN = 1e-4
RATE = STRAIN / (NSTEPS * DT)
TOL = 0.01                  # the 1%
A0 = vl.ROW                 # area per disc, L = 1

DECK = """
read_data       lat.data
pair_style      zero 1.5
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn {kn} ks {ks}
fix             m all mortar
"""


def periodic_lattice(nx=8, ny=8):
    pos = mt.hex_lattice(nx, ny, 1.0, origin=(0.25, 0.25))
    Lx, Ly = float(nx), ny * vl.ROW
    return pos, vl.periodic_bonds(pos, 1.01, Lx, Ly), Lx, Ly


def check(name, got, expected, tol=TOL):
    err = abs(got - expected) / abs(expected)
    print(f"{name}: measured {got:.6g}, closed form {expected:.6g}, rel. error {err:.2e}")
    assert err < tol, f"{name}: measured {got:.6g}, closed form {expected:.6g} (rel. error {err:.3g})"


@pytest.mark.parametrize("kn,ks", [(100.0, 40.0), (100.0, 1e-9), (100.0, 250.0)])
@pytest.mark.parametrize("axis", ["x", "y"])
def test_uniaxial_strain_periodic_virial(wd, kn, ks, axis):
    pos, bonds, Lx, Ly = periodic_lattice()
    k = 0 if axis == "x" else 1
    centre = (Lx / 2, Ly / 2)[k]
    vel = {i + 1: ((RATE * (p[0] - centre), 0.0, 0.0) if k == 0 else (0.0, RATE * (p[1] - centre), 0.0))
           for i, p in enumerate(pos)}
    files = {"lat.data": mt.lattice_data(pos, 0.5, 1.0, bonds, ((0, Lx), (0, Ly), (-0.5, 0.5)),
                                         velocities=vel)}
    deck = mt.header("p p p") + DECK.format(kn=kn, ks=ks) + f"""
fix             d all deform 1 {axis} erate {RATE} remap v
fix             1 all nve/sphere disc
fix             2 all enforce2d
compute         pv all pressure NULL virial
timestep        {DT}
thermo          {NSTEPS}
thermo_style    custom step lx ly c_pv[1] c_pv[2] c_pv[4]
thermo_modify   norm no format float %.17g
run             {NSTEPS}
unfix           d
run             0
"""
    # `run 0` re-evaluates the forces with the final box: fix deform moves the
    # box after the force computation, so the last step's bonds across the
    # boundary see the box of the step before (and setup does not advance us).
    run = mt.run_lammps(deck, wd, files=files)
    final = run.thermo[-1]
    eps = final["Lx" if k == 0 else "Ly"][-1] / (Lx if k == 0 else Ly) - 1.0
    assert mt.rel(eps, STRAIN) < 1e-6
    s_axial = -final["c_pv[1]" if k == 0 else "c_pv[2]"][-1]
    s_lateral = -final["c_pv[2]" if k == 0 else "c_pv[1]"][-1]
    assert abs(final["c_pv[4]"][-1]) < 1e-6 * abs(s_axial)
    c = vl.hex_constants(kn, ks)
    C11, C12 = s_axial / eps, s_lateral / eps
    check(f"C11 ({axis})", C11, c["C11"])
    check(f"C12 ({axis})", C12, c["C12"])
    E, nu = vl.plane_E_nu(C11, C12)
    check("E", E, c["E"])
    assert abs(nu - c["nu"]) < TOL, (nu, c["nu"])
    if ks > kn:
        assert nu < 0            # auxetic for ks > kn


def wall_deck(kn, ks, extra):
    return DECK.format(kn=kn, ks=ks) + extra + f"""
fix             1 all nve/sphere disc
fix             2 all enforce2d
compute         sa all stress/atom NULL virial
compute         si inner reduce sum c_sa[1] c_sa[2] c_sa[4]
timestep        {DT}
thermo          {NSTEPS // 10}
"""


def test_uniaxial_strain_wall_forces_x(wd):
    """Walls at the x ends (fix setforce keeps their affine velocity), periodic
    in y, so the lateral strain is zero. The force of the specimen on the
    right wall is -sigma_xx Ly; stress/atom of the interior discs, divided by
    their current area, is sigma."""
    kn, ks = 100.0, 40.0
    nx, ny = 12, 6
    pos = mt.hex_lattice(nx, ny, 1.0, origin=(0.0, 0.25))
    Ly = ny * vl.ROW
    bonds = vl.periodic_bonds(pos, 1.01, Ly=Ly)
    X = pos[:, 0].max()
    vel = {i + 1: (RATE * p[0], 0.0, 0.0) for i, p in enumerate(pos)}
    left = [i + 1 for i, p in enumerate(pos) if p[0] < 0.75]
    right = [i + 1 for i, p in enumerate(pos) if p[0] > X - 0.75]
    inner = [i + 1 for i, p in enumerate(pos) if 0.75 <= p[0] <= X - 0.75]
    files = {"lat.data": mt.lattice_data(pos, 0.5, 1.0, bonds, ((-2, X + 2), (0, Ly), (-0.5, 0.5)),
                                         velocities=vel)}
    groups = "\n".join(f"group           {g} id " + " ".join(map(str, ids))
                       for g, ids in (("left", left), ("right", right), ("inner", inner)))
    deck = mt.header("f p p") + wall_deck(kn, ks, groups + """
fix             fl left setforce 0 0 0
fix             fr right setforce 0 0 0
""") + f"""
variable        d equal x[{right[0]}]-x[{left[0]}]
thermo_style    custom step v_d f_fl[1] f_fr[1] f_fr[2] c_si[1] c_si[2] c_si[3]
thermo_modify   norm no format float %.17g
run             {NSTEPS}
"""
    run = mt.run_lammps(deck, wd, files=files)
    d = run.col("v_d")
    eps = d[-1] / d[0] - 1.0
    assert mt.rel(eps, STRAIN) < 1e-6
    c = vl.hex_constants(kn, ks)
    check("C11 from the right wall", -run.last("f_fr[1]") / Ly / eps, c["C11"])
    check("C11 from the left wall", run.last("f_fl[1]") / Ly / eps, c["C11"])
    assert abs(run.last("f_fr[2]")) < 1e-6 * abs(run.last("f_fr[1]"))
    area = len(inner) * A0 * (1.0 + eps)
    check("C11 from stress/atom", run.last("c_si[1]") / area / eps, c["C11"])
    check("C12 from stress/atom", run.last("c_si[2]") / area / eps, c["C12"])


def test_uniaxial_strain_wall_forces_lateral(wd):
    """Periodic in x and stretched by fix deform; the bottom and top rows are
    walls held in y (their x velocity stays affine). The force on the top
    wall is -sigma_yy Lx: the lateral stress C12 eps from boundary forces."""
    kn, ks = 100.0, 40.0
    nx, ny = 8, 9
    pos = mt.hex_lattice(nx, ny, 1.0, origin=(0.25, 0.0))
    Lx = float(nx)
    bonds = vl.periodic_bonds(pos, 1.01, Lx=Lx)
    Y = pos[:, 1].max()
    vel = {i + 1: (RATE * (p[0] - Lx / 2), 0.0, 0.0) for i, p in enumerate(pos)}
    files = {"lat.data": mt.lattice_data(pos, 0.5, 1.0, bonds, ((0, Lx), (-2, Y + 2), (-0.5, 0.5)),
                                         velocities=vel)}
    ninner = nx * (ny - 2)
    deck = mt.header("p f p") + wall_deck(kn, ks, f"""
group           bot id 1:{nx}
group           top id {nx * (ny - 1) + 1}:{nx * ny}
group           inner subtract all bot top
fix             fb bot setforce 0 0 0
fix             ft top setforce 0 0 0
fix             d all deform 1 x erate {RATE} remap v
""") + f"""
thermo_style    custom step lx f_fb[2] f_ft[1] f_ft[2] c_si[1] c_si[2] c_si[3]
thermo_modify   norm no format float %.17g
run             {NSTEPS}
unfix           d
run             0
"""
    run = mt.run_lammps(deck, wd, files=files)
    lx = run.last("Lx")
    eps = lx / Lx - 1.0
    assert mt.rel(eps, STRAIN) < 1e-6
    c = vl.hex_constants(kn, ks)
    check("C12 from the top wall", -run.last("f_ft[2]") / lx / eps, c["C12"])
    check("C12 from the bottom wall", run.last("f_fb[2]") / lx / eps, c["C12"])
    area = ninner * A0 * (1.0 + eps)
    check("C11 from stress/atom", run.last("c_si[1]") / area / eps, c["C11"])
    check("C12 from stress/atom", run.last("c_si[2]") / area / eps, c["C12"])


def simple_shear(wd, kn, ks, held):
    pos, bonds, Lx, Ly = periodic_lattice()
    spin = 0.0 if held else -0.5 * RATE          # discs co-rotate with the material
    vel = {i + 1: (RATE * (p[1] - Ly / 2), 0.0, spin) for i, p in enumerate(pos)}
    files = {"lat.data": vl.triclinic(mt.lattice_data(pos, 0.5, 1.0, bonds,
                                                      ((0, Lx), (0, Ly), (-0.5, 0.5)), velocities=vel))}
    integrate = "fix             1 all nve" if held else "fix             1 all nve/sphere disc"
    deck = mt.header("p p p") + DECK.format(kn=kn, ks=ks) + f"""
fix             d all deform 1 xy erate {RATE} remap v
{integrate}
fix             2 all enforce2d
compute         pv all pressure NULL virial
compute         pa all property/atom omegaz tqz
compute         w all reduce ave c_pa[1]
compute         wmin all reduce min c_pa[1]
compute         wmax all reduce max c_pa[1]
compute         tq all reduce sum c_pa[2]
variable        Wxy equal c_pv[4]*vol
timestep        {DT}
thermo          {NSTEPS}
thermo_style    custom step xy vol c_pv[1] c_pv[2] v_Wxy c_tq c_w c_wmin c_wmax
thermo_modify   norm no format float %.17g
run             {NSTEPS}
unfix           d
run             0
"""
    run = mt.run_lammps(deck, wd, files=files)
    gamma = run.last("Xy") / Ly
    assert mt.rel(gamma, STRAIN) < 1e-6
    vol = run.last("Volume")
    Wxy, tq = run.last("v_Wxy"), run.last("c_tq")
    return run, gamma, -Wxy / vol, -(Wxy + tq) / vol


# strict: the test reports XPASS (a failure) once the cause is fixed
@pytest.mark.xfail(strict=True, reason=(
    "fix_mortar_history.cpp: post_run() stores each bond's centre-to-centre vector "
    "from the bond list's ghost image, whose coordinates predate fix deform's last "
    "tilt change (end_of_step); the `run 0` setup (apply_moves) then adds that "
    "step's tilt change to `us` of every bond across the periodic y boundary: "
    "torque sum -3.84e-4 = 16 bonds x ks 40 x 0.866 x 6.93e-7, sigma_yx off by 1e-3"))
def test_simple_shear_free_rotations(wd):
    kn, ks = 100.0, 40.0
    run, gamma, sxy, syx = simple_shear(wd, kn, ks, held=False)
    mu = vl.hex_constants(kn, ks)["mu"]
    check("mu from sigma_xy", sxy / gamma, mu)
    check("mu from sigma_yx", syx / gamma, mu)
    assert abs(sxy - syx) < 1e-6 * abs(sxy)          # no couple stress: torques vanish
    w = run.thermo[0]
    # the discs turn with the material spin: exactly on average; row by row the
    # spin varies by up to 30 % (a standing rotational wave started by fix
    # deform's one-step box lag at the periodic y boundary), all clockwise
    assert mt.rel(w["c_w"][-1], -0.5 * RATE) < 1e-6, (w["c_w"][-1], -0.5 * RATE)
    assert w["c_wmax"][-1] < 0.0
    print("spins / (-gamma_dot/2): mean, min, max", [w[c][-1] / (-0.5 * RATE) for c in ("c_w", "c_wmin", "c_wmax")])
    assert abs(run.last("c_pv[1]")) < 0.01 * abs(sxy) and abs(run.last("c_pv[2]")) < 0.01 * abs(sxy)


def test_simple_shear_rotations_held(wd):
    kn, ks = 100.0, 40.0
    run, gamma, sxy, syx = simple_shear(wd, kn, ks, held=True)
    c = vl.hex_constants(kn, ks)
    assert np.all(run.col("c_wmin") == 0.0) and np.all(run.col("c_wmax") == 0.0)
    check("sigma_xy/gamma, rotations held", sxy / gamma, c["sxy_held"])
    check("sigma_yx/gamma, rotations held", syx / gamma, c["syx_held"])
    # and it is not mu: holding the rotations stiffens simple shear by sqrt3/2 ks
    assert mt.rel(syx / gamma, c["mu"]) > 0.3
