"""tools/mortar_analysis: every bad input gives an AnalysisError (exit
status 2 on the command line) whose message names the file and the line:
missing, empty, truncated and malformed dumps, a dump or bond dump that does
not match the data file, stages that do not exist, bad breakage logs and
data files."""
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

from mortar_analysis import (AnalysisError, DumpIndex, Run, RunFiles,  # noqa: E402
                             read_breaks, read_columns, read_data)
from mortar_analysis import synth  # noqa: E402
from mortar_analysis.cli import main as cli  # noqa: E402

N = 10                     # atoms per frame
LINES_PER_FRAME = 9 + N


def make_inputs(d: Path, nframes: int = 3):
    return synth.write_patch(d, 5, 2, nframes)       # N = 10 atoms


def lines(p: Path) -> list[str]:
    return p.read_text().splitlines(keepends=True)


def expect(fn, *match: str) -> AnalysisError:
    with pytest.raises(AnalysisError) as exc:
        fn()
    text = str(exc.value)
    for m in match:
        assert m in text, f"{m!r} not in {text!r}"
    return exc.value


def test_truncated_dump_names_file_and_line(tmp_path):
    make_inputs(tmp_path)
    dump = tmp_path / "a.dump"
    ls = lines(dump)
    # frame 3: header lines 39..47 (ITEM: ATOMS at 47), rows 48..57; keep 4 rows
    # and half of the fifth
    cut = ls[:2 * LINES_PER_FRAME + 9 + 4]
    half = ls[2 * LINES_PER_FRAME + 9 + 4]
    dump.write_text("".join(cut) + half[: len(half) // 2])
    err = expect(lambda: DumpIndex.scan(dump, "atom dump"), "truncated", "step 200",
                 "announces 10", "ends after 4")
    assert err.path == dump and err.line == 52
    assert str(err).startswith(f"{dump}:52: ")


def test_truncated_dump_on_the_command_line(tmp_path):
    make_inputs(tmp_path)
    dump = tmp_path / "a.dump"
    dump.write_text("".join(lines(dump)[: LINES_PER_FRAME + 12]))
    env = dict(os.environ, PYTHONPATH=str(TOOLS))
    proc = subprocess.run([sys.executable, "-m", "mortar_analysis", "figures", "--data",
                           str(tmp_path / "s.data"), "--dump", str(dump), "-o",
                           str(tmp_path / "x.png")], capture_output=True, text=True, env=env,
                          cwd=tmp_path)
    assert proc.returncode == 2
    assert f"{dump}:{LINES_PER_FRAME + 13}: truncated" in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


def test_truncated_header_and_interrupted_frame(tmp_path):
    make_inputs(tmp_path)
    dump = tmp_path / "a.dump"
    ls = lines(dump)
    # the file ends right after 'ITEM: NUMBER OF ATOMS' of frame 2
    dump.write_text("".join(ls[: LINES_PER_FRAME + 3]))
    err = expect(lambda: DumpIndex.scan(dump), "truncated", "NUMBER OF ATOMS")
    assert err.line == LINES_PER_FRAME + 3
    # frame 2 cut after 3 rows, then frame 3 follows (a run appended to a
    # crashed one): the ITEM line of frame 3 is reported
    dump.write_text("".join(ls[: LINES_PER_FRAME + 9 + 3] + ls[2 * LINES_PER_FRAME:]))
    err = expect(lambda: DumpIndex.scan(dump), "truncated frame", "step 100", "only 3")
    assert err.line == LINES_PER_FRAME + 9 + 3 + 1
    # more rows than announced
    extra = ls[: LINES_PER_FRAME] + [ls[LINES_PER_FRAME - 1]] + ls[LINES_PER_FRAME:]
    dump.write_text("".join(extra))
    err = expect(lambda: DumpIndex.scan(dump), "more rows")
    assert err.line == LINES_PER_FRAME + 1


@pytest.mark.parametrize("chunk", [5, 7, 13, 64, 1000])
def test_index_pass_does_not_depend_on_chunk_size(tmp_path, monkeypatch, chunk):
    """The index pass reads in fixed chunks; frames, truncation and ITEM
    lines among rows are found wherever the chunk boundaries fall."""
    import mortar_analysis.dumpfile as df
    make_inputs(tmp_path)
    dump = tmp_path / "a.dump"
    ls = lines(dump)
    ref = DumpIndex.scan(dump)
    cases = {"interrupted": "".join(ls[: LINES_PER_FRAME + 9 + 3] + ls[2 * LINES_PER_FRAME:]),
             "cut": "".join(ls[: 2 * LINES_PER_FRAME + 9 + 4]),
             "no final newline": "".join(ls)[:-1]}
    monkeypatch.setattr(df, "_CHUNK", chunk)
    small = DumpIndex.scan(dump)
    assert [(f.step, f.data_offset, f.data_size, f.data_line) for f in small.frames] == \
        [(f.step, f.data_offset, f.data_size, f.data_line) for f in ref.frames]
    lines_seen = {}
    for name, text in cases.items():
        p = tmp_path / f"{name}.dump"
        p.write_text(text)
        if name == "no final newline":
            assert DumpIndex.scan(p).steps.tolist() == [0, 100, 200]
            continue
        with pytest.raises(AnalysisError) as exc:
            DumpIndex.scan(p)
        lines_seen[name] = exc.value.line
    assert lines_seen == {"interrupted": LINES_PER_FRAME + 9 + 3 + 1,
                          "cut": 2 * LINES_PER_FRAME + 9 + 4 + 1}


def test_malformed_rows(tmp_path):
    make_inputs(tmp_path)
    dump = tmp_path / "a.dump"
    ls = lines(dump)
    row = LINES_PER_FRAME + 9 + 3          # 1-based line of the 3rd row of frame 2
    bad = list(ls)
    bad[row - 1] = bad[row - 1].replace(" ", " abc ", 1)
    dump.write_text("".join(bad))
    index = DumpIndex.scan(dump)           # structure is fine ...
    err = expect(lambda: read_columns(index.at(100)), "malformed row")  # ... the numbers not
    assert err.line == row
    bad = list(ls)
    bad[row - 1] = " ".join(bad[row - 1].split()[:-1]) + "\n"
    dump.write_text("".join(bad))
    err = expect(lambda: read_columns(DumpIndex.scan(dump).at(100)), "malformed row",
                 "values")
    assert err.line == row
    dump.write_text("".join(ls).replace("ITEM: TIMESTEP\n100", "ITEM: TIMESTEP\nx100"))
    err = expect(lambda: DumpIndex.scan(dump), "malformed timestep")
    assert err.line == LINES_PER_FRAME + 2


def test_missing_empty_and_wrong_files(tmp_path):
    make_inputs(tmp_path)
    expect(lambda: DumpIndex.scan(tmp_path / "nope.dump", "atom dump"), "nope.dump",
           "atom dump not found")
    (tmp_path / "empty.dump").write_text("")
    expect(lambda: DumpIndex.scan(tmp_path / "empty.dump"), "empty.dump:1:", "no frame")
    (tmp_path / "text.dump").write_text("hello\n")
    expect(lambda: DumpIndex.scan(tmp_path / "text.dump"), "text.dump:1:", "ITEM:")
    expect(lambda: DumpIndex.scan(str(tmp_path / "atoms.*.dump")), "no file matches")
    # a dump local given where an atom dump is expected
    with open(tmp_path / "b.dump", "w") as f:
        synth.write_bond_frame(f, 0, np.array([1]), np.array([2]), np.zeros((1, 2)),
                               np.zeros(1), np.zeros(1), np.ones(1, np.int64),
                               ((0, 1), (0, 1), (0, 1)))
    err = expect(lambda: DumpIndex.scan(tmp_path / "b.dump", "atom dump", kind="ATOMS"),
                 "not a dump custom")
    assert err.line == 9


def test_dump_that_does_not_match_the_data_file(tmp_path):
    ids, pos, bonds = make_inputs(tmp_path)
    radius = np.full(N, 0.5)
    with open(tmp_path / "m.dump", "w") as f:
        synth.write_atom_frame(f, 0, ids, np.ones(N, np.int64), pos, radius)
        synth.write_atom_frame(f, 100, ids[:-1], np.ones(N - 1, np.int64), pos[:-1],
                               radius[:-1])
        t = np.ones(N, np.int64)
        t[3] = 2
        synth.write_atom_frame(f, 200, ids, t, pos, radius)
        synth.write_atom_frame(f, 300, ids + 1, np.ones(N, np.int64), pos, radius)
    run = Run(RunFiles(data=str(tmp_path / "s.data"), dumps=[str(tmp_path / "m.dump")],
                       warn=False))
    run.trajectory.read(run.atom_index.at(0))
    err = expect(lambda: run.trajectory.read(run.atom_index.at(100)), "does not match",
                 "s.data", "9 atoms", "atom id 10 of it is not in the dump")
    assert err.path == tmp_path / "m.dump" and err.line == LINES_PER_FRAME + 1
    expect(lambda: run.trajectory.read(run.atom_index.at(200)), "atom 4 has type 2")
    expect(lambda: run.trajectory.read(run.atom_index.at(300)),
           "atom id 11 of the dump is not in it")


def test_stage_that_does_not_exist(tmp_path):
    make_inputs(tmp_path)
    index = DumpIndex.scan(tmp_path / "a.dump", "atom dump")
    expect(lambda: index.select("150"), "stage 150 does not exist", "a.dump",
           "steps 0, 100, 200", "nearest: 100")
    expect(lambda: index.select("#7"), "stage #7 does not exist", "3 frames")
    expect(lambda: index.select("500:900"), "holds no frame")
    expect(lambda: index.select("middle"), "bad stage 'middle'")
    assert [f.step for f in index.select("last,first,every:2,#1")] == [200, 0, 100]
    rc = cli(["figures", "--data", str(tmp_path / "s.data"), "--dump", str(tmp_path / "a.dump"),
              "--stages", "0,150", "-o", str(tmp_path / "f.png"), "--quiet"])
    assert rc == 2


def test_bond_dump_and_breaks_that_do_not_match(tmp_path):
    ids, pos, bonds = make_inputs(tmp_path)
    nb = len(bonds)
    mid = np.zeros((nb + 1, 2))
    i1 = np.append(ids[bonds[:, 0]], 1)
    i2 = np.append(ids[bonds[:, 1]], 10)          # 1-10 is not a bond
    with open(tmp_path / "b.dump", "w") as f:
        synth.write_bond_frame(f, 0, i1, i2, mid, np.zeros(nb + 1), np.zeros(nb + 1),
                               np.ones(nb + 1, np.int64), ((0, 1), (0, 1), (0, 1)))
    run = Run(RunFiles(data=str(tmp_path / "s.data"), bonds=[str(tmp_path / "b.dump")],
                       warn=False))
    err = expect(lambda: run.bonds_at(0), "bond dump does not match", "bond 1-10")
    assert err.line == 9 + nb + 1
    synth.write_breaklog(tmp_path / "x.log", np.array([5, 7]), np.array([1, 1]),
                         np.array([2, 10]), np.zeros(2), np.zeros(2), np.array([1, 2]))
    run = Run(RunFiles(data=str(tmp_path / "s.data"), breaks=[str(tmp_path / "x.log")],
                       warn=False))
    assert len(run.bonds_at(6)) == nb - 1
    expect(lambda: run.bonds_at(8), "bond 1-10 at step 7 is not a bond", "x.log")
    # forces need the bond dump
    run = Run(RunFiles(data=str(tmp_path / "s.data"), dumps=[str(tmp_path / "a.dump")],
                       warn=False))
    expect(lambda: run.bonds_at(100, need_forces=True), "needs the bond dump")


def test_bad_breakage_log_and_data_file(tmp_path):
    make_inputs(tmp_path)
    log = tmp_path / "bad.log"
    log.write_text("# step id1 id2 x y mode fn fs type\n"
                   "10 1 2 0.5 0.0 tension 1.0 0.0 1\n"
                   "12 2 3 0.5 0.0 sideways 1.0 0.0 1\n")
    err = expect(lambda: read_breaks(log), "neither tension nor shear")
    assert err.line == 3
    log.write_text("10 1 2 0.5 0.0 tension 1.0 0.0\n")
    assert expect(lambda: read_breaks(log), "9").line == 1
    data = tmp_path / "s.data"
    ls = lines(data)
    k = next(i for i, ln in enumerate(ls) if ln.startswith("Atoms")) + 2 + 4   # 5th atom
    bad = list(ls)
    toks = bad[k].split()
    toks[2] = "1.0x"
    bad[k] = " ".join(toks) + "\n"
    (tmp_path / "bad.data").write_text("".join(bad))
    err = expect(lambda: read_data(tmp_path / "bad.data"), "Atoms section", "not a number")
    assert err.line == k + 1
    bad = list(ls)
    del bad[k]
    (tmp_path / "short.data").write_text("".join(bad))
    expect(lambda: read_data(tmp_path / "short.data"), "9 lines", "10 atoms")
    (tmp_path / "none.data").write_text("title\n\nhello\n")
    expect(lambda: read_data(tmp_path / "none.data"), "not a LAMMPS data file")
