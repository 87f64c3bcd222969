"""tools/mortar_analysis: inputs that are well-formed but not usable stop
every command with one clear error (exit status 2, no traceback):

* an atom dump (or data file) with a non-finite coordinate: the message
  names the file, the line, the step and the atom id;
* a breakage log whose breaks do not belong to the topology: `cracks` and
  `summary` check it with the same function and give the same message.
"""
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

from mortar_analysis import AnalysisError, read_data, synth  # noqa: E402
from mortar_analysis.cli import main as cli  # noqa: E402

N = 10                       # atoms per frame (a 5 x 2 hex patch)
HEADER = 9                   # header lines of a dump frame
BAD_ID = 4                   # the atom whose coordinate is not finite
BAD_STEP = 100


def write_inputs(d: Path, bad: str | None, column: int = 0) -> dict:
    """Data file, breakage log and an atom dump of 3 frames (steps 0, 100,
    200), written sorted by id; with `bad` ('nan', '-nan', 'inf') the
    coordinate `column` (0: x, 1: y) of atom BAD_ID in the frame at step 100."""
    ids, pos, bonds = synth.write_patch(d, 5, 2, 3, shuffle=False)
    b = bonds[:2]
    synth.write_breaklog(d / "breaks.log", np.array([50, 150]), ids[b[:, 0]], ids[b[:, 1]],
                         pos[b[:, 0], 0], pos[b[:, 0], 1], np.array([1, 2]))
    line = None
    if bad is not None:
        ls = (d / "a.dump").read_text().splitlines(keepends=True)
        line = (N + HEADER) + HEADER + BAD_ID        # 1-based line of the atom's row
        toks = ls[line - 1].split()
        assert toks[0] == str(BAD_ID)
        toks[2 + column] = bad
        ls[line - 1] = " ".join(toks) + "\n"
        (d / "a.dump").write_text("".join(ls))
    return dict(dir=d, line=line, bonds=bonds, ids=ids, pos=pos)


COMMANDS = {
    "figures": ["--stages", "all", "--kinds", "particles,springs,cracks"],
    "fragments": ["--stages", "all"],
    "cracks": ["--directions", "frames"],
    "movie": ["--gif"],
    "summary": [],
}


def command_line(d: Path, name: str, extra: list[str] = ()) -> list[str]:
    out = d / f"{name}.out"
    args = [name, "--data", str(d / "s.data"), "--dump", str(d / "a.dump"), "--breaks",
            str(d / "breaks.log"), "--no-progress", "--quiet"]
    if name == "fragments":
        args += ["--csv", str(d / "f.csv")]
    if name != "summary":
        args += ["-o", str(out) + (".gif" if name == "movie" else ".png")]
    return args + COMMANDS[name] + list(extra)


@pytest.mark.parametrize("name", list(COMMANDS))
def test_nonfinite_coordinate_stops_every_command(tmp_path, capsys, name):
    w = write_inputs(tmp_path, "nan")
    rc = cli(command_line(tmp_path, name))
    err = capsys.readouterr().err
    assert rc == 2, err
    dump = tmp_path / "a.dump"
    assert f"{dump}:{w['line']}:" in err, err
    assert f"step {BAD_STEP}" in err and f"atom {BAD_ID}" in err and "x = nan" in err, err
    assert "not finite" in err, err


@pytest.mark.parametrize("bad,column", [("-nan", 1), ("inf", 0), ("-inf", 1)])
def test_nonfinite_spellings_and_columns(tmp_path, capsys, bad, column):
    w = write_inputs(tmp_path, bad, column)
    rc = cli(command_line(tmp_path, "fragments"))
    err = capsys.readouterr().err
    assert rc == 2, err
    shown = {"-nan": "nan"}.get(bad, bad)
    assert f"{'xy'[column]} = {shown}" in err and f"{tmp_path / 'a.dump'}:{w['line']}:" in err


def test_nonfinite_coordinate_with_the_mdanalysis_engine(tmp_path, capsys):
    write_inputs(tmp_path, "nan")
    rc = cli(command_line(tmp_path, "fragments", ["--engine", "mdanalysis"]))
    err = capsys.readouterr().err
    assert rc == 2, err
    assert str(tmp_path / "a.dump") in err and f"step {BAD_STEP}" in err
    assert f"atom {BAD_ID}" in err and "not finite" in err


def test_nonfinite_coordinate_without_a_data_file(tmp_path, capsys):
    """The topology taken from the first frame is checked too."""
    pos = synth.hex_positions(5, 2)
    pos[BAD_ID - 1, 0] = np.nan
    with open(tmp_path / "a.dump", "w") as f:
        synth.write_atom_frame(f, 0, np.arange(1, N + 1), np.ones(N, np.int64), pos,
                               np.full(N, 0.5))
    rc = cli(["fragments", "--dump", str(tmp_path / "a.dump"), "--csv", str(tmp_path / "f.csv"),
              "-o", str(tmp_path / "f.png"), "--quiet", "--no-progress"])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert f"{tmp_path / 'a.dump'}:{HEADER + BAD_ID}:" in err and f"atom {BAD_ID}" in err


def test_nonfinite_coordinate_in_the_data_file(tmp_path):
    write_inputs(tmp_path, None)
    data = tmp_path / "s.data"
    ls = data.read_text().splitlines(keepends=True)
    k = next(i for i, ln in enumerate(ls) if ln.startswith("Atoms")) + 2 + BAD_ID - 1
    toks = ls[k].split()
    assert toks[0] == str(BAD_ID)
    toks[3] = "nan"
    ls[k] = " ".join(toks) + "\n"
    data.write_text("".join(ls))
    with pytest.raises(AnalysisError) as exc:
        read_data(data)
    assert exc.value.path == data and exc.value.line == k + 1
    assert f"atom {BAD_ID}" in str(exc.value) and "y = nan" in str(exc.value)


def test_nonfinite_coordinate_no_traceback_on_the_command_line(tmp_path):
    w = write_inputs(tmp_path, "nan")
    env = dict(os.environ, PYTHONPATH=str(TOOLS))
    proc = subprocess.run([sys.executable, "-m", "mortar_analysis",
                           *command_line(tmp_path, "figures")], capture_output=True, text=True,
                          env=env, cwd=tmp_path)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert f"{tmp_path / 'a.dump'}:{w['line']}:" in proc.stderr


def test_finite_dump_still_works(tmp_path, capsys):
    """The same inputs without the bad value: every command succeeds."""
    write_inputs(tmp_path, None)
    for name in COMMANDS:
        assert cli(command_line(tmp_path, name)) == 0, capsys.readouterr().err


def bad_breaks(tmp_path, w, kind: str) -> Path:
    """Breakage log with one break that does not belong to the data file:
    'bond' (atoms 1 and 10 exist but are not bonded), 'atom' (atom 99)."""
    ids, bonds = w["ids"], w["bonds"]
    other = {"bond": 10, "atom": 99}[kind]
    assert not any(set(ids[b]) == {1, other} for b in bonds)
    path = tmp_path / f"{kind}.log"
    synth.write_breaklog(path, np.array([50, 70]), np.array([ids[bonds[0, 0]], 1]),
                         np.array([ids[bonds[0, 1]], other]), np.zeros(2), np.zeros(2),
                         np.array([1, 2]))
    return path


def breaks_command(d: Path, name: str, data: Path, log: Path, capsys) -> tuple[int, str]:
    """Exit status and stderr of `cracks` or `summary` on the data file, the
    atom dump of d and the breakage log."""
    args = [name, "--data", str(data), "--dump", str(d / "a.dump"), "--breaks", str(log),
            "--quiet", "--no-progress"]
    if name == "cracks":
        args += ["-o", str(d / "c.png"), "--directions", "data"]
    rc = cli(args)
    return rc, capsys.readouterr().err


@pytest.mark.parametrize("kind,message", [("bond", "the break of bond 1-10 at step 70 is "
                                                    "not a bond of"),
                                           ("atom", "atom id 99 is not an atom of")])
def test_cracks_and_summary_validate_breaks_alike(tmp_path, capsys, kind, message):
    w = write_inputs(tmp_path, None)
    log = bad_breaks(tmp_path, w, kind)
    errors = {}
    for name in ("cracks", "summary"):
        rc, err = breaks_command(tmp_path, name, tmp_path / "s.data", log, capsys)
        assert rc == 2, (name, err)
        errors[name] = err.split("error: ", 1)[1]
    assert errors["cracks"] == errors["summary"]
    assert message in errors["cracks"] and str(log) in errors["cracks"]


def test_break_before_the_data_file_is_accepted_by_both(tmp_path, capsys):
    """A break at or before the data file's timestep of a bond it does not
    have happened before the file was written: both commands accept it."""
    w = write_inputs(tmp_path, None)
    ids, bonds, pos = w["ids"], w["bonds"], w["pos"]
    synth.write_data(tmp_path / "t.data", ids, np.ones(N, np.int64), pos, np.full(N, 0.5),
                     np.ones(N), bonds[1:], timestep=60)
    log = tmp_path / "early.log"
    synth.write_breaklog(log, np.array([50, 70]), ids[bonds[:2, 0]], ids[bonds[:2, 1]],
                         np.zeros(2), np.zeros(2), np.array([1, 2]))
    for name in ("cracks", "summary"):
        rc, err = breaks_command(tmp_path, name, tmp_path / "t.data", log, capsys)
        assert rc == 0, (name, err)
