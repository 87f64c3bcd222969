"""The bond history (r0, us, break counters) survives the LAMMPS commands
that edit atoms and bonds between runs, or the command stops with an error
that names the reason (issue 10's table, one test per row).

A 48-disc patch with random velocities (no contacts: pair_style zero) is
run until it is stressed and a few bonds have broken. Each test then applies
one command and compares the per-bond energies of compute bond/local (which
calls bond_style mortar's single(), i.e. the law) before and after: a bond
that lost its history would come back stress-free (energy 0 after `run 0`).
"""
import re

import numpy as np
import pytest

import mortar_testlib as mt

NX, NY = 8, 6
RADIUS = 0.5
PATCH_STEPS = 400

COEFF = "bond_coeff      1 kn 100 ks 50 tension 0.8 cohesion 0.5 friction 0.3"


def patch_files():
    pos = mt.hex_lattice(NX, NY, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01)
    vel = mt.random_velocities(len(pos), 0.05, 0.05, seed=7)
    box = ((-3.0, NX + 3.0), (-3.0, NY + 3.0), (-0.5, 0.5))
    return {"p.data": mt.lattice_data(pos, RADIUS, 1.0, bonds, box, velocities=vel,
                                      extra_bonds_per_atom=2)}, len(bonds)


STYLES = f"""
pair_style      zero 2.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
{COEFF}
"""

COMMON = """
fix             1 all nve/sphere disc
fix             2 all enforce2d
timestep        0.01
compute         bl all bond/local engpot dist
compute         pl all property/local batom1 batom2
thermo          100
thermo_style    custom step ebond bonds f_{fix}[1] f_{fix}[2] f_{fix}[6]
thermo_modify   norm no format float %.17g lost/bond ignore
"""


def dump_energies(name):
    """Deck lines that write the per-bond energies of the current state."""
    return (f"dump            E{name} all local 1 {name}.bonds c_pl[1] c_pl[2] c_bl[1] c_bl[2]\n"
            f"dump_modify     E{name} format float %.17g\n"
            "run             0\n"
            f"undump          E{name}\n")


def patch_deck(fix="m", fix_options="log b.log"):
    return (mt.header() + "read_data       p.data\n" + STYLES +
            f"fix             {fix} all mortar {fix_options}\n" + COMMON.format(fix=fix) +
            f"run             {PATCH_STEPS}\n" + dump_energies("before"))


def energies(path):
    """{(id1, id2) sorted: energy} of a bond dump written by dump_energies."""
    snap = mt.parse_dump(path)[-1]
    d = snap["data"]
    return {tuple(sorted((int(a), int(b)))): e for a, b, e in zip(d[:, 0], d[:, 1], d[:, 2])}


def thermo_agrees(run, fix="m"):
    """Thermo `bonds` and f_ID[1] (intact bonds) on every output line that
    has both."""
    blocks = [b for b in run.thermo if f"f_{fix}[1]" in b]
    assert blocks
    for b in blocks:
        assert np.array_equal(b["Bonds"], b[f"f_{fix}[1]"]), (b["Bonds"], b[f"f_{fix}[1]"])


def assert_same_energies(before, after, keys=None):
    keys = set(after) if keys is None else keys
    assert keys, "no bonds to compare"
    for k in keys:
        assert after[k] == pytest.approx(before[k], rel=1e-9, abs=1e-15), k


@pytest.fixture(scope="module")
def patch(tmp_path_factory):
    """The stressed, partly broken patch: a deck prefix that reproduces it
    and the energies and counts it ends with."""
    wd = tmp_path_factory.mktemp("patch")
    files, nbonds = patch_files()
    run = mt.run_lammps(patch_deck(), wd, files=files)
    broken = int(run.last("f_m[2]"))
    before = energies(wd / "before.bonds")
    assert 0 < broken < nbonds // 4, broken
    assert len(before) == nbonds - broken
    assert min(before.values()) > 0.0    # every bond is stressed
    return dict(files=files, nbonds=nbonds, broken=broken, before=before)


def run_after(patch, wd, commands, fix="m", np_=1):
    deck = patch_deck() + commands + dump_energies("after")
    run = mt.run_lammps(deck, wd, files=patch["files"], np_=np_)
    return run, energies(wd / "after.bonds")


def test_delete_bonds_remove_keeps_the_other_bonds(patch, wd):
    # bonds of atoms 1-4 go; LAMMPS moves the owners' last bonds into the
    # freed slots: their history must follow them
    run, after = run_after(patch, wd, "group gone id 1 2 3 4\n"
                                      "delete_bonds gone multi remove\n")
    gone = {k for k in patch["before"] if k[0] <= 4 and k[1] <= 4}
    assert gone and set(after) == set(patch["before"]) - gone
    assert_same_energies(patch["before"], after)
    thermo_agrees(run)


# a column of the odd rows (x = 3.5 in the lattice; moves are < 0.2): their
# lower-ID neighbours lose a bond from the middle of their bond lists, and
# LAMMPS moves the last bond into the freed slot
DELETE_REGION = "region column block 3.3 3.7 INF INF INF INF\n"
DELETED = {12, 28, 44}


def test_delete_atoms_with_bonds_keeps_the_other_bonds(patch, wd):
    run, after = run_after(patch, wd, DELETE_REGION + "delete_atoms region column bond yes\n")
    lost = set(patch["before"]) - set(after)
    assert lost and all(set(k) & DELETED for k in lost)
    assert_same_energies(patch["before"], after)
    thermo_agrees(run)


def test_delete_bonds_undo_restores_the_turned_off_bonds(patch, wd):
    # turned off during a run, then undone: same count, and the bonds carry
    # their old reference length (a fresh bond has energy 0 after `run 0`)
    run, after = run_after(patch, wd, "group off id 10 11 12\n"
                                      "delete_bonds off multi\n"
                                      "run 50\n"
                                      "delete_bonds off multi undo\n")
    assert set(after) == set(patch["before"])
    off = [k for k in after if 10 <= k[0] <= 12 and 10 <= k[1] <= 12]
    assert off and all(after[k] > 0.0 for k in off)
    thermo_agrees(run)
    # while off: counted as intact by both, and as turned off in f_m[6]
    assert 0 < max(run.col("f_m[6]"))


def test_reset_atom_ids_keeps_the_history(patch, wd):
    # deleting atoms leaves gaps in the IDs; reset_atom_ids renumbers all
    run, after = run_after(patch, wd, DELETE_REGION + "delete_atoms region column bond yes\n"
                                      "run 0\nreset_atom_ids\n")
    kept = [e for k, e in patch["before"].items() if not set(k) & DELETED]
    assert sorted(after.values()) == pytest.approx(sorted(kept), rel=1e-9)
    thermo_agrees(run)


def test_fix_mortar_given_again_keeps_the_history(patch, wd):
    run, after = run_after(patch, wd, "fix m all mortar log b2.log\n")
    assert_same_energies(patch["before"], after)
    assert run.last("f_m[2]") == patch["broken"]
    thermo_agrees(run)


def test_unfix_and_new_fix_keep_history_and_counters(patch, wd):
    deck = patch_deck() + "unfix m\nfix n all mortar\n" + \
        "thermo_style custom step ebond bonds f_n[1] f_n[2]\n" + dump_energies("after")
    run = mt.run_lammps(deck, wd, files=patch["files"])
    assert_same_energies(patch["before"], energies(wd / "after.bonds"))
    assert run.last("f_n[2]") == patch["broken"]
    thermo_agrees(run, "n")


def test_read_restart_with_another_fix_id(patch, wd):
    mt.run_lammps(patch_deck() + "write_restart p.restart\n", wd, files=patch["files"])
    deck = (mt.header().replace("atom_style      hybrid sphere bond\n", "") +
            "read_restart    p.restart\ncomm_modify vel yes\n"
            "fix             other all mortar\n" + COMMON.format(fix="other") +
            dump_energies("after"))
    run = mt.run_lammps(deck, wd, name="in.restart", logname="log2.lammps")
    assert_same_energies(patch["before"], energies(wd / "after.bonds"))
    assert run.last("f_other[2]") == patch["broken"]


def test_write_data_read_data_round_trip(patch, wd):
    """write_data writes the MortarHistory section; read into a box of the
    same size with `read_data ... add append fix m NULL MortarHistory` (a
    fix needs a box), the bonds carry on stressed and the counters too."""
    mt.run_lammps(patch_deck() + "fix m all mortar data yes\nwrite_data p2.data\n", wd,
                  files=patch["files"])
    text = mt.without_zero_masses((wd / "p2.data").read_text())
    (wd / "p2.data").write_text(text)
    counters = re.search(r"\nMortarHistory\n\ncounters (\d+) (\d+)(?: \S+)?\n", text)
    assert counters and int(counters[1]) + int(counters[2]) == patch["broken"]
    deck = (mt.header() +
            f"region          box block -3 {NX + 3} -3 {NY + 3} -0.5 0.5\n"
            "create_box      1 box bond/types 1 extra/bond/per/atom 8\n" + STYLES +
            "fix             m all mortar\n"
            "read_data       p2.data add append fix m NULL MortarHistory\n" +
            COMMON.format(fix="m") + dump_energies("after"))
    run = mt.run_lammps(deck, wd, name="in.data", logname="log2.lammps")
    assert_same_energies(patch["before"], energies(wd / "after.bonds"))
    assert run.last("f_m[2]") == patch["broken"]
    assert not [w for w in run.warnings() if "stress-free" in w]


def test_read_data_without_history_warns(patch, wd):
    mt.run_lammps(patch_deck() + "write_data p2.data\n", wd, files=patch["files"])
    text = mt.without_zero_masses((wd / "p2.data").read_text())
    assert "MortarHistory" not in text    # only with `fix ... mortar data yes`
    (wd / "p2.data").write_text(text)
    deck = mt.header() + "bond_style mortar\npair_style zero 2.0\nread_data p2.data\n" + STYLES + "fix m all mortar\n" + \
        COMMON.format(fix="m") + "run 0\n"
    run = mt.run_lammps(deck, wd, name="in.data", logname="log2.lammps")
    assert [w for w in run.warnings() if "start stress-free" in w]


def test_minimize_stops_with_the_reason(patch, wd):
    msg = mt.expect_error(patch_deck() + "minimize 1e-8 1e-8 100 1000\n", wd,
                          files=patch["files"])
    assert "cannot be minimized" in msg and "not the gradient of an energy" in msg


def test_rerun_stops_with_the_reason(patch, wd):
    deck = patch_deck().replace(
        f"run             {PATCH_STEPS}\n",
        "dump d all custom 100 traj.dump id x y vx vy omegaz\n"
        f"run             {PATCH_STEPS}\nundump d\n")
    mt.run_lammps(deck, wd, files=patch["files"])
    msg = mt.expect_error(patch_deck().split("run             ")[0] +
                          "rerun traj.dump dump x y vx vy\n", wd, files=patch["files"])
    assert "cannot be used with rerun" in msg


def two_discs_deck(move, ks=50.0):
    files = {"two.data": mt.data_text([(1, 1, 0.0, 0.0, 0.5, 1.0), (2, 1, 1.0, 0.0, 0.5, 1.0)],
                                      [(1, 1, 1, 2)], box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5)))}
    deck = mt.header() + "read_data two.data\n" + f"""
pair_style      zero 2.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks {ks}
fix             m all mortar
fix             2 all enforce2d
timestep        0.001
thermo_style    custom step ebond
thermo_modify   norm no format float %.17g
run             0
""" + move + "run 0\n"
    return deck, files


def test_displace_atoms_reaches_the_tangential_spring(wd):
    # disc 2 moved by 0.2 across the bond: by displace_atoms between runs,
    # or by fix move over 200 steps; the shear spring sees the same move
    # (closed form: the tangential displacement is asinh(0.2) for a straight
    # move of the centre-to-centre vector from (1, 0) to (1, 0.2))
    deck, files = two_discs_deck("group two id 2\ndisplace_atoms two move 0 0.2 0\n")
    displaced = mt.run_lammps(deck, wd, files=files)
    us = np.arcsinh(0.2)
    stretch = np.hypot(1.0, 0.2) - 1.0
    expected = 0.5 * 100 * stretch ** 2 + 0.5 * 50 * us ** 2
    assert displaced.last("ebond") == pytest.approx(expected, rel=1e-9)
    deck, files = two_discs_deck("group two id 2\nfix mv two move linear 0 1 0\nrun 200\n"
                                 "unfix mv\n")
    moved = mt.run_lammps(deck, wd / "move", files=files)
    assert moved.last("ebond") == pytest.approx(expected, rel=1e-6)


def test_same_pair_bonded_twice_is_an_error(wd):
    files = {"two.data": mt.data_text([(1, 1, 0.0, 0.0, 0.5, 1.0), (2, 1, 1.0, 0.0, 0.5, 1.0)],
                                      [(1, 1, 1, 2), (2, 1, 2, 1)],
                                      box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5)))}
    deck = mt.header() + "read_data two.data\n" + STYLES + "fix m all mortar\n" + \
        COMMON.format(fix="m") + "run 10\n"
    for np_ in (1, 2):
        msg = mt.expect_error(deck, wd / f"np{np_}", np_=np_, files=files)
        assert "atoms 1 and 2 are bonded more than once" in msg


def test_bond_coeff_change_applies_with_run_pre_no(wd):
    # damped bonds cache per-bond constants; a new bond_coeff must reach them
    deck, files = two_discs_deck("group two id 2\ndisplace_atoms two move 0.01 0 0\n")
    deck = deck.replace("bond_coeff      1 kn 100 ks 50.0",
                        "bond_coeff      1 kn 100 ks 50 damp 0.1")
    deck = deck.replace("thermo_style    custom step ebond", "variable fx2 equal fx[2]\n"
                        "thermo_style    custom step ebond v_fx2")
    # `pre no`: no setup, the first step computes with the new coefficients
    # (no integrator: the discs stay where they are)
    deck += "bond_coeff 1 kn 400 ks 50 damp 0.1\nthermo 1\nrun 1 pre no\n"
    run = mt.run_lammps(deck, wd, files=files)
    f = run.col("v_fx2")
    assert f[-2] == pytest.approx(-100 * 0.01, rel=1e-9)
    assert f[-1] == pytest.approx(-400 * 0.01, rel=1e-9)


def test_extract_fix_vector_on_rank_0_alone(wd):
    """python3-lammps on 2 ranks reading f_m's global vector on rank 0 only
    (outside a run) must not hang or abort."""
    files, nbonds = patch_files()
    script = wd / "probe.py"
    script.write_text(f"""
import ctypes
from lammps import lammps
lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
ctypes.CDLL({str(mt.LIB)!r}).mortar_register(lmp.lmp)
lmp.file("in.deck")
if lmp.extract_setting("world_rank") == 0:
    values = [lmp.extract_fix("m", 0, 1, k) for k in range(6)]
    print("VECTOR", *values, flush=True)
lmp.finalize()
""")
    (wd / "in.deck").write_text(patch_deck())
    for name, text in files.items():
        (wd / name).write_text(text)
    import os
    import subprocess
    env = dict(os.environ, **mt.MPI_ENV)
    out = subprocess.run(["mpirun", "-np", "2", "/usr/bin/python3", str(script)], cwd=wd,
                         env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    line = [ln for ln in out.stdout.splitlines() if ln.startswith("VECTOR")][0].split()
    intact, broken = float(line[1]), float(line[2])
    assert broken > 0 and intact + broken == nbonds


def test_short_comm_cutoff_warns_once_per_run(wd):
    # shrink-wrapped box: LAMMPS redoes its comm setup at every reneighbouring
    # and used to repeat its bond-length warning there
    files, _ = patch_files()
    deck = patch_deck().replace(mt.header(), mt.header(boundary="s s p", comm_cutoff=1.05))
    deck = deck.replace("pair_style      zero 2.0", "pair_style      zero 0.5")
    deck += "neigh_modify every 1 delay 0 check no\nrun 300\n"
    run = mt.run_lammps(deck, wd, files=files, check=False)
    ours = [w for w in run.warnings() if "beyond the ghost cutoff" in w]
    stock = [w for w in run.warnings() if "shorter than a bond" in w]
    runs = run.log.count("Loop time")
    assert runs == 3 and len(ours) == runs and len(stock) <= runs, (len(ours), len(stock), runs)


def test_single_agrees_with_compute(patch, wd):
    """compute bond/local (single()) and fix mortar's bond listing report the
    law's state as the force loop computes it: their energies add up to
    thermo ebond, their normal forces agree bond by bond, on 1 and 2 ranks."""
    listing = ("fix             m all mortar log b.log bonds 1\n"
               "compute         blf all bond/local engpot force\n"
               "dump            F all local 1 forces.bonds c_pl[1] c_pl[2] c_blf[1] c_blf[2]\n"
               "dump            L all local 1 listing.bonds f_m_bonds[1] f_m_bonds[2] "
               "f_m_bonds[5] f_m_bonds[6]\n"
               "dump_modify     F format float %.17g\n"
               "dump_modify     L format float %.17g\n"
               "run             0\n")
    for np_ in (1, 2):
        run = mt.run_lammps(patch_deck() + listing, wd / f"np{np_}", files=patch["files"],
                            np_=np_)
        forces = mt.parse_dump(wd / f"np{np_}" / "forces.bonds")[-1]["data"]
        listed = mt.parse_dump(wd / f"np{np_}" / "listing.bonds")[-1]["data"]
        assert forces[:, 2].sum() == pytest.approx(run.last("ebond"), rel=1e-12)
        assert len(forces) == len(listed) == len(patch["before"])
        by_pair = {tuple(sorted(r[:2].astype(int))): r for r in listed}
        for a, b, _, f in forces:
            fn = by_pair[tuple(sorted((int(a), int(b))))][2]
            # bond/local's force is -dE/dr: the normal spring's -fn
            assert f == pytest.approx(-fn, rel=1e-12, abs=1e-15)


def test_mortar_analysis_reads_a_data_file_with_the_history_section(patch, wd):
    mt.run_lammps(patch_deck() + "fix m all mortar data yes\nwrite_data p2.data\n", wd,
                  files=patch["files"])
    from mortar_analysis import datafile
    data = datafile.read_data(wd / "p2.data")
    assert len(data.bonds) == len(patch["before"])
