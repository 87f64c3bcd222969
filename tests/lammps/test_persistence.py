"""A broken bond stays broken, and the per-bond history (r0, us) survives
reneighbouring, a second `run`, write_restart/read_restart; write_data omits
broken bonds.

Two kinds of checks:
* two discs: break by pulling, then push back through r0 into compression
  and stretch again, across reneighbouring every step, a second run and a
  restart: the pair never feels a force again, counts stay put;
* a 30-disc patch with random velocities (no contacts: pair_style zero) in
  which ~12 bonds break in tension and shear over 3000 steps: reneighbouring
  every step, `run 1500; run 1500` and a restart after 1500 steps all give
  the trajectory of the uninterrupted `run 3000` (positions to ~1e-10), the
  same broken bonds (log), the same counters.
"""

import numpy as np
import pytest

import mortar_testlib as mt

# ---------------------------------------------------------------------------
# two discs

R = 0.4
X0 = 1.0

TWO_SETUP = """
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 50 tension 0.05
"""

TWO_COMMON = """
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear 0 0 0
fix             2 all enforce2d
variable        dx equal x[2]-x[1]
variable        fx2 equal fx[2]
variable        fy2 equal fy[2]
timestep        0.01
thermo          1
thermo_style    custom step v_dx v_fx2 v_fy2 ebond bonds f_m[1] f_m[2] f_m[3]
thermo_modify   norm no format float %.17g
"""


def two_files():
    return {"two.data": mt.data_text([(1, 1, 0.0, 0.0, R, 1.0), (2, 1, X0, 0.0, R, 1.0)],
                                     [(1, 1, 1, 2)], box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5)))}


def test_broken_bond_stays_broken(wd):
    # phase 1: pull at 0.01 -> break at kn*(0.0001 n) > 0.05, n = 6
    # phase 2 (reneighbour every step): back through r0 into compression
    # phase 3 (second run command): stretched again; then write_restart
    deck1 = mt.header() + "read_data two.data\n" + TWO_SETUP + \
        "fix m all mortar log b1.log\n" + TWO_COMMON + """
fix             mv2 a2 move linear 0.01 0 0
run             60
neigh_modify    every 1 delay 0 check no
unfix           mv2
fix             mv2 a2 move linear -0.5 0 0
run             100
unfix           mv2
fix             mv2 a2 move linear 1.0 0 0.0
run             100
write_restart   two.restart
write_data      two_after.data
"""
    run1 = mt.run_lammps(deck1, wd, files=two_files())
    step = run1.col("step")
    n_break = int(step[np.argmax(run1.col("f_m[2]") > 0)])
    assert n_break == 6
    after = step >= n_break
    dx = run1.col("v_dx")
    assert dx[after].min() < X0 - 0.3 and dx[after].max() > X0 + 0.05   # passed through r0
    for name in ("v_fx2", "v_fy2", "ebond", "bonds", "f_m[1]"):
        assert np.all(run1.col(name)[after] == 0), name
    assert np.all(run1.col("f_m[2]")[after] == 1)
    assert len(mt.parse_breaklog(wd / "b1.log")) == 1
    header, sections = mt.data_file_counts(wd / "two_after.data")
    assert header.get("bonds", 0) == 0 and len(sections.get("Bonds", [])) == 0

    # phase 4, new process: read_restart, same fix ID, compress and stretch again
    deck2 = mt.header().replace("atom_style      hybrid sphere bond\n", "") + \
        "read_restart two.restart\n" + \
        "comm_modify vel yes\nfix m all mortar log b2.log\n" + TWO_COMMON + """
fix             mv2 a2 move linear -1.0 0 0
run             80
unfix           mv2
fix             mv2 a2 move linear 1.0 0 0
run             80
"""
    run2 = mt.run_lammps(deck2, wd, name="in.restart", logname="log2.lammps")
    dx2 = run2.col("v_dx")
    assert dx2.min() < X0 - 0.2 and dx2.max() > X0 + 0.3
    for name in ("v_fx2", "v_fy2", "ebond", "bonds", "f_m[1]"):
        assert np.all(run2.col(name) == 0), name
    assert np.all(run2.col("f_m[2]") == 1) and np.all(run2.col("f_m[3]") == 1)
    assert len(mt.parse_breaklog(wd / "b2.log")) == 0


def test_write_data_round_trip(wd):
    """write_data after a break: header and Bonds section agree with thermo
    `bonds`; read_data of that file gives a deck that runs with the same count."""
    pos = mt.hex_lattice(4, 3, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01)
    box = ((-3, 7), (-3, 6), (-0.5, 0.5))
    files = {"p.data": mt.lattice_data(pos, 0.45, 1.0, bonds, box)}
    deck = mt.header() + """
read_data       p.data
pair_style      zero 2.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 50 tension 0.02
fix             m all mortar log b.log
fix             2 all enforce2d
group           right id 4 8 12
group           rest subtract all right
fix             mv1 rest move linear 0 0 0
fix             mv2 right move linear 0.02 0 0
timestep        0.01
thermo          10
thermo_style    custom step bonds f_m[1] f_m[2]
run             200
write_data      after.data
"""
    run = mt.run_lammps(deck, wd, files=files)
    nb = int(run.last("bonds"))
    nbroken = int(run.last("f_m[2]"))
    assert nbroken > 0 and nb == len(bonds) - nbroken and nb == run.last("f_m[1]")
    header, sections = mt.data_file_counts(wd / "after.data")
    assert header["bonds"] == nb
    assert len(sections["Bonds"]) == nb
    kept = {tuple(sorted((int(b[2]), int(b[3])))) for b in sections["Bonds"]}
    broken = mt.bond_pairs(mt.parse_breaklog(wd / "b.log"))
    assert len(broken) == nbroken and not (kept & broken)
    assert all(int(b[1]) == 1 for b in sections["Bonds"])   # no type-0 entries
    # the written file reads back (its Bond Coeffs section included)
    deck2 = mt.header() + """
bond_style      mortar
pair_style      zero 2.0
read_data       after.data
special_bonds   lj 1 1 1
fix             m all mortar
fix             2 all enforce2d
thermo_style    custom step bonds f_m[1] f_m[2]
run             0
"""
    text = mt.without_zero_masses((wd / "after.data").read_text())
    run2 = mt.run_lammps(deck2, wd / "reread", files={"after.data": text})
    assert run2.last("bonds") == nb and run2.last("f_m[1]") == nb and run2.last("f_m[2]") == 0


# ---------------------------------------------------------------------------
# 30-disc patch with breaks


NSTEPS = 3000
HALF = 1500


def patch_files():
    pos = mt.hex_lattice(6, 5, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01)
    box = ((-3.0, 9.0), (-3.0, 8.0), (-0.5, 0.5))
    vel = mt.random_velocities(len(pos), 0.05, 0.3, seed=3)
    return {"p.data": mt.lattice_data(pos, 0.45, 1.0, bonds, box, velocities=vel)}, len(bonds)


PATCH_STYLES = """
pair_style      zero 2.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 40 tension 1.2 cohesion 1.0 friction 0.3
"""

PATCH_RUN_SETUP = """
fix             m all mortar log {log}
fix             1 all nve/sphere disc
fix             2 all enforce2d
{neigh}
timestep        0.002
thermo          100
thermo_style    custom step ke ebond bonds f_m[1] f_m[2] f_m[3] f_m[4]
thermo_modify   norm no format float %.17g
"""

FINAL_DUMP = "write_dump all custom final.dump id x y vx vy omegaz modify sort id format float %.17g\n"


def patch_deck(runs, neigh="", log="b.log", tail=""):
    text = mt.header() + "read_data p.data\n" + PATCH_STYLES + \
        PATCH_RUN_SETUP.format(log=log, neigh=neigh)
    for n in runs:
        text += f"run             {n}\n"
    return text + tail + FINAL_DUMP


@pytest.fixture(scope="module")
def reference(tmp_path_factory, lmp_binary):
    wd = tmp_path_factory.mktemp("reference")
    files, nbonds = patch_files()
    run = mt.run_lammps(patch_deck([NSTEPS]), wd, files=files)
    final = mt.dump_by_id(wd / "final.dump")
    recs = mt.parse_breaklog(wd / "b.log")
    # the scenario must have breaks before and after the half-way point
    steps = [r["step"] for r in recs]
    assert any(s < HALF for s in steps) and any(s > HALF for s in steps), steps
    assert {r["mode"] for r in recs} == {"tension", "shear"}
    return dict(run=run, final=final, recs=recs, nbonds=nbonds)


def assert_same_state(final, ref_final):
    for c in ("x", "y", "vx", "vy", "omegaz"):
        scale = max(1.0, float(np.max(np.abs(ref_final[c]))))
        diff = float(np.max(np.abs(final[c] - ref_final[c])))
        assert diff < 1e-10 * scale, f"{c} differs by {diff:.3g}"


def assert_same_breaks(recs, ref_recs):
    key = lambda r: (r["step"], min(r["id1"], r["id2"]), max(r["id1"], r["id2"]), r["mode"])
    assert sorted(map(key, recs)) == sorted(map(key, ref_recs))


def test_reneighbour_every_step(wd, reference):
    files, _ = patch_files()
    run = mt.run_lammps(patch_deck([NSTEPS], neigh="neigh_modify every 1 delay 0 check no\n"
                                   "atom_modify sort 50 0.0"), wd, files=files)
    assert_same_breaks(mt.parse_breaklog(wd / "b.log"), reference["recs"])
    assert_same_state(mt.dump_by_id(wd / "final.dump"), reference["final"])
    for c in ("bonds", "f_m[1]", "f_m[2]", "f_m[3]", "f_m[4]"):
        assert np.array_equal(run.col(c), reference["run"].col(c)), c


def test_second_run_command(wd, reference):
    files, _ = patch_files()
    run = mt.run_lammps(patch_deck([HALF, NSTEPS - HALF]), wd, files=files)
    assert_same_breaks(mt.parse_breaklog(wd / "b.log"), reference["recs"])
    assert_same_state(mt.dump_by_id(wd / "final.dump"), reference["final"])
    assert run.last("f_m[2]") == reference["run"].last("f_m[2]")
    assert run.last("bonds") == reference["run"].last("bonds")


def test_restart_continues_trajectory(wd, reference):
    files, nbonds = patch_files()
    first = mt.run_lammps(patch_deck([HALF], log="b1.log", tail="write_restart half.restart\n"),
                          wd, files=files)
    n_first = len(mt.parse_breaklog(wd / "b1.log"))
    assert 0 < n_first < len(reference["recs"])
    assert first.last("bonds") == nbonds - n_first
    # new process from the restart file: styles and coefficients come from
    # the file, the fix is defined again with the same ID
    deck = mt.header().replace("atom_style      hybrid sphere bond\n", "") + \
        "read_restart    half.restart\ncomm_modify vel yes\n" + \
        PATCH_RUN_SETUP.format(log="b2.log", neigh="") + \
        f"run             {NSTEPS - HALF}\n" + FINAL_DUMP
    second = mt.run_lammps(deck, wd, name="in.second", logname="log2.lammps")
    recs = mt.parse_breaklog(wd / "b1.log") + mt.parse_breaklog(wd / "b2.log")
    assert_same_breaks(recs, reference["recs"])
    ref = reference["run"]
    assert second.col("bonds")[0] == first.last("bonds")
    assert second.last("bonds") == ref.last("bonds")
    assert second.last("f_m[1]") == ref.last("f_m[1]")
    assert second.last("f_m[2]") == ref.last("f_m[2]")      # counters stored in the restart
    assert second.last("f_m[3]") == ref.last("f_m[3]")
    assert second.last("f_m[4]") == ref.last("f_m[4]")
    assert_same_state(mt.dump_by_id(wd / "final.dump"), reference["final"])


def test_setup_does_not_advance_history(wd):
    """Setting up a run (forces at step 0, or again for each `run` command)
    must not add vt*dt to the tangential displacement: with a relative
    tangential velocity but no displacement yet, the first setup sees no
    tangential force, and repeated `run 0` leave the force unchanged."""
    vel = {1: (0.0, -0.01, 0.0), 2: (0.0, 0.01, 0.0)}
    files = {"two.data": mt.data_text([(1, 1, 0.0, 0.0, R, 1.0), (2, 1, X0, 0.0, R, 1.0)],
                                      [(1, 1, 1, 2)], box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5)),
                                      velocities=vel)}
    deck = mt.header() + "read_data two.data\n" + TWO_SETUP + "fix m all mortar\n" + """
fix             1 all nve/sphere disc
fix             2 all enforce2d
compute         pa all property/atom tqz
variable        tq1 equal C_pa[1]
variable        fy2 equal fy[2]
timestep        0.01
thermo_style    custom step v_tq1 v_fy2 ebond
thermo_modify   norm no format float %.17g
run             0
run             0
run             0
run             1
"""
    run = mt.run_lammps(deck, wd, files=files)
    first_setup = run.thermo[0]
    assert first_setup["v_fy2"][0] == 0.0 and first_setup["v_tq1"][0] == 0.0, \
        (first_setup["v_fy2"][0], first_setup["v_tq1"][0])
    assert first_setup["E_bond"][0] == 0.0
    for k in (1, 2, 3):
        assert run.thermo[k]["v_fy2"][0] == 0.0, (k, run.thermo[k]["v_fy2"][0])
    # one real step (no force at step 0, so vt = 0.02 over the step):
    # us = 0.02 dt, force on atom 2 along y = -ks us; the law takes the bond
    # direction at mid-step, which turns the force by O(v dt / r) and changes
    # its y component at O((v dt / r)^2) ~ 1e-8
    assert mt.rel(run.thermo[3]["v_fy2"][-1], -50 * 0.02 * 0.01) < 1e-7, run.thermo[3]["v_fy2"]
