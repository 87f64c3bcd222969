"""Cross-check of the stock contact models without bonds: LAMMPS pair
gran/hooke/history (+ fix wall/gran hooke/history) against LIGGGHTS pair
gran model hooke/stiffness tangential history (+ fix wall/gran ...
primitive), same constants: kn, kt, gamma_n, gamma_t (both multiply the
damping by the effective mass), Coulomb friction mu, 2D discs with disc
inertia.

Method: each engine's trajectory is compared with contact_model.py, a numpy
implementation of that engine's law (read from its source) integrated with
the same velocity Verlet. Agreement to round-off shows that the engines
differ by exactly the documented design differences and nothing else:
  (1) tangential lever arm R (LAMMPS) vs R - delta/2 (LIGGGHTS),
  (2) Coulomb cap with tangential damping,
  (3) LIGGGHTS keeps a separated pair's tangential history until the next
      neighbour-list rebuild.
Then the engines are compared with each other: a head-on collision agrees to
round-off, an oblique one within a difference that scales with the overlap
delta/R, a collapsing pile in its aggregate outcome.
"""
import math

import numpy as np
import pytest

import contact_model as cm
import lgtest as lg

R = 0.005                      # m
RHO = 2500.0                   # kg/m^3 x 1 m (2D: m = rho pi R^2)
M = RHO * math.pi * R * R


def contact(kn, zeta, mu, tdamp=0.0, meff=M / 2):
    gn = 2.0 * zeta * math.sqrt(kn / meff)    # 1/s: F = -m_eff gn vn
    return dict(kn=kn, kt=2.0 / 7.0 * kn, gn=gn, gt=tdamp * gn, mu=mu)


def run_both(tmp_path, scene, nsteps, every):
    out = {}
    for eng, writer in (("lammps", lg.lammps_deck), ("liggghts", lg.liggghts_deck)):
        lg.run(eng, writer(scene, f"run {nsteps}", dump_every=every), tmp_path / eng)
        out[eng] = lg.dump_frames(tmp_path / eng / "atoms.dump")
    return out


def deviation(frames, ref, scale_x, scale_w):
    """max over frames and atoms of |position|/scale_x, |velocity|, |omega|*scale_w
    differences (all in velocity-like or dimensionless units)."""
    worst = 0.0
    for step, e in frames.items():
        X, V, W = ref[step]
        worst = max(worst,
                    np.max(np.abs(e["x"] - X[:, 0])) / scale_x,
                    np.max(np.abs(e["y"] - X[:, 1])) / scale_x,
                    np.max(np.abs(e["vx"] - V[:, 0])),
                    np.max(np.abs(e["vy"] - V[:, 1])),
                    np.max(np.abs(e["omegaz"] - W)) * scale_w)
    return worst


def collision(b, kn, zeta=0.215, mu=0.3, tdamp=0.0, v=0.5):
    """Two equal discs approaching at +-v along x, impact parameter b*R."""
    c = contact(kn, zeta, mu, tdamp)
    tc = math.pi / math.sqrt(kn / (M / 2) * (1 - zeta ** 2))
    dt = tc / 50
    atoms = [dict(id=1, type=1, x=-1.5 * R, y=0.0, r=R, m=M, vx=v, vy=0.0, wz=0.0),
             dict(id=2, type=1, x=1.5 * R, y=b * R, r=R, m=M, vx=-v, vy=0.0, wz=0.0)]
    nsteps = int((R / v + 2 * tc) / dt)
    return atoms, c, dt, nsteps, tc


# ---------------------------------------------------------------------------

def test_head_on_collision_identical(tmp_path):
    # restitution e = exp(-zeta pi / sqrt(1 - zeta^2)) = 0.5 for zeta = 0.215
    atoms, c, dt, nsteps, tc = collision(0.0, 1e5)
    out = run_both(tmp_path, lg.Scene(atoms, ((-0.1, -0.1), (0.1, 0.1)), dt, contact=c),
                   nsteps, 10)
    last = max(out["lammps"])
    a, g = out["lammps"][last], out["liggghts"][last]
    e_lmp = -a["vx"][0] / 0.5
    e_lig = -g["vx"][0] / 0.5
    e_closed = math.exp(-0.215 * math.pi / math.sqrt(1 - 0.215 ** 2))
    # same law and arithmetic up to the order of operations
    assert abs(e_lmp - e_lig) < 1e-13
    for step in out["lammps"]:
        assert np.allclose(out["lammps"][step]["x"], out["liggghts"][step]["x"], rtol=0,
                           atol=1e-15)
    # time discretisation (dt = tc/50) and the attractive end of the dashpot
    # contact: within 3 % of the continuous-time value
    assert abs(e_lig - e_closed) < 0.03 * e_closed, (e_lig, e_closed)
    assert np.all(g["omegaz"] == 0.0) and np.all(g["vy"] == 0.0)


@pytest.mark.parametrize("b,tdamp", [(0.5, 0.0), (0.9, 0.0), (0.5, 0.5)])
def test_oblique_collision_matches_each_engines_law(tmp_path, b, tdamp):
    atoms, c, dt, nsteps, tc = collision(b, 1e5, tdamp=tdamp)
    out = run_both(tmp_path, lg.Scene(atoms, ((-0.1, -0.1), (0.1, 0.1)), dt, contact=c),
                   nsteps, 5)
    for eng in ("lammps", "liggghts"):
        ref = cm.simulate(eng, atoms, c, dt, nsteps, every=5)
        dev = deviation(out[eng], ref, R, R)
        assert dev < 1e-12, (eng, dev)
    last = max(out["lammps"])
    wl, wg = out["lammps"][last]["omegaz"][0], out["liggghts"][last]["omegaz"][0]
    assert abs(wl) > 10.0 and abs(wg) > 10.0       # friction did spin the discs
    assert abs(wl - wg) > 1e-3 * abs(wl)            # the engines do differ (lever arm)


def test_oblique_difference_scales_with_overlap(tmp_path):
    """With gt = 0 the only difference is the lever arm R vs R - delta/2: the
    relative difference of the final spin is O(delta_max/R), so a 100 times
    stiffer contact (10 times less overlap) gives a 10 times smaller one."""
    rel = {}
    for kn in (1e5, 1e7):
        atoms, c, dt, nsteps, tc = collision(0.5, kn)
        out = run_both(tmp_path / f"kn{kn:g}",
                       lg.Scene(atoms, ((-0.1, -0.1), (0.1, 0.1)), dt, contact=c), nsteps,
                       nsteps)
        last = max(out["lammps"])
        wl, wg = out["lammps"][last]["omegaz"][0], out["liggghts"][last]["omegaz"][0]
        delta_max = 1.0 * math.sqrt((M / 2) / kn)   # relative speed 1 m/s, normal part 1
        rel[kn] = (abs(wl - wg) / abs(wl), delta_max / R)
    for kn, (r, d) in rel.items():
        assert r < d, (kn, r, d)                   # bounded by delta_max/R
    ratio = rel[1e5][0] / rel[1e7][0]
    assert 7.0 < ratio < 14.0, rel                 # ~ sqrt(100) = 10


def pile(seed=3, rows=5, cols=2):
    rng = np.random.default_rng(seed)
    atoms = []
    for row in range(rows):
        for col in range(cols):
            atoms.append(dict(id=len(atoms) + 1, type=1,
                              x=(col - 0.5 * (cols - 1)) * 2.02 * R + rng.normal(0, 0.02 * R),
                              y=1.01 * R + row * 2.02 * R,
                              r=R * (1 + 0.02 * rng.uniform(-1, 1)), m=M, vx=0.0, vy=0.0,
                              wz=0.0))
    return atoms


def pile_setup():
    """Contacts, step, length, discs and skin of the collapsing-pile scene."""
    kn = 1e5
    dt = math.pi / math.sqrt(kn / (M / 2)) / 40
    return contact(kn, 0.3, 0.4), dt, 1900, pile(), 0.2 * R


def test_pile_collapse(tmp_path):
    """A square-stacked column of 10 discs (unstable) collapses under gravity
    onto a floor: many contacts open and close. Each engine follows its own
    law to round-off for the whole collapse (the LIGGGHTS model includes its
    neighbour-list rebuilds); the two piles end up alike."""
    c, dt, nsteps, atoms, skin = pile_setup()
    scene = lg.Scene(atoms, ((-0.1, -0.01), (0.1, 0.2)), dt, contact=c, gravity=9.81,
                     floor=0.0, skin=skin)
    out = run_both(tmp_path, scene, nsteps, 20)
    refs = {}
    for eng in ("lammps", "liggghts"):
        refs[eng] = cm.simulate(eng, atoms, c, dt, nsteps, every=20, floor=0.0, gravity=9.81,
                                skin=skin)
        dev = deviation(out[eng], refs[eng], R, R)
        assert dev < 1e-9, (eng, dev)
    # with LAMMPS's history rule the LIGGGHTS run would not match its model:
    # the stale-history rule (3) is exercised by this scene
    wrong = cm.simulate("lammps", atoms, c, dt, nsteps, every=20, floor=0.0, gravity=9.81)
    assert deviation(out["liggghts"], wrong, R, R) > 1e-6
    # the engines' difference is the models' difference, frame by frame
    for step in out["lammps"]:
        d_eng = out["lammps"][step]["x"] - out["liggghts"][step]["x"]
        d_ref = refs["lammps"][step][0][:, 0] - refs["liggghts"][step][0][:, 0]
        assert np.max(np.abs(d_eng - d_ref)) < 1e-9 * R
    # aggregate outcome: the column has collapsed (centre of mass lower by
    # > 20 %) in both, to the same height within 3 %
    last = max(out["lammps"])
    y0 = np.mean([a["y"] for a in atoms])
    ycm = {eng: out[eng][last]["y"].mean() for eng in out}
    assert ycm["lammps"] < 0.8 * y0 and ycm["liggghts"] < 0.8 * y0
    if not cm.WALL_CONTACT_RADIUS:
        assert abs(ycm["lammps"] - ycm["liggghts"]) < 0.03 * ycm["lammps"], ycm
    else:
        # LAMMPS 4Feb2025's wall spring kt sqrt(delta R) is almost no
        # friction at these overlaps: its pile spreads lower.  The LAMMPS
        # model with the 29Sep2021 wall law lands where LIGGGHTS does
        old = cm.simulate("lammps", atoms, c, dt, nsteps, every=20, floor=0.0, gravity=9.81,
                          skin=skin, wall_contact_radius=False)
        y_old = old[last][0][:, 1].mean()
        print(f"pile height: LAMMPS 4Feb2025 {ycm['lammps']:.5g}, LIGGGHTS {ycm['liggghts']:.5g}, "
              f"LAMMPS law with the 29Sep2021 wall {y_old:.5g}")
        assert ycm["lammps"] < ycm["liggghts"]
        assert abs(y_old - ycm["liggghts"]) < 0.03 * y_old, (y_old, ycm)


def test_fix_mortar_drops_the_history_of_separated_pairs(tmp_path):
    """The collapsing pile again, in LIGGGHTS with a fix mortar (no bonds):
    the fix zeroes the tangential history of every pair that no longer
    overlaps, LAMMPS's rule (3), so that pieces of a broken specimen that part
    and touch again do not resume a stale spring. The run then follows the
    LIGGGHTS law with that rule to round-off, and not the plain LIGGGHTS law
    (the scene exercises the rule)."""
    c, dt, nsteps, atoms, skin = pile_setup()
    scene = lg.Scene(atoms, ((-0.1, -0.01), (0.1, 0.2)), dt, contact=c, gravity=9.81,
                     floor=0.0, skin=skin, coeffs={1: "kn 1 ks 1"}, bonds=[])
    lg.run("liggghts", lg.liggghts_deck(scene, f"run {nsteps}", dump_every=20),
           tmp_path / "liggghts")
    frames = lg.dump_frames(tmp_path / "liggghts" / "atoms.dump")
    dropped = cm.simulate("liggghts", atoms, c, dt, nsteps, every=20, floor=0.0, gravity=9.81,
                          skin=skin, drop_separated=True)
    assert deviation(frames, dropped, R, R) < 1e-9
    stale = cm.simulate("liggghts", atoms, c, dt, nsteps, every=20, floor=0.0, gravity=9.81,
                        skin=skin)
    assert deviation(frames, stale, R, R) > 1e-6
