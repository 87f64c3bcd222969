"""Cross-checks against stock LAMMPS styles (docs/verification.md, section 6).

1. Zero-strength bonds (tension 0, cohesion 0, friction 0) in a dense,
   periodic, colliding packing with random velocities and spins: every bond
   breaks at step 1 (each has fn > 0 or us != 0), and at setup the bonds
   carry exactly zero force (r = r0, us = 0, no dashpot). The run must then
   reproduce, to round-off, the same packing without bonds under
   pair_style gran/hooke/history alone (positions, velocities, spins,
   forces, torques at 5 instants over 2000 steps). It does, bit for bit.
2. A bonded pair in compression (bond only, kn) against an unbonded pair
   with a gran/hooke/history contact of the same stiffness (kn, no damping):
   the same closing speed from touching gives the same trajectory during
   compression, the contact lasts half the bond's period, and both equal
   pi/omega, omega^2 = kn (1/m1 + 1/m2).
3. bond_style harmonic (K = kn/2, r0 = spacing) against mortar's normal
   spring in free dynamics of a bonded patch with random in-plane velocities
   (mortar ks = 1e-8, so the tangential spring is negligible): the same
   trajectories and virial. (test_contacts.py::test_harmonic_equivalence
   compares forces, energies and bond/local output for a prescribed stretch
   history; this adds the integrated dynamics of a network.)
"""
import math

import numpy as np

import mortar_testlib as mt
import verify_lib as vl

# ---------------------------------------------------------------------------
# 1. zero strength = granular only

R = 0.5
PACK_SPACING = 0.98          # 2% overlap: the packing is loaded from the start


def packing_files(bonded):
    nx, ny = 10, 8
    pos = mt.hex_lattice(nx, ny, PACK_SPACING, origin=(0.2, 0.2))
    Lx, Ly = nx * PACK_SPACING, ny * PACK_SPACING * vl.ROW
    bonds = vl.periodic_bonds(pos, 1.01 * PACK_SPACING, Lx, Ly) if bonded else []
    vel = mt.random_velocities(len(pos), 0.3, 1.0, seed=9)
    return {"g.data": mt.lattice_data(pos, R, 1.0, bonds, ((0, Lx), (0, Ly), (-0.5, 0.5)), velocities=vel,
                                      nbond_types=1 if bonded else 0)}, len(bonds)


PACKING_DECK = mt.header("p p p") + """
read_data       g.data
pair_style      gran/hooke/history 2000 NULL 0.5 NULL 0.5 1
pair_coeff      * *
special_bonds   lj 1 1 1
{bond}
fix             1 all nve/sphere disc
fix             2 all enforce2d
timestep        0.002
thermo          100
thermo_style    custom step ke
thermo_modify   norm no format float %.17g
dump            d all custom 500 traj.dump id x y vx vy omegaz fx fy tqz
dump_modify     d sort id format float %.17g
run             2000
"""


def test_zero_strength_bonds_reproduce_granular(wd):
    files, nbonds = packing_files(bonded=True)
    bonded = mt.run_lammps(PACKING_DECK.format(bond="""bond_style      mortar
bond_coeff      1 kn 1000 ks 400 tension 0 cohesion 0 friction 0
fix             m all mortar log breaks.log"""), wd / "bonded", files=files)
    gran = mt.run_lammps(PACKING_DECK.format(bond=""), wd / "gran", files=packing_files(bonded=False)[0])
    recs = mt.parse_breaklog(wd / "bonded" / "breaks.log")
    assert nbonds > 200 and len(recs) == nbonds
    assert {r["step"] for r in recs} == {1}
    A = mt.parse_dump(wd / "bonded" / "traj.dump")
    B = mt.parse_dump(wd / "gran" / "traj.dump")
    assert [a["step"] for a in A] == [b["step"] for b in B] == [0, 500, 1000, 1500, 2000]
    for a, b in zip(A, B):
        assert a["columns"] == b["columns"]
        for k, c in enumerate(b["columns"]):
            scale = max(1e-300, float(np.max(np.abs(b["data"][:, k]))))
            err = float(np.max(np.abs(a["data"][:, k] - b["data"][:, k])))
            assert err <= 1e-12 * scale, f"step {b['step']} column {c}: differ by {err:.3g} (scale {scale:.3g})"
    exact = all(np.array_equal(a["data"], b["data"]) for a, b in zip(A, B))
    print("zero-strength bonds vs gran/hooke/history alone: bit-identical =", exact)
    # the packing really collides all along: it still moves at the end and the
    # contacts push the discs around in between
    ke = gran.col("KinEng")
    print(f"kinetic energy {ke[0]:.4g} -> {ke[-1]:.4g}")
    assert ke[-1] > 0.01 * ke[0]
    assert np.max(np.abs(B[2]["data"][:, B[2]["columns"].index("fx")])) > 1.0


# ---------------------------------------------------------------------------
# 2. compression period: bond against contact

M1, M2, R1, R2 = 1.0, 3.0, 0.4, 0.6           # touching at r = R1 + R2 = 1 = r0
KN = 200.0
U = 0.01                                       # closing speed


def pair_files(bonded):
    vel = {1: (U * M2 / (M1 + M2), 0.0, 0.0), 2: (-U * M1 / (M1 + M2), 0.0, 0.0)}
    return {"two.data": mt.data_text([(1, 1, 0.0, 0.0, R1, M1), (2, 1, R1 + R2, 0.0, R2, M2)],
                                     [(1, 1, 1, 2)] if bonded else [], box=((-3, 4), (-3, 3), (-0.5, 0.5)),
                                     velocities=vel, bond_types=1 if bonded else 0)}


PAIR_DECK = mt.header() + """
read_data       two.data
{pair}
pair_coeff      * *
special_bonds   lj 1 1 1
{bond}
fix             1 all nve/sphere disc
fix             2 all enforce2d
variable        dx equal x[2]-x[1]
variable        vrel equal vx[2]-vx[1]
timestep        {dt!r}
thermo          1
thermo_style    custom step v_dx v_vrel
thermo_modify   norm no format float %.17g
run             {n}
"""


def test_compression_period_bond_equals_contact(wd):
    omega = math.sqrt(KN * (1 / M1 + 1 / M2))
    dt = (2 * math.pi / omega) / 400
    n = 900                                             # 2.25 bond periods
    bond = mt.run_lammps(PAIR_DECK.format(
        pair="pair_style      zero 2.0", bond=f"bond_style      mortar\nbond_coeff      1 kn {KN} ks 50\n"
        "fix             m all mortar", dt=dt, n=n), wd / "bond", files=pair_files(True))
    contact = mt.run_lammps(PAIR_DECK.format(
        pair=f"pair_style      gran/hooke/history {KN} NULL 0 NULL 0.5 0", bond="", dt=dt, n=n),
        wd / "contact", files=pair_files(False))
    t = bond.col("step") * dt
    sb = bond.col("v_dx") - 1.0
    sc = contact.col("v_dx") - 1.0
    # contact: the first return to touching ends the contact
    down = mt.crossings(t, sc, direction=+1)
    assert len(down) >= 1
    t_contact = down[0]
    in_contact = t < t_contact
    assert in_contact.sum() > 150
    assert np.max(np.abs(sb[in_contact] - sc[in_contact])) <= 1e-12 * np.max(np.abs(sc)), \
        "bond and contact trajectories differ in compression"
    # after the contact the discs separate at the closing speed
    assert mt.rel(contact.last("v_vrel"), U) < 1e-3
    assert np.all(sc[t > t_contact + 2 * dt] > 0)
    # the bond goes on into tension: its period is twice the contact duration
    period = mt.period_from_crossings(t, sb)
    print(f"contact duration {t_contact:.6g}, bond half period {period / 2:.6g}, pi/omega {math.pi / omega:.6g}")
    assert mt.rel(period / 2, t_contact) < 1e-3
    assert mt.rel(t_contact, math.pi / omega) < 1e-3
    assert mt.rel(period, 2 * math.pi / omega) < 1e-3


# ---------------------------------------------------------------------------
# 3. harmonic against mortar's normal spring, free dynamics


def test_harmonic_network_dynamics(wd):
    kn = 100.0
    pos = mt.hex_lattice(6, 5, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01)
    vel = mt.random_velocities(len(pos), 0.02, 0.0, seed=12)
    files = {"p.data": mt.lattice_data(pos, 0.45, 1.0, bonds, ((-3, 9), (-3, 7), (-0.5, 0.5)),
                                       velocities=vel)}
    deck = mt.header() + """
read_data       p.data
pair_style      zero 2.0
pair_coeff      * *
special_bonds   lj 1 1 1
{bond}
fix             1 all nve/sphere disc
fix             2 all enforce2d
compute         pv all pressure NULL virial
variable        wxx equal c_pv[1]*vol
variable        wyy equal c_pv[2]*vol
variable        wxy equal c_pv[4]*vol
timestep        0.005
thermo          10
thermo_style    custom step ke ebond v_wxx v_wyy v_wxy
thermo_modify   norm no format float %.17g
dump            d all custom 500 traj.dump id x y vx vy
dump_modify     d sort id format float %.17g
run             3000
"""
    mortar = mt.run_lammps(deck.format(bond=f"bond_style      mortar\nbond_coeff      1 kn {kn} ks 1e-8\n"
                                       "fix             m all mortar"), wd / "mortar", files=files)
    harmonic = mt.run_lammps(deck.format(bond=f"bond_style      harmonic\nbond_coeff      1 {kn / 2} 1.0"),
                             wd / "harmonic", files=files)
    assert np.max(harmonic.col("E_bond")) > 0.1 * harmonic.col("KinEng")[0]
    worst = {}
    for c in ("KinEng", "E_bond", "v_wxx", "v_wyy", "v_wxy"):
        a, b = mortar.col(c), harmonic.col(c)
        scale = float(np.max(np.abs(b)))
        worst[c] = float(np.max(np.abs(a - b))) / scale
    for a, b in zip(mt.parse_dump(wd / "mortar" / "traj.dump"), mt.parse_dump(wd / "harmonic" / "traj.dump")):
        cols = b["columns"]
        for k, c in enumerate(cols[1:], 1):
            scale = float(np.max(np.abs(b["data"][:, k])))
            worst[f"{c}@{b['step']}"] = float(np.max(np.abs(a["data"][:, k] - b["data"][:, k]))) / scale
    print("mortar (ks 1e-8) vs harmonic, worst relative differences:", max(worst.values()))
    bad = {k: v for k, v in worst.items() if v > 1e-6}
    assert not bad, bad
