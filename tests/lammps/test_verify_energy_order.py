"""Undamped energy: the error of velocity Verlet is O(dt^2), and it must stay
bounded (docs/verification.md, section 4).

Scene: the free bonded patch of test_energy.py, one size larger (6 x 5 discs,
R = 0.45, spacing 1, kn = 100, ks = 40, no contacts), random velocities and
spins (0.05 and 0.2: bond strains ~3e-3), disc inertia. E = translational +
rotational kinetic energy + ebond.

* order: max |E - E0|/E0 over the same physical time (400 f_m[5]) at
  dt = 0.2, 0.1, 0.05 f_m[5], sampled at the same instants; the observed order
  log2(err(dt)/err(dt/2)) must be 2 +- 0.2 for both halvings.
* bounded, small amplitude (velocities x 0.01, strains ~3e-5): over 40000
  steps at 0.5 f_m[5] the deviation in the last quarter is no larger than in
  the first (within 20%).
* bounded, the scene's own amplitude: the same criterion (within 50%).
  With us advanced by vt(x(n+1), v(n+1/2)) dt (bond direction and lever arms
  at the end of the drift) the energy drifted upwards without bound (5% in
  the first quarter, 36% in the last; 211% after 1e5 steps). The law now takes
  direction and lever arms at mid-drift, (x(n) + x(n+1))/2, and stays bounded.
* the LAMMPS run follows, to round-off, an independent numpy integration of
  the law as documented with the exact mid-drift geometry
  (verify_lib.reference_energy(midpoint=True)); the law's second-order
  expansion of r_mid differs from it at O(eps^3).
"""
import math

import numpy as np

import mortar_testlib as mt
import verify_lib as vl

R = 0.45


def patch_files(amplitude=1.0, seed=3):
    pos = mt.hex_lattice(6, 5, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01)
    vel = mt.random_velocities(len(pos), 0.05 * amplitude, 0.2 * amplitude, seed=seed)
    return {"patch.data": mt.lattice_data(pos, R, 1.0, bonds, ((-2, 8), (-2, 6), (-0.5, 0.5)),
                                          velocities=vel)}, len(bonds)


DECK = mt.header("f f p") + """
read_data       patch.data
pair_style      zero 2.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 40
fix             m all mortar
fix             1 all nve/sphere disc
fix             2 all enforce2d
""" + vl.ENERGY_COMPUTES + """
timestep        {dt!r}
thermo          {every}
thermo_style    custom step ke c_erot ebond v_etot f_m[1] f_m[5]
thermo_modify   norm no format float %.17g
run             {n}
"""


def critical_dt(wd, files):
    run = mt.run_lammps(DECK.format(dt=1e-4, every=1, n=0), wd / "dtcrit", files=files)
    return float(run.col("f_m[5]")[0])


def test_energy_error_is_second_order(wd):
    files, nbonds = patch_files()
    dtc = critical_dt(wd, files)
    T = 400 * dtc
    errors = []
    for k, f in enumerate((0.2, 0.1, 0.05)):
        dt = f * dtc
        run = mt.run_lammps(DECK.format(dt=dt, every=2 ** k, n=int(round(T / dt))), wd / f"dt{k}",
                            files=files)
        assert run.col("f_m[1]")[-1] == nbonds
        E = run.col("v_etot")
        assert len(E) == 2001
        errors.append(float(np.max(np.abs(E - E[0])) / E[0]))
    orders = [math.log2(errors[0] / errors[1]), math.log2(errors[1] / errors[2])]
    print("max |E-E0|/E0 at dt = 0.2, 0.1, 0.05 f_m[5]:", errors, "observed orders:", orders)
    assert errors[0] > 1e-3            # the scene does exercise the integrator
    for p in orders:
        assert abs(p - 2.0) < 0.2, f"observed order {p:.3f} (errors {errors})"


def bounded_run(wd, amplitude):
    files, nbonds = patch_files(amplitude)
    dtc = critical_dt(wd, files)
    run = mt.run_lammps(DECK.format(dt=0.5 * dtc, every=20, n=40000), wd, files=files)
    vl.assert_finite_thermo(run)
    assert run.col("f_m[1]")[-1] == nbonds
    dev = vl.window_deviation(run.col("v_etot"), 4)
    print(f"amplitude {amplitude}: max |E-E0|/E0 per quarter of 40000 steps at 0.5 f_m[5]:", dev)
    return dev


def test_energy_bounded_small_amplitude(wd):
    dev = bounded_run(wd, 0.01)
    assert max(dev) < 0.1, dev
    assert dev[-1] < 1.2 * dev[0], f"energy error grows: {dev}"


def test_energy_bounded_finite_amplitude(wd):
    dev = bounded_run(wd, 1.0)
    assert max(dev) < 0.1, f"energy error per quarter {dev}: not bounded"
    assert dev[-1] < 1.5 * dev[0], f"energy error grows: {dev}"


def test_lammps_follows_the_midpoint_reference(wd):
    """Energy series of LAMMPS against the numpy reference of the law with the
    us increment by the midpoint rule (direction and lever arms at
    (x(n) + x(n+1))/2, the bounded scheme) over 2000 steps at 0.5 f_m[5].
    Before the kernel used it, LAMMPS matched instead the end-of-drift
    reference (the scheme then documented) to 1e-10 and this one only to 1e-3."""
    files, _ = patch_files()
    dtc = critical_dt(wd, files)
    run = mt.run_lammps(DECK.format(dt=0.5 * dtc, every=20, n=2000), wd, files=files)
    pos = mt.hex_lattice(6, 5, 1.0)
    args = (pos, mt.neighbour_bonds(pos, 1.01), mt.random_velocities(len(pos), 0.05, 0.2, seed=3), R,
            1.0, 100.0, 40.0, 0.5 * dtc, 2000)
    E = run.col("v_etot")
    err = {}
    for midpoint in (True, False):
        ref = vl.reference_energy(*args, every=20, midpoint=midpoint)
        assert len(E) == len(ref)
        err[midpoint] = float(np.max(np.abs(E - ref)) / E[0])
    print(f"LAMMPS vs reference, relative energy difference: midpoint {err[True]:.3g}, "
          f"end of drift {err[False]:.3g}")
    # 1e-7: the kernel expands r_mid to second order in the step's strain (6e-9 here)
    assert err[True] < 1e-7, (f"LAMMPS differs from the midpoint-rule reference by {err[True]:.3g} "
                              f"(from the end-of-drift reference by {err[False]:.3g})")
