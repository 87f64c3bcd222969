"""`python3 -m mortar_analysis material`: E, nu, the peak and the shape of
the curve of a specimen test, recovered from a synthetic run directory of
known content (an affine deformation of a disc lattice with the platen
forces of a known stress; a stress-strain table of known peak, initial
modulus, secant and post-peak stress)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
from mortar_analysis import synth  # noqa: E402

W, H = 0.1, 0.2
E, NU = 31.5e9, 0.185
STEPS = (0, 400, 800, 1200, 1600, 2000)
STRAIN_PER_STEP = 2.5e-7
FIRST_BREAK = 1500            # the fit stops at the first break
PEAK, EP, E0 = 30.0e6, 1.6e-3, 36.0e9     # Pa, -, Pa: the curve of the table


def write_dump(path: Path, step: int, ids, types, pos, fy) -> None:
    with open(path, "w") as f:
        f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(ids)}\n")
        f.write(f"ITEM: BOX BOUNDS mm mm pp\n-0.01 0.11\n-0.01 0.21\n-0.001 0.001\n")
        f.write("ITEM: ATOMS id type x y z radius fy\n")
        for k in np.random.default_rng(step).permutation(len(ids)):    # rows as MPI writes them
            f.write(f"{ids[k]} {types[k]} {pos[k, 0]:.16e} {pos[k, 1]:.16e} 0 0.0015 "
                    f"{fy[k]:.16e}\n")


def curve_table():
    """Linear with E0 to 0.4 peak, a parabola to the peak at EP (slope 0
    there), a straight fall to 0.4 peak at 1.5 EP."""
    e1 = 0.4 * PEAK / E0
    e = np.linspace(0, e1, 40)
    s = E0 * e
    # parabola through (e1, 0.4 PEAK) with slope 0 at (EP, PEAK)
    ep = np.linspace(e1, EP, 60)[1:]
    a = (0.4 * PEAK - PEAK) / (e1 - EP) ** 2
    sp = PEAK + a * (ep - EP) ** 2
    ef = np.linspace(EP, 1.5 * EP, 41)[1:]
    sf = PEAK - 0.6 * PEAK * (ef - EP) / (0.5 * EP)
    strain = np.concatenate([e, ep, ef])
    stress = np.concatenate([s, sp, sf])
    return strain, stress


def run_dir(tmp: Path, mode: str = "compression") -> Path:
    sign = 1 if mode == "compression" else -1
    pos0 = synth.hex_positions(30, 70, 0.0033)
    pos0[:, 1] += 0.0017
    n = len(pos0)
    ids = np.arange(1, n + 3 * 20 + 1)
    platen_x = np.linspace(0.0, W, 20)
    bottom = np.column_stack([platen_x, np.full(20, -0.0016)])
    top = np.column_stack([platen_x, np.full(20, H + 0.0016)])
    other = np.column_stack([platen_x, np.full(20, 0.5 * H)])    # type 4: ignored by the fit
    types = np.concatenate([np.ones(n, int), np.full(20, 2), np.full(20, 3), np.full(20, 4)])
    for step in STEPS:
        e = sign * STRAIN_PER_STEP * step      # axial shortening > 0 in compression
        pos = pos0.copy()
        pos[:, 0] = pos0[:, 0] * (1 + NU * e) + 1e-4
        pos[:, 1] = pos0[:, 1] * (1 - e) - 2e-5
        stress = sign * E * e                 # > 0 in the loading sense
        fy = np.concatenate([np.zeros(n), np.full(20, -sign * stress * W / 20),
                             np.full(20, sign * stress * W / 20), np.full(20, 1e9)])
        write_dump(tmp / f"atoms.{step}.dump", step, ids,
                   types, np.vstack([pos, bottom, top, other]), fy)
    synth.write_breaklog(tmp / "breaks.log", np.array([FIRST_BREAK]), np.array([1]),
                         np.array([2]), np.array([0.05]), np.array([0.1]), np.array([1]))
    strain, stress = curve_table()
    table = np.column_stack([strain, stress / 1e6, np.zeros_like(strain), np.zeros_like(strain),
                             np.zeros_like(strain), np.zeros_like(strain)])
    np.savetxt(tmp / "stress_strain.txt", table,
               header="strain stress_MPa broken tension shear dissipated_J")
    (tmp / "log.lammps").write_text(
        "LAMMPS (29 Sep 2021 - Update 2)\n"
        f"test: {mode}, packing random (read by python3 -m mortar_analysis material)\n"
        f"specimen: {n} discs, 40 platen discs, W = {W} m, H0 = {H} m\n")
    return tmp


def material(*args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))
    return subprocess.run([sys.executable, "-m", "mortar_analysis", "material", *args],
                          capture_output=True, text=True, env=env, timeout=120)


@pytest.mark.parametrize("mode", ["compression", "tension"])
def test_material_recovers_the_known_values(tmp_path, mode):
    d = run_dir(tmp_path, mode)
    r = material(str(d), "--json", str(tmp_path / "m.json"))
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "m.json").read_text())
    assert m["mode"] == mode
    assert m["E"] == pytest.approx(E, rel=1e-6)
    assert m["nu"] == pytest.approx(NU, rel=1e-6)
    assert m["peak_Pa"] == pytest.approx(PEAK, rel=1e-9)
    assert m["fc" if mode == "compression" else "ft"] == m["peak_Pa"]
    assert m["strain_at_peak"] == pytest.approx(EP, rel=1e-9)
    assert m["E0"] == pytest.approx(E0, rel=1e-9)
    assert m["secant_ratio"] == pytest.approx(PEAK / EP / E0, rel=1e-9)
    # 1.3 EP on the straight fall: PEAK - 0.6 PEAK x 0.3 / 0.5
    assert m["post13"] == pytest.approx(1 - 0.6 * 0.6, rel=1e-9)
    # the report names what it printed
    label = "fc" if mode == "compression" else "ft"
    assert f"{label} {PEAK / 1e6:8.2f} MPa" in r.stdout
    assert f"E  {E / 1e9:8.2f} GPa" in r.stdout
    assert (d / "stress_strain.png").stat().st_size > 10000


def test_material_stops_at_the_first_break(tmp_path):
    """Snapshots from the first break on are not elastic: with the break
    before the second snapshot there is nothing to fit."""
    d = run_dir(tmp_path)
    synth.write_breaklog(d / "breaks.log", np.array([300]), np.array([1]), np.array([2]),
                         np.array([0.05]), np.array([0.1]), np.array([1]))
    r = material(str(d))
    assert r.returncode == 2
    assert "fewer than 2 elastic snapshots (first break at step 300)" in r.stderr


def test_material_names_what_is_missing(tmp_path):
    d = run_dir(tmp_path)
    (d / "log.lammps").write_text("LAMMPS (29 Sep 2021)\n")
    r = material(str(d))
    assert r.returncode == 2 and "not a log of inputs/compression/in.compression" in r.stderr
    assert str(d / "log.lammps") in r.stderr
    (d / "stress_strain.txt").unlink()
    run_dir(d)
    (d / "stress_strain.txt").unlink()
    r = material(str(d))
    assert r.returncode == 2 and "stress_strain.txt" in r.stderr
