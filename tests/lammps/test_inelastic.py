"""The inelastic laws of bond_style mortar (issue 11) in LAMMPS, one bond at
a time and on a lattice:

- two discs driven by fix move along load / unload / reload paths, for
  each law (gn, gs, yield, bondslip): the bond force at every step against
  the law's closed form replayed on the positions LAMMPS prints, the step
  and mode of the break, f_m[7] (dissipated energy) and f_m[8] (bonds with
  inelastic history);
- an energy balance over a softening lattice pulled apart: work done by the
  driver = kinetic + stored + dissipated;
- 1 and 2 ranks, a restart in the middle of softening, write_data /
  read_data of the history;
- the error messages of bad keyword combinations.

The oracle below is written from the formulas of docs/bond_mortar.md, not
from the C++ kernel.
"""
import math

import numpy as np
import pytest

import mortar_testlib as mt  # (puts tools/ on the path)

import lawpaths  # noqa: E402

X0 = lawpaths.X0


# ---------------------------------------------------------------------------
# oracle: the laws of docs/bond_mortar.md


class Softening:
    """Normal softening: linear to Ft, linear envelope to 0 at du = 2G/Ft,
    secant unloading, kn in compression. With a knee R at X (bilinear):
    the envelope through (d0, Ft), (d0 + X L, R Ft), (d0 + L, 0) with
    L = 2 (G - Ft d0/2) / (Ft (R + X))."""

    def __init__(self, kn, ft, g, knee=0.0, kneeopen=0.2):
        self.kn, self.ft, self.g = kn, ft, g
        self.d0, self.du = ft / kn, 2 * g / ft
        self.knee = knee
        if knee:
            length = 2 * (g - 0.5 * ft * self.d0) / (ft * (knee + kneeopen))
            self.dk, self.du = self.d0 + kneeopen * length, self.d0 + length
        self.dmax = 0.0

    def envelope(self, d):
        if d <= self.d0:
            return self.kn * d
        if self.knee:
            pts_d = [self.d0, self.dk, self.du]
            pts_f = [self.ft, self.knee * self.ft, 0.0]
            return float(np.interp(d, pts_d, pts_f, right=0.0))
        return max(0.0, self.ft * (self.du - d) / (self.du - self.d0))

    def step(self, d):
        self.dmax = max(self.dmax, d)
        if d <= 0:
            return self.kn * d
        secant = self.kn if self.dmax <= self.d0 else self.envelope(self.dmax) / self.dmax
        return secant * d

    def broken(self):
        return self.dmax >= self.du

    def dissipated(self):
        if self.dmax <= self.d0:
            return 0.0
        if self.dmax >= self.du:
            return self.g
        f = self.envelope(self.dmax)
        if self.knee and self.dmax > self.dk:    # the trapezoids of both segments
            fk = self.knee * self.ft
            area = 0.5 * (self.ft + fk) * (self.dk - self.d0) + 0.5 * (fk + f) * (self.dmax - self.dk)
        else:
            area = 0.5 * (self.ft + f) * (self.dmax - self.d0)
        return 0.5 * self.ft * self.d0 + area - 0.5 * f * self.dmax


class Crushing(Softening):
    """Softening in tension from the crushed length d + q; in compression
    elastic to Fc, then plastic shortening q with the tangent h kn."""

    def __init__(self, kn, ft, g, fc, h):
        super().__init__(kn, ft, g)
        self.fc, self.H = fc, kn * h / (1 - h)
        self.q = self.crushed = 0.0

    def step(self, d):
        trial = self.kn * (d + self.q)
        cap = self.fc + self.H * self.q
        if -trial > cap:
            dq = (-trial - cap) / (self.kn + self.H)
            self.crushed += (cap + 0.5 * self.H * dq) * dq
            self.q += dq
        return super().step(d + self.q)

    def dissipated(self):
        return super().dissipated() + self.crushed


class Steel:
    """Elastic, then linear kinematic hardening with tangent h kn."""

    def __init__(self, kn, fy, h, rupture):
        self.kn, self.fy, self.rupture = kn, fy, rupture
        self.H = kn * h / (1 - h)
        self.dp = self.alpha = 0.0

    def step(self, d):
        f = self.kn * (d - self.dp)
        xi = f - self.alpha
        if abs(xi) > self.fy:
            dl = (abs(xi) - self.fy) / (self.kn + self.H)
            self.dp += math.copysign(dl, xi)
            self.alpha += math.copysign(self.H * dl, xi)
        return self.kn * (d - self.dp)


class ShearSoftening:
    """|fs| <= c (1 - kappa/ku) + mu max(0, -fn), ku = 2G/c; elastic with ks
    from the plastic slip; fs = -ks (us - sp)."""

    def __init__(self, ks, c, mu, g):
        self.ks, self.c, self.mu, self.g = ks, c, mu, g
        self.ku = 2 * g / c
        self.sp = self.kappa = 0.0

    def cohesion(self, kappa):
        return 0.0 if kappa >= self.ku else self.c * (1 - kappa / self.ku)

    def step(self, us, fn):
        comp = max(0.0, -fn)
        trial = -self.ks * (us - self.sp)
        excess = abs(trial) - (self.cohesion(self.kappa) + self.mu * comp)
        if excess <= 0:
            return trial
        flow = excess / (self.ks - self.c / self.ku)
        if self.kappa + flow > self.ku:
            flow = (abs(trial) - self.mu * comp) / self.ks
            self.kappa = self.ku
        else:
            self.kappa += flow
        self.sp -= math.copysign(flow, trial)
        return -self.ks * (us - self.sp)


class BondSlip:
    """MC2010 shape: rising (s/s1)^alpha to Fmax, plateau to s2, linear decay
    to Fres at s3, residual; elastic ks bound; damage of the decay kept."""

    def __init__(self, ks, fmax, s1, s2, s3, fres, alpha):
        self.ks, self.fmax, self.s1, self.s2, self.s3, self.fres, self.alpha = ks, fmax, s1, s2, s3, fres, alpha
        self.sp = self.smax = 0.0

    def envelope(self, s):
        if s <= self.s1:
            return self.fmax * (s / self.s1) ** self.alpha
        if s <= self.s2:
            return self.fmax
        if s <= self.s3:
            return self.fmax - (self.fmax - self.fres) * (s - self.s2) / (self.s3 - self.s2)
        return self.fres

    def step(self, us):
        s = abs(us)
        self.smax = max(self.smax, s)
        cap = self.envelope(s)
        if self.smax > self.s2:
            cap = min(cap, self.envelope(self.smax))
        trial = -self.ks * (us - self.sp)
        if abs(trial) <= cap:
            return trial
        self.sp = us + math.copysign(cap, trial) / self.ks
        return math.copysign(cap, trial)


# ---------------------------------------------------------------------------
# two discs on a prescribed path (the deck of tools/lawpaths, which draws the
# figure of docs/bond_mortar.md from the same cases)


def two_discs():
    return {"two.data": lawpaths.two_discs_data()}


def path_deck(coeff, legs):
    return lawpaths.path_deck(coeff, legs)


def run_path(wd, coeff, legs):
    run = mt.run_lammps(path_deck(coeff, legs), wd, files=two_discs())
    path = lawpaths.read_path(run.log)
    return run, path.stretch, path.slip, path.fn, path.fs


def case(name):
    return lawpaths.LAWS[name].coeff, list(lawpaths.LAWS[name].legs)


def first_break_row(run):
    broken = run.col("f_m[2]")
    return int(np.argmax(broken > 0)) if np.any(broken > 0) else None


def test_normal_softening_path(wd):
    """Load into softening, unload into compression, reload to separation."""
    kn, ft, g = 1000.0, 2.0, 0.01      # d0 = 0.002, du = 0.01
    run, d, us, fn, fs = run_path(wd, *case("softening"))
    law = Softening(kn, ft, g)
    brk = first_break_row(run)
    assert brk is not None
    for k in range(brk):
        assert fn[k] == pytest.approx(law.step(d[k]), rel=1e-9, abs=1e-12), k
        assert not law.broken(), k
        # f_m[8]: the bond is damaged once its opening passed d0
        assert run.col("f_m[8]")[k] == (1 if law.dmax > law.d0 else 0), k
        assert run.col("f_m[7]")[k] == pytest.approx(law.dissipated(), rel=1e-9, abs=1e-15), k
        assert run.col("ebond")[k] == pytest.approx(0.5 * fn[k] * d[k], rel=1e-9, abs=1e-15)
    # the bond breaks (in tension) at the first step whose opening reaches du
    law.step(d[brk])
    assert law.broken() and d[brk - 1] < law.du <= d[brk]
    assert run.col("f_m[3]")[-1] == 1 and run.col("f_m[4]")[-1] == 0
    assert run.col("f_m[1]")[-1] == 0
    # the whole work of separation, G, is dissipated, and no more
    assert run.col("f_m[7]")[-1] == pytest.approx(g, rel=1e-9)
    # softening reached the compression side with kn (crack closure)
    assert fn.min() == pytest.approx(-kn * 1e-3, rel=1e-6)
    recs = mt.parse_breaklog(wd / "breaks.log")
    assert len(recs) == 1 and recs[0]["mode"] == "tension"


def test_bilinear_softening_path(wd):
    """Load before the knee, unload into compression, reload beyond the
    knee, unload, reload to separation: the MC2010 shape knee 0.2 kneeopen
    0.2 (d0 0.002, knee 0.4 at 0.006, du 0.022)."""
    kn, ft, g = 1000.0, 2.0, 0.01
    run, d, us, fn, fs = run_path(wd, *case("bilinear"))
    law = Softening(kn, ft, g, knee=0.2, kneeopen=0.2)
    assert (law.dk, law.du) == (pytest.approx(0.006), pytest.approx(0.022))
    brk = first_break_row(run)
    assert brk is not None
    for k in range(brk):
        assert fn[k] == pytest.approx(law.step(d[k]), rel=1e-9, abs=1e-12), k
        assert run.col("f_m[8]")[k] == (1 if law.dmax > law.d0 else 0), k
        assert run.col("f_m[7]")[k] == pytest.approx(law.dissipated(), rel=1e-9, abs=1e-15), k
        assert run.col("ebond")[k] == pytest.approx(0.5 * fn[k] * d[k], rel=1e-9, abs=1e-15)
    # the path went beyond the knee on the envelope: the force there is the tail's
    assert law.dmax > law.dk
    beyond = (d[:brk] > 0.0065) & (d[:brk] >= np.maximum.accumulate(d[:brk]))
    assert beyond.sum() > 20
    assert np.allclose(fn[:brk][beyond], 0.4 * (0.022 - d[:brk][beyond]) / 0.016, rtol=1e-9)
    # separated at du = 0.022, in tension, having dissipated G and no more
    law.step(d[brk])
    assert law.broken() and d[brk - 1] < law.du <= d[brk]
    assert run.col("f_m[3]")[-1] == 1 and run.col("f_m[1]")[-1] == 0
    assert run.col("f_m[7]")[-1] == pytest.approx(g, rel=1e-9)


def test_crushing_path(wd):
    """Crush, open into softening from the crushed length, close (elastic
    within the hardened capacity), open to separation."""
    kn, ft, g, fc, h = 1000.0, 2.0, 0.01, 5.0, 0.2
    run, d, us, fn, fs = run_path(wd, *case("crushing"))
    law = Crushing(kn, ft, g, fc, h)
    brk = first_break_row(run)
    assert brk is not None
    for k in range(brk):
        assert fn[k] == pytest.approx(law.step(d[k]), rel=1e-9, abs=1e-12), k
        assert run.col("f_m[7]")[k] == pytest.approx(law.dissipated(), rel=1e-9, abs=1e-15), k
        # f_m[8]: history once crushed (q > 0) or damaged
        assert run.col("f_m[8]")[k] == (1 if law.q > 0 or law.dmax > law.d0 else 0), k
    # crushed on the hardening line: |fn| = Fc + h kn (|d| - Fc/kn) at the deepest point
    deepest = int(np.argmin(d[:brk]))
    assert -fn[deepest] == pytest.approx(fc + h * kn * (-d[deepest] - fc / kn), rel=1e-6)
    assert law.q == pytest.approx((-d[deepest] - fc / kn) * (1 - h), rel=1e-6)
    # the second closing stayed inside the hardened capacity: no more crushing
    # cracked at Ft from the shortened length, separated at du - q (in tension)
    assert fn[:brk].max() == pytest.approx(ft, rel=1e-3)
    law.step(d[brk])
    assert law.broken() and d[brk - 1] + law.q < law.du <= d[brk] + law.q
    assert run.col("f_m[3]")[-1] == 1 and run.col("f_m[4]")[-1] == 0
    # dissipated: G and the plastic work of the crushing
    assert run.col("f_m[7]")[-1] == pytest.approx(g + law.crushed, rel=1e-9)


def test_shear_softening_under_compression(wd):
    """Compress, slide into softening, reverse, slide on to exhaustion."""
    kn, ks, c, mu, g = 1000.0, 500.0, 1.0, 0.5, 0.005    # ku = 0.01
    run, d, us, fn, fs = run_path(wd, *case("shear_softening"))
    law = ShearSoftening(ks, c, mu, g)
    brk = first_break_row(run)
    assert brk is not None
    dissipated = 0.0
    for k in range(brk):
        assert fn[k] == pytest.approx(kn * d[k], rel=1e-9, abs=1e-12)
        sp0, kappa0 = law.sp, law.kappa
        expected = law.step(us[k], kn * d[k])
        assert fs[k] == pytest.approx(expected, rel=1e-7, abs=1e-8), k
        dissipated += mu * max(0.0, -kn * d[k]) * abs(law.sp - sp0) + \
            0.5 * (law.cohesion(kappa0) + law.cohesion(law.kappa)) * (law.kappa - kappa0)
        assert run.col("f_m[7]")[k] == pytest.approx(dissipated, rel=1e-6, abs=1e-12), k
    # the softening was reached in both directions, with friction on top
    assert fs.max() > c * 0.5 and fs.min() < -(c * 0.3)
    law.step(us[brk], kn * d[brk])
    assert law.kappa >= law.ku
    assert run.col("f_m[4]")[-1] == 1 and run.col("f_m[3]")[-1] == 0
    assert mt.parse_breaklog(wd / "breaks.log")[0]["mode"] == "shear"
    # the cohesion's whole G went, plus friction work, plus what the bond held
    assert run.col("f_m[7]")[-1] > g


def test_steel_yield_unload_reverse_rupture(wd):
    kn, fy, h, e = 1000.0, 1.0, 0.1, 0.05
    run, d, us, fn, fs = run_path(wd, *case("steel"))
    law = Steel(kn, fy, h, e)
    brk = first_break_row(run)
    assert brk is not None
    yielded = False
    for k in range(brk):
        assert fn[k] == pytest.approx(law.step(d[k]), rel=1e-9, abs=1e-12), k
        yielded = yielded or law.dp != 0.0
        assert run.col("f_m[8]")[k] == (1 if yielded else 0), k
        elastic = d[k] - law.dp
        stored = 0.5 * kn * elastic ** 2 + 0.5 * law.alpha ** 2 / law.H
        assert run.col("ebond")[k] == pytest.approx(stored, rel=1e-9, abs=1e-15)
    # hardening above Fy, yield in reverse (Bauschinger) below alpha - Fy
    assert fn.max() > 1.5 * fy and fn.min() < 0.0
    # rupture at the first step whose strain (r - r0)/r0 reaches e
    assert d[brk - 1] / X0 < e <= d[brk] / X0
    assert run.col("f_m[3]")[-1] == 1


def test_bond_slip_plateau_decay_residual(wd):
    ks = 1e4
    p = dict(fmax=10.0, s1=0.01, s2=0.02, s3=0.05, fres=4.0, alpha=0.4)
    run, d, us, fn, fs = run_path(wd, *case("bondslip"))
    law = BondSlip(ks, **p)
    assert first_break_row(run) is None    # bond-slip never breaks
    plateau = residual = 0
    for k in range(len(d)):
        expected = law.step(us[k])
        assert fs[k] == pytest.approx(expected, rel=1e-7, abs=1e-8), k
        s = abs(us[k])
        plateau += p["s1"] < s < p["s2"] and abs(abs(fs[k]) - p["fmax"]) < 1e-9
        residual += s > p["s3"] and abs(abs(fs[k]) - p["fres"]) < 1e-9
    assert plateau > 50 and residual > 50
    assert run.col("f_m[8]")[-1] == 1


# ---------------------------------------------------------------------------
# a softening lattice pulled apart


LATTICE_COEFF = "kn 1000 ks 500 tension 2 gn 0.02 cohesion 2 friction 0.3 gs 0.02"
# the lattice pulled apart with the bilinear softening
BILINEAR_COEFF = LATTICE_COEFF.replace("gn 0.02", "gn 0.02 knee 0.2 kneeopen 0.25")


def lattice_files(nx=10, ny=5):
    pos = mt.hex_lattice(nx, ny, 1.0)
    bonds = mt.neighbour_bonds(pos, 1.05)
    text = mt.lattice_data(pos, 0.5, 1.0, bonds, box=((-2.0, nx + 6.0), (-2.0, ny + 1.0), (-0.5, 0.5)))
    return {"lattice.data": text}, pos


def lattice_deck(nsteps, pull=0.01, read="read_data lattice.data", restart_at=None, extra="",
                 fix_opts="", coeff=LATTICE_COEFF):
    """coeff None: no bond_style, no bond_coeff (a restart file's own)."""
    middle = f"run {restart_at}\nwrite_restart mid.restart\n" if restart_at else ""
    bonds = "" if coeff is None else f"bond_style      mortar\nbond_coeff      1 {coeff}"
    return mt.header() + f"""
{read}
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
{bonds}
fix             m all mortar {fix_opts}
region          left block INF 0.6 INF INF INF INF
region          right block 8.9 INF INF INF INF INF
group           left region left
group           right region right
group           inner subtract all left right
fix             mvl left move linear 0 0 0
fix             mvr right move linear {pull} 0 0
fix             nve inner nve/sphere
fix             2 all enforce2d
compute         er all erotate/sphere
compute         fr right reduce sum fx
variable        power equal -{pull}*c_fr
timestep        0.005
thermo          20
thermo_style    custom step ke c_er ebond v_power f_m[1] f_m[2] f_m[3] f_m[4] f_m[7] f_m[8]
thermo_modify   norm no format float %.17g
{extra}
{middle}run {nsteps - (restart_at or 0)}
"""


def test_energy_balance_of_a_softening_lattice(wd):
    files, pos = lattice_files()
    deck = lattice_deck(6000).replace("thermo          20", "thermo          1")
    run = mt.run_lammps(deck, wd, files=files)
    t = run.col("step") * 0.005
    power = run.col("v_power")
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t))])
    budget = run.col("ke") + run.col("c_er") + run.col("ebond") + run.col("f_m[7]")
    # the lattice softened and separated: bonds damaged and broken in both modes
    assert run.col("f_m[8]").max() >= 10
    assert run.col("f_m[3]")[-1] >= 5
    assert run.col("f_m[7]")[-1] > 0.5 * work[-1]
    error = np.abs(work - budget).max()
    assert error < 2e-3 * work.max(), (error, work.max())


@pytest.mark.parametrize("coeff", ["linear", "bilinear"])
def test_lattice_one_and_two_ranks_agree(wd, coeff):
    files, _ = lattice_files()
    deck = lattice_deck(3000, coeff=BILINEAR_COEFF if coeff == "bilinear" else LATTICE_COEFF)
    runs = [mt.run_lammps(deck, wd / f"np{n}", np_=n, files=files) for n in (1, 2)]
    # the sums over bonds run in another order on 2 ranks: round-off, the
    # same to 1e-9 while the lattice softens, which the breaks (a dynamic
    # event) amplify to ~1e-8 by the end of the run
    intact = runs[0].col("f_m[2]") == 0
    assert intact.sum() >= 10 and runs[0].col("f_m[8]")[intact].max() > 0
    for name in ("ebond", "ke", "f_m[7]"):
        a, b = runs[0].col(name)[intact], runs[1].col(name)[intact]
        assert np.allclose(a, b, rtol=1e-9, atol=1e-15), name
    for name in ("f_m[8]", "f_m[2]", "f_m[3]", "f_m[4]"):
        assert np.array_equal(runs[0].col(name), runs[1].col(name)), name
    for name in ("ebond", "ke", "f_m[7]"):
        a, b = runs[0].col(name), runs[1].col(name)
        assert np.allclose(a, b, rtol=1e-6, atol=1e-12), name
    assert runs[0].col("f_m[8]").max() > 0 and runs[0].col("f_m[2]")[-1] > 0


def whole_split_resumed(wd, files, resume_coeff_from_file=False, **deck):
    """The lattice run for 2400 steps at once, and run to 1200, written to a
    restart file and resumed for 1200 (with the deck's bond_coeff, or with
    the restart file's own coefficients)."""
    whole = mt.run_lammps(lattice_deck(2400, **deck), wd / "whole", files=files)
    first = mt.run_lammps(lattice_deck(2400, restart_at=1200, **deck), wd / "split", files=files)
    resume = dict(deck, coeff=None) if resume_coeff_from_file else deck
    resumed = mt.run_lammps(lattice_deck(2400, read="read_restart mid.restart", **resume)
                            .replace("run 2400", "run 1200"), wd / "split")
    return whole, first, resumed


def assert_resumed_ends_as_whole(whole, resumed, rel):
    for name in ("ebond", "ke", "f_m[7]", "f_m[8]", "f_m[2]"):
        a, b = whole.col(name)[-1], resumed.col(name)[-1]
        assert b == pytest.approx(a, rel=rel, abs=1e-15), name


def test_restart_in_the_middle_of_softening(wd):
    files, _ = lattice_files()
    whole, first, resumed = whole_split_resumed(wd, files)
    assert first.col("f_m[8]", block=0)[-1] > 0    # softening under way at the restart
    assert_resumed_ends_as_whole(whole, resumed, rel=1e-12)


def test_history_through_write_data_and_read_data(wd):
    files, _ = lattice_files()
    deck = lattice_deck(1500, fix_opts="data yes bonds 1500") + \
        "write_data after.data\n"
    run = mt.run_lammps(deck, wd, files=files)
    lines = (wd / "after.data").read_text().splitlines()
    start = lines.index("MortarHistory") + 2
    counters = lines[start].split()
    assert counters[0] == "counters" and float(counters[3]) == pytest.approx(run.last("f_m[7]"), rel=1e-12)
    rows = [ln.split() for ln in lines[start + 1:] if ln.strip()][:run.last("f_m[1]").astype(int)]
    assert all(len(r) == 10 for r in rows[:5])
    damaged = sum(any(float(v) != 0.0 for v in r[6:]) for r in rows)
    assert damaged == int(run.last("f_m[8]"))
    # read back into a new box: same bond energy, same count of damaged bonds
    text = mt.without_zero_masses((wd / "after.data").read_text())
    restored = mt.run_lammps(_reread_deck(), wd / "reread", files={"after.data": text})
    assert restored.last("f_m[8]") == run.last("f_m[8]")
    assert restored.last("f_m[7]") == pytest.approx(run.last("f_m[7]"), rel=1e-12)
    assert restored.last("ebond") == pytest.approx(run.last("ebond"), rel=1e-9)


# the lattice pushed together: its bonds crush (history n2 = q) and soften
CRUSHING_COEFF = LATTICE_COEFF.replace("gn 0.02", "gn 0.02 crush 2 crushslope 0.2")


def test_crushing_history_through_restart_and_data_files(wd):
    files, _ = lattice_files()
    push = dict(pull=-0.01, coeff=CRUSHING_COEFF)
    whole, first, resumed = whole_split_resumed(wd, files, **push)
    assert first.col("f_m[8]", block=0)[-1] > 0 and first.col("f_m[7]", block=0)[-1] > 0
    # round-off, not bit for bit as for softening alone: 1.5e-12 in ebond
    # after 1200 steps (session 5; the source is not found yet)
    assert_resumed_ends_as_whole(whole, resumed, rel=1e-10)
    # write_data keeps q (column n2) and read_data gives it back
    run = mt.run_lammps(lattice_deck(1500, fix_opts="data yes bonds 1500", **push) +
                        "write_data after.data\n", wd / "data", files=files)
    lines = (wd / "data" / "after.data").read_text().splitlines()
    start = lines.index("MortarHistory") + 2
    rows = [ln.split() for ln in lines[start + 1:] if ln.strip()][:int(run.last("f_m[1]"))]
    assert sum(float(r[7]) > 0.0 for r in rows) > 0        # crushed bonds: q > 0
    text = mt.without_zero_masses((wd / "data" / "after.data").read_text())
    restored = mt.run_lammps(_reread_deck(CRUSHING_COEFF), wd / "reread", files={"after.data": text})
    assert restored.last("f_m[8]") == run.last("f_m[8]")
    assert restored.last("f_m[7]") == pytest.approx(run.last("f_m[7]"), rel=1e-12)
    assert restored.last("ebond") == pytest.approx(run.last("ebond"), rel=1e-9)


def test_bilinear_coefficients_through_restart_and_data_files(wd):
    """The knee lives in the bond coefficients: a restart that does not give
    bond_coeff again, and a data file read without bond_coeff, continue
    the bilinear law (a lost knee would be the linear law: other forces)."""
    files, _ = lattice_files()
    pull = dict(coeff=BILINEAR_COEFF)
    whole, first, resumed = whole_split_resumed(wd, files, resume_coeff_from_file=True, **pull)
    linear = mt.run_lammps(lattice_deck(2400), wd / "linear", files=files)
    assert first.col("f_m[8]", block=0)[-1] > 0    # softening under way at the restart
    # round-off, as for crushing (3.7e-12 in ebond after 1200 steps, the same
    # whether bond_coeff is given again or not: not the coefficients)
    assert_resumed_ends_as_whole(whole, resumed, rel=1e-10)
    assert whole.last("ebond") != pytest.approx(linear.last("ebond"), rel=1e-3)
    # write_data writes the knee with the coefficients; read back without bond_coeff
    run = mt.run_lammps(lattice_deck(1500, fix_opts="data yes bonds 1500", **pull) +
                        "write_data after.data\n", wd / "data", files=files)
    text = (wd / "data" / "after.data").read_text()
    assert "knee 0.20000000000000001 kneeopen 0.25" in text
    restored = mt.run_lammps(_reread_deck(None), wd / "reread",
                             files={"after.data": mt.without_zero_masses(text)})
    assert restored.last("f_m[8]") == run.last("f_m[8]") > 0
    assert restored.last("ebond") == pytest.approx(run.last("ebond"), rel=1e-9)


def _reread_deck(coeff=LATTICE_COEFF):
    """A data file with a MortarHistory section is read after the fix exists:
    create_box, fix, then read_data ... add append fix m NULL MortarHistory.
    coeff None: the data file's Bond Coeffs give the coefficients."""
    bond_coeff = "" if coeff is None else f"bond_coeff      1 {coeff}"
    return mt.header() + f"""
region          box block -2 16 -2 6 -0.5 0.5
create_box      1 box bond/types 1 extra/bond/per/atom 8
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
{bond_coeff}
fix             m all mortar data yes
read_data       after.data add append fix m NULL MortarHistory
thermo_style    custom step ebond f_m[1] f_m[7] f_m[8]
thermo_modify   norm no format float %.17g
run 0
"""


# ---------------------------------------------------------------------------
# bad input


@pytest.mark.parametrize("coeff, words", [
    ("kn 1000 ks 500 gn 0.01", "gn (normal softening) needs a finite 'tension Ft'"),
    ("kn 1000 ks 500 tension 2 gn 0.001", "gn 0.001 is below Ft^2/(2 kn) = 0.002"),
    ("kn 1000 ks 500 cohesion 1 gs 0.0009", "must exceed c^2/(2 ks) = 0.001"),
    ("kn 1000 ks 500 gs 0.1", "gs (shear softening) needs a finite 'cohesion c'"),
    ("kn 1000 ks 500 tension 2 gn 0.1 yield 1", "yield (steel) and gn (normal softening)"),
    ("kn 1000 ks 500 tension 2 yield 1", "leave tension out"),
    ("kn 1000 ks 500 harden 0.1", "give 'yield Fy' too"),
    ("kn 1000 ks 500 yield 1 harden 1", "harden must be in [0, 1)"),
    ("kn 1000 ks 500 yield 1 rupture 0", "rupture must be a strain > 0"),
    ("kn 1000 ks 500 bondslip 10 s1 1 s2 2", "bondslip needs the slips s1, s2 and s3"),
    ("kn 1000 ks 500 bondslip 10 s1 2 s2 1 s3 5", "0 < s1 <= s2 < s3"),
    ("kn 1000 ks 500 cohesion 1 bondslip 10 s1 1 s2 2 s3 5", "bondslip is a shear law of its own"),
    ("kn 1000 ks 500 bondslip 10 s1 1 s2 2 s3 5 residual 11", "residual must be in [0, Fmax]"),
    ("kn 1000 ks 500 s3 5", "give 'bondslip Fmax' too"),
    ("kn 1000 ks 500 tension 2 gn 0.1 gn 0.2", "keyword 'gn' is given twice"),
    ("kn 1000 ks 500 tension 2 crush 5", "crush (compressive crushing) extends the normal softening"),
    ("kn 1000 ks 500 tension 2 gn 0.1 crush 0", "crush must be a finite number > 0"),
    ("kn 1000 ks 500 tension 2 gn 0.1 crush 5 crushslope 1", "crushslope must be in [0, 1)"),
    ("kn 1000 ks 500 tension 2 gn 0.1 crushslope 0.1", "give 'crush Fc' too"),
    ("kn 1000 ks 500 tension 2 knee 0.2", "knee (bilinear softening) shapes the normal softening"),
    ("kn 1000 ks 500 tension 2 gn 0.1 knee 1", "knee (the force at the knee / Ft) must be in (0, 1)"),
    ("kn 1000 ks 500 tension 2 gn 0.1 knee 0.2 kneeopen 0", "kneeopen (where the knee lies"),
    ("kn 1000 ks 500 tension 2 gn 0.1 knee 0.5 kneeopen 0.5", "knee + kneeopen must be < 1"),
    ("kn 1000 ks 500 tension 2 gn 0.1 kneeopen 0.2", "give 'knee R' too"),
])
def test_bad_law_keywords(wd, coeff, words):
    msg = mt.expect_error(path_deck(coeff, [(0, 0, 1)]), wd, files=two_discs())
    assert "bond_coeff mortar" in msg and words in msg, msg


def test_work_of_separation_checked_per_bond_with_wave_speeds(wd):
    # kn = m vp^2 / r0^2 = 1 x 100^2 / 1 = 1e4 for this bond: Ft^2/(2 kn) = 2e-4
    msg = mt.expect_error(path_deck("vp 100 vs 60 tension 2 gn 1e-4", [(0, 0, 1)]), wd,
                          files=two_discs())
    assert "bond 1-2" in msg and "is below Ft^2/(2 kn) = 0.0002" in msg, msg
    ok = mt.run_lammps(path_deck("vp 100 vs 60 tension 2 gn 3e-4", [(1e-5, 0, 25)]), wd / "ok",
                       files=two_discs())
    # 25 steps of 1e-5: past d0 = Ft/kn = 2e-4, short of du = 2G/Ft = 3e-4
    assert ok.col("f_m[8]")[-1] == 1 and ok.col("f_m[2]")[-1] == 0
