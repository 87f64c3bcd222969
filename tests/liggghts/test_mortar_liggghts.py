"""fix mortar inside LIGGGHTS: closed-form checks of the law, the failure
criteria, the outputs (global vector, breakage log, local arrays, energy),
restarts, and 2 MPI ranks, all with liggghts-mortar.

Two discs of mass 1 and radius 0.45 at distance 1 (no contact: the discs do
not touch) make the two-body checks:
  normal mode           omega^2 = kn (1/mi + 1/mj)
  tangential + rotation omega^2 = ks (1/mi + 1/mj + li^2/Ii + lj^2/Ij),
                        li = lj = 1/2, I = m R^2/2 (2D LIGGGHTS: disc inertia)
"""
import math

import numpy as np
import pytest

import lgtest as lg

R = 0.45
CONTACT = dict(kn=1000.0, kt=300.0, gn=0.0, gt=0.0, mu=0.5)


def pair_scene(v1=(0.0, 0.0, 0.0), v2=(0.0, 0.0, 0.0), coeff="kn 100 ks 40", fix="",
               dt=0.001, m=(1.0, 1.0), r=(R, R), dist=1.0, extra=""):
    atoms = [dict(id=1, type=1, x=0.0, y=0.0, r=r[0], m=m[0], vx=v1[0], vy=v1[1], wz=v1[2]),
             dict(id=2, type=1, x=dist, y=0.0, r=r[1], m=m[1], vx=v2[0], vy=v2[1], wz=v2[2])]
    return lg.Scene(atoms, ((-3.0, -3.0), (4.0, 3.0)), dt, contact=CONTACT, units="lj",
                    coeffs={1: coeff}, bonds=[("all", "all", 1, 0.0, 1.5 * dist)],
                    mortar_fix=fix, skin=0.3, extra_liggghts=extra)


THERMO = ("variable dx equal x[2]-x[1]\nvariable dy equal y[2]-y[1]\n"
          "variable w1 equal omegaz[1]\nvariable w2 equal omegaz[2]\n"
          "thermo_style custom step v_dx v_dy v_w1 v_w2 f_m[1] f_m[2] f_m[3] f_m[4] f_m[5] "
          "f_m ke\nthermo_modify norm no format float %.17g\nthermo 1\n")
COL = dict(step=0, dx=1, dy=2, w1=3, w2=4, intact=5, broken=6, tension=7, shear=8, dtcrit=9,
           ebond=10, ke=11)


def run_pair(tmp_path, scene, nsteps, np_=1, thermo=THERMO):
    r = lg.run("liggghts", lg.liggghts_deck(scene, f"run {nsteps}", thermo_text=thermo),
               tmp_path, np_=np_)
    return r, r.blocks[-1]


def period(t, y):
    y = y - y.mean()
    c = [t[k] + (t[k + 1] - t[k]) * y[k] / (y[k] - y[k + 1])
         for k in range(len(y) - 1) if y[k] < 0.0 <= y[k + 1]]
    assert len(c) >= 3, "no oscillation"
    return float(np.mean(np.diff(c)))


# ---------------------------------------------------------------------------

def test_normal_mode_and_energy(tmp_path):
    kn = 100.0
    scene = pair_scene(v2=(0.01, 0.0, 0.0), coeff=f"kn {kn} ks 40", m=(1.0, 2.0))
    r, th = run_pair(tmp_path, scene, 3000)
    t = th[:, COL["step"]] * 0.001
    T = period(t, th[:, COL["dx"]])
    T_exact = 2 * math.pi / math.sqrt(kn * (1.0 + 0.5))
    # velocity Verlet: omega_num = (2/dt) asin(omega dt/2), relative O((omega dt)^2/24)
    assert abs(T - T_exact) < 2e-4 * T_exact, (T, T_exact)
    # undamped: bond energy (f_m scalar) + kinetic energy conserved
    e = th[:, COL["ebond"]] + th[:, COL["ke"]]
    assert np.ptp(e) < 1e-4 * e.mean()
    assert th[0, COL["ebond"]] == 0.0 and th[:, COL["ebond"]].max() > 0.3 * e.mean()
    assert np.all(th[:, COL["intact"]] == 1) and np.all(th[:, COL["broken"]] == 0)
    assert "created 1 bonds of type 1" in r.log


def test_tangential_rotation_mode(tmp_path):
    ks = 40.0
    scene = pair_scene(v1=(0.0, -0.005, 0.0), v2=(0.0, 0.005, 0.0), coeff=f"kn 1000 ks {ks}")
    r, th = run_pair(tmp_path, scene, 3000)
    t = th[:, COL["step"]] * 0.001
    inertia = 0.5 * 1.0 * R * R
    w2 = ks * (2.0 + 2 * 0.25 / inertia)
    T_exact = 2 * math.pi / math.sqrt(w2)
    T = period(t, th[:, COL["w1"]])
    assert abs(T - T_exact) < 5e-3 * T_exact, (T, T_exact)
    # both discs spin alike in this mode (li = lj)
    assert np.allclose(th[:, COL["w1"]], th[:, COL["w2"]], rtol=1e-6, atol=1e-12)


def test_wave_speeds_and_critical_timestep(tmp_path):
    """vp/vs give kn = m Vp^2/r0^2 with m the harmonic mean of the masses;
    f_m[5] is the element bound 2/sqrt(max(omega_n^2, omega_t^2)) with the
    sphere inertia 0.4 m R^2 (one bond: no sharing)."""
    m1, m2, vp, vs = 1.0, 3.0, 20.0, 11.0
    scene = pair_scene(v2=(0.01, 0.0, 0.0), coeff=f"vp {vp} vs {vs}", m=(m1, m2))
    r, th = run_pair(tmp_path, scene, 3000)
    mh = 2 * m1 * m2 / (m1 + m2)
    kn, ks = mh * vp ** 2, mh * vs ** 2          # r0 = 1
    T_exact = 2 * math.pi / math.sqrt(kn * (1 / m1 + 1 / m2))
    T = period(th[:, COL["step"]] * 0.001, th[:, COL["dx"]])
    assert abs(T - T_exact) < 2e-3 * T_exact
    on = kn * (1 / m1 + 1 / m2)
    ot = ks * (1 / m1 + 1 / m2 + 0.25 / (0.4 * m1 * R * R) + 0.25 / (0.4 * m2 * R * R))
    dtc = 2 / math.sqrt(max(on, ot))
    assert abs(th[0, COL["dtcrit"]] - dtc) < 1e-12 * dtc
    assert f"seed eq. (3) Dmin/Vp = {2 * R / vp:.6g}" in r.log


def test_tension_break_exact_step_and_log(tmp_path):
    """Disc 2 pulled away at constant speed u: fn = kn (r - r0) exceeds Ft
    first at the step where kn u t > Ft (displacement of a fix move linear
    atom: u n dt)."""
    kn, Ft, u, dt = 100.0, 0.05, 0.01, 0.001
    extra = ("group a2 id 2\ngroup a1 id 1\nunfix nve\nfix nve a1 nve/sphere\n"
             f"fix mv a2 move linear {u} 0 0\n")
    scene = pair_scene(coeff=f"kn {kn} ks 40 tension {Ft}", fix="log breaks.log breaks 10",
                       extra=extra)
    thermo = THERMO + ("dump brk all local 10 brk.dump f_m[1] f_m[2] f_m[3] f_m[4] f_m[5] "
                       "f_m[6] f_m[7] f_m[8] f_m[9]\n")
    r, th = run_pair(tmp_path, scene, 120, thermo=thermo)
    recs = lg.parse_breaklog(tmp_path / "breaks.log")
    assert len(recs) == 1
    b = recs[0]
    # first step n with kn * u * n * dt > Ft; disc 1 is pulled a little too,
    # so the break comes at that step or within a few steps after it
    n_free = math.floor(Ft / (kn * u * dt)) + 1
    assert n_free <= b["step"] <= n_free + 5, (b, n_free)
    assert b["mode"] == "tension" and (b["id1"], b["id2"], b["type"]) == (1, 2, 1)
    assert b["fn"] > Ft and b["fn"] < Ft + kn * u * dt * 1.01
    assert (tmp_path / "breaks.log").read_text().splitlines()[0] == \
        "# step id1 id2 x y mode fn fs type"
    after = th[th[:, 0] >= b["step"]]
    assert np.all(after[:, COL["intact"]] == 0) and np.all(after[:, COL["broken"]] == 1)
    assert np.all(after[:, COL["tension"]] == 1) and np.all(after[:, COL["shear"]] == 0)
    assert np.all(after[:, COL["ebond"]] == 0.0)
    # dump local of the fix's breaks: the break listed once, in the window
    # after its step, with mode 1
    rows = [(s, d) for s, c, d in lg.parse_dump(tmp_path / "brk.dump") if len(d)]
    assert len(rows) == 1
    s, d = rows[0]
    assert d.shape == (1, 9) and d[0, 0] == b["step"] and d[0, 5] == 1.0
    assert s == 10 * math.ceil(b["step"] / 10)


def test_shear_break_seed_eq4(tmp_path):
    """A bond pressed by fn_el < 0 and sheared: it breaks when
    |fs_el| > c + mu |fn_el| (seed eq. 4), the logged forces satisfy the
    criterion and the step before did not."""
    c, mu = 0.02, 0.5
    extra = ("group a1 id 1\ngroup a2 id 2\nunfix nve\n"
             "fix mv1 a1 move linear 0 0 0\n"
             "fix mv2 a2 move linear -0.01 0.02 0\n")
    scene = pair_scene(coeff=f"kn 100 ks 40 cohesion {c} friction {mu}", fix="log breaks.log",
                       extra=extra)
    r, th = run_pair(tmp_path, scene, 200)
    recs = lg.parse_breaklog(tmp_path / "breaks.log")
    assert len(recs) == 1 and recs[0]["mode"] == "shear"
    b = recs[0]
    assert b["fn"] < 0
    assert abs(b["fs"]) > c + mu * abs(b["fn"])
    # previous step's elastic forces did not satisfy it: reconstruct them
    # (rigid prescribed motion: both grow linearly, one step less)
    n = b["step"]
    fs_prev, fn_prev = b["fs"] * (n - 1) / n, b["fn"] * (n - 1) / n
    assert abs(fs_prev) <= c + mu * abs(fn_prev) + 1e-9
    assert th[-1, COL["shear"]] == 1 and th[-1, COL["tension"]] == 0


def test_bonds_local_array_and_energy_in_pe(tmp_path):
    kn, ks = 100.0, 40.0
    scene = pair_scene(v2=(0.01, 0.003, 0.0), coeff=f"kn {kn} ks {ks}", fix="bonds 5")
    thermo = ("fix_modify m energy yes\ncompute epot all pe\n"
              "thermo_style custom step c_epot f_m\nthermo_modify norm no format float %.17g\n"
              "thermo 5\n"
              "dump bnd all local 5 bnd.dump f_m_bonds[1] f_m_bonds[2] f_m_bonds[3] "
              "f_m_bonds[4] f_m_bonds[5] f_m_bonds[6] f_m_bonds[7]\n"
              "dump a all custom 5 a.dump id x y\ndump_modify a sort id format "
              "\"%d %.17g %.17g\"\n"
              "dump_modify bnd format \"%.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n")
    r = lg.run("liggghts", lg.liggghts_deck(scene, "run 200", thermo_text=thermo), tmp_path)
    th = r.blocks[-1]
    # fix_modify energy yes: pe = the bond energy (no other potential)
    assert np.allclose(th[:, 1], th[:, 2], rtol=1e-12, atol=0)
    assert th[-1, 2] > 0
    atoms = lg.dump_frames(tmp_path / "a.dump")
    for step, cols, d in lg.parse_dump(tmp_path / "bnd.dump"):
        assert d.shape == (1, 7)
        a = atoms[step]
        r_now = math.hypot(a["x"][1] - a["x"][0], a["y"][1] - a["y"][0])
        assert (d[0, 0], d[0, 1], d[0, 6]) == (1, 2, 1)
        assert abs(d[0, 4] - kn * (r_now - 1.0)) < 1e-12
        assert abs(d[0, 2] - 0.5 * (a["x"][0] + a["x"][1])) < 1e-12
        # energy = kn s^2/2 + ks us^2/2 with us = -fs/ks
        e = 0.5 * kn * (r_now - 1) ** 2 + 0.5 * d[0, 5] ** 2 / ks
        row = th[th[:, 0] == step]
        assert abs(row[0, 2] - e) < 1e-12 + 1e-9 * e


def lattice_scene(nx, ny, fix="", coeff="kn 200 ks 80 tension 0.6 cohesion 1.2 friction 0.3",
                  drift=0.0, seed=11, box=None):
    pts = lg.hex_patch(nx, ny, 1.0)
    rng = np.random.default_rng(seed)
    atoms = [dict(id=k + 1, type=1, x=p[0], y=p[1], r=0.45, m=1.0 + 0.3 * rng.uniform(),
                  vx=drift + rng.normal(0, 0.03), vy=rng.normal(0, 0.03),
                  wz=rng.normal(0, 0.05)) for k, p in enumerate(pts)]
    return lg.Scene(atoms, box or ((-2.0, -2.0), (nx + 14.0, ny + 2.0)), 0.002,
                    contact=dict(kn=1000.0, kt=300.0, gn=2.0, gt=0.0, mu=0.4), units="lj",
                    coeffs={1: coeff}, bonds=[("all", "all", 1, 0.0, 1.05)], mortar_fix=fix,
                    skin=0.3)


LAT_THERMO = ("thermo_style custom step f_m[1] f_m[2] f_m[3] f_m[4] f_m[5] f_m ke\n"
              "thermo_modify norm no format float %.17g\nthermo 100\n")


def test_restart_continues_identically(tmp_path):
    """run 1000 + write_restart + (new LIGGGHTS) read_restart, the same fix
    ID again, run 1000 == run 2000 in one go: same atoms, same bonds (r0, us
    restored), same break counts."""
    scene = lattice_scene(6, 5, fix="log breaks.log")
    dump = ("dump d all custom 1000 atoms.dump id x y vx vy omegaz\n"
            "dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g\" sort id\n")
    ref = lg.run("liggghts", lg.liggghts_deck(scene, "run 2000", thermo_text=LAT_THERMO + dump),
                 tmp_path / "ref")
    part1 = lg.liggghts_deck(scene, "run 1000\nwrite_restart state.restart",
                             thermo_text=LAT_THERMO)
    lg.run("liggghts", part1, tmp_path / "rst")
    part2 = f"""units lj
dimension 2
atom_style sphere
atom_modify map array
newton off
communicate single vel yes
read_restart state.restart
fix p1 all property/global kn peratomtypepair 1 1000.0
fix p2 all property/global kt peratomtypepair 1 300.0
fix p3 all property/global gamman peratomtypepair 1 2.0
fix p4 all property/global gammat peratomtypepair 1 0.0
fix p5 all property/global coefficientFriction peratomtypepair 1 0.4
pair_style gran model hooke/stiffness tangential history tangential_damping off
pair_coeff * *
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix m all mortar bondtypes 1 log breaks2.log
fix nve all nve/sphere
fix e2d all enforce2d
timestep 0.002
{LAT_THERMO}{dump}run 1000
"""
    r2 = lg.run("liggghts", part2, tmp_path / "rst", name="in.part2", logname="log2.txt")
    assert "Resetting per-atom state of Fix MORTAR_HISTORY Style MORTAR_HISTORY" in r2.log
    a = lg.dump_frames(tmp_path / "ref" / "atoms.dump")[2000]
    b = lg.dump_frames(tmp_path / "rst" / "atoms.dump")[2000]
    for k in ("x", "y", "vx", "vy", "omegaz"):
        assert np.max(np.abs(a[k] - b[k])) < 1e-12, k
    # counts after the restart include the breaks before it
    assert np.array_equal(ref.blocks[-1][-1, 1:5], r2.blocks[-1][-1, 1:5])
    assert ref.blocks[-1][-1, 2] > 0, "the scene should break some bonds"
    breaks = lg.parse_breaklog(tmp_path / "ref" / "breaks.log")
    later = [x for x in breaks if x["step"] > 1000]
    assert [(x["step"], x["id1"], x["id2"]) for x in later] == \
        [(x["step"], x["id1"], x["id2"]) for x in lg.parse_breaklog(tmp_path / "rst" /
                                                                     "breaks2.log")]


def test_unfix_and_new_fix_keep_the_bonds(tmp_path):
    """run 1000, `unfix m`, `fix m all mortar` again (coefficients given
    again), run 1000 == run 2000 in one go: the bonds and the break counts
    live in fix MORTAR_HISTORY, not in fix m."""
    scene = lattice_scene(6, 5, fix="log breaks.log")
    coeff = "kn 200 ks 80 tension 0.6 cohesion 1.2 friction 0.3"
    dump = ("dump d all custom 1000 atoms.dump id x y vx vy omegaz\n"
            "dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g\" sort id\n")
    ref = lg.run("liggghts", lg.liggghts_deck(scene, "run 2000", thermo_text=LAT_THERMO + dump),
                 tmp_path / "ref")
    again = (f"run 1000\nunfix m\nfix m all mortar bondtypes 1 log breaks2.log\n"
             f"fix_modify m bond_coeff 1 {coeff}\n{LAT_THERMO}run 1000")
    r2 = lg.run("liggghts", lg.liggghts_deck(scene, again, thermo_text=LAT_THERMO + dump),
                tmp_path / "again")
    a = lg.dump_frames(tmp_path / "ref" / "atoms.dump")[2000]
    b = lg.dump_frames(tmp_path / "again" / "atoms.dump")[2000]
    for k in ("x", "y", "vx", "vy", "omegaz"):
        assert np.max(np.abs(a[k] - b[k])) < 1e-12, k
    assert np.array_equal(ref.blocks[-1][-1, 1:5], r2.blocks[-1][-1, 1:5])
    assert ref.blocks[-1][-1, 2] > 0, "the scene should break some bonds"


def test_two_ranks_match_one_with_migration(tmp_path):
    """A bonded patch drifting across the middle of the box: on 2 ranks its
    atoms and bonds migrate from one sub-domain to the other; the run is
    the same as on 1 rank (round-off) and breaks the same bonds."""
    scene = lattice_scene(6, 5, fix="log breaks.log", drift=3.0, box=((-2.0, -2.0), (30.0, 7.0)))
    dump = ("dump d all custom 500 atoms.dump id x y vx vy omegaz\n"
            "dump_modify d format \"%d %.17g %.17g %.17g %.17g %.17g\" sort id\n")
    runs = {}
    for n in (1, 2):
        runs[n] = lg.run("liggghts", lg.liggghts_deck(scene, "run 3000",
                                                      thermo_text=LAT_THERMO + dump),
                         tmp_path / f"np{n}", np_=n)
    a = lg.dump_frames(tmp_path / "np1" / "atoms.dump")
    b = lg.dump_frames(tmp_path / "np2" / "atoms.dump")
    # every disc crossed the sub-domain boundary x = 14
    assert a[0]["x"].max() < 14.0 < a[3000]["x"].min()
    for step in a:
        for k in ("x", "y", "vx", "vy"):
            assert np.max(np.abs(a[step][k] - b[step][k])) < 1e-9, (step, k)
    assert np.array_equal(runs[1].blocks[-1][:, 1:5], runs[2].blocks[-1][:, 1:5])
    la = lg.parse_breaklog(tmp_path / "np1" / "breaks.log")
    lb = lg.parse_breaklog(tmp_path / "np2" / "breaks.log")
    assert len(la) > 0
    assert [(x["step"], x["id1"], x["id2"], x["mode"]) for x in la] == \
        [(x["step"], x["id1"], x["id2"], x["mode"]) for x in lb]
    assert "2 by 1 by 1 MPI processor grid" in runs[2].log


# ---------------------------------------------------------------------------
# bad input: clear LIGGGHTS errors

ERRORS = [
    ("fix m all mortar bogus 1", "unknown keyword 'bogus'"),
    ("fix m all mortar dtcheck maybe", "dtcheck must be warn, error or off"),
    ("fix m all mortar breaks 0", "breaks needs a positive number of steps"),
    ("fix m all mortar bondtypes 0", "bondtypes must be an integer"),
    ("group a1 id 1\nfix m a1 mortar", "the group must be 'all'"),
    ("fix m all mortar\nfix_modify m bond_coeff 1 kn -5 ks 3", "kn must be a finite number > 0"),
    ("fix m all mortar\nfix_modify m bond_coeff 1 kn 5", "kn and ks must be given together"),
    ("fix m all mortar\nfix_modify m bond_coeff 1 kn 5 ks 3 vp 1 vs 1",
     "either 'kn K ks K' or 'vp V vs V'"),
    ("fix m all mortar\nfix_modify m bond_coeff 1 tension 3", "a stiffness pair is required"),
    ("fix m all mortar\nfix_modify m bond_coeff 1 kn 5 ks 3 tension -1",
     "tension must be >= 0 or inf"),
    ("fix m all mortar\nfix_modify m bond_coeff 1 kn 5 ks 3 damp x", "must be a number"),
    ("fix m all mortar\nfix_modify m bond_coeff 2 kn 5 ks 3", "not in 1..1"),
    ("fix m all mortar bondtypes 2\nfix_modify m bond_coeff 1*3 kn 5 ks 3", "not in 1..2"),
    ("fix m all mortar bondtypes 2\nfix_modify m bond_coeff * kn 5 ks 3\n"
     "fix_modify m create_bonds many all all 2 0 1.5\nfix_modify m bond_coeff 2* kn 5 ks 3 "
     "vp 1 vs 1", "not both"),
    ("fix m all mortar\nfix_modify m bond_coeff 1 kn 5 ks 3 stiff 2", "unknown keyword 'stiff'"),
    ("fix m all mortar\nfix_modify m bond_coeff 1 kn 1000 kn 5 ks 3", "keyword 'kn' is given twice"),
    ("fix m all mortar\nfix_modify m create_bonds many all nogroup 1 0 1",
     "no group 'nogroup'"),
    ("fix m all mortar\nfix_modify m create_bonds many all all 3 0 1",
     "bond type must be in 1..1"),
    ("fix m all mortar\nfix_modify m create_bonds many all all 1 1.0 0.5",
     "need 0 <= rmin < rmax"),
    ("fix m all mortar\nfix_modify m create_bonds all all 1 0 1.5", "expected 'create_bonds many"),
    ("fix m all mortar\nfix_modify m colour red", "unknown keyword 'colour'"),
    ("fix m all mortar\nrun 1", "no coefficients for bond type(s) 1"),
    ("fix m all mortar\nfix n all mortar", "fix mortar is already defined"),
    ("fix m all mortar dtcheck error\nfix_modify m bond_coeff 1 kn 1e9 ks 1\n"
     "fix_modify m create_bonds many all all 1 0 1.5\nrun 1", "exceeds the critical time step"),
]


@pytest.mark.parametrize("commands,expected", ERRORS, ids=[e[1][:30] for e in ERRORS])
def test_bad_input_errors(tmp_path, commands, expected):
    deck = f"""units lj
dimension 2
atom_style sphere
atom_modify map array
boundary f f p
newton off
communicate single vel yes
region box block -3 4 -3 3 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1 0 0 units box
set atom * diameter 0.9 mass 1.0
fix p1 all property/global kn peratomtypepair 1 1000
fix p2 all property/global kt peratomtypepair 1 300
fix p3 all property/global gamman peratomtypepair 1 0
fix p4 all property/global gammat peratomtypepair 1 0
fix p5 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hooke/stiffness tangential history
pair_coeff * *
fix nve all nve/sphere
timestep 0.01
{commands}
"""
    msg = lg.expect_error("liggghts", deck, tmp_path)
    assert expected in msg, msg


@pytest.mark.parametrize("setting,expected", [
    ("3d", "is 2D only"),
    ("nomap", "requires an atom map"),
    ("novel", "requires ghost velocities"),
])
def test_context_errors(tmp_path, setting, expected):
    dim = "dimension 3" if setting == "3d" else "dimension 2"
    amap = "" if setting == "nomap" else "atom_modify map array"
    vel = "communicate single vel no" if setting == "novel" else "communicate single vel yes"
    # pair gran stops first without ghost velocities: that case has no pair style
    contacts = "" if setting == "novel" else """fix p1 all property/global kn peratomtypepair 1 1000
fix p2 all property/global kt peratomtypepair 1 300
fix p3 all property/global gamman peratomtypepair 1 0
fix p4 all property/global gammat peratomtypepair 1 0
fix p5 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hooke/stiffness tangential history
pair_coeff * *"""
    sort = "atom_modify sort 0 0.0" if setting == "novel" else ""
    deck = f"""units lj
{dim}
atom_style sphere
{amap}
{sort}
boundary f f p
newton off
{vel}
region box block -3 4 -3 3 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1 0 0 units box
set atom * diameter 0.9 mass 1.0
{contacts}
fix m all mortar
fix_modify m bond_coeff 1 kn 5 ks 3
fix_modify m create_bonds many all all 1 0 1.5
fix nve all nve/sphere
timestep 0.01
run 1
"""
    msg = lg.expect_error("liggghts", deck, tmp_path)
    assert expected in msg, msg
