"""Hard cases: each either runs with bounded energy (and finite numbers
throughout) or stops with a diagnostic that says what happened and where;
the tests assert on the message. Numbers in docs/verification.md, section 5.

1. stiffness contrast 1000:1 (steel bonds among heavy discs against mortar
   bonds) in one patch: f_m[5] follows the steel and is below the true Verlet
   limit; at 0.5 f_m[5] the energy is bounded; with dt chosen for the mortar
   alone the run diverges and bond_style mortar stops it naming the bond,
   the step, positions and velocities.
2. size ratio 1:10: a ring of 34 small discs bonded around a disc 10 times
   larger (vp/vs springs, lever arms 10:1), 1 and 2 MPI ranks.
3. a steel projectile at 100 m/s into a bonded concrete plate (SI units):
   energy never above the initial kinetic energy, momentum conserved, the
   plate fractures, the projectile rebounds.
4. most bonds breaking within one step (an exploding lattice whose weak bonds,
   92%, all break at step 1), 1 and 2 ranks; the fragments then fly apart.
   Before 5d5c259 (fix mortar removes broken bonds from their owner's list)
   the 2-rank run stopped at step 529 with "Bond atoms 90 91 missing" for a
   bond broken at step 1; regression test, with
   test_broken_bond_partners_separate_on_two_ranks (one `run` on purpose: at
   a second `run` LAMMPS itself skips bonds already of type 0).
5. dt at 0.9 and 1.1 f_m[5]: in a periodic chain the bound is exact, 0.9 is
   stable and 1.1 diverges (warning at setup, then LAMMPS stops because a
   bond partner left the ghost shell); in a 2D patch the bound is 1.34 times
   below the true limit, so 1.1 runs (with the warning).
6. particles leaving a fixed box: stock "Lost atoms" error; with
   `thermo_modify lost ignore` the rest runs on bit for bit as without the
   lost atom (the bond history moves with the atoms); a bond whose partner
   is lost stops with "Bond atoms i j missing".
7. a bond stretched to three times its length before it breaks: exact linear
   force throughout, break logged with fn = kn * stretch; on 2 ranks the
   stretched bond outgrows the ghost cutoff (r0 + skin) and LAMMPS stops with
   "Bond atoms 1 2 missing" unless comm_modify cutoff covers the stretch.
"""
import math
import re

import numpy as np
import pytest

import mortar_testlib as mt
import verify_lib as vl

ENERGY_THERMO = "thermo_style    custom step ke c_erot ebond v_etot f_m[1] f_m[2] f_m[5]"


def bonded_deck(data, coeffs, fix_opts="", pair="pair_style      zero 2.0", extra=""):
    return f"""
read_data       {data}
{pair}
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
{coeffs}
fix             m all mortar {fix_opts}
fix             1 all nve/sphere disc
fix             2 all enforce2d
{extra}
""" + vl.ENERGY_COMPUTES


def run_section(dt, every, n):
    return f"""
timestep        {float(dt)!r}
thermo          {every}
{ENERGY_THERMO}
thermo_modify   norm no format float %.17g
run             {n}
"""


# ---------------------------------------------------------------------------
# 1. stiffness contrast


def contrast_files():
    nx, ny = 8, 6
    pos = mt.hex_lattice(nx, ny, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01)
    steel = pos[:, 0] < 3.6
    btypes = [2 if steel[i] and steel[j] else 1 for i, j in bonds]
    masses = np.where(steel, 3.0, 1.0)
    vel = mt.random_velocities(len(pos), 1e-4, 4e-4, seed=7, masses=masses)

    def files(bond_types):
        return {"p.data": mt.lattice_data(pos, 0.45, masses, bonds, ((-2, nx + 2), (-2, ny + 1), (-0.5, 0.5)),
                                          velocities=vel, types=[2 if s else 1 for s in steel],
                                          bond_types=bond_types, atom_types=2, nbond_types=2)}
    kn = np.array([1e5 if b == 2 else 100.0 for b in btypes])
    return pos, bonds, masses, btypes, kn, files


CONTRAST_COEFFS = "bond_coeff      1 kn 100 ks 40\nbond_coeff      2 kn 100000 ks 40000"
CONTRAST_PAIR = "pair_style      gran/hooke/history 50 NULL 0 NULL 0.5 0"


def test_stiffness_contrast_1000_to_1(wd):
    pos, bonds, masses, btypes, kn, files = contrast_files()
    assert 40 < sum(b == 2 for b in btypes) < len(bonds) - 40
    deck = mt.header() + bonded_deck("p.data", CONTRAST_COEFFS, pair=CONTRAST_PAIR)
    dtc = mt.run_lammps(deck + run_section(1e-5, 1, 0), wd / "dtc", files=files(btypes)).col("f_m[5]")[0]
    true_limit = 2.0 / vl.max_frequency(pos, 0.45, masses, bonds, kn, 0.4 * kn)
    print(f"f_m[5] = {dtc:.6g}, true Verlet limit {true_limit:.6g} (ratio {true_limit / dtc:.3f})")
    assert dtc <= true_limit
    assert dtc > 0.5 * true_limit
    run = mt.run_lammps(deck + run_section(0.5 * dtc, 20, 20000), wd, files=files(btypes))
    vl.assert_finite_thermo(run)
    dev = vl.window_deviation(run.col("v_etot"))
    print("stiffness contrast: max |E-E0|/E0 per quarter of 20000 steps at 0.5 f_m[5]:", dev)
    assert max(dev) < 0.05 and dev[-1] < 1.2 * dev[0], dev
    assert run.col("f_m[1]")[-1] == len(bonds)


def test_stiffness_contrast_dt_from_mortar_alone(wd):
    """dt picked for the mortar (half of f_m[5] as if every bond were mortar)
    is 9 times the steel's critical step: fix mortar warns at setup with the ratio, the
    run diverges within steps and bond_style mortar stops it."""
    pos, bonds, masses, btypes, kn, files = contrast_files()
    deck = mt.header() + bonded_deck("p.data", CONTRAST_COEFFS, pair=CONTRAST_PAIR)
    soft = mt.run_lammps(deck + run_section(1e-5, 1, 0), wd / "soft", files=files([1] * len(bonds)))
    dt = 0.5 * soft.col("f_m[5]")[0]
    run = mt.run_lammps(deck + run_section(dt, 1, 2000), wd, files=files(btypes), check=False)
    text = vl.full_text(run)
    assert run.returncode != 0
    warn = re.search(r"timestep \S+ exceeds the critical time step \S+ of the bond network \(ratio ([0-9.]+)\)",
                     text)
    assert warn and float(warn.group(1)) > 5, text[-2000:]
    msg = mt.error_message(text)
    print(msg)
    # bond_style mortar stops at the first non-finite bond force (29Sep2021);
    # LAMMPS 4Feb2025 may stop first, when the diverging discs leave the
    # ghost shell and its bond topology build misses a partner
    m = (re.search(r"non-finite force in bond (\d+)-(\d+) at step (\d+): x\1 = \(", msg or "")
         or re.search(r"Bond atoms (\d+) (\d+) missing on proc \d+ at step (\d+)", msg or ""))
    assert m, msg
    assert int(m.group(3)) < 100


# ---------------------------------------------------------------------------
# 2. size ratio 1:10


@pytest.mark.parametrize("nprocs", [1, 2])
def test_size_ratio_1_to_10(wd, nprocs):
    Rb, rs, nring = 5.0, 0.5, 34
    Rr = Rb + rs + 0.05                   # a small gap: no contact at rest
    pos = [(0.0, 0.0)] + [(Rr * math.cos(2 * math.pi * k / nring), Rr * math.sin(2 * math.pi * k / nring))
                          for k in range(nring)]
    pos = np.array(pos)
    radii = np.array([Rb] + [rs] * nring)
    masses = np.array([100.0] + [1.0] * nring)          # mass ~ area
    bonds = [(0, k + 1) for k in range(nring)] + [(k + 1, (k + 1) % nring + 1) for k in range(nring)]
    vel = mt.random_velocities(len(pos), 1e-3, 1e-3, seed=4, masses=masses)
    files = {"s.data": mt.lattice_data(pos, radii, masses, bonds, ((-9, 9), (-9, 9), (-0.5, 0.5)),
                                       velocities=vel)}
    deck = mt.header() + bonded_deck("s.data", "bond_coeff      1 vp 10 vs 6",
                                     pair="pair_style      gran/hooke/history 5 NULL 0 NULL 0.5 0")
    dtc = mt.run_lammps(deck + run_section(1e-5, 1, 0), wd / "dtc", files=files).col("f_m[5]")[0]
    mh = 2 * masses[0] * masses[1] / (masses[0] + masses[1])
    kn = np.array([(mh if i == 0 else 1.0) * 100.0 / np.hypot(*(pos[j] - pos[i])) ** 2 for i, j in bonds])
    true_limit = 2.0 / vl.max_frequency(pos, radii, masses, bonds, kn, kn * 0.36)
    print(f"size ratio: f_m[5] = {dtc:.6g}, true limit {true_limit:.6g} (ratio {true_limit / dtc:.3f})")
    assert dtc <= true_limit
    run = mt.run_lammps(deck + run_section(0.5 * dtc, 10, 6000), wd, files=files, np_=nprocs)
    vl.assert_finite_thermo(run)
    dev = vl.window_deviation(run.col("v_etot"))
    print(f"size ratio, {nprocs} rank(s): max |E-E0|/E0 per quarter:", dev)
    assert max(dev) < 0.05 and dev[-1] < 1.2 * dev[0], dev
    assert run.col("f_m[1]")[-1] == len(bonds)


# ---------------------------------------------------------------------------
# 3. projectile


def test_projectile_100_m_per_s(wd):
    """Concrete discs D = 10 mm (2400 kg/m^3, 10 mm thick), vp 4000 m/s,
    vs 2300 m/s, tension 300 N, cohesion 600 N, friction 0.5; a steel disc of
    twice the radius (7850 kg/m^3) at -100 m/s onto the middle of the top
    face; undamped Hooke contacts kn = 1e8 N/m (below the bonds' 3e8)."""
    D, R, thick = 0.01, 0.005, 0.01
    m = 2400 * math.pi * R * R * thick
    Rp = 2 * R
    mp = 7850 * math.pi * Rp * Rp * thick
    nx, ny = 24, 8
    pos = mt.hex_lattice(nx, ny, D)
    bonds = mt.neighbour_bonds(pos, 1.01 * D)
    atoms = [(k + 1, 1, float(p[0]), float(p[1]), R, m) for k, p in enumerate(pos)]
    pid = len(atoms) + 1
    atoms.append((pid, 2, float(pos[:, 0].mean()), float(pos[:, 1].max() + R + Rp + 0.2 * D), Rp, mp))
    vel = {k: (0.0, 0.0, 0.0) for k in range(1, pid)}
    vel[pid] = (0.0, -100.0, 0.0)
    files = {"plate.data": mt.data_text(atoms, [(b + 1, 1, i + 1, j + 1) for b, (i, j) in enumerate(bonds)],
                                        box=((-0.1, 0.35), (-0.2, 0.3), (-0.005, 0.005)), velocities=vel,
                                        atom_types=2)}
    deck = mt.header().replace("units           lj", "units           si") + bonded_deck(
        "plate.data", "bond_coeff      1 vp 4000 vs 2300 tension 300 cohesion 600 friction 0.5",
        fix_opts="log breaks.log", pair="pair_style      gran/hooke/history 1.0e8 NULL 0.0 NULL 0.5 0",
        extra=f"""
variable        px atom mass*vx
variable        py atom mass*vy
compute         p all reduce sum v_px v_py
variable        vyp equal vy[{pid}]""")
    dtc = mt.run_lammps(deck + run_section(1e-9, 1, 0), wd / "dtc", files=files).col("f_m[5]")[0]
    deck += f"""
timestep        {float(0.3 * dtc)!r}
thermo          20
thermo_style    custom step ke c_erot ebond v_etot f_m[1] f_m[2] f_m[3] f_m[4] c_p[1] c_p[2] v_vyp
thermo_modify   norm no format float %.17g
run             6000
"""
    run = mt.run_lammps(deck, wd, files=files)
    vl.assert_finite_thermo(run)
    E = run.col("v_etot")
    E0 = 0.5 * mp * 100.0 ** 2
    assert mt.rel(E[0], E0) < 1e-12
    print(f"projectile: E0 = {E0:.6g} J, max E = {E.max():.6g} J, final {E[-1]:.6g} J, "
          f"broken {run.last('f_m[2]'):.0f} of {len(bonds)} (tension {run.last('f_m[3]'):.0f}, "
          f"shear {run.last('f_m[4]'):.0f}), projectile vy {run.last('v_vyp'):.4g} m/s")
    assert E.max() <= E0 * (1 + 1e-3), "energy rose above the projectile's kinetic energy"
    p0 = -mp * 100.0
    assert np.max(np.abs(run.col("c_p[2]") - p0)) < 1e-9 * abs(p0)
    assert np.max(np.abs(run.col("c_p[1]"))) < 1e-9 * abs(p0)
    assert run.last("f_m[3]") > 0 and run.last("f_m[4]") > 0
    assert len(mt.parse_breaklog(wd / "breaks.log")) == run.last("f_m[2]")
    assert run.last("f_m[1]") + run.last("f_m[2]") == len(bonds)
    assert run.last("v_vyp") > 0                         # it bounced back


# ---------------------------------------------------------------------------
# 4. most bonds breaking within one step


@pytest.mark.parametrize("nprocs", [1, 2])
def test_most_bonds_break_in_one_step(wd, nprocs):
    nx, ny = 12, 10
    pos = mt.hex_lattice(nx, ny, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01)
    rng = np.random.default_rng(3)
    btypes = [2 if rng.random() < 0.1 else 1 for _ in bonds]
    nweak = btypes.count(1)
    c = pos.mean(0)
    a = 0.1                                  # expansion rate: every bond stretches at step 1
    vel = {k + 1: (a * (p[0] - c[0]), a * (p[1] - c[1]), 0.0) for k, p in enumerate(pos)}
    files = {"p.data": mt.lattice_data(pos, 0.5, 1.0, bonds, ((-25, nx + 25), (-25, ny + 25), (-0.5, 0.5)),
                                       velocities=vel, bond_types=btypes, nbond_types=2)}
    deck = mt.header() + bonded_deck(
        "p.data", "bond_coeff      1 kn 100 ks 40 tension 1e-3 cohesion 1e-3\nbond_coeff      2 kn 100 ks 40",
        fix_opts="log breaks.log", pair="pair_style      gran/hooke/history 100 NULL 0 NULL 0.5 0") + """
timestep        0.01
thermo          20
thermo_style    custom step ke c_erot ebond v_etot bonds f_m[1] f_m[2] f_m[3] f_m[4]
thermo_modify   norm no format float %.17g
run             3000
"""
    run = mt.run_lammps(deck, wd, files=files, np_=nprocs)
    vl.assert_finite_thermo(run)
    broken = run.col("f_m[2]")
    assert broken[0] == 0 and np.all(broken[1:] == nweak), (nweak, broken[:3])
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == nweak and {r["step"] for r in recs} == {1}
    assert {r["type"] for r in recs} == {1}
    assert run.last("f_m[2]") == nweak and run.last("f_m[1]") == len(bonds) - nweak
    assert run.last("Bonds") == len(bonds) - nweak
    assert run.last("f_m[3]") + run.last("f_m[4]") == nweak
    E = run.col("v_etot")
    assert E.max() <= E[0] * (1 + 1e-4), (E[0], E.max())


def test_broken_bond_partners_separate_on_two_ranks(wd):
    """Two discs pulled apart: the bond breaks in tension at step 1, the
    discs go on separating. Expected on 2 ranks: as on 1 rank, the run ends
    normally. Before 5d5c259 it stopped with 'Bond atoms 1 2 missing on
    proc 0 at step 182' once the discs were farther apart than the ghost
    cutoff (regression test): LAMMPS's bond topology
    build (NTopoBondAll) still looks up the partner of a bond of type 0; it
    uses the variant that skips them (NTopoBondPartial) only when, at init,
    some bond already has type <= 0 or the bond style is 'quartic'. So the
    extension has to keep broken bonds out of that lookup itself."""
    files = {"two.data": mt.data_text([(1, 1, -0.5, 0.0, 0.4, 1.0), (2, 1, 0.5, 0.0, 0.4, 1.0)],
                                      [(1, 1, 1, 2)], box=((-10.0, 10.0), (-3.0, 3.0), (-0.5, 0.5)))}
    deck = mt.header() + """
read_data       two.data
pair_style      zero 1.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 40 tension 1
fix             m all mortar log breaks.log
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear -0.5 0 0
fix             mv2 a2 move linear 0.5 0 0
timestep        0.01
thermo          50
thermo_style    custom step f_m[1] f_m[2] bonds
run             400
"""
    serial = mt.run_lammps(deck, wd / "serial", files=files)
    assert serial.last("f_m[2]") == 1
    run = mt.run_lammps(deck, wd / "mpi", files=files, np_=2, check=False)
    recs = mt.parse_breaklog(wd / "mpi" / "breaks.log")
    assert [(r["step"], r["mode"]) for r in recs] == [(1, "tension")]
    msg = mt.error_message(vl.full_text(run))
    assert msg is None and run.returncode == 0, \
        f"2 ranks: run stopped after the bond had broken at step 1: {msg}"


# ---------------------------------------------------------------------------
# 5. time step at 0.9 and 1.1 of f_m[5]


def chain_files(N=16, kn=100.0):
    pos = np.array([[i + 0.5, 0.0] for i in range(N)])
    bonds = [(i, (i + 1) % N) for i in range(N)]
    rng = np.random.default_rng(1)
    vx = rng.normal(0, 1e-3, N)
    vx -= vx.mean()
    vel = {k + 1: (float(vx[k]), 0.0, 0.0) for k in range(N)}
    return {"c.data": mt.lattice_data(pos, 0.4, 1.0, bonds, ((0, N), (-2, 2), (-0.5, 0.5)), velocities=vel)}


CHAIN_DECK = mt.header("p f p") + bonded_deck("c.data", "bond_coeff      1 kn 100 ks 10")


def small_patch_files():
    pos = mt.hex_lattice(6, 5, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.01)
    vel = mt.random_velocities(len(pos), 5e-4, 2e-3, seed=3)
    return pos, bonds, {"p.data": mt.lattice_data(pos, 0.45, 1.0, bonds, ((-2, 8), (-2, 6), (-0.5, 0.5)),
                                                  velocities=vel)}


PATCH_DECK = mt.header() + bonded_deck("p.data", "bond_coeff      1 kn 100 ks 40")


def test_dt_090_critical_is_stable(wd):
    """Periodic chain of 16 equal discs: f_m[5] = 2/sqrt(4 kn/m) is the exact
    limit (the zone-boundary mode); and the 2D patch, small amplitude."""
    files = chain_files()
    dtc = mt.run_lammps(CHAIN_DECK + run_section(1e-4, 1, 0), wd / "c0", files=files).col("f_m[5]")[0]
    assert mt.rel(dtc, 2.0 / math.sqrt(4 * 100.0)) < 1e-12
    run = mt.run_lammps(CHAIN_DECK + run_section(0.9 * dtc, 10, 10000), wd / "chain", files=files)
    vl.assert_finite_thermo(run)
    dev = vl.window_deviation(run.col("v_etot"))
    print("chain at 0.9 f_m[5]: max |E-E0|/E0 per quarter:", dev)
    # near the limit the Verlet energy oscillates by up to 1/(1 - (0.9)^2) = 5.3 x; it must not grow
    assert max(dev) < 5 and dev[-1] < 1.2 * max(dev[:2]), dev

    pos, bonds, files = small_patch_files()
    dtc = mt.run_lammps(PATCH_DECK + run_section(1e-4, 1, 0), wd / "p0", files=files).col("f_m[5]")[0]
    run = mt.run_lammps(PATCH_DECK + run_section(0.9 * dtc, 10, 10000), wd / "patch", files=files)
    vl.assert_finite_thermo(run)
    dev = vl.window_deviation(run.col("v_etot"))
    print("patch at 0.9 f_m[5]: max |E-E0|/E0 per quarter:", dev)
    assert max(dev) < 0.5 and dev[-1] < 1.2 * dev[0], dev


def test_dt_110_critical_chain_diverges_and_stops(wd):
    files = chain_files()
    dtc = 2.0 / math.sqrt(4 * 100.0)
    run = mt.run_lammps(CHAIN_DECK + run_section(1.1 * dtc, 1, 2000), wd, files=files, check=False)
    text = vl.full_text(run)
    assert "exceeds the critical time step 0.1 of the bond network (ratio 1.1)" in text
    E = run.col("v_etot")
    assert np.all(np.isfinite(E))
    assert E.max() > 1e3 * E[0]                        # it did diverge
    msg = mt.error_message(text)
    print(msg, f"after E/E0 = {E.max() / E[0]:.3g}")
    assert run.returncode != 0
    m = re.search(r"Bond atoms (\d+) (\d+) missing on proc \d+ at step (\d+)", msg or "")
    assert m, msg
    assert int(m.group(3)) < 200


def test_dt_110_critical_patch_runs(wd):
    """The element-by-element bound is not tight in 2D: the true limit of the
    patch (eigenvalues of its linearised network) is 1.34 f_m[5], so 1.1 f_m[5]
    runs with bounded energy after the setup warning."""
    pos, bonds, files = small_patch_files()
    dtc = mt.run_lammps(PATCH_DECK + run_section(1e-4, 1, 0), wd / "p0", files=files).col("f_m[5]")[0]
    true_limit = 2.0 / vl.max_frequency(pos, 0.45, 1.0, bonds, 100.0, 40.0)
    print(f"patch: f_m[5] = {dtc:.6g}, true limit {true_limit:.6g} = {true_limit / dtc:.3f} f_m[5]")
    assert 1.1 * dtc < true_limit
    run = mt.run_lammps(PATCH_DECK + run_section(1.1 * dtc, 20, 20000), wd, files=files)
    assert any("(ratio 1.1)" in w for w in run.warnings())
    vl.assert_finite_thermo(run)
    dev = vl.window_deviation(run.col("v_etot"))
    print("patch at 1.1 f_m[5]: max |E-E0|/E0 per quarter:", dev)
    assert max(dev) < 0.5 and dev[-1] < 1.2 * dev[0], dev


# ---------------------------------------------------------------------------
# 6. particles leaving the box


LEAVE_DECK = mt.header() + """
read_data       p.data
pair_style      gran/hooke/history 100 NULL 0 NULL 0.5 0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 40
fix             m all mortar
fix             1 all nve/sphere disc
fix             2 all enforce2d
timestep        0.01
thermo          50
thermo_style    custom step atoms bonds f_m[1] f_m[2] ke ebond
thermo_modify   norm no format float %.17g
{lost}
run             1000
write_dump      all custom final.dump id x y vx vy omegaz modify sort id format float %.17g
"""


def leave_files(runner=True, runner_bond=None):
    """A bonded 5 x 4 patch (ids 2..21) and, with runner, disc 1 flying
    towards the +x wall of the fixed box at speed 3; runner_bond=(a, b)
    bonds it (the bond is stored with atom a)."""
    pos = mt.hex_lattice(5, 4, 1.0, origin=(2.0, 2.0))
    bonds = mt.neighbour_bonds(pos, 1.01)
    vel = mt.random_velocities(len(pos), 1e-3, 4e-3, seed=2)
    atoms = [(1, 1, 7.5, 1.0, 0.45, 1.0)] if runner else []
    atoms += [(k + 2, 1, float(p[0]), float(p[1]), 0.45, 1.0) for k, p in enumerate(pos)]
    blist = [(b + 1, 1, i + 2, j + 2) for b, (i, j) in enumerate(bonds)]
    if runner_bond:
        blist.append((len(blist) + 1, 1) + tuple(runner_bond))
    v = {k + 2: vel[k + 1] for k in range(len(pos))}
    if runner:
        v[1] = (3.0, 0.0, 0.0)
    return {"p.data": mt.data_text(atoms, blist, box=((0, 9), (0, 7), (-0.5, 0.5)), velocities=v)}


def test_particle_leaving_the_box_stops(wd):
    msg = mt.expect_error(LEAVE_DECK.format(lost=""), wd, files=leave_files())
    assert "Lost atoms: original 21 current 20" in msg, msg


def test_particle_leaving_the_box_ignored(wd):
    """lost ignore: the patch goes on exactly as in a run without disc 1 (its
    slot is refilled by another atom, whose bond history must move along)."""
    run = mt.run_lammps(LEAVE_DECK.format(lost="thermo_modify   lost ignore"), wd / "lost", files=leave_files())
    ref = mt.run_lammps(LEAVE_DECK.format(lost=""), wd / "ref", files=leave_files(runner=False))
    vl.assert_finite_thermo(run)
    assert run.col("Atoms")[0] == 21 and run.last("Atoms") == 20
    assert run.last("f_m[1]") == ref.last("f_m[1]") == 43
    a = mt.dump_by_id(wd / "lost" / "final.dump")
    b = mt.dump_by_id(wd / "ref" / "final.dump")
    assert np.array_equal(a["id"], b["id"])
    for c in ("x", "y", "vx", "vy", "omegaz"):
        assert np.max(np.abs(a[c] - b[c])) <= 1e-12 * max(1.0, np.max(np.abs(b[c]))), c
    assert np.max(np.abs(b["omegaz"])) > 1e-4             # the patch is not at rest


def test_bonded_partner_leaving_the_box_stops(wd):
    """Disc 1 bonded to the patch's corner disc 6 (bond stored with atom 6):
    the whole system drifts to +x, disc 1 leaves; with lost ignore the
    remaining end of the bond has no partner."""
    msg = mt.expect_error(LEAVE_DECK.format(lost="thermo_modify   lost ignore"), wd,
                          files=leave_files(runner_bond=(6, 1)))
    m = re.search(r"Bond atoms 6 1 missing on proc \d+ at step (\d+)", msg)
    assert m, msg


# ---------------------------------------------------------------------------
# 7. a bond stretched far before it breaks


STRETCH_DECK = """
read_data       two.data
pair_style      gran/hooke/history 1000 NULL 0 NULL 0.5 0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 100 ks 40 tension 200
fix             m all mortar log breaks.log
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear -0.5 0 0
fix             mv2 a2 move linear 0.5 0 0
fix             2 all enforce2d
variable        dx equal x[2]-x[1]
variable        fx2 equal fx[2]
timestep        0.01
thermo          1
thermo_style    custom step v_dx v_fx2 ebond f_m[1] f_m[2]
thermo_modify   norm no format float %.17g
run             400
"""

STRETCH_FILES = {"two.data": mt.data_text([(1, 1, -0.5, 0.0, 0.4, 1.0), (2, 1, 0.5, 0.0, 0.4, 1.0)],
                                          [(1, 1, 1, 2)], box=((-10.0, 10.0), (-3.0, 3.0), (-0.5, 0.5)))}


def check_stretch(run, wd):
    """Tension 200 = kn * 2 r0: the bond carries kn (r - r0) up to r = 3 r0
    (step 200), breaks at the first step with r - r0 > 2, and then nothing."""
    vl.assert_finite_thermo(run)
    dx, fx2 = run.col("v_dx"), run.col("v_fx2")
    intact = run.col("f_m[1]") == 1
    assert np.allclose(fx2[intact], -100.0 * (dx[intact] - 1.0), rtol=1e-9, atol=1e-9)
    assert dx[intact].max() > 2.99
    assert np.all(fx2[~intact] == 0.0) and np.all(run.col("E_bond")[~intact] == 0.0)
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == 1 and recs[0]["mode"] == "tension"
    assert recs[0]["step"] == 201
    assert mt.rel(recs[0]["fn"], 100.0 * 2.01) < 1e-6, recs[0]


def test_bond_stretched_to_three_times_its_length(wd):
    run = mt.run_lammps(mt.header() + STRETCH_DECK, wd, files=STRETCH_FILES)
    check_stretch(run, wd)


def test_bond_stretched_far_two_ranks(wd):
    """The ghost cutoff (r0 + skin = 1.1 here) bounds how far an intact bond
    can stretch across ranks: LAMMPS stops naming the bond and the step;
    comm_modify cutoff covering the stretch makes 2 ranks equal 1 rank."""
    msg = mt.expect_error(mt.header() + STRETCH_DECK, wd / "default", np_=2, files=STRETCH_FILES)
    print(msg)
    m = re.search(r"Bond atoms 1 2 missing on proc \d+ at step (\d+)", msg)
    assert m and int(m.group(1)) < 200, msg
    run = mt.run_lammps(mt.header(comm_cutoff=4.0) + STRETCH_DECK, wd / "cutoff", np_=2, files=STRETCH_FILES)
    check_stretch(run, wd / "cutoff")
