"""Failure of a mortar bond: tension at exactly Ft, shear at c + mu*max(0,-fn),
the counters f_m[1..4], thermo `bonds`, the breakage log, the local arrays
of `breaks N` and `bonds N`.

The two discs are driven by fix move (prescribed positions and velocities),
so that the elastic forces are known in closed form at every step and the
break step can be predicted exactly by replaying the law in Python.
"""
import math

import numpy as np
import pytest

import mortar_testlib as mt

R = 0.4
X0 = 1.0    # initial (reference) distance


def data(m2=1.0):
    return {"two.data": mt.data_text([(1, 1, 0.0, 0.0, R, 1.0), (2, 1, X0, 0.0, R, m2)],
                                     [(1, 1, 1, 2)], box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5)))}


def deck(coeff, motion2, nsteps, dt, fix_opts="log breaks.log", extra=""):
    return mt.header() + f"""
read_data       two.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 {coeff}
fix             m all mortar {fix_opts}
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear 0 0 0
fix             mv2 a2 move {motion2}
fix             2 all enforce2d
variable        dx equal x[2]-x[1]
variable        dy equal y[2]-y[1]
variable        fx2 equal fx[2]
variable        fy2 equal fy[2]
{extra}
timestep        {dt}
thermo          1
thermo_style    custom step v_dx v_dy v_fx2 v_fy2 ebond bonds f_m[1] f_m[2] f_m[3] f_m[4]
thermo_modify   norm no format float %.17g
run             {nsteps}
"""


def predict_shear(vs, dt, ks, threshold, nmax):
    """Replays the law for atom 2 moving along y at vs (atom 1 fixed, no spin):
    returns (first step n with ks*us > threshold, fs at that step)."""
    us = 0.0
    for n in range(1, nmax + 1):
        dx = X0
        dy = vs * (n * dt)
        r = math.sqrt(dx * dx + dy * dy)
        ty = dx / r
        vt = vs * ty
        us += vt * dt
        if abs(-ks * us) > threshold:
            return n, -ks * us
    raise AssertionError("no break predicted")


def test_tension_break_step_and_records(wd):
    kn, v, dt = 100.0, 1e-3, 0.01
    Ft = 0.1234                      # crossed between steps 123 and 124
    inc = kn * v * dt
    n_pred = next(n for n in range(1, 10000) if kn * (abs(X0 + v * (n * dt)) - X0) > Ft)
    assert n_pred == 124
    extra = ("dump dl all local 50 brk.dump f_m[1] f_m[2] f_m[3] f_m[6] f_m[7] f_m[8]\n"
             "dump db all local 10 bnd.dump f_m_bonds[1] f_m_bonds[2] f_m_bonds[5] f_m_bonds[6]")
    run = mt.run_lammps(deck(f"kn {kn} ks 50 tension {Ft}", f"linear {v} 0 0", 300, dt,
                             fix_opts="log breaks.log breaks 50 bonds 10", extra=extra),
                        wd, files=data())
    step = run.col("step").astype(int)
    broken = run.col("f_m[2]")
    n_break = step[np.argmax(broken > 0)]
    assert n_break == n_pred, (n_break, n_pred)
    before, after = step < n_break, step >= n_break
    # counters
    assert np.all(broken[before] == 0) and np.all(broken[after] == 1)
    assert np.all(run.col("f_m[3]")[after] == 1)
    assert np.all(run.col("f_m[4]") == 0)
    assert np.all(run.col("f_m[1]")[before] == 1) and np.all(run.col("f_m[1]")[after] == 0)
    bonds = run.col("bonds")
    assert np.all(bonds[before] == 1) and np.all(bonds[after] == 0)
    # the force: -kn (r - r0) on atom 2 until the break, nothing from the break step on
    stretch = run.col("v_dx") - X0
    fx2 = run.col("v_fx2")
    assert np.allclose(fx2[before], -kn * stretch[before], rtol=1e-9, atol=1e-14)
    assert np.all(fx2[after] == 0.0)
    assert np.all(run.col("ebond")[after] == 0.0)
    eb = run.col("ebond")[before]
    assert np.allclose(eb, 0.5 * kn * stretch[before] ** 2, rtol=1e-9, atol=1e-16)
    # breakage log
    assert mt.breaklog_header(wd / "breaks.log")
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == 1
    b = recs[0]
    assert b["mode"] == "tension" and b["step"] == n_pred and b["type"] == 1
    assert (b["id1"], b["id2"]) in ((1, 2), (2, 1))
    assert Ft < b["fn"] <= Ft + inc * (1 + 1e-6), (b["fn"], Ft, inc)
    assert abs(b["fs"]) < 1e-12
    xmid = 0.5 * (X0 + v * n_pred * dt)
    assert abs(b["x"] - xmid) < 1e-8 and abs(b["y"]) < 1e-12
    # local array of breaks: the break is listed once, in the window (100, 150]
    snaps = mt.parse_dump(wd / "brk.dump")
    rows = [(s["step"], row) for s in snaps for row in s["data"]]
    assert len(rows) == 1, rows
    s_step, row = rows[0]
    assert s_step == 150
    assert row[0] == n_pred and set(row[1:3]) == {1.0, 2.0} and row[3] == 1
    assert mt.rel(row[4], b["fn"]) < 1e-8
    # local array of intact bonds: fn = kn (r - r0), empty after the break
    for s in mt.parse_dump(wd / "bnd.dump"):
        if s["step"] < n_pred:
            assert s["data"].shape[0] == 1
            fn = s["data"][0, 2]
            assert abs(fn - kn * v * dt * s["step"]) < 1e-9 * max(1.0, abs(fn)) + 1e-15
            assert abs(s["data"][0, 3]) < 1e-15
        else:
            assert s["data"].shape[0] == 0


def test_shear_break_cohesion_only(wd):
    """Atom 2 slides along y: break when |fs| > c (fn > 0 here, so mu plays no part)."""
    kn, ks, vs, dt = 100.0, 40.0, 2e-3, 0.01
    c = 0.1017
    inc = ks * vs * dt
    n_pred, fs_pred = predict_shear(vs, dt, ks, c, 100000)
    run = mt.run_lammps(deck(f"kn {kn} ks {ks} cohesion {c} friction 0.7", f"linear 0 {vs} 0",
                             n_pred + 30, dt), wd, files=data())
    step = run.col("step").astype(int)
    n_break = step[np.argmax(run.col("f_m[2]") > 0)]
    assert n_break == n_pred, (n_break, n_pred)
    after = step >= n_break
    assert np.all(run.col("f_m[4]")[after] == 1)
    assert np.all(run.col("f_m[3]") == 0)
    assert run.col("bonds")[-1] == 0 and run.col("bonds")[0] == 1
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == 1
    b = recs[0]
    assert b["mode"] == "shear" and b["step"] == n_pred
    assert c < abs(b["fs"]) <= c + inc * (1 + 1e-6), (b["fs"], c, inc)
    assert mt.rel(b["fs"], fs_pred) < 1e-6
    assert b["fn"] > 0    # the sliding disc stretches the bond a little


def test_shear_break_with_compression(wd):
    """Constant compression N (fix addforce, ramped in over exactly 4 normal
    periods so that no oscillation is left), then slow shear: the bond fails
    in shear at |fs| = c + mu*N, within one step's increment ks*vs*dt."""
    kn, ks, m2 = 100.0, 40.0, 1.0
    N, c, mu = 0.3, 0.05, 0.6
    omega = math.sqrt(kn / m2)          # atom 1 does not move
    steps_per_period = 200
    dt = (2 * math.pi / omega) / steps_per_period
    n_ramp = 4 * steps_per_period
    vs = 2e-3
    inc = ks * vs * dt
    threshold = c + mu * N
    n_shear = int(1.5 * threshold / ks / (vs * dt))
    text = mt.header() + f"""
read_data       two.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn {kn} ks {ks} cohesion {c} friction {mu}
fix             m all mortar log breaks.log
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear 0 0 0
fix             mv2 a2 move linear NULL 0 0
fix             2 all enforce2d
variable        dx equal x[2]-x[1]
variable        fN equal -{N}*ramp(0,1)
fix             push a2 addforce v_fN 0 0
timestep        {dt}
thermo          1
thermo_style    custom step v_dx ebond bonds f_m[1] f_m[2] f_m[3] f_m[4]
thermo_modify   norm no format float %.17g
run             {n_ramp}
unfix           push
fix             push a2 addforce -{N} 0 0
unfix           mv2
fix             mv2 a2 move linear NULL {vs} 0
run             {n_shear}
"""
    run = mt.run_lammps(text, wd, files=data(m2))
    # end of the ramp: at rest under the static compression N/kn
    ramp = run.thermo[0]
    comp = ramp["v_dx"][-20:] - X0
    assert np.allclose(comp, -N / kn, rtol=2e-3), (comp.min(), comp.max(), -N / kn)
    shear = run.thermo[1]
    assert shear["f_m[2]"][0] == 0 and shear["f_m[2]"][-1] == 1
    assert shear["f_m[4]"][-1] == 1 and shear["f_m[3]"][-1] == 0
    assert shear["Bonds"][-1] == 0
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == 1
    b = recs[0]
    assert b["mode"] == "shear"
    assert mt.rel(-b["fn"], N) < 1e-2, (b["fn"], N)
    # the criterion on the recorded elastic forces, exceeded by at most one increment
    crit = c + mu * max(0.0, -b["fn"])
    assert crit < abs(b["fs"]) <= crit + inc * (1 + 1e-6), (b["fs"], crit, inc)
    assert abs(abs(b["fs"]) - threshold) < inc + mu * 1e-2 * N
    # without friction the bond would have failed at c, far earlier
    us_at_break = (b["step"] - n_ramp) * vs * dt
    assert ks * us_at_break > c + 0.5 * mu * N


def test_tension_wins_over_shear(wd):
    """Both criteria exceeded in the same step: the failure is a tension failure."""
    kn, ks, dt = 100.0, 100.0, 0.01
    # step 1: dx = 0.05, dy = 0.05 -> fn ~ 5 > Ft = 1, |fs| ~ ks*0.05*... > c = 0.01
    run = mt.run_lammps(deck(f"kn {kn} ks {ks} tension 1.0 cohesion 0.01", "linear 5 5 0",
                             3, dt), wd, files=data())
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == 1 and recs[0]["step"] == 1
    assert recs[0]["mode"] == "tension"
    assert abs(recs[0]["fs"]) > 0.01 and recs[0]["fn"] > 1.0
    assert run.col("f_m[3]")[-1] == 1 and run.col("f_m[4]")[-1] == 0


def test_unbreakable_defaults(wd):
    """Without tension/cohesion the bond does not fail under a large stretch and slide."""
    run = mt.run_lammps(deck("kn 100 ks 100", "linear 0.5 0.5 0", 200, 0.01), wd,
                        files=data())
    assert run.col("f_m[2]")[-1] == 0 and run.col("bonds")[-1] == 1
    assert run.col("f_m[1]")[-1] == 1
    assert abs(run.col("v_fx2")[-1]) > 10.0


def test_bond_types_have_their_own_strength(wd):
    """Chain 1-2-3 with bond 1-2 of type 1 (Ft = 1.0) and bond 2-3 of type 2
    (Ft = 0.3, stiffer): pulling disc 3 slowly (disc 2 free, disc 1 held)
    loads both bonds alike; the type-2 bond fails at 0.3, the other one holds."""
    atoms = [(1, 1, 0.0, 0.0, R, 1.0), (2, 1, 1.0, 0.0, R, 1.0), (3, 1, 2.0, 0.0, R, 1.0)]
    files = {"three.data": mt.data_text(atoms, [(1, 1, 1, 2), (2, 2, 2, 3)],
                                        box=((-3.0, 6.0), (-3.0, 3.0), (-0.5, 0.5)),
                                        bond_types=2)}
    text = mt.header() + """
read_data       three.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 40 tension 1.0 damp 0.7
bond_coeff      2 kn 300 ks 40 tension 0.3 damp 0.7
fix             m all mortar log breaks.log bonds 20
group           a1 id 1
group           a2 id 2
group           a3 id 3
fix             mv1 a1 move linear 0 0 0
fix             mv3 a3 move linear 0.002 0 0
fix             1 a2 nve/sphere disc
fix             2 all enforce2d
dump            db all local 20 bnd.dump f_m_bonds[1] f_m_bonds[2] f_m_bonds[5] f_m_bonds[7]
timestep        0.01
thermo          20
thermo_style    custom step bonds f_m[1] f_m[2] f_m[3]
thermo_modify   norm no
run             2000
"""
    run = mt.run_lammps(text, wd, files=files)
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == 1
    b = recs[0]
    assert b["type"] == 2 and {b["id1"], b["id2"]} == {2, 3} and b["mode"] == "tension"
    assert 0.3 < b["fn"] < 0.3 + 300 * 0.002 * 0.01 * 3
    assert run.last("bonds") == 1 and run.last("f_m[1]") == 1
    # the bonds array reports the type of each intact bond and similar forces before the break
    snaps = [s for s in mt.parse_dump(wd / "bnd.dump") if 60 <= s["step"] < b["step"]]
    assert snaps
    for s in snaps:
        types = sorted(s["data"][:, 3].astype(int).tolist())
        assert types == [1, 2]
        fn = s["data"][:, 2]
        assert abs(fn[0] - fn[1]) < 0.2 * abs(fn).max() + 2e-3
    last = mt.parse_dump(wd / "bnd.dump")[-1]
    assert last["data"].shape[0] == 1 and int(last["data"][0, 3]) == 1
