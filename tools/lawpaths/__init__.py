"""One mortar bond driven along a prescribed path, for each law of
bond_style mortar (docs/bond_mortar.md, "Inelastic laws").

Two discs: disc 1 fixed, disc 2 moved by ``fix move linear`` along legs of
constant velocity, one ``run`` per leg, so that the bond's deformation is
known exactly at every step. The deck, its data file and the reading of its
thermo output live here once; ``tests/lammps/test_inelastic.py`` checks the
forces against the laws' closed forms, ``python3 -m lawpaths`` draws them
(docs/figures/law_*.png).
"""
from __future__ import annotations

import math
import os
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mortar_analysis import thermo

ROOT = Path(os.environ.get("MORTAR_ROOT", Path(__file__).resolve().parents[2]))
RADIUS = 0.4
X0 = 1.0    # reference length of the bond

THERMO = ("thermo_style custom step v_dx v_dy v_fx2 v_fy2 ebond f_m[1] f_m[2] f_m[3] f_m[4] "
          "f_m[7] f_m[8]\nthermo_modify norm no format float %.17g")


@dataclass(frozen=True)
class LawCase:
    """One law on one path: its bond_coeff, the legs of disc 2, and what to
    draw (the normal or the tangential spring)."""
    title: str
    coeff: str
    legs: tuple[tuple[float, float, int], ...]
    spring: str    # "normal" (fn against r - r0) or "shear" (fs against us)


# The paths of the tests and of the figures (lj units): load past the peak,
# unload (into compression for the normal laws, reversed slip for shear),
# reload to failure or far along the residual branch.
LAWS = {
    "softening": LawCase("normal softening: tension 2 gn 0.01 (kn 1000)",
                         "kn 1000 ks 500 tension 2 gn 0.01",
                         ((1e-4, 0, 60), (-1e-4, 0, 70), (1e-4, 0, 115)), "normal"),
    "shear_softening": LawCase("shear softening under compression: cohesion 1 friction 0.5 gs 0.005",
                               "kn 1000 ks 500 cohesion 1 friction 0.5 gs 0.005",
                               ((-1e-4, 0, 10), (0, 1e-4, 60), (0, -1e-4, 40), (0, 2e-4, 120)),
                               "shear"),
    "steel": LawCase("steel: yield 1 harden 0.1 rupture 0.05 (kn 1000, r0 1)",
                     "kn 1000 ks 500 yield 1 harden 0.1 rupture 0.05",
                     ((1e-4, 0, 110), (-1e-4, 0, 80), (2e-4, 0, 240)), "normal"),
    "bondslip": LawCase("bond-slip: bondslip 10 s1 0.01 s2 0.02 s3 0.05 residual 4 (ks 1e4)",
                        "kn 1000 ks 10000 bondslip 10 s1 0.01 s2 0.02 s3 0.05 residual 4 shape 0.4",
                        ((0, 1e-4, 350), (0, -1e-4, 50), (0, 1e-4, 300)), "shear"),
    "bilinear": LawCase("bilinear softening: tension 2 gn 0.01 knee 0.2 kneeopen 0.2 (kn 1000)",
                        "kn 1000 ks 500 tension 2 gn 0.01 knee 0.2 kneeopen 0.2",
                        ((1e-4, 0, 50), (-1e-4, 0, 60), (1e-4, 0, 110), (-1e-4, 0, 50),
                         (1e-4, 0, 200)), "normal"),
    "crushing": LawCase("crushing: tension 2 gn 0.01 crush 5 crushslope 0.2 (kn 1000)",
                        "kn 1000 ks 500 tension 2 gn 0.01 crush 5 crushslope 0.2",
                        ((-1e-4, 0, 200), (1e-4, 0, 140), (-1e-4, 0, 100), (1e-4, 0, 200)),
                        "normal"),
}


def two_discs_data() -> str:
    """Data file (atom_style hybrid sphere bond, lj units) of the two discs,
    unit masses, bonded once."""
    density = 1.0 / (4.0 / 3.0 * math.pi * RADIUS ** 3)    # Debian LAMMPS: 4/3 pi r^3 in 2d too
    lines = ["LAMMPS data file (mortar law paths)", "", "2 atoms", "1 bonds", "1 atom types",
             "1 bond types", "", "-3.0 4.0 xlo xhi", "-3.0 3.0 ylo yhi", "-0.5 0.5 zlo zhi", "",
             "Atoms # hybrid", ""]
    for aid, x in ((1, 0.0), (2, X0)):
        lines.append(f"{aid} 1 {x!r} 0.0 0.0 {2 * RADIUS!r} {density!r} 1")
    lines += ["", "Bonds", "", "1 1 1 2", ""]
    return "\n".join(lines)


def path_deck(coeff: str, legs: list[tuple[float, float, int]], dt: float = 1.0) -> str:
    """The deck: bond_coeff 1 `coeff`; disc 2 moved along `legs` [(vx, vy,
    steps), ...], one run per leg; thermo every step."""
    runs = "\n".join(f"fix mv2 a2 move linear {vx!r} {vy!r} 0\nrun {n}" for vx, vy, n in legs)
    return f"""units           lj
dimension       2
atom_style      hybrid sphere bond
atom_modify     map array
boundary        f f p
newton          on
comm_modify     vel yes
read_data       two.data
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 {coeff}
fix             m all mortar log breaks.log
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear 0 0 0
fix             2 all enforce2d
variable        dx equal x[2]-x[1]
variable        dy equal y[2]-y[1]
variable        fx2 equal fx[2]
variable        fy2 equal fy[2]
timestep        {dt}
thermo          1
{THERMO}
{runs}
"""


@dataclass
class BondPath:
    """What the bond did at every printed step (all runs concatenated)."""
    stretch: np.ndarray       # r - r0 [distance]
    slip: np.ndarray          # tangential displacement us, closed form of the straight moves
    fn: np.ndarray            # normal force, > 0 in tension [force]
    fs: np.ndarray            # tangential force on disc 2 along t [force]
    columns: dict[str, np.ndarray]    # every thermo column by keyword

    def col(self, name: str) -> np.ndarray:
        return self.columns[name]


def tangential_move(d0: tuple[float, float], d1: tuple[float, float]) -> float:
    """Tangential displacement at the contact made by a straight move of the
    centre-to-centre vector from d0 to d1 without spin: int (d x d')/|d|
    (mortar::tangential_move)."""
    e = (d1[0] - d0[0], d1[1] - d0[1])
    cross = d0[0] * e[1] - d0[1] * e[0]
    a = e[0] ** 2 + e[1] ** 2
    if cross == 0.0 or a == 0.0:
        return 0.0
    b = d0[0] * e[0] + d0[1] * e[1]
    h = abs(cross)
    return cross / math.sqrt(a) * (math.asinh((a + b) / h) - math.asinh(b / h))


def read_path(log_text: str) -> BondPath:
    """The bond's path from the thermo blocks of the deck's log."""
    blocks = thermo.parse_log(log_text.splitlines())
    if not blocks:
        raise RuntimeError("no thermo output in the log")
    names = ["step", "v_dx", "v_dy", "v_fx2", "v_fy2", "ebond", "f_m[1]", "f_m[2]", "f_m[3]",
             "f_m[4]", "f_m[7]", "f_m[8]"]
    data = np.concatenate([b.data for b in blocks])
    cols = {n: data[:, k] for k, n in enumerate(names)}
    dx, dy, fx, fy = cols["v_dx"], cols["v_dy"], cols["v_fx2"], cols["v_fy2"]
    r = np.hypot(dx, dy)
    nx, ny = dx / r, dy / r
    us = np.zeros_like(dx)
    for k in range(1, len(dx)):
        us[k] = us[k - 1] + tangential_move((dx[k - 1], dy[k - 1]), (dx[k], dy[k]))
    # force on 2: -fn n + fs t, t = (-ny, nx)
    return BondPath(r - X0, us, -(fx * nx + fy * ny), -fx * ny + fy * nx, cols)


def run_path(workdir: Path, coeff: str, legs: list[tuple[float, float, int]],
             lmp: str | None = None) -> BondPath:
    """Write and run the deck in `workdir` (lmp-mortar: `lmp`, $MORTAR_LMP or
    build/lmp-mortar); raise RuntimeError with the ERROR line if it stops."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "two.data").write_text(two_discs_data())
    (workdir / "in.path").write_text(path_deck(coeff, legs))
    exe = lmp or os.environ.get("MORTAR_LMP", str(ROOT / "build" / "lmp-mortar"))
    proc = subprocess.run([exe, "-in", "in.path", "-log", "log.lammps", "-nocite"], cwd=workdir,
                          capture_output=True, text=True)
    log = (workdir / "log.lammps").read_text() if (workdir / "log.lammps").exists() else ""
    errors = [ln for ln in (proc.stdout + log).splitlines() if ln.startswith("ERROR")]
    if errors or proc.returncode != 0:
        raise RuntimeError(errors[0] if errors else f"lmp-mortar exited with {proc.returncode}")
    return read_path(log)
