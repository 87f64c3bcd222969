"""Bonds next to pair_style granular (the GranularModel pair style of both
supported LAMMPS versions), and how special_bonds weights act on granular
pairs in each version (docs/verification.md, section 6; README, "How bonds
and contacts combine").

1. As test_crosscheck.py 1 with pair_style granular instead of
   gran/hooke/history, for the combinations hooke + linear_history +
   mass_velocity damping and hooke + linear_history + viscoelastic damping:
   zero-strength bonds in a dense, periodic, colliding packing all break at
   step 1, and the run then reproduces the unbonded packing under the pair
   style alone (positions, velocities, spins, forces, torques, 5 instants,
   2000 steps) to round-off.
2. As test_crosscheck.py 2: a bond in compression (kn) against an unbonded
   contact of pair_style granular hooke kn (no damping, no friction): the
   same trajectory while in contact, contact time pi/omega.
3. special_bonds on a bonded, overlapping pair under a granular pair style
   (pair gran/hooke/history and pair granular): the contact force on the
   pair for 1-2 weights 1, 0.5 and 0.  LAMMPS 29Sep2021 ignores the weights
   (its size neighbour lists carry no special bits): the full contact acts in
   all three cases.  LAMMPS 4Feb2025 skips the pair for weight 0 (it is left
   out of the neighbour list when the lj and coul weights are both 0, skipped
   in the pair loop otherwise) and scales the contact force and torque by
   the weight otherwise.  Weight 1 (what the decks set after create_bonds)
   gives the same on both.
"""
import math

import numpy as np
import pytest

import mortar_testlib as mt
import test_crosscheck as xc

NEW_SPECIAL = mt.LAMMPS_VERSION > 20210929     # 4Feb2025: weights act on granular pairs

GRANULAR_MODELS = {
    "mass_velocity": "hooke 2000 0.5 tangential linear_history 800 1.0 0.5 damping mass_velocity",
    "viscoelastic": "hooke 2000 0.5 tangential linear_history 800 1.0 0.5 damping viscoelastic",
}

PACKING_DECK = mt.header("p p p") + """
read_data       g.data
pair_style      granular
pair_coeff      * * {model}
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


@pytest.mark.parametrize("damping", sorted(GRANULAR_MODELS))
def test_zero_strength_bonds_reproduce_pair_granular(wd, damping):
    model = GRANULAR_MODELS[damping]
    files, nbonds = xc.packing_files(bonded=True)
    mt.run_lammps(PACKING_DECK.format(model=model, bond="""bond_style      mortar
bond_coeff      1 kn 1000 ks 400 tension 0 cohesion 0 friction 0
fix             m all mortar log breaks.log"""), wd / "bonded", files=files)
    gran = mt.run_lammps(PACKING_DECK.format(model=model, bond=""), wd / "gran",
                         files=xc.packing_files(bonded=False)[0])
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
    print(f"{damping}: bit-identical =", all(np.array_equal(a["data"], b["data"]) for a, b in zip(A, B)))
    # the packing collides all along and the contacts dissipate
    ke = gran.col("KinEng")
    assert 0.01 * ke[0] < ke[-1] < ke[0]
    assert np.max(np.abs(B[2]["data"][:, B[2]["columns"].index("fx")])) > 1.0


def test_compression_period_bond_equals_granular_hooke(wd):
    kn = xc.KN
    omega = math.sqrt(kn * (1 / xc.M1 + 1 / xc.M2))
    dt = (2 * math.pi / omega) / 400
    n = 900
    bond = mt.run_lammps(xc.PAIR_DECK.format(
        pair="pair_style      zero 2.0", bond=f"bond_style      mortar\nbond_coeff      1 kn {kn} ks 50\n"
        "fix             m all mortar", dt=dt, n=n), wd / "bond", files=xc.pair_files(True))
    # PAIR_DECK's "pair_coeff * *" line gives way to the granular model's
    granular = (f"pair_style      granular\npair_coeff      * * hooke {kn} 0 tangential linear_nohistory 0 0 "
                "damping mass_velocity")
    deck = xc.PAIR_DECK.format(pair=granular, bond="", dt=dt, n=n).replace("\npair_coeff      * *\n", "\n", 1)
    contact = mt.run_lammps(deck, wd / "contact", files=xc.pair_files(False))
    t = bond.col("step") * dt
    sb = bond.col("v_dx") - 1.0
    sc = contact.col("v_dx") - 1.0
    down = mt.crossings(t, sc, direction=+1)
    assert len(down) >= 1
    t_contact = down[0]
    in_contact = t < t_contact
    assert in_contact.sum() > 150
    assert np.max(np.abs(sb[in_contact] - sc[in_contact])) <= 1e-12 * np.max(np.abs(sc))
    assert mt.rel(contact.last("v_vrel"), xc.U) < 1e-3
    assert mt.rel(t_contact, math.pi / omega) < 1e-3


# ---------------------------------------------------------------------------
# 3. special_bonds weights on a bonded, overlapping granular pair

KC = 500.0          # contact stiffness
OVERLAP = 0.02      # the two discs (R = 0.5) overlap by 2 %, the bond has r0 = r


def contact_force(wd, pair, weights):
    """x-force on disc 2 of a bonded pair at r = 1 - OVERLAP with a bond of
    zero stretch (r0 = r): the bond carries nothing, any force is the
    contact's.  `weights`: the 1-2 lj and coul weights."""
    r = 1.0 - OVERLAP
    files = {"two.data": mt.data_text([(1, 1, 0.0, 0.0, 0.5, 1.0), (2, 1, r, 0.0, 0.5, 1.0)],
                                      [(1, 1, 1, 2)], box=((-3, 4), (-3, 3), (-0.5, 0.5)))}
    lj, coul = weights
    deck = mt.header() + f"""
read_data       two.data
{pair}
special_bonds   lj {lj} 1 1 coul {coul} 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 40
fix             m all mortar
fix             2 all enforce2d
variable        fx2 equal fx[2]
thermo_style    custom step v_fx2 ebond
thermo_modify   norm no format float %.17g
run             0
"""
    run = mt.run_lammps(deck, wd, files=files)
    assert run.last("E_bond") == 0.0
    return run.last("v_fx2")


PAIRS = {
    "gran/hooke/history": f"pair_style      gran/hooke/history {KC} NULL 0 NULL 0.5 0\npair_coeff      * *",
    "granular": f"pair_style      granular\npair_coeff      * * hooke {KC} 0 tangential linear_history 0 0 0.5 "
                "damping mass_velocity",
}


@pytest.mark.parametrize("pair", sorted(PAIRS))
def test_special_bonds_weights_on_granular_pairs(wd, pair):
    full = KC * OVERLAP                       # Hooke contact: kn * overlap, pushing disc 2 to +x
    got = {w: contact_force(wd / f"w{w[0]}_{w[1]}", PAIRS[pair], w)
           for w in ((1, 1), (0.5, 0.5), (0, 1), (0, 0))}
    print(f"LAMMPS {mt.LAMMPS_VERSION}, {pair}: contact force for 1-2 weights (lj, coul):", got)
    assert got[(1, 1)] == pytest.approx(full, rel=1e-12)
    if NEW_SPECIAL:
        assert got[(0.5, 0.5)] == pytest.approx(0.5 * full, rel=1e-12)
        assert got[(0, 1)] == 0.0          # listed (coul weight 1), skipped in the pair loop
        assert got[(0, 0)] == 0.0          # not even in the neighbour list
    else:
        for w in ((0.5, 0.5), (0, 1), (0, 0)):
            assert got[w] == pytest.approx(full, rel=1e-12), w
