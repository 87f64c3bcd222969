"""Parallel consistency: a notched, bonded hexagonal patch (236 discs,
bonds from create_bonds many, pair_style gran/hooke/history contacts) pulled
apart in y until a crack runs through it (~150 tension and a few shear
breaks). At 1 and 2 MPI ranks the same bonds break at the same steps, the
counters agree, and the final states agree to round-off. With `balance`
and `fix balance` moving the sub-domain boundary (and so the atoms and
their bond histories between ranks) the result is that of the run without.
"""
import re

import numpy as np
import pytest

import mortar_testlib as mt

NX, NY = 20, 12


def lattice_files(xhi):
    rng = np.random.default_rng(7)
    pos = mt.hex_lattice(NX, NY, 1.0)
    pos += rng.uniform(-0.01, 0.01, pos.shape)
    row = np.round(pos[:, 1] / (np.sqrt(3) / 2)).astype(int)
    keep = ~((row == NY // 2) & (pos[:, 0] < 3.6))      # notch: 4 discs removed
    pos = pos[keep]
    box = ((-1.0, xhi), (-1.0, NY * 0.866 + 1.5), (-0.5, 0.5))
    return {"lat.data": mt.lattice_data(pos, 0.485, 1.0, [], box)}, len(pos)


DECK = mt.header() + """
processors      * 1 1
read_data       lat.data extra/bond/per/atom 8 extra/special/per/atom 16
pair_style      gran/hooke/history 2000 NULL 50 0.5 0.5 1
pair_coeff      * *
special_bonds   lj 0 1 1
bond_style      mortar
bond_coeff      1 kn 1000 ks 400 tension 1.5 cohesion 1.0 friction 0.3 damp 0.1
create_bonds    many all all 1 0.9 1.05
special_bonds   lj 1 1 1
fix             m all mortar log breaks.log
variable        ytop equal bound(all,ymax)-1.0
region          rb block INF INF INF 1.0 INF INF
region          rt block INF INF ${{ytop}} INF INF INF
group           bottom region rb
group           top region rt
group           mobile subtract all bottom top
fix             mvb bottom move linear 0 0 0
fix             mvt top move linear 0 0.05 0
fix             1 mobile nve/sphere disc
fix             2 all enforce2d
velocity        mobile ramp vy 0 0.05 y 1.0 ${{ytop}} sum yes
compute         peb all pe/atom bond
compute         sumpeb all reduce sum c_peb
timestep        0.004
{balance}
thermo          50
thermo_style    custom step ke ebond c_sumpeb bonds f_m[1] f_m[2] f_m[3] f_m[4] f_m[5]
thermo_modify   norm no format float %.17g
run             800
write_dump      all custom final.dump id x y vx vy omegaz modify sort id format float %.17g
"""

BALANCE = ("balance 1.0 shift x 10 1.0\n"
           "fix bal all balance 100 1.0 shift x 10 1.0")


def run_case(wd, nprocs, xhi, balance=""):
    files, natoms = lattice_files(xhi)
    run = mt.run_lammps(DECK.format(balance=balance), wd, np_=nprocs, files=files, timeout=300)
    recs = mt.parse_breaklog(wd / "breaks.log")
    final = mt.dump_by_id(wd / "final.dump")
    assert len(final["id"]) == natoms
    return run, recs, final


def key(r):
    return (r["step"], min(r["id1"], r["id2"]), max(r["id1"], r["id2"]), r["mode"])


def assert_same(a, b, tol=1e-8):
    run_a, recs_a, fin_a = a
    run_b, recs_b, fin_b = b
    assert sorted(map(key, recs_a)) == sorted(map(key, recs_b))
    for c in ("bonds", "f_m[1]", "f_m[2]", "f_m[3]", "f_m[4]"):
        assert np.array_equal(run_a.col(c), run_b.col(c)), c
    for c in ("x", "y", "vx", "vy", "omegaz"):
        scale = max(1.0, float(np.max(np.abs(fin_a[c]))))
        diff = float(np.max(np.abs(fin_a[c] - fin_b[c])))
        assert diff < tol * scale, f"{c} differs by {diff:.3g}"


@pytest.fixture(scope="module")
def serial(tmp_path_factory, lmp_binary):
    res = run_case(tmp_path_factory.mktemp("np1"), 1, 21.0)
    run, recs, _ = res
    nbonds0 = run.col("bonds")[0]
    assert nbonds0 > 600                                     # create_bonds made the network
    modes = [r["mode"] for r in recs]
    assert modes.count("tension") > 50 and modes.count("shear") >= 1, (len(recs), set(modes))
    assert run.last("f_m[2]") == len(recs) == nbonds0 - run.last("bonds")
    assert run.last("f_m[3]") == modes.count("tension")
    assert run.last("f_m[4]") == modes.count("shear")
    return res


def test_two_ranks_same_fracture(tmp_path, serial):
    assert_same(serial, run_case(tmp_path, 2, 21.0))


def test_balance_keeps_history(tmp_path):
    """Wide box: at 2 ranks all atoms start on rank 0; balance moves the cut."""
    plain = run_case(tmp_path / "plain", 2, 40.0)
    balanced = run_case(tmp_path / "bal", 2, 40.0, BALANCE)
    m = re.search(r"initial/final imbalance factor\s*=\s*(\S+)\s+(\S+)", balanced[0].log)
    assert m, "no balance output in the log"
    before, after = float(m.group(1)), float(m.group(2))
    assert before > 1.8 and after < 1.2, (before, after)    # atoms really migrated
    assert_same(plain, balanced)
    serial_wide = run_case(tmp_path / "np1", 1, 40.0)
    assert_same(serial_wide, balanced)


def test_per_atom_energy_sums_to_ebond_two_ranks(tmp_path):
    """compute pe/atom bond summed over atoms equals ebond when bonds cross
    the sub-domain boundary (newton_bond on: the ghost's half comes back by
    reverse communication)."""
    run, _, _ = run_case(tmp_path, 2, 21.0)
    eb, peb = run.col("ebond"), run.col("c_sumpeb")
    worst = float(np.max(np.abs(peb - eb) / np.maximum(np.abs(eb), 1e-30)))
    assert worst < 1e-10, f"sum of pe/atom bond differs from ebond by up to {worst:.3g} (relative)"
