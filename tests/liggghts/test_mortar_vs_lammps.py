"""The mortar model in LIGGGHTS (fix mortar, liggghts-mortar) against the
LAMMPS version (bond_style mortar + create_bonds + fix mortar, lmp-mortar)
on the same bonded patch: same trajectories to round-off, same breaks
(step, pair, mode), same counts and critical time step.

The discs either do not touch (radius 0.45 at spacing 1: bonds only) or
touch (radius 0.5) with frictionless, tangentially undamped contacts, where
the two engines' contact laws coincide (see test_contacts_crosscheck.py for
where they differ). Both engines' forces are summed in different orders, so
"round-off" is a few 1e-13 after thousands of steps.
"""
import numpy as np
import pytest

import lgtest as lg

# c_pv: the virial part of the pressure tensor (xx, yy, xy), to which the
# bonds contribute in both engines
THERMO = ("compute tt all temp\ncompute pv all pressure tt virial\n"
          "thermo_style custom step f_m[1] f_m[2] f_m[3] f_m[4] f_m[5] ke c_pv[1] c_pv[2] "
          "c_pv[4] f_m[7] f_m[8]\n"
          "thermo_modify norm no format float %.17g\nthermo 100\n")


def patch(radius, coeff, seed=7, nx=6, ny=5):
    pts = lg.hex_patch(nx, ny, 1.0)
    rng = np.random.default_rng(seed)
    atoms = [dict(id=k + 1, type=1, x=p[0], y=p[1], r=radius, m=1.0 + 0.2 * rng.uniform(),
                  vx=rng.normal(0, 0.02), vy=rng.normal(0, 0.02), wz=rng.normal(0, 0.05))
             for k, p in enumerate(pts)]
    return lg.Scene(atoms, ((-2.0, -2.0), (nx + 2.0, ny + 2.0)), 0.002,
                    contact=dict(kn=2000.0, kt=500.0, gn=5.0, gt=0.0, mu=0.0), units="lj",
                    coeffs={1: coeff}, bonds=[("all", "all", 1, 0.0, 1.05)],
                    mortar_fix="log breaks.log", skin=0.3)


CASES = {
    "bonds-only-vp-damped": (0.45, "vp 30 vs 17 tension 0.8 cohesion 1.5 friction 0.3 damp 0.05"),
    "bonds-only-kn-undamped": (0.45, "kn 900 ks 300 tension 0.3 cohesion 0.25 friction 0.5"),
    "bonds-and-contacts": (0.5, "vp 30 vs 17 tension 0.6 cohesion 1.0 friction 0.3 damp 0.05"),
}


def run_pair_of_engines(tmp_path, scene, nsteps, np_=1, files=None):
    """Both engines on the scene; with `files` ({name: text} holding one
    data file) both read their atoms and bonds from it."""
    dump_cols = "id x y vx vy omegaz fx fy tqz"
    data_file = next(iter(files)) if files else None
    out = {}
    for eng, writer in (("lammps", lg.lammps_deck), ("liggghts", lg.liggghts_deck)):
        r = lg.run(eng, writer(scene, f"run {nsteps}", dump_every=100, dump_cols=dump_cols,
                               thermo_text=THERMO, data_file=data_file), tmp_path / eng,
                   np_=np_, files=files)
        out[eng] = dict(run=r, frames=lg.dump_frames(tmp_path / eng / "atoms.dump"),
                        breaks=lg.parse_breaklog(tmp_path / eng / "breaks.log"))
    return out


def check_same(out, tol_state=1e-10, tol_force=1e-9):
    A, G = out["lammps"]["frames"], out["liggghts"]["frames"]
    assert sorted(A) == sorted(G)
    for step in A:
        for k in ("x", "y", "vx", "vy", "omegaz"):
            assert np.max(np.abs(A[step][k] - G[step][k])) < tol_state, (step, k)
        for k in ("fx", "fy", "tqz"):
            assert np.max(np.abs(A[step][k] - G[step][k])) < tol_force, (step, k)
    ba, bg = out["lammps"]["breaks"], out["liggghts"]["breaks"]
    assert [(b["step"], b["id1"], b["id2"], b["mode"], b["type"]) for b in ba] == \
        [(b["step"], b["id1"], b["id2"], b["mode"], b["type"]) for b in bg]
    for a, g in zip(ba, bg):
        assert abs(a["fn"] - g["fn"]) <= 1e-8 * max(1.0, abs(a["fn"]))
        assert abs(a["fs"] - g["fs"]) <= 1e-8 * max(1.0, abs(a["fs"]))
        assert abs(a["x"] - g["x"]) < 1e-9 and abs(a["y"] - g["y"]) < 1e-9
    ta, tg = out["lammps"]["run"].blocks[-1], out["liggghts"]["run"].blocks[-1]
    assert np.array_equal(ta[:, :5], tg[:, :5])                # step, intact, broken, t, s
    assert np.allclose(ta[:, 5], tg[:, 5], rtol=1e-12, atol=0)  # dt_crit
    scale = np.abs(ta[:, 7:10]).max()
    assert scale > 0 and np.max(np.abs(ta[:, 7:10] - tg[:, 7:10])) < 1e-9 * scale  # virial
    assert np.allclose(ta[:, 10], tg[:, 10], rtol=1e-9, atol=1e-14)   # dissipated energy
    assert np.array_equal(ta[:, 11], tg[:, 11])                       # inelastic bonds
    return len(ba)


@pytest.mark.parametrize("case", sorted(CASES))
def test_same_as_lammps(tmp_path, case):
    radius, coeff = CASES[case]
    out = run_pair_of_engines(tmp_path, patch(radius, coeff), 3000)
    nbreak = check_same(out)
    assert nbreak >= 2, "the scene should break bonds"
    assert out["liggghts"]["run"].blocks[-1][-1, 1] + nbreak == \
        out["liggghts"]["run"].blocks[0][0, 1]                 # intact + broken = created


# the inelastic laws (bond_coeff gn, knee, crush, gs, yield, bondslip): the same kernel
# behind both adapters, the same history
INELASTIC_CASES = {
    "softening-normal-and-shear": (0.45, "kn 900 ks 300 tension 0.3 gn 1e-4 cohesion 0.25 "
                                         "friction 0.5 gs 2e-4"),
    "crushing-and-shear-softening": (0.45, "kn 900 ks 300 tension 0.3 gn 1e-4 crush 0.1 "
                                           "crushslope 0.2 cohesion 0.25 friction 0.5 gs 2e-4"),
    "bilinear-crushing-and-shear-softening": (0.45, "kn 900 ks 300 tension 0.3 gn 1e-4 knee 0.2 "
                                                    "kneeopen 0.2 crush 0.1 crushslope 0.2 "
                                                    "cohesion 0.25 friction 0.5 gs 2e-4"),
    "steel-and-bondslip-vp-damped": (0.45, "vp 30 vs 17 yield 0.3 harden 0.05 rupture 0.0008 "
                                           "bondslip 0.2 s1 0.0005 s2 0.001 s3 0.003 damp 0.05"),
}


@pytest.mark.parametrize("case", sorted(INELASTIC_CASES))
def test_inelastic_laws_as_in_lammps(tmp_path, case):
    radius, coeff = INELASTIC_CASES[case]
    out = run_pair_of_engines(tmp_path, patch(radius, coeff), 3000)
    nbreak = check_same(out)
    thermo = out["lammps"]["run"].blocks[-1]
    assert thermo[:, 11].max() >= 3, "bonds should leave their elastic range"
    assert thermo[-1, 10] > 0.0 and nbreak >= 1


@pytest.mark.parametrize("radius, coeff", [CASES["bonds-only-vp-damped"],
                                           INELASTIC_CASES["softening-normal-and-shear"]],
                         ids=["bonds-only-vp-damped", "softening-normal-and-shear"])
def test_same_as_lammps_two_ranks(tmp_path, radius, coeff):
    scene = patch(radius, coeff, nx=10, ny=6)
    out = run_pair_of_engines(tmp_path, scene, 2000, np_=2)
    check_same(out)
    assert "2 by 1 by 1 MPI processor grid" in out["liggghts"]["run"].log


def data_file_of(scene, cutoff):
    """The scene as a LAMMPS data file (hybrid sphere bond) with the bonds
    that create_bonds would make (pairs closer than cutoff)."""
    pos = np.array([(a["x"], a["y"]) for a in scene.atoms])
    pairs = lg.mt.neighbour_bonds(pos, cutoff)
    (xlo, ylo), (xhi, yhi) = scene.box
    atoms = [(a["id"], a["type"], a["x"], a["y"], a["r"], a["m"]) for a in scene.atoms]
    bonds = [(k + 1, 1, i + 1, j + 1) for k, (i, j) in enumerate(pairs)]
    return lg.mt.data_text(atoms, bonds, box=((xlo, xhi), (ylo, yhi), (-0.5, 0.5))), len(bonds)


@pytest.mark.parametrize("np_", [1, 2])
def test_bonds_from_a_data_file_as_in_lammps(tmp_path, np_):
    """liggghts-mortar reads the bonds of a LAMMPS data file (atom_style
    hybrid sphere molecular; fix mortar takes them over at setup) and runs
    as lmp-mortar does with the same file."""
    radius, coeff = CASES["bonds-only-vp-damped"]
    scene = patch(radius, coeff, nx=10, ny=6)
    text, nbonds = data_file_of(scene, 1.05)
    out = run_pair_of_engines(tmp_path, scene, 2000, np_=np_, files={"patch.data": text})
    check_same(out)
    assert out["liggghts"]["run"].blocks[0][0, 1] == nbonds
    assert f"{nbonds} bonds of the data file are mortar bonds now" in out["liggghts"]["run"].log
