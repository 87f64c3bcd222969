"""The chunked, vectorised force loop of bond_style mortar
(docs/bond_mortar.md, "How the force loop runs").

The loop has two ways of getting a bond's constants: broadcast, when every
bond of a chunk of 256 has one type, and gathered by type otherwise. A
scene whose bonds all have type 1 takes the first way in every chunk; the
same scene with types 1 and 2 alternating along the bond list (both with
the same coefficients) takes the second way in every chunk. Both must give
the same trajectory and the same breaks, across chunk boundaries, with
breaks in many chunks, for kn/ks springs without dashpots and for wave
speeds (per-bond springs) with dashpots.
"""
import numpy as np
import pytest

import mortar_testlib as mt

NX, NY = 36, 28                 # 1008 discs, ~2900 bonds: ~11 chunks
STEPS = 300
COEFFS = {
    "springs": "kn 100 ks 40 tension 0.6 cohesion 0.45 friction 0.5",
    "wave_damped": "vp 12 vs 7 tension 0.35 cohesion 0.25 friction 0.5 damp 0.05",
}


def scene(alternate_types):
    """Data file of a polydisperse hexagonal patch (radii 0.42-0.5, so the
    contact point is not the midpoint) with random velocities and spins."""
    rng = np.random.default_rng(20261213)
    pos = mt.hex_lattice(NX, NY)
    radius = rng.uniform(0.42, 0.5, len(pos))
    mass = np.pi * radius ** 2                       # density 1 per unit area
    bonds = mt.neighbour_bonds(pos, 1.05)
    types = [1 + (b % 2) if alternate_types else 1 for b in range(len(bonds))]
    vel = mt.random_velocities(len(pos), 0.05, 0.1, seed=7, masses=mass)
    box = ((-2.0, NX + 2.0), (-2.0, NY + 2.0), (-0.5, 0.5))
    return mt.lattice_data(pos, radius, mass, bonds, box, velocities=vel, bond_types=types,
                           nbond_types=2, extra_bonds_per_atom=6), bonds, types


def deck(coeff, coeff2=None):
    second = f"bond_coeff      2 {coeff2}" if coeff2 else ""
    return mt.header() + f"""
read_data       lattice.data
pair_style      zero 1.2
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      * {coeff}
{second}
fix             m all mortar log breaks.log dtcheck off
fix             nve all nve/sphere disc
fix             e2d all enforce2d
timestep        0.005
thermo          50
thermo_style    custom step ebond ke bonds f_m[2]
thermo_modify   norm no format float %.17g
run             {STEPS}
write_dump      all custom final.dump id x y vx vy omegaz modify format float %.17g
"""


@pytest.mark.parametrize("variant", sorted(COEFFS))
def test_gathered_constants_match_broadcast(wd, variant):
    runs = {}
    for alternate in (False, True):
        text, bonds, _ = scene(alternate)
        nbonds = len(bonds)
        sub = wd / ("two_types" if alternate else "one_type")
        runs[alternate] = mt.run_lammps(deck(COEFFS[variant]), sub, files={"lattice.data": text})
    one, two = runs[False], runs[True]

    breaks_one = mt.parse_breaklog(one.dir / "breaks.log")
    breaks_two = mt.parse_breaklog(two.dir / "breaks.log")
    # a real test of the break path: many bonds break, spread over the list
    assert 30 <= len(breaks_one) <= nbonds // 2, (len(breaks_one), nbonds)
    first_ids = sorted(min(r["id1"], r["id2"]) for r in breaks_one)
    assert first_ids[-1] - first_ids[0] > 0.6 * NX * NY, "breaks confined to a few chunks"
    # the same bonds break at the same steps, in both modes
    key = lambda r: (r["step"], min(r["id1"], r["id2"]), max(r["id1"], r["id2"]), r["mode"])
    assert sorted(map(key, breaks_one)) == sorted(map(key, breaks_two))
    # types are the only difference in the logs
    assert {r["type"] for r in breaks_one} == {1}
    assert {r["type"] for r in breaks_two} == {1, 2}

    a = mt.dump_by_id(one.dir / "final.dump")
    b = mt.dump_by_id(two.dir / "final.dump")
    for col in ("x", "y", "vx", "vy", "omegaz"):
        scale = max(1.0, float(np.abs(a[col]).max()))
        assert np.abs(a[col] - b[col]).max() <= 1e-12 * scale, col
    ebond_one, ebond_two = one.col("ebond"), two.col("ebond")
    assert np.allclose(ebond_one, ebond_two, rtol=1e-12, atol=0.0)


def test_each_bond_gets_its_own_types_constants(wd):
    """Types 1 and 2 alternate in every chunk; type 2 is unbreakable. Every
    broken bond must be a type-1 bond of the data file (a chunk treated as
    uniform, or constants gathered from the wrong lane, would break type-2
    bonds too)."""
    text, bonds, types = scene(True)
    run = mt.run_lammps(deck(COEFFS["springs"], "kn 100 ks 40 tension inf cohesion inf"), wd,
                        files={"lattice.data": text})
    type_of = {(i + 1, j + 1): t for (i, j), t in zip(bonds, types)}
    broken = mt.parse_breaklog(run.dir / "breaks.log")
    assert len(broken) >= 30, len(broken)
    pairs = [(min(r["id1"], r["id2"]), max(r["id1"], r["id2"])) for r in broken]
    assert all(type_of[p] == 1 for p in pairs), [p for p in pairs if type_of[p] != 1][:5]
    assert {r["type"] for r in broken} == {1}
