"""Contacts and the normal spring.

* Touching bonded discs with a gran/hooke/history contact (special_bonds
  lj 1 1 1): under compression the bond and the contact both push; after
  the bond broke in tension the former partners still collide: the contact
  force is kn_contact*overlap and an elastic contact sends the disc back
  with its speed reversed.
* bond_style harmonic with K = kn/2 and the same reference length gives the
  same forces, energies and compute bond/local values as mortar's normal
  spring for the same (prescribed) stretch history along an oblique bond.
"""
import math

import numpy as np

import mortar_testlib as mt

R = 0.5           # touching: r0 = 2R = 1
KN_BOND = 100.0
KN_CONTACT = 2000.0


def touching_files(vel=None):
    return {"two.data": mt.data_text([(1, 1, 0.0, 0.0, R, 1.0), (2, 1, 2 * R, 0.0, R, 1.0)],
                                     [(1, 1, 1, 2)], box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5)),
                                     velocities=vel)}


CONTACT_SETUP = mt.header() + f"""
read_data       two.data
pair_style      gran/hooke/history {KN_CONTACT} NULL 0.0 NULL 0.5 0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn {KN_BOND} ks 50 tension 0.05
fix             m all mortar log breaks.log
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear 0 0 0
fix             2 all enforce2d
variable        dx equal x[2]-x[1]
variable        fx2 equal fx[2]
variable        vx2 equal vx[2]
timestep        0.001
thermo          1
thermo_style    custom step v_dx v_fx2 v_vx2 ebond epair bonds f_m[2]
thermo_modify   norm no format float %.17g
"""


def test_contact_with_and_after_bond(wd):
    # phase 1: compress the bonded pair (bond and contact both repulsive)
    # phase 2: pull apart until the bond breaks (kn*(r-r0) > 0.05: 5e-4 stretch)
    # phase 3: push back into overlap: only the contact acts
    deck = CONTACT_SETUP + """
fix             mv2 a2 move linear -0.05 0 0
run             20
unfix           mv2
fix             mv2 a2 move linear 0.05 0 0
run             60
unfix           mv2
fix             mv2 a2 move linear -0.05 0 0
run             80
"""
    run = mt.run_lammps(deck, wd, files=touching_files())
    comp, pull, back = run.thermo
    overlap = 2 * R - comp["v_dx"]
    assert overlap[-1] > 5e-4
    # bonded and overlapping: fx2 = (kn_contact + kn_bond) * overlap
    assert np.allclose(comp["v_fx2"][1:], (KN_CONTACT + KN_BOND) * overlap[1:], rtol=1e-9)
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == 1 and recs[0]["mode"] == "tension"
    assert pull["Bonds"][-1] == 0
    # after the break, in overlap again: fx2 = kn_contact * overlap only
    ov = 2 * R - back["v_dx"]
    inside = ov > 0
    assert inside.sum() > 20
    assert np.allclose(back["v_fx2"][inside], KN_CONTACT * ov[inside], rtol=1e-9)
    assert np.all(back["v_fx2"][~inside] == 0.0)
    assert np.all(back["E_bond"] == 0.0) and np.all(back["Bonds"] == 0)


def test_broken_pair_rebounds(wd):
    """Pull apart to break, release disc 2 towards disc 1 (held fixed) at
    speed u: the elastic contact (no damping) sends it back at +u."""
    u = 0.05
    deck = CONTACT_SETUP + f"""
fix             mv2 a2 move linear 0.05 0 0
run             20
unfix           mv2
velocity        a2 set -{u} 0 0
fix             1 a2 nve/sphere disc
run             400
"""
    run = mt.run_lammps(deck, wd, files=touching_files())
    assert run.thermo[0]["f_m[2]"][-1] == 1
    free = run.thermo[1]
    assert free["v_vx2"][0] == -u
    assert np.min(free["v_dx"]) < 2 * R - 5e-4            # they did collide
    assert mt.rel(free["v_vx2"][-1], u) < 1e-3, free["v_vx2"][-1]
    assert free["v_dx"][-1] > 2 * R                       # and separated again
    assert np.all(free["Bonds"] == 0) and np.all(free["E_bond"] == 0)


# ---------------------------------------------------------------------------


OBLIQUE = mt.header() + """
read_data       two.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
{bond}
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear 0 0 0
variable        s equal 0.05*sin(7.0*elapsed*dt)+0.01*sin(23.0*elapsed*dt)
variable        sv equal 0.35*cos(7.0*elapsed*dt)+0.23*cos(23.0*elapsed*dt)
variable        ddx equal 0.6*v_s
variable        ddy equal 0.8*v_s
variable        vvx equal 0.6*v_sv
variable        vvy equal 0.8*v_sv
fix             mv2 a2 move variable v_ddx v_ddy NULL v_vvx v_vvy NULL
fix             2 all enforce2d
compute         bl all bond/local engpot force dist
compute         bls all reduce sum c_bl[1] c_bl[2] c_bl[3]""" + mt.REDUCE_LOCAL + """
variable        fx2 equal fx[2]
variable        fy2 equal fy[2]
variable        fx1 equal fx[1]
timestep        0.002
thermo          5
thermo_style    custom step v_fx2 v_fy2 v_fx1 ebond c_bls[1] c_bls[2] c_bls[3]
thermo_modify   norm no format float %.17g
run             1000
"""


def test_harmonic_equivalence(wd):
    files = {"two.data": mt.data_text([(1, 1, 0.0, 0.0, 0.4, 1.0), (2, 1, 0.6, 0.8, 0.4, 2.0)],
                                      [(1, 1, 1, 2)], box=((-3.0, 4.0), (-3.0, 4.0), (-0.5, 0.5)))}
    kn = 80.0
    mortar = mt.run_lammps(OBLIQUE.format(
        bond=f"bond_style mortar\nbond_coeff 1 kn {kn} ks 30\nfix m all mortar"), wd / "mortar",
        files=files)
    harmonic = mt.run_lammps(OBLIQUE.format(
        bond=f"bond_style harmonic\nbond_coeff 1 {kn / 2} 1.0"), wd / "harmonic", files=files)
    s = harmonic.col("c_bls[3]") - 1.0
    assert np.max(np.abs(s)) > 0.04                       # the bond is really stretched
    assert np.max(np.abs(harmonic.col("v_fx2"))) > 1.0
    for c in ("v_fx2", "v_fy2", "v_fx1", "ebond", "c_bls[1]", "c_bls[2]", "c_bls[3]"):
        a, b = mortar.col(c), harmonic.col(c)
        scale = max(1e-12, float(np.max(np.abs(b))))
        err = float(np.max(np.abs(a - b)))
        assert err < 1e-9 * scale, f"{c}: mortar vs harmonic differ by {err:.3g} (scale {scale:.3g})"
    # force magnitude of compute bond/local is kn*(r - r0) with the harmonic sign
    assert np.allclose(mortar.col("c_bls[2]"), -kn * s, rtol=1e-9, atol=1e-12)
