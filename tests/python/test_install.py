"""Installation as users know it (README, "Installed programs and tools").

1. `cmake --install <build> --prefix P` puts lmp-mortar (and liggghts-mortar
   when built) in P/bin and libmortar.so in P/lib; the installed lmp-mortar
   loads the installed libmortar (RPATH $ORIGIN/../lib, not the build tree)
   and runs a deck with bond_style mortar: two bonded discs, bond stretched
   by 0.01 at kn = 100, so the bond force on disc 2 is exactly -1.
2. `pip install` of the checkout (pyproject.toml) into a venv of Debian's
   python3 that sees its numpy, matplotlib and MDAnalysis, without network
   (--no-index): mortar-analysis, mortar-scenes and mortar-calibrate are
   scripts of the venv, and `python -m mortar_analysis` runs from an
   unrelated directory (the "No module named mortar_analysis" of issue 13).
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(os.environ.get("MORTAR_ROOT", Path(__file__).resolve().parents[2]))
BUILD = Path(os.environ.get("MORTAR_LMP", ROOT / "build" / "lmp-mortar")).parent
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1", PIP_FIND_LINKS="", PIP_NO_INDEX="1")
ENV.pop("PYTHONPATH", None)

DECK = """units lj
dimension 2
atom_style hybrid sphere bond
atom_modify map array
boundary f f p
newton on
comm_modify vel yes
read_data two.data
pair_style zero 2.0
pair_coeff * *
special_bonds lj 1 1 1
bond_style mortar
bond_coeff 1 kn 100 ks 40
fix m all mortar
fix 2 all enforce2d
run 0
variable fx2 equal fx[2]
set atom 2 x 1.01
run 0
print "FX2 ${fx2}"
"""

DATA = """two discs

2 atoms
1 bonds
1 atom types
1 bond types

-3 4 xlo xhi
-3 3 ylo yhi
-0.5 0.5 zlo zhi

Atoms # hybrid

1 1 0.0 0.0 0.0 0.8 1.0 1
2 1 1.0 0.0 0.0 0.8 1.0 1

Bonds

1 1 1 2
"""


def test_cmake_install_puts_programs_and_library_where_users_find_them(tmp_path):
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(BUILD), "--prefix", str(prefix)], check=True,
                   capture_output=True, text=True)
    lmp = prefix / "bin" / "lmp-mortar"
    libs = sorted(prefix.glob("lib*/**/libmortar*"))       # lib/ (or lib/<triplet>/ for /usr)
    assert lmp.is_file() and os.access(lmp, os.X_OK)
    assert [p.name for p in libs] == ["libmortar.so"]
    if (BUILD / "liggghts-mortar").exists():
        assert (prefix / "bin" / "liggghts-mortar").is_file()
    ldd = subprocess.run(["ldd", str(lmp)], capture_output=True, text=True, check=True).stdout
    line = [ln for ln in ldd.splitlines() if "libmortar.so" in ln][0]
    assert Path(line.split("=>")[1].split("(")[0].strip()).resolve() == libs[0].resolve(), line
    wd = tmp_path / "run"
    wd.mkdir()
    (wd / "two.data").write_text(DATA)
    (wd / "in.two").write_text(DECK)
    out = subprocess.run([str(lmp), "-in", "in.two", "-log", "none"], cwd=wd, env=ENV,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    fx2 = float([ln for ln in out.stdout.splitlines() if ln.startswith("FX2 ")][-1].split()[1])
    assert fx2 == pytest.approx(-1.0, rel=1e-9)


def test_pip_install_of_the_checkout_gives_the_commands(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", str(venv)], check=True)
    src = tmp_path / "src"          # a copy: the build must not write into the checkout
    def skip(d, names):
        top = Path(d) == ROOT
        return [n for n in names if n in (".git", "__pycache__") or n.endswith(".egg-info")
                or (top and (n.startswith("build") or n == "out"))]
    shutil.copytree(ROOT, src, ignore=skip)
    r = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-index", "--no-build-isolation", str(src)],
                       env=ENV, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    for cmd in ("mortar-analysis", "mortar-scenes", "mortar-calibrate"):
        assert (venv / "bin" / cmd).is_file(), cmd
    elsewhere = tmp_path / "some_output_folder"
    elsewhere.mkdir()
    h = subprocess.run([str(venv / "bin" / "mortar-analysis"), "--help"], cwd=elsewhere, env=ENV,
                       capture_output=True, text=True)
    assert h.returncode == 0 and h.stdout.startswith("usage:"), h.stdout + h.stderr
    for sub in ("figures", "cracks", "fragments", "curve", "movie"):
        assert sub in h.stdout, sub
    m = subprocess.run([str(venv / "bin" / "python"), "-m", "mortar_analysis", "--help"], cwd=elsewhere,
                       env=ENV, capture_output=True, text=True)
    assert m.returncode == 0 and m.stdout == h.stdout
    s = subprocess.run([str(venv / "bin" / "mortar-scenes"), "--help"], cwd=elsewhere, env=ENV,
                       capture_output=True, text=True)
    assert s.returncode == 0 and "build" in s.stdout, s.stdout + s.stderr
    # the installed package is the copy's, not the checkout's tools/
    where = subprocess.run([str(venv / "bin" / "python"), "-c",
                            "import mortar_analysis, scenes; print(mortar_analysis.__file__, scenes.__file__)"],
                           cwd=elsewhere, env=ENV, capture_output=True, text=True, check=True).stdout
    assert str(ROOT / "tools") not in where, where
