"""Wave speeds of bonded bars calibrated with `vp`/`vs`, against theory
(docs/verification.md, section 3).

A smooth Gaussian velocity pulse (width sigma = 6 spacings, amplitude 1e-4)
is started at x0 = 60 in a bar at rest; the arrival time is the time of the
velocity peak at two stations (x = 120 and 220), the speed their distance
over the time difference. No contacts (pair_style zero), no damping, equal
discs of mass 1 at spacing r0 = 1 (touching, R = 1/2) unless said otherwise;
vp = 1, vs = 0.6, so kn = 1, ks = 0.36.

Where the 1D-chain calibration is exact:
* P along a 1D chain: Vp.
* S along a 1D chain with the rotations held (fix nve): Vs.
* P along a chain of alternating masses 1 and 3: the calibration uses the
  harmonic mean m_h = 1.5, the chain's long wave the arithmetic mean 2, so
  Vp sqrt(m_h/mbar) = 0.866 Vp (the bound stated in bond_mortar.md).
With free rotations (fix nve/sphere disc) a 1D chain has no transverse wave
at all: a pulse stays where it started.
In a triangular lattice (strip 4 rows wide, periodic across, so the lateral
strain is zero) the speeds follow from the closed-form constants:
* P: sqrt((lambda + 2 mu)/rho) = sqrt(3 (3 Vp^2 + Vs^2)/8)
* S, free rotations: sqrt(mu/rho) = sqrt(3 (Vp^2 + Vs^2)/8)
* S, rotations held: sqrt((mu + sqrt3/2 ks)/rho) = sqrt(3 (Vp^2 + 3 Vs^2)/8)
The tolerance is the issue's 2%; the measured errors are 0.2-0.4%
(discreteness dispersion of the pulse).
"""
import math

import numpy as np
import pytest

import mortar_testlib as mt
import verify_lib as vl

VP, VS = 1.0, 0.6
DT = 0.05              # f_m[5] is 0.38 for the strip (tangential), 1/sqrt(2) for the chain
SIGMA, X0, STATIONS = 6.0, 60.0, (120.0, 220.0)
AMP = 1e-4
TOL = 0.02


def pulse(x):
    """Gaussian velocity profile and its x derivative."""
    s = AMP * math.exp(-0.5 * ((x - X0) / SIGMA) ** 2)
    return s, -s * (x - X0) / SIGMA ** 2


def bar(geometry, n=300, ny=4, masses=None):
    if geometry == "chain":
        pos = np.array([[float(i), 0.0] for i in range(n)])
        bonds = [(i, i + 1) for i in range(n - 1)]
        return pos, bonds, ((-2.0, n + 2.0), (-3.0, 3.0), (-0.5, 0.5)), "f f p"
    pos = mt.hex_lattice(n, ny, 1.0, origin=(0.0, 0.25))
    Ly = ny * vl.ROW
    bonds = vl.periodic_bonds(pos, 1.01, Ly=Ly)
    return pos, bonds, ((-2.0, n + 2.0), (0.0, Ly), (-0.5, 0.5)), "f p p"


def run_pulse(wd, kind, geometry, held, n=300, masses=None, tend=None):
    """Run the pulse; return the Run (thermo v_a, v_b: station velocities)
    and the station positions."""
    pos, bonds, box, boundary = bar(geometry, n)
    masses = np.ones(len(pos)) if masses is None else np.asarray(masses, float)
    vel = {}
    for k, p in enumerate(pos):
        s, ds = pulse(p[0])
        # free rotations: start the discs on the material spin (1/2) dvy/dx,
        # so that no rotational (optical) motion is started with the pulse
        vel[k + 1] = (s, 0.0, 0.0) if kind == "P" else (0.0, s, 0.0 if held else 0.5 * ds)
    row0 = pos[0, 1]
    ids = [int(np.argmin(np.hypot(pos[:, 0] - x, pos[:, 1] - row0))) for x in STATIONS]
    comp = "vx" if kind == "P" else "vy"
    # a station is a disc and its right neighbour, mass-weighted: the
    # centre-of-mass velocity of a cell of the alternating chain
    station_vars = []
    for name, i in zip("ab", ids):
        mi, mj = masses[i], masses[i + 1]
        station_vars.append(f"variable        {name} equal ({float(mi)!r}*{comp}[{i + 1}]+{float(mj)!r}*{comp}[{i + 2}])"
                            f"/{float(mi + mj)!r}")
    xs = [0.5 * (pos[i, 0] + pos[i + 1, 0]) for i in ids]
    tend = tend or (xs[1] - X0) / 0.5
    files = {"bar.data": mt.lattice_data(pos, 0.5, masses, bonds, box, velocities=vel)}
    integrate = "fix             1 all nve" if held else "fix             1 all nve/sphere disc"
    deck = mt.header(boundary) + f"""
read_data       bar.data
pair_style      zero 1.5
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 vp {VP} vs {VS}
fix             m all mortar
{integrate}
fix             2 all enforce2d
{chr(10).join(station_vars)}
timestep        {DT}
thermo          2
thermo_style    custom step v_a v_b f_m[5]
thermo_modify   norm no format float %.17g
run             {int(tend / DT)}
"""
    run = mt.run_lammps(deck, wd, files=files)
    assert DT < 0.2 * run.col("f_m[5]")[0]
    return run, xs


def arrival_speed(wd, *args, **kwargs):
    run, xs = run_pulse(wd, *args, **kwargs)
    t = run.col("step") * DT
    arrivals = []
    for c in ("v_a", "v_b"):
        tp, yp = mt.peaks(t, run.col(c))
        assert len(tp), f"no pulse at station {c}"
        arrivals.append(tp[np.argmax(yp)])
    return (xs[1] - xs[0]) / (arrivals[1] - arrivals[0]), run


def check_speed(name, got, expected):
    err = abs(got - expected) / expected
    print(f"{name}: measured {got:.5g}, theory {expected:.5g}, rel. error {err:.2e}")
    assert err < TOL, f"{name}: measured {got:.5g}, expected {expected:.5g} (rel. error {err:.3g})"


def test_p_wave_chain(wd):
    speed, _ = arrival_speed(wd, "P", "chain", held=False)
    check_speed("P, 1D chain", speed, VP)


def test_s_wave_chain_rotations_held(wd):
    speed, _ = arrival_speed(wd, "S", "chain", held=True)
    check_speed("S, 1D chain, rotations held", speed, VS)


def test_p_wave_chain_alternating_masses(wd):
    masses = [1.0 if i % 2 == 0 else 3.0 for i in range(300)]
    mh, mbar = 2 * 1.0 * 3.0 / 4.0, 2.0
    speed, _ = arrival_speed(wd, "P", "chain", held=False, masses=masses, tend=(230 - X0) / 0.4)
    check_speed("P, chain of masses 1, 3", speed, VP * math.sqrt(mh / mbar))


def test_no_s_wave_in_chain_with_free_rotations(wd):
    """u_n = gamma n r0 with rotation gamma r0/(2R) loads no bond: the
    transverse branch of a free-rotation chain has zero frequency, so the
    pulse does not travel (held rotations: it arrives with half its amplitude)."""
    run_held, _ = run_pulse(wd / "held", "S", "chain", held=True)
    free, _ = run_pulse(wd / "free", "S", "chain", held=False)
    for station in ("v_a", "v_b"):
        a_free = np.max(np.abs(free.col(station)))
        a_held = np.max(np.abs(run_held.col(station)))
        print(f"station {station}: peak |vy| free {a_free:.3g}, held {a_held:.3g}")
        assert a_held > 0.4 * AMP
        assert a_free < 1e-4 * a_held, (station, a_free, a_held)


@pytest.mark.parametrize("kind,held,expected", [
    ("P", False, math.sqrt(3 * (3 * VP ** 2 + VS ** 2) / 8)),
    ("S", False, math.sqrt(3 * (VP ** 2 + VS ** 2) / 8)),
    ("S", True, math.sqrt(3 * (VP ** 2 + 3 * VS ** 2) / 8)),
])
def test_triangular_lattice_strip(wd, kind, held, expected):
    speed, _ = arrival_speed(wd, kind, "strip", held=held, n=260)
    check_speed(f"{kind}, triangular strip, rotations {'held' if held else 'free'}", speed, expected)
    if kind == "S":
        # neither is the calibration value vs: the lattice is not a chain
        assert mt.rel(speed, VS) > 0.15
