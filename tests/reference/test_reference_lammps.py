"""Reference data of bond_style mortar + fix mortar (the YAML files of this
folder, written by regenerate.py from lmp-mortar at 1 rank) against the
same case run through every LAMMPS route: lmp-mortar at 1 and 2 ranks,
python3-lammps in-process, a restart in a new process and a data file read
back into a fresh box, each at both reference states ("init": `run 0` after
the loading, "run": after run_steps more steps). Per-atom values are
matched by atom ID; the tolerances are relative (refcase.rel_errors, the
YAML's epsilon keys; README.md).
"""
import os
import pickle
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest

import refcase as rc

mt = rc.mt
FIRST = sorted(rc.CASES)[0]


@pytest.fixture(scope="module")
def lmp_runs(tmp_path_factory):
    """lmp-mortar runs of the whole case, also saving the loaded state to
    p.restart and p.data, once per (case, ranks): {(case, np): (dir, state)}."""
    cache = {}

    def get(case, np_):
        if (case, np_) not in cache:
            wd = tmp_path_factory.mktemp(f"{case}-np{np_}")
            cache[case, np_] = (wd, rc.run_lammps_reference(case, wd, np_=np_, save=True))
        return cache[case, np_]
    return get


def assert_same_breaks(got, ref):
    assert [tuple(b) for b in got] == [tuple(b) for b in ref["breaks"]]


def report(what, errors):
    print(f"{what}: " + ", ".join(f"{k} {v:.1e}" for k, v in sorted(errors.items())))


def test_yaml_is_of_this_case(ref):
    """The YAML was generated from the case as refcase.py describes it now
    (a changed case needs regenerate.py), and holds a stressed, partly
    broken state: breaks of both modes before init, more after it."""
    case, y = ref
    assert y["case_parameters"] == rc.case_parameters_text(case)
    p = rc.patch(case)
    assert y["natoms"] == len(p["pos"]) and y["nbonds"] == len(p["bonds"])
    init = y["init"]["step"]
    modes = {b[3] for b in y["breaks"] if b[0] <= init}
    assert modes == {"tension", "shear"}
    assert [b for b in y["breaks"] if b[0] > init]
    intact, broken, tension, shear = y["init"]["global_vector"][:4]
    assert intact + broken == y["nbonds"] and tension + shear == broken
    assert broken == len([b for b in y["breaks"] if b[0] <= init])
    assert y["init"]["energy"] > 0 and np.abs(y["init"]["torques"][:, 1]).max() > 0
    turned_off = y["init"]["global_vector"][5]
    assert (turned_off > 0) == bool(rc.CASES[case]["turn_off"]), turned_off


def test_lmp_mortar_one_rank(ref, lmp_runs):
    """Also: write_restart and write_data between the loading and `run 0`
    leave the state alone (the YAML was made without them)."""
    case, y = ref
    _, state = lmp_runs(case, 1)
    report("1 rank", rc.compare(state, y, y["epsilon"], "lmp-mortar 1 rank"))
    assert_same_breaks(state["breaks"], y)


def test_lmp_mortar_two_ranks(ref, lmp_runs):
    case, y = ref
    wd, state = lmp_runs(case, 2)
    log = (wd / "log.lammps").read_text()
    assert "1 by 2 by 1 MPI processor grid" in log or "2 by 1 by 1 MPI processor grid" in log
    report("2 ranks", rc.compare(state, y, y["epsilon_roundoff"], "lmp-mortar 2 ranks"))
    assert_same_breaks(state["breaks"], y)


# ---------------------------------------------------------------------------
# python3-lammps: in this process, and at 2 ranks under mpirun


def test_python_in_process(ref, tmp_path):
    case, y = ref
    state = rc.run_python_reference(case, tmp_path)
    report("python", rc.compare(state, y, y["epsilon"], "python3-lammps"))
    assert_same_breaks(state["breaks"], y)


def test_python_two_ranks(ref, tmp_path):
    """The same calls from `mpirun -np 2 python3`: gather_atoms collects the
    per-atom arrays by ID from both ranks. (The first case only: the
    turned-off bonds add nothing to this route.)"""
    case, y = ref
    if case != FIRST:
        pytest.skip(f"the python 2-rank route is checked on {FIRST}")
    script = tmp_path / "ref.py"
    script.write_text(f"""
import pickle, sys
from pathlib import Path
sys.path.insert(0, {str(rc.HERE)!r})
import refcase as rc
state = rc.run_python_reference({case!r}, Path({str(tmp_path)!r}), finalize=True)
if state is not None:
    Path("state.pickle").write_bytes(pickle.dumps(state))
""")
    env = dict(os.environ, **mt.MPI_ENV)
    proc = subprocess.run(["mpirun", "-np", "2", sys.executable, str(script)], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    state = pickle.loads((tmp_path / "state.pickle").read_bytes())
    assert state["nprocs"] == 2
    report("python 2 ranks", rc.compare(state, y, y["epsilon_roundoff"], "python3-lammps 2 ranks"))
    assert_same_breaks(state["breaks"], y)


# ---------------------------------------------------------------------------
# restart and data files, continued in a new process


def continued(lmp_runs, case, np_, tmp_path, name):
    """Copy file `name` of the saved run to tmp_path; return the breaks of
    the loading (steps up to init) of that run."""
    wd, state = lmp_runs(case, np_)
    shutil.copy(wd / name, tmp_path / name)
    return [b for b in state["breaks"] if b[0] <= rc.CASES[case]["pre_steps"]]


@pytest.mark.parametrize("np_", [1, 2])
def test_read_restart(ref, lmp_runs, tmp_path, np_):
    """The loaded state from p.restart in a new process: the fixes again (fix
    move resumes from the restart), `run 0`, `run run_steps`."""
    case, y = ref
    before = continued(lmp_runs, case, np_, tmp_path, "p.restart")
    run = mt.run_lammps(rc.restart_deck(case), tmp_path, np_=np_, name="in.restart",
                        logname="log.restart")
    # every fix took its state back (fix move too: defined before delete_bonds)
    assert "Unused restart file" not in run.log
    state = rc.state_from_outputs(tmp_path, run)
    # 1 rank: the same operations in the same order, bit for bit
    eps = y["epsilon"] if np_ == 1 else y["epsilon_roundoff"]
    report(f"restart {np_}", rc.compare(state, y, eps, f"read_restart, {np_} rank(s)"))
    assert_same_breaks(before + state["breaks"], y)


@pytest.mark.parametrize("np_", [1, 2])
def test_write_data_read_data(ref, lmp_runs, tmp_path, np_):
    """p.data (write_data under `fix m all mortar data yes`) read back into a
    fresh box (`read_data ... add append fix m NULL MortarHistory`). The step
    count restarts at 0 (write_data does not keep it)."""
    case, y = ref
    before = continued(lmp_runs, case, np_, tmp_path, "p.data")
    data = tmp_path / "p.data"
    text = data.read_text()
    assert "\nMortarHistory\n" in text
    data.write_text(mt.without_zero_masses(text))
    run = mt.run_lammps(rc.data_deck(case), tmp_path, np_=np_, name="in.data", logname="log.data")
    assert not [w for w in run.warnings() if "stress-free" in w]
    state = rc.state_from_outputs(tmp_path, run, breaks_offset=rc.CASES[case]["pre_steps"])
    for tag in ("init", "run"):
        state[tag]["step"] += rc.CASES[case]["pre_steps"]
    eps = y["epsilon_roundoff"]    # fix move starts afresh: round-off in the top row
    report(f"data {np_}", rc.compare(state, y, eps, f"write_data/read_data, {np_} rank(s)"))
    assert_same_breaks(before + state["breaks"], y)


def test_a_changed_law_is_detected(ref, tmp_path, monkeypatch):
    """The comparison is sharp enough to see a small change of the law: with
    the bond dashpots 0.1 % stronger the forces differ by far more than the
    round-off tolerance, and the comparison fails. (The first case only.)"""
    case, y = ref
    if case != FIRST:
        pytest.skip(f"checked on {FIRST}")
    changed = dict(rc.CASES[case])
    changed["coeff"] = re.sub(r"damp (\S+)", lambda m: f"damp {float(m[1]) * 1.001!r}",
                              changed["coeff"])
    assert changed["coeff"] != rc.CASES[case]["coeff"]
    monkeypatch.setitem(rc.CASES, case, changed)
    state = rc.run_lammps_reference(case, tmp_path)
    errors = rc.compare(state, y, None, "changed damping")
    report("damp x 1.001", errors)
    assert max(errors["init_forces"], errors["run_forces"]) > 100 * y["epsilon_roundoff"]
    with pytest.raises(AssertionError):
        rc.compare(state, y, y["epsilon_roundoff"], "changed damping")
