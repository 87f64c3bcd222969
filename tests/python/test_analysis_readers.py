"""tools/mortar_analysis as the project's one reader of run outputs (the
tests, tools/calibrate, scenes and bench use it): thermo blocks of LAMMPS
and LIGGGHTS logs (nan rows, repeated header words, a run that stopped),
the runs' 'Loop time of', CPU-use and memory lines and the timing
breakdown, dumps in file order, a breakage log as written, a data file's
layout, and the closest periodic image (MDAnalysis minimize_vectors)
against a brute-force search."""
from __future__ import annotations

import itertools
import os
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(os.environ.get("MORTAR_ROOT", Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(ROOT / "tools"))

from mortar_analysis import (AnalysisError, loops, minimum_image, parse_log,  # noqa: E402
                             read_breaklog, read_layout, scan_file, read_rows, synth,
                             timing_breakdown)

LOG = """LAMMPS (29 Sep 2021 - Update 2)
Per MPI rank memory allocation (min/avg/max) = 1.5 | 2.25 | 3 Mbytes
Step Temp v_a c_a
0 1 2 3
10 nan 2 3
20 1 2
WARNING: something (src/x.cpp:1)
30 -inf 2 3
Loop time of 0.25 on 2 procs for 30 steps with 400 atoms

95.5% CPU use with 2 MPI tasks x 1 OpenMP threads

Performance: 1 tau/day

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg|  %CPU | %total
-----------------------------------------------------------------------
Pair    | 0.1        | 0.15       | 0.2        |   1.0 |  99.0 | 60.00
Bond    | 0.01       | 0.02       | 0.03       |   2.0 |  98.0 | 8.00
Other   |            | 0.05       |            |       |       | 20.00

Nlocal:            200 ave         210 max         190 min
Step Atoms a a m[1]
40 400 1.5 2.5 7
50 400 1.5 2.5 8
ERROR: Lost atoms (src/thermo.cpp:1)
"""


def test_thermo_blocks_keep_nan_rows_positions_and_a_stopped_run():
    blocks = parse_log(LOG)
    assert [b.names for b in blocks] == [["Step", "Temp", "v_a", "c_a"],
                                         ["Step", "Atoms", "a", "a", "m[1]"]]
    first, second = blocks
    assert first.col("Step").tolist() == [0, 10, 30]           # the short row is skipped
    t = first.col("Temp")
    assert t[0] == 1 and np.isnan(t[1]) and t[2] == -np.inf    # nan and inf rows are kept
    assert first.lines.tolist() == [4, 5, 8]
    # a repeated header word (LIGGGHTS drops v_/c_/f_) is kept by position;
    # the block that an ERROR ended is kept
    assert second.data[:, 2].tolist() == [1.5, 1.5] and second.data[:, 3].tolist() == [2.5, 2.5]
    assert second.col("m[1]").tolist() == [7, 8]


def test_loops_and_timing_breakdown():
    (loop,) = loops(LOG)
    assert (loop.seconds, loop.procs, loop.steps, loop.atoms, loop.line) == (0.25, 2, 30, 400, 9)
    assert loop.cpu_use == 95.5 and loop.memory_mb == (1.5, 2.25, 3.0)
    timing = timing_breakdown(LOG)
    assert list(timing) == ["Pair", "Bond", "Other"]
    assert timing["Bond"]["avg time"] == 0.02 and timing["Bond"]["%CPU"] == 98.0
    assert timing["Other"]["min time"] is None and timing["Other"]["avg time"] == 0.05
    assert timing_breakdown("no table here") == {}


def test_dump_frames_in_file_order_with_a_repeated_step(tmp_path):
    pos = synth.hex_positions(3, 2)
    ids = np.arange(1, 7)
    with open(tmp_path / "a.dump", "w") as f:
        for step, shift in ((100, 0.0), (0, 1.0), (100, 2.0)):
            synth.write_atom_frame(f, step, ids, np.ones(6, np.int64), pos + shift,
                                   np.full(6, 0.5))
    frames = scan_file(tmp_path / "a.dump")
    assert [fr.step for fr in frames] == [100, 0, 100]
    x = [read_rows(fr)[:, fr.columns.index("x")] for fr in frames]
    assert [float(v[0] - pos[0, 0]) for v in x] == [0.0, 1.0, 2.0]
    with pytest.raises(AnalysisError, match="not found"):
        scan_file(tmp_path / "none.dump")


def test_breaklog_as_written(tmp_path):
    path = synth.write_breaklog(tmp_path / "b.log", np.array([30, 10]), np.array([5, 2]),
                                np.array([1, 9]), np.array([0.5, 1.5]), np.zeros(2),
                                np.array([2, 1]), np.array([1.0, 2.0]))
    log = read_breaklog(path)
    assert log.comments == ["# step id1 id2 x y mode fn fs type"]
    assert log.columns["step"].tolist() == [30, 10]             # file order, ids as written
    assert log.records()[0] == dict(step=30, id1=5, id2=1, x=0.5, y=0.0, mode="shear", fn=1.0,
                                    fs=0.0, type=1)
    assert log.lines.tolist() == [2, 3]


def test_data_file_layout(tmp_path):
    ids, _, pos, radius, bonds = synth.write_patch_data(tmp_path / "s.data", 4, 3)
    text = (tmp_path / "s.data").read_text().replace("\n\nAtoms", "\n# {\"atoms\": 12}\n\nAtoms")
    (tmp_path / "s.data").write_text(text)
    lay = read_layout(tmp_path / "s.data")
    assert lay.counts["atoms"] == 12 and lay.counts["bonds"] == len(bonds)
    assert lay.comments == ['# {"atoms": 12}']
    assert len(lay.rows("Atoms")) == 12 and len(lay.rows("Bonds")) == len(bonds)
    assert lay.rows("Velocities") == []
    assert sorted(int(r[0]) for r in lay.rows("Atoms")) == ids.tolist()


def brute_force(d, lx, ly, px, py, xy):
    """Shortest of the images d + i a + j b (a = (lx, 0), b = (xy, ly))."""
    best = d.copy()
    for k, v in enumerate(d):
        cands = [v + i * np.array([lx, 0.0]) + j * np.array([xy, ly])
                 for i, j in itertools.product(range(-3, 4) if px else [0],
                                               range(-3, 4) if py else [0])]
        best[k] = min(cands, key=lambda c: np.hypot(*c))
    return best


@pytest.mark.parametrize("px,py,xy", [(True, True, 0.0), (True, False, 0.0), (False, True, 0.0),
                                      (True, True, 0.6)])
def test_minimum_image_against_brute_force(px, py, xy):
    rng = np.random.default_rng(4)
    lx, ly = 3.0, 2.0
    d = rng.uniform(-4.0, 4.0, (200, 2))
    got = minimum_image(d, (lx, ly), (px, py), xy)
    want = brute_force(d, lx, ly, px, py, xy)
    # MDAnalysis keeps the box in float32: agreement to ~1e-7 of a box length
    assert np.allclose(np.hypot(*got.T), np.hypot(*want.T), atol=1e-6)
    assert np.allclose(got, want, atol=1e-6)
    if not px:
        assert np.array_equal(got[:, 0], d[:, 0])
    assert np.array_equal(minimum_image(d, (lx, ly), (False, False)), d)
