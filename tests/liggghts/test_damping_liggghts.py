"""fix viscous/sphere and fix damping/cundall in liggghts-mortar (LIGGGHTS
has neither) against the same closed forms as tests/lammps/test_damping.py:
the spin decay of a free disc in velocity Verlet's own recurrence, and a
constant force scaled by 1 -+ gamma_l along or against the motion."""
import math

import pytest

import lgtest as lg

R, M = 0.5, 2.0


def one_disc_deck(fix_lines, thermo, steps, dt, w0=0.0, v0=0.0, types=1):
    atoms = [dict(id=1, type=1, x=0.0, y=0.0, r=R, m=M, vx=v0, wz=w0)]
    if types == 2:
        atoms.append(dict(id=2, type=2, x=3.0, y=0.0, r=R, m=M, vx=v0, wz=w0))
    scene = lg.Scene(atoms, ((-50.0, -5.0), (50.0, 5.0)), dt, contact=None, units="lj",
                     ntypes=types, extra_liggghts=fix_lines)
    text = ("compute pa all property/atom omegaz\n" + thermo +
            "\nthermo_modify norm no format float %.17g\n")
    return lg.liggghts_deck(scene, f"run {steps}", thermo_text=text)


def test_viscous_sphere_decays_the_spin(tmp_path):
    gamma, w0, dt, steps = 0.05, 2.0, 0.001, 2000
    deck = one_disc_deck("fix d all viscous/sphere 0.05 scale 2 3.0",
                         "variable w1 equal c_pa[1]\nvariable w2 equal c_pa[2]\n"
                         f"thermo {steps}\nthermo_style custom step v_w1 v_w2", steps, dt,
                         w0=w0, types=2)
    run = lg.run("liggghts", deck, tmp_path)
    inertia = 0.5 * M * R * R
    last = run.blocks[-1][-1]
    for col, g in ((1, gamma), (2, 3.0 * gamma)):
        k = g / inertia
        expected = w0 * (1 - 0.5 * k * dt) ** 2 * (1 - k * dt) ** (steps - 1)
        assert last[col] == pytest.approx(expected, rel=1e-12)
        assert last[col] == pytest.approx(w0 * math.exp(-k * dt * steps),
                                          rel=2 * k * k * dt * dt * steps)


@pytest.mark.parametrize("v0", [1.0, -1.0])
def test_damping_cundall_scales_a_constant_force(tmp_path, v0):
    force, gamma, dt, steps = 0.4, 0.3, 0.01, 100
    deck = one_disc_deck(f"fix push all addforce {force} 0.0 0.0\n"
                         f"fix d all damping/cundall {gamma} 0.0",
                         f"variable vx equal vx[1]\nthermo {steps}\nthermo_style custom step v_vx",
                         steps, dt, v0=v0)
    run = lg.run("liggghts", deck, tmp_path)
    expected = v0 + force * (1 - gamma if v0 > 0 else 1 + gamma) / M * dt * steps
    assert run.blocks[-1][-1][1] == pytest.approx(expected, rel=1e-12)


def test_bad_input_is_named(tmp_path):
    deck = one_disc_deck("fix d all damping/cundall 1.5 0.1", "thermo_style custom step", 1, 0.01)
    msg = lg.expect_error("liggghts", deck, tmp_path)
    assert "gamma_l must be in [0, 1]" in msg
