"""Particle damping of the seed's eqs (1)-(2): fix viscous/sphere (D_i) and
fix damping/cundall (Cundall's local damping) against their closed forms
(src_extension/law/mortar_damping.h, docs/damping.md).

* viscous/sphere: a free disc spinning at w0 (disc inertia I = m R^2/2)
  slows as w0 exp(-gamma t / I); `scale type ratio` multiplies gamma.
* damping/cundall, linear: a disc pushed by a constant force F along its
  motion accelerates with F (1 - gamma_l)/m, against its motion with
  F (1 + gamma_l)/m (exact for velocity Verlet).
* damping/cundall, oscillator: a disc on a mortar spring to a fixed disc
  keeps (1 - gamma)/(1 + gamma) of its energy per half cycle, which lasts
  pi/2 (1/w+ + 1/w-), w+- = sqrt(k (1 +- gamma)/m).
* damping/cundall, torque: at `run 0` the torque of a bond sheared by
  displace_atoms is scaled by 1 - gamma_a sign(T w).
"""
import math

import numpy as np
import pytest

import mortar_testlib as mt

R = 0.5
M = 2.0


def engine_has_fix(style):
    """Whether the installed LAMMPS has the fix style itself (then
    libmortar does not register its own)."""
    from lammps import lammps
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
    try:
        return lmp.has_style("fix", style)
    finally:
        lmp.close()


def one_disc(w0=0.0, v0=0.0, types=1):
    atoms = [(1, 1, 0.0, 0.0, R, M)] + ([(2, 2, 3.0, 0.0, R, M)] if types == 2 else [])
    vel = {a[0]: (v0, 0.0, w0) for a in atoms}
    return {"d.data": mt.data_text(atoms, box=((-50, 50), (-5, 5), (-0.5, 0.5)),
                                   velocities=vel, atom_types=types)}


BASE = """read_data d.data
pair_style      zero 1.0
pair_coeff      * *
fix             1 all nve/sphere disc
fix             2 all enforce2d
compute         pa all property/atom omegaz tqz
"""
THERMO_FORMAT = "thermo_modify   norm no format float %.17g\n"


def test_viscous_sphere_decays_the_spin_exponentially(wd):
    gamma, w0, dt, steps = 0.05, 2.0, 0.001, 2000
    deck = mt.header() + BASE + f"""
fix             d all viscous/sphere {gamma} scale 2 3.0
variable        w1 equal C_pa[1][1]
variable        w2 equal C_pa[2][1]
timestep        {dt}
thermo          {steps}
thermo_style    custom step v_w1 v_w2
{THERMO_FORMAT}run             {steps}
"""
    run = mt.run_lammps(deck, wd, files=one_disc(w0=w0, types=2))
    inertia = 0.5 * M * R * R
    t = dt * steps
    for name, g in (("v_w1", gamma), ("v_w2", 3.0 * gamma)):
        k = g / inertia
        # velocity Verlet's own recurrence: the torque acts on the half-step
        # spin, w_N = w0 (1 - k dt/2)^2 (1 - k dt)^(N-1) ...
        assert run.last(name) == pytest.approx(
            w0 * (1 - 0.5 * k * dt) ** 2 * (1 - k * dt) ** (steps - 1), rel=1e-12)
        # ... which converges to the continuous w0 exp(-k t) (O(k^2 dt t))
        assert run.last(name) == pytest.approx(w0 * math.exp(-k * t), rel=2 * k * k * dt * t)


@pytest.mark.parametrize("v0", [1.0, -1.0])
def test_cundall_scales_a_constant_force(wd, v0):
    force, gamma, dt, steps = 0.4, 0.3, 0.01, 100
    deck = mt.header() + BASE + f"""
fix             push all addforce {force} 0.0 0.0
fix             d all damping/cundall {gamma} 0.0
variable        vx equal vx[1]
timestep        {dt}
thermo          {steps}
thermo_style    custom step v_vx
{THERMO_FORMAT}run             {steps}
"""
    run = mt.run_lammps(deck, wd, files=one_disc(v0=v0))
    along = v0 > 0    # stays so for the whole run: |a t| < |v0|
    expected = v0 + force * (1 - gamma if along else 1 + gamma) / M * dt * steps
    assert run.last("v_vx") == pytest.approx(expected, rel=1e-12)


def oscillator_deck(gamma, kn, dt, steps):
    files = {"o.data": mt.data_text([(1, 1, 0.0, 0.0, R, M), (2, 1, 1.0, 0.0, R, M)],
                                    [(1, 1, 1, 2)], box=((-3, 4), (-3, 3), (-0.5, 0.5)),
                                    velocities={1: (0.0, 0.0, 0.0), 2: (0.1, 0.0, 0.0)})}
    deck = mt.header() + f"""read_data o.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn {kn} ks 1.0
fix             m all mortar
group           free id 2
fix             1 free nve/sphere disc
fix             2 all enforce2d
fix             d free damping/cundall {gamma} 0.0
variable        vx equal vx[2]
timestep        {dt}
thermo          1
thermo_style    custom step v_vx
thermo_modify   norm no format float %.17g
run             {steps}
"""
    return deck, files


def test_cundall_oscillator_loses_the_closed_form_energy_per_half_cycle(wd):
    gamma, kn, dt = 0.2, 50.0, 0.0005
    w_plus, w_minus = math.sqrt(kn * (1 + gamma) / M), math.sqrt(kn * (1 - gamma) / M)
    half = 0.5 * math.pi * (1 / w_plus + 1 / w_minus)
    steps = int(4.2 * half / dt)
    deck, files = oscillator_deck(gamma, kn, dt, steps)
    run = mt.run_lammps(deck, wd, files=files)
    t = run.col("step") * dt
    v = run.col("v_vx")
    # the speed peaks at the equilibrium crossings: all energy is kinetic there
    tp, vp = mt.peaks(t, np.abs(v))
    assert len(vp) >= 4
    ratios = (vp[1:] / vp[:-1]) ** 2
    assert ratios == pytest.approx((1 - gamma) / (1 + gamma), rel=2e-3)
    assert np.diff(tp) == pytest.approx(half, rel=2e-3)


def test_cundall_scales_the_bond_torque(wd):
    files = {"t.data": mt.data_text([(1, 1, 0.0, 0.0, R, M), (2, 1, 1.0, 0.0, R, M)],
                                    [(1, 1, 1, 2)], box=((-3, 4), (-3, 3), (-0.5, 0.5)),
                                    velocities={1: (0.0, 0.0, 0.3), 2: (0.0, 0.0, -0.2)})}
    torques = {}
    for gamma_a in (0.0, 0.25):
        deck = mt.header() + f"""read_data t.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 50 ks 20
fix             m all mortar
fix             1 all nve/sphere disc
fix             2 all enforce2d
group           two id 2
run             0
displace_atoms  two move 0 0.05 0
fix             d all damping/cundall 0.0 {gamma_a}
compute         pa all property/atom tqz
variable        t1 equal C_pa[1]
variable        t2 equal C_pa[2]
thermo_style    custom step v_t1 v_t2
thermo_modify   norm no format float %.17g
run             0
"""
        run = mt.run_lammps(deck, wd / f"g{gamma_a}", files=files)
        torques[gamma_a] = (run.last("v_t1"), run.last("v_t2"))
    for k, w in enumerate((0.3, -0.2)):
        t0, t1 = torques[0.0][k], torques[0.25][k]
        assert t0 != 0.0
        assert t1 == pytest.approx(t0 * (1 - 0.25 * (1 if t0 * w >= 0 else -1)), rel=1e-12)


@pytest.mark.parametrize("line, message", [
    ("fix d all viscous/sphere -1", "gamma must be a finite number >= 0"),
    ("fix d all viscous/sphere 0.1 scale 9 2", "scale atom type 9 is not in 1..1"),
    ("fix d all viscous/sphere 0.1 colour 2", "unknown keyword 'colour'"),
    ("fix d all damping/cundall 1.5 0.1", "gamma_l must be in [0, 1]"),
    ("fix d all damping/cundall 0.1", "expected 'fix ID group damping/cundall"),
    ("fix d all damping/cundall 0.1 0.1 scale v_nope", "scale variable nope does not exist"),
    ("fix d all damping/cundall 0.1 0.1 scale 1 2 scale v_x", "use one style of scale"),
])
def test_bad_input_is_named(wd, line, message):
    style = line.split()[3]
    if engine_has_fix(style):
        pytest.skip(f"this LAMMPS has its own fix {style}, with its own messages")
    deck = mt.header() + BASE + line + "\nrun 0\n"
    msg = mt.expect_error(deck, wd, files=one_disc())
    assert message in msg, msg
