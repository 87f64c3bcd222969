"""tools/mortar_analysis streams: memory does not grow with the number of
frames; one file per frame (atoms.*.dump) is ordered by step, not by name;
repeated steps keep the last frame; the progress bar shows."""
from __future__ import annotations

import os
import sys
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(os.environ.get("MORTAR_ROOT", Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(ROOT / "tools"))

from mortar_analysis import AtomTrajectory, DumpIndex, Run, RunFiles  # noqa: E402
from mortar_analysis import synth  # noqa: E402
from mortar_analysis.commands.fragments import fragments_table  # noqa: E402

NX, NY = 50, 40            # 2000 discs


def write_run(d: Path, nframes: int, per_file: bool = False):
    ids, types, pos, radius, bonds = synth.write_patch_data(d / "r.data", NX, NY)
    n = len(pos)
    rng = np.random.default_rng(0)
    y_cut = pos[:, 1].mean()
    cut = (pos[bonds[:, 0], 1] < y_cut) != (pos[bonds[:, 1], 1] < y_cut)
    cb = bonds[cut]
    mid = 0.5 * (pos[cb[:, 0]] + pos[cb[:, 1]])
    steps = 100 * np.arange(nframes)
    brk = np.linspace(0, steps[-1], len(cb)).astype(np.int64)
    synth.write_breaklog(d / "b.log", brk, ids[cb[:, 0]], ids[cb[:, 1]], mid[:, 0], mid[:, 1],
                         np.ones(len(cb), np.int64))
    paths = []
    f = None if per_file else open(d / "a.dump", "w")
    for k, s in enumerate(steps):
        p = pos.copy()
        p[pos[:, 1] > y_cut, 1] += 0.01 * k
        vel = np.zeros((n, 2))
        vel[pos[:, 1] > y_cut, 1] = 0.1
        if per_file:
            path = d / f"atoms.{s}.dump"
            with open(path, "w") as g:
                synth.write_atom_frame(g, int(s), ids, types, p, radius, vel, rng=rng)
            paths.append(path)
        else:
            synth.write_atom_frame(f, int(s), ids, types, p, radius, vel, rng=rng)
    if f is not None:
        f.close()
        paths = [d / "a.dump"]
    return paths


def peak_bytes(fn) -> int:
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_memory_does_not_grow_with_frames(tmp_path):
    peaks = {}
    for nframes in (4, 40):
        d = tmp_path / f"f{nframes}"
        d.mkdir()
        write_run(d, nframes)
        run = Run(RunFiles(data=str(d / "r.data"), dumps=[str(d / "a.dump")],
                           breaks=[str(d / "b.log")], warn=False))
        # read before measuring: topology and breaks do not depend on the number of
        # frames; the index pass reads in fixed 2 MB chunks
        run.topology
        run.breaks
        run.atom_index

        def work():
            evo, shown = fragments_table(run, "all", d / "f.csv", panels=2, progress=False)
            assert len(evo.steps) == nframes and len(shown) == 2
            assert evo.count[-1] == 2 and shown[-1][0].size.tolist() == [1000, 1000]

        peaks[nframes] = peak_bytes(work)
    # ten times the frames, (nearly) the same peak: frames are not accumulated
    print(peaks)
    assert peaks[40] < 1.25 * peaks[4] + 200_000, peaks


def test_one_file_per_frame_sorted_by_step(tmp_path):
    paths = write_run(tmp_path, 12, per_file=True)
    names = sorted(p.name for p in paths)               # by name: 0, 100, 1000, 1100, 200 ...
    assert names[:3] == ["atoms.0.dump", "atoms.100.dump", "atoms.1000.dump"]
    index = DumpIndex.scan([str(tmp_path / "atoms.*.dump")], "atom dump")
    assert index.steps.tolist() == list(range(0, 1200, 100))
    assert len(index.paths) == 12 and index.duplicates == 0
    run = Run(RunFiles(data=str(tmp_path / "r.data"), dumps=[str(tmp_path / "atoms.*.dump")],
                       warn=False))
    native = run.trajectory
    frames = run.atom_index.select("every:5")
    assert [f.step for f in frames] == [0, 500, 1000, 1100]
    pos = [s.pos for s in native.iterate(frames, progress=False)]
    mda = AtomTrajectory(run.files.dumps, run.topology, engine="mdanalysis",
                         index=run.atom_index)
    for p, s in zip(pos, mda.iterate(frames, progress=False)):
        assert np.abs(p - s.pos).max() < 1e-4


def test_repeated_steps_keep_the_last_frame(tmp_path):
    pos = synth.hex_positions(3, 2)
    n = len(pos)
    ids = np.arange(1, n + 1)
    t = np.ones(n, np.int64)
    r = np.full(n, 0.5)
    with open(tmp_path / "a.dump", "w") as f:
        synth.write_atom_frame(f, 0, ids, t, pos, r)
        synth.write_atom_frame(f, 100, ids, t, pos, r)
        synth.write_atom_frame(f, 100, ids, t, pos + 1.0, r)   # a run's 'first yes' frame
        synth.write_atom_frame(f, 200, ids, t, pos, r)
    index = DumpIndex.scan(tmp_path / "a.dump")
    assert index.steps.tolist() == [0, 100, 200] and index.duplicates == 1
    traj = AtomTrajectory(None, None, index=index)
    assert np.allclose(traj.read(index.at(100)).pos, pos + 1.0)


def test_progress_bar(tmp_path, capsys):
    write_run(tmp_path, 3)
    run = Run(RunFiles(data=str(tmp_path / "r.data"), dumps=[str(tmp_path / "a.dump")],
                       warn=False))
    list(run.trajectory.iterate(run.atom_index.frames, progress=True, desc="reading"))
    err = capsys.readouterr().err
    assert "reading" in err and "/3 [" in err
