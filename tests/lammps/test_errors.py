"""Bad input stops LAMMPS with an ERROR that names the problem.

Each case changes one thing in a valid two-disc deck (checked to run) and
asserts a distinctive part of the message of src_extension/lammps/*.cpp.
"""
import pytest

import mortar_testlib as mt

FIELDS = dict(
    dimension="2",
    atom_style="hybrid sphere bond",
    newton="on",
    comm="comm_modify     vel yes",
    data="two.data",
    coeff="kn 100 ks 40",
    bond_style="mortar",
    fix="fix             m all mortar",
    fix_extra="",
    integrate="fix             1 all nve/sphere disc\nfix             2 all enforce2d",
    dt="0.001",
    pre_bond="",
)

TEMPLATE = """
units           lj
dimension       {dimension}
atom_style      {atom_style}
atom_modify     map array
boundary        f f p
newton          {newton}
{comm}
read_data       {data}
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
{pre_bond}
bond_style      {bond_style}
bond_coeff      1 {coeff}
{fix}
{fix_extra}
{integrate}
timestep        {dt}
thermo_style    custom step ebond bonds
run             10
"""


def files(x2=1.0):
    return {
        "two.data": mt.data_text([(1, 1, 0.0, 0.0, 0.4, 1.0), (2, 1, x2, 0.0, 0.4, 1.0)],
                                 [(1, 1, 1, 2)], box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5))),
        # atom_style bond: id molecule type x y z
        "bond.data": "\n".join([
            "LAMMPS data file (atom_style bond)", "", "2 atoms", "1 bonds", "1 atom types",
            "1 bond types", "", "-3 4 xlo xhi", "-3 3 ylo yhi", "-0.5 0.5 zlo zhi", "",
            "Masses", "", "1 1.0", "", "Atoms # bond", "", "1 1 1 0.0 0.0 0.0",
            "2 1 1 1.0 0.0 0.0", "", "Bonds", "", "1 1 1 2", ""]),
        # atom_style sphere: id type diameter density x y z
        "sphere.data": "\n".join([
            "LAMMPS data file (atom_style sphere)", "", "2 atoms", "1 atom types", "",
            "-3 4 xlo xhi", "-3 3 ylo yhi", "-0.5 0.5 zlo zhi", "", "Atoms # sphere", "",
            "1 1 0.8 1.0 0.0 0.0 0.0", "2 1 0.8 1.0 1.0 0.0 0.0", ""]),
    }


def deck(**kw):
    f = dict(FIELDS)
    f.update(kw)
    return TEMPLATE.format(**f)


def test_valid_deck_runs(wd):
    run = mt.run_lammps(deck(), wd, files=files())
    assert run.last("bonds") == 1 and run.last("ebond") == 0.0


CASES = {
    # bond_coeff
    "ks_missing": (dict(coeff="kn 100"), "kn and ks must be given together"),
    "kn_without_value": (dict(coeff="kn"), "expected 'N keyword value"),
    "vs_missing": (dict(coeff="vp 10"), "vp and vs must be given together"),
    "negative_kn": (dict(coeff="kn -5 ks 40"), "kn must be a finite number > 0"),
    "zero_ks": (dict(coeff="kn 100 ks 0"), "ks must be a finite number > 0"),
    "negative_vp": (dict(coeff="vp -3 vs 2"), "vp must be a finite number > 0"),
    "non_numeric_kn": (dict(coeff="kn abc ks 40"),
                       "value of kn must be a number, got 'abc'"),
    "unknown_keyword": (dict(coeff="kn 100 ks 40 stiffness 3"), "unknown keyword 'stiffness'"),
    "duplicate_keyword": (dict(coeff="kn 1000 kn 5 ks 40"), "keyword 'kn' is given twice"),
    "no_stiffness_pair": (dict(coeff="tension 5 cohesion 2"), "a stiffness pair is required"),
    "both_stiffness_pairs": (dict(coeff="kn 100 ks 40 vp 10 vs 5"), "not both"),
    "negative_tension": (dict(coeff="kn 100 ks 40 tension -1"), "tension must be >= 0 or inf"),
    "negative_cohesion": (dict(coeff="kn 100 ks 40 cohesion -2"), "cohesion must be >= 0 or inf"),
    "non_numeric_tension": (dict(coeff="kn 100 ks 40 tension strong"),
                            "value of tension must be a number, got 'strong'"),
    "negative_friction": (dict(coeff="kn 100 ks 40 friction -0.1"), "friction must be a finite"),
    "negative_damp": (dict(coeff="kn 100 ks 40 damp -0.5"), "damp must be a finite number >= 0"),
    # deck context
    "dimension_3": (dict(dimension="3", integrate="fix             1 all nve/sphere"),
                    "2D only"),
    "newton_bond_off": (dict(newton="on off"), "requires newton_bond on"),
    "no_ghost_velocities": (dict(comm="comm_modify     vel no"), "comm_modify vel yes"),
    "atom_style_bond": (dict(atom_style="bond", data="bond.data",
                             integrate="fix             1 all nve\nfix             2 all enforce2d"),
                        "radius, mass, omega and torque"),
    "atom_style_without_bonds": (dict(atom_style="sphere", data="sphere.data", bond_style="zero",
                                      coeff="", pre_bond="fix m all mortar", fix=""),
                                 "has no bonds"),
    # fix mortar
    "fix_missing": (dict(fix=""), "requires fix mortar"),
    "fix_twice": (dict(fix_extra="fix             m2 all mortar"), "already defined"),
    "fix_group_not_all": (dict(fix="group one id 1\nfix             m one mortar"),
                          "group must be 'all'"),
    "fix_without_bond_style": (dict(bond_style="harmonic", coeff="100 1.0"),
                               "requires bond_style mortar"),
    "bad_dtcheck": (dict(fix="fix             m all mortar dtcheck maybe"),
                    "dtcheck must be warn, error or off"),
    "fix_unknown_keyword": (dict(fix="fix             m all mortar every 10"),
                            "unknown keyword 'every'"),
    "fix_keyword_without_value": (dict(fix="fix             m all mortar log"), "needs a value"),
    "fix_breaks_zero": (dict(fix="fix             m all mortar breaks 0"),
                        "positive number of steps"),
    "dt_above_critical_error": (dict(fix="fix             m all mortar dtcheck error", dt="0.5"),
                                "exceeds the critical time step"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_error_message(wd, name):
    overrides, expected = CASES[name]
    msg = mt.expect_error(deck(**overrides), wd, files=files())
    assert expected in msg, f"expected {expected!r} in: {msg}"


def test_coincident_bonded_particles(wd):
    msg = mt.expect_error(deck(), wd, files=files(x2=0.0))
    assert "coincide" in msg, msg


def test_dt_above_critical_warns_by_default(wd):
    """dtcheck warn (default): a WARNING that names both time steps, the run goes on."""
    run = mt.run_lammps(deck(dt="0.5"), wd, files=files())
    w = [line for line in run.warnings() if "exceeds the critical time step" in line]
    assert w, run.warnings()
    assert "0.5" in w[0]
    assert run.last("bonds") == 1       # the run went on


def test_dtcheck_off_is_silent(wd):
    run = mt.run_lammps(deck(dt="0.5", fix="fix             m all mortar dtcheck off"), wd,
                        files=files())
    assert not [line for line in run.warnings() if "critical time step" in line]
