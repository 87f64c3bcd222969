"""The ctypes route of INTERFACE.md: python3-lammps's lammps(), styles
registered by libmortar.so's mortar_register(), physics read back through
extract_fix / extract_variable / get_thermo.
"""
import ctypes
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lammps"))
import mortar_testlib as mt  # noqa: E402

from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, lammps  # noqa: E402


@pytest.fixture
def lmp():
    assert mt.LIB.exists(), f"libmortar.so not found at {mt.LIB}"
    handle = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lib = ctypes.CDLL(str(mt.LIB))
    lib.mortar_register.argtypes = [ctypes.c_void_p]
    # handle.lmp is already a ctypes.c_void_p in this python3-lammps
    lib.mortar_register(handle.lmp)
    yield handle
    handle.close()


def setup_two(lmp, tmp_path, m2, coeff, vel=None, fix_opts=""):
    data = tmp_path / "two.data"
    mt.write_data(data, [(1, 1, 0.0, 0.0, 0.4, 1.0), (2, 1, 1.0, 0.0, 0.4, m2)], [(1, 1, 1, 2)],
                  box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5)), velocities=vel)
    lmp.commands_string(mt.header() + f"""
read_data       {data}
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 {coeff}
fix             m all mortar {fix_opts}
fix             2 all enforce2d
variable        dx equal x[2]-x[1]
thermo_style    custom step ebond bonds f_m[2]
""")


def fm(lmp, k):
    """f_m[k] (1-based as in thermo) through the library interface."""
    return lmp.extract_fix("m", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k - 1)


def test_normal_oscillation_in_python(lmp, tmp_path):
    m2, kn = 2.0, 150.0
    omega = math.sqrt(kn * (1.0 + 1.0 / m2))
    v0 = 1e-3
    vel = {1: (-v0 * m2 / (1 + m2), 0.0, 0.0), 2: (v0 / (1 + m2), 0.0, 0.0)}
    setup_two(lmp, tmp_path, m2, f"kn {kn} ks 1.0", vel)
    dt = 2 * math.pi / omega / 200
    n = 700
    lmp.commands_string(f"""
fix             1 all nve/sphere disc
fix             vec all vector 1 v_dx
timestep        {float(dt)!r}
run             {n}
""")
    s = [lmp.extract_fix("vec", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k) - 1.0 for k in range(n)]
    t = [dt * (k + 1) for k in range(n)]
    period = mt.period_from_crossings(t, s)
    assert mt.rel(period, 2 * math.pi / omega) < 5e-3, (period, 2 * math.pi / omega)
    assert fm(lmp, 1) == 1.0 and lmp.get_thermo("bonds") == 1
    # normal mode is the fastest here: dt_crit = 2/omega
    assert mt.rel(fm(lmp, 5), 2.0 / omega) < 1e-9, (fm(lmp, 5), 2.0 / omega)


def test_tension_break_in_python(lmp, tmp_path):
    kn, v, dt, Ft = 100.0, 1e-3, 0.01, 0.1234
    log = tmp_path / "breaks.log"
    setup_two(lmp, tmp_path, 1.0, f"kn {kn} ks 50 tension {Ft}", fix_opts=f"log {log}")
    lmp.commands_string(f"""
group           a1 id 1
group           a2 id 2
fix             mv1 a1 move linear 0 0 0
fix             mv2 a2 move linear {v} 0 0
timestep        {dt}
run             123
""")
    # one step before the predicted break (kn v dt n > Ft first at n = 124)
    assert fm(lmp, 2) == 0.0 and lmp.get_thermo("bonds") == 1
    assert mt.rel(lmp.extract_variable("dx"), 1.0 + 123 * v * dt) < 1e-12
    lmp.command("run 1")
    assert fm(lmp, 2) == 1.0 and fm(lmp, 3) == 1.0 and fm(lmp, 4) == 0.0
    assert fm(lmp, 1) == 0.0 and lmp.get_thermo("bonds") == 0
    assert lmp.get_thermo("ebond") == 0.0
    lmp.command("unfix m")     # closes the breakage log
    recs = mt.parse_breaklog(log)
    assert len(recs) == 1 and recs[0]["step"] == 124 and recs[0]["mode"] == "tension"
    assert Ft < recs[0]["fn"] <= Ft + kn * v * dt * (1 + 1e-6)


def test_interface_snippet_verbatim(tmp_path):
    """The Python block of docs/INTERFACE.md, run as written (library path and
    deck name substituted), registers the styles: the deck's bond_style
    mortar run gives the closed-form dt_crit."""
    text = (mt.ROOT / "docs" / "INTERFACE.md").read_text()
    m = re.search(r"Python[^\n]*\n```\n(.*?)```", text, re.S)
    assert m, "no Python code block in INTERFACE.md"
    code = m.group(1)
    assert "mortar_register" in code and 'lmp.file("deck")' in code
    code = code.replace('"build/libmortar.so"', repr(str(mt.LIB)))
    deck = tmp_path / "deck"
    code = code.replace('lmp.file("deck")', f"lmp.file({str(deck)!r})")
    code += "\nprint('DTCRIT', lmp.extract_fix('m', 0, 1, 4))\n"
    mt.write_data(tmp_path / "two.data", [(1, 1, 0.0, 0.0, 0.4, 1.0), (2, 1, 1.0, 0.0, 0.4, 1.0)],
                  [(1, 1, 1, 2)], box=((-3.0, 4.0), (-3.0, 3.0), (-0.5, 0.5)))
    deck.write_text(mt.header() + f"""
read_data       {tmp_path / "two.data"}
pair_style      zero 3.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 kn 1000 ks 1
fix             m all mortar
fix             1 all nve/sphere disc
fix             2 all enforce2d
timestep        0.001
run             10
""")
    (tmp_path / "snippet.py").write_text(code)
    proc = subprocess.run(["/usr/bin/python3", "snippet.py"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120, env=dict(__import__("os").environ, **mt.MPI_ENV))
    assert proc.returncode == 0, f"INTERFACE.md snippet failed:\n{proc.stderr[-2000:]}"
    value = float(proc.stdout.split("DTCRIT")[1].split()[0])
    assert mt.rel(value, 2.0 / math.sqrt(2000.0)) < 1e-9
