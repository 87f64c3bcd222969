"""tools/mortar_analysis on the output of a real run: the tiny notched-plate
deck of tools/mortar_analysis/examples run through build/lmp-mortar on 1 and
2 MPI ranks. The tool's intact-spring count of every frame (bond-dump rows,
and data file minus breakage log) equals the fix's thermo count f_m[1]; the
break counts equal f_m[2..4]; both atom-dump engines agree; every
subcommand produces its picture."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(os.environ.get("MORTAR_ROOT", Path(__file__).resolve().parents[2]))
TOOLS = ROOT / "tools"
sys.path.insert(0, str(TOOLS))
sys.path.insert(0, str(ROOT / "tests" / "lammps"))

import mortar_testlib as mt  # noqa: E402
from mortar_analysis import AtomTrajectory, Run, RunFiles, read_breaks  # noqa: E402
from mortar_analysis.cli import main as cli  # noqa: E402
from mortar_analysis.commands.movie import make_movie  # noqa: E402
from mortar_analysis.commands.summary import disagreements, frame_table  # noqa: E402

DECK = TOOLS / "mortar_analysis" / "examples" / "in.notched"
TINY = {"nx": 8, "ny": 8, "notch": 3, "nrun": 4000, "npost": 4000, "nout": 200}


def run_deck(workdir: Path, np_: int):
    assert mt.LMP.exists(), f"lmp-mortar not found at {mt.LMP}; build the project first"
    return mt.run_lammps(DECK.read_text(), workdir, np_=np_, variables=TINY, timeout=240)


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    d = tmp_path_factory.mktemp("serial")
    return run_deck(d, 1)


@pytest.fixture(scope="module")
def mpi(tmp_path_factory):
    d = tmp_path_factory.mktemp("mpi")
    return run_deck(d, 2)


def files(r, **kw) -> RunFiles:
    d = r.dir
    base = dict(data=str(d / "notched.data"), dumps=[str(d / "atoms.dump")],
                bonds=[str(d / "bonds.dump")], breaks=[str(d / "breaks.log")],
                log=str(d / "log.lammps"), warn=False, progress=False)
    base.update(kw)
    return RunFiles(**base)


def check_counts_against_thermo(r):
    run = Run(files(r))
    rows = frame_table(run)
    assert len(rows) == TINY["nrun"] // TINY["nout"] + TINY["npost"] // TINY["nout"] + 1
    assert disagreements(rows) == []
    thermo = {}
    for block in r.thermo:            # the deck's first block (run 0) has no f_m[1]
        if "f_m[1]" in block:
            for k, s in enumerate(block["Step"].astype(int)):
                thermo[int(s)] = tuple(block[f"f_m[{c}]"][k] for c in (1, 2, 3, 4))
    broke = 0
    for row in rows:
        intact, broken, tension, shear = thermo[row["step"]]
        assert row["intact_dump"] == intact, row
        assert row["intact_breaks"] == intact, row
        assert row["intact_thermo"] == intact, row
        assert (row["broken"], row["tension"], row["shear"]) == (broken, tension, shear), row
        broke = max(broke, row["broken"])
    assert broke > 0, "the tiny deck broke no spring: the test would prove nothing"
    # the breaks dump (breaks N local array) gives the same breaks as the log
    bl = read_breaks(r.dir / "breaks.log")
    bd = read_breaks(r.dir / "breaks.dump")
    assert np.array_equal(bl.step, bd.step) and np.array_equal(bl.id1, bd.id1)
    assert np.array_equal(bl.id2, bd.id2) and np.array_equal(bl.mode, bd.mode)
    run2 = Run(files(r, breaks=[str(r.dir / "breaks.dump")], bonds=[]))
    assert disagreements(frame_table(run2)) == []
    return rows


def test_intact_count_per_frame_equals_thermo_serial(serial):
    check_counts_against_thermo(serial)


def test_intact_count_per_frame_equals_thermo_mpi(mpi):
    # the 2-rank dump lists atoms in rank order, not by id
    run = Run(files(mpi))
    info = run.atom_index.frames[-1]
    from mortar_analysis.dumpfile import read_columns
    ids = read_columns(info)["id"]
    assert np.any(np.diff(ids) < 0)
    check_counts_against_thermo(mpi)


def test_engines_agree(serial):
    run = Run(files(serial))
    native = run.trajectory
    mda = AtomTrajectory(run.files.dumps, run.topology, engine="mdanalysis",
                         index=run.atom_index)
    for info in run.atom_index.select("first,#10,last"):
        a, b = native.read(info), mda.read(info)
        assert np.array_equal(a.ids, b.ids)
        scale = np.abs(a.pos).max()
        assert np.abs(a.pos - b.pos).max() <= 1e-6 * scale      # float32 in MDAnalysis
        assert np.allclose(a.vel, b.vel, rtol=1e-5, atol=1e-7 * np.abs(a.vel).max() + 1e-30)
        # native: radius of the dump (6 digits), mdanalysis: of the data file
        assert np.allclose(a.radius, b.radius, rtol=1e-5) and np.array_equal(a.mass, b.mass)


def test_subcommands_make_their_pictures(serial, tmp_path):
    d = serial.dir
    common = ["--data", str(d / "notched.data"), "--dump", str(d / "atoms.dump"), "--bonds",
              str(d / "bonds.dump"), "--breaks", str(d / "breaks.log"), "--log",
              str(d / "log.lammps"), "--no-progress", "--quiet"]
    out = tmp_path
    assert cli(["figures", *common, "--stages", "first,3800,last", "--kinds",
                "particles,springs,forces,cracks", "-o", str(out / "fig.png"),
                "--dpi", "60"]) == 0
    assert cli(["cracks", *common, "--x", "v_dd", "-o", str(out / "cr.png"), "--dpi",
                "60"]) == 0
    assert cli(["fragments", *common, "--stages", "every:5", "--csv", str(out / "fr.csv"),
                "-o", str(out / "fr.png"), "--dpi", "60"]) == 0
    assert cli(["curve", *common, "--x", "v_dd", "--y", "v_load", "--y2", "f_m[2]",
                "--steps", "0:4000", "-o", str(out / "curve.png"), "--dpi", "60"]) == 0
    assert cli(["movie", *common, "--every", "6", "--dpi", "50", "--width", "3",
                "-o", str(out / "m.mp4")]) == 0
    for name in ("fig.png", "cr.png", "fr.png", "curve.png", "m.mp4"):
        assert (out / name).stat().st_size > 2000, name
    run = Run(files(serial))
    gif = make_movie(run, out / "m.mp4", "every:8", kind="particles", width=2.5, dpi=40,
                     ffmpeg=None)
    assert gif.suffix == ".gif" and gif.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    # at the end the plate is in two pieces (at least), the top one pulled away
    snap = run.trajectory.read(run.atom_index.frames[-1])
    fr = run.fragments(snap)
    assert len(fr) >= 2 and fr.size[1] > 10
    assert fr.status[1] == "separated" and fr.v_away[1] > 0


def test_command_line_from_tools_directory(serial):
    """python3 -m mortar_analysis works with cwd=tools (as docs/analysis.md says)."""
    d = serial.dir
    proc = subprocess.run([sys.executable, "-m", "mortar_analysis", "summary", "--data",
                           str(d / "notched.data"), "--bonds", str(d / "bonds.dump"),
                           "--breaks", str(d / "breaks.log"), "--log", str(d / "log.lammps"),
                           "--check"], cwd=TOOLS, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "agree with the thermo column" in proc.stdout
    assert proc.stderr == ""
