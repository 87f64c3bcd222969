"""Reference data of bond_style mortar + fix mortar (the YAML files of this
folder, written by regenerate.py from lmp-mortar at 1 rank) against the
same case run through every LAMMPS route: lmp-mortar at 1 and 2 ranks,
python3-lammps in-process, a restart in a new process and a data file read
back into a fresh box, each at both reference states ("init": `run 0` after
the loading, "run": after run_steps more steps). Per-atom values are
matched by atom ID; the tolerances are relative (refcase.rel_errors, the
YAML's epsilon keys; README.md).
"""
import ctypes
import shutil

import numpy as np
import pytest

import refcase as rc

mt = rc.mt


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


def test_lmp_mortar_one_rank(ref, tmp_path):
    case, y = ref
    state = rc.run_lammps_reference(case, tmp_path)
    report("1 rank", rc.compare(state, y, y["epsilon"], "lmp-mortar 1 rank"))
    assert_same_breaks(state["breaks"], y)


def test_lmp_mortar_two_ranks(ref, tmp_path):
    case, y = ref
    state = rc.run_lammps_reference(case, tmp_path, np_=2)
    assert "1 by 2 by 1 MPI processor grid" in (tmp_path / "log.lammps").read_text() or \
        "2 by 1 by 1 MPI processor grid" in (tmp_path / "log.lammps").read_text()
    report("2 ranks", rc.compare(state, y, y["epsilon_roundoff"], "lmp-mortar 2 ranks"))
    assert_same_breaks(state["breaks"], y)


# ---------------------------------------------------------------------------
# python3-lammps, in this process


def python_state(lmp, step):
    """The reference quantities through the library interface: per-atom
    arrays by gather_atoms (ordered by ID on any number of ranks), the bond
    energy (thermo keyword), the bonds' virial (compute pb), fix mortar's
    global vector (extract_fix)."""
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
    n = lmp.get_natoms()
    ids = np.arange(1, n + 1, dtype=float)[:, None]

    def gather(name):
        return np.ctypeslib.as_array(lmp.gather_atoms(name, 1, 3)).reshape(n, 3)

    f, t, x, v, w = (gather(k) for k in ("f", "torque", "x", "v", "omega"))
    assert lmp.extract_global("ntimestep") == step
    return dict(step=step, energy=lmp.get_thermo("ebond"),
                stress=list(lmp.numpy.extract_compute("pb", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)),
                global_vector=[lmp.extract_fix("m", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k)
                               for k in range(6)],
                forces=np.hstack([ids, f[:, :2]]), torques=np.hstack([ids, t[:, 2:]]),
                pos=np.hstack([ids, x[:, :2]]), vel=np.hstack([ids, v[:, :2], w[:, 2:]]))


def test_python_in_process(ref, tmp_path, monkeypatch):
    from lammps import lammps
    case, y = ref
    monkeypatch.chdir(tmp_path)
    for name, text in rc.lammps_files(case).items():
        (tmp_path / name).write_text(text)
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lib = ctypes.CDLL(str(mt.LIB))
    lib.mortar_register.argtypes = [ctypes.c_void_p]
    lib.mortar_register(lmp.lmp)
    c = rc.CASES[case]
    try:
        lmp.commands_string(rc.lammps_loading(case))
        lmp.command("run 0")
        state = {"init": python_state(lmp, c["pre_steps"])}
        lmp.command(f"run {c['run_steps']}")
        state["run"] = python_state(lmp, c["pre_steps"] + c["run_steps"])
    finally:
        lmp.close()     # closes the breakage log
    state["breaks"] = [(b["step"], b["id1"], b["id2"], b["mode"])
                       for b in mt.parse_breaklog(tmp_path / "breaks.log")]
    report("python", rc.compare(state, y, y["epsilon"], "python3-lammps"))
    assert_same_breaks(state["breaks"], y)


# ---------------------------------------------------------------------------
# restart and data files, continued in a new process


def loaded(case, wd, np_, tail, fix_options="log breaks.log"):
    """Run the loading and `tail` (write_restart / write_data), keep its breaks."""
    mt.run_lammps(rc.lammps_loading(case, fix_options) + tail, wd, np_=np_,
                  files=rc.lammps_files(case))
    shutil.move(wd / "breaks.log", wd / "breaks.loading.log")
    return [(b["step"], b["id1"], b["id2"], b["mode"])
            for b in mt.parse_breaklog(wd / "breaks.loading.log")]


@pytest.mark.parametrize("np_", [1, 2])
def test_read_restart(ref, tmp_path, np_):
    case, y = ref
    before = loaded(case, tmp_path, np_, "write_restart   p.restart\n")
    run = mt.run_lammps(rc.restart_deck(case), tmp_path, np_=np_, name="in.restart",
                        logname="log.restart")
    state = rc.state_from_outputs(tmp_path, run)
    # 1 rank: the same operations in the same order, bit for bit; except
    # with bonds turned off again after the restart, where the "run" state
    # differs at round-off (2e-11, cause not found; the "init" state is
    # identical)
    eps = y["epsilon"] if np_ == 1 and not rc.CASES[case]["turn_off"] else y["epsilon_roundoff"]
    report(f"restart {np_}", rc.compare(state, y, eps, f"read_restart, {np_} rank(s)"))
    assert_same_breaks(before + state["breaks"], y)


@pytest.mark.parametrize("np_", [1, 2])
def test_write_data_read_data(ref, tmp_path, np_):
    """write_data under `fix m all mortar data yes`, read back into a fresh
    box (`read_data ... add append fix m NULL MortarHistory`). The step
    count restarts at 0 (write_data does not keep it)."""
    case, y = ref
    before = loaded(case, tmp_path, np_, "write_data      p.data\n",
                    fix_options="log breaks.log data yes")
    data = tmp_path / "p.data"
    data.write_text(mt.without_zero_masses(data.read_text()))
    run = mt.run_lammps(rc.data_deck(case), tmp_path, np_=np_, name="in.data", logname="log.data")
    assert not [w for w in run.warnings() if "stress-free" in w]
    state = rc.state_from_outputs(tmp_path, run, breaks_offset=rc.CASES[case]["pre_steps"])
    for tag in ("init", "run"):
        state[tag]["step"] += rc.CASES[case]["pre_steps"]
    eps = y["epsilon_roundoff"]    # fix move starts afresh: round-off in the top row
    report(f"data {np_}", rc.compare(state, y, eps, f"write_data/read_data, {np_} rank(s)"))
    assert_same_breaks(before + state["breaks"], y)


def test_a_changed_law_is_detected(ref, tmp_path, monkeypatch):
    """The comparison is sharp enough to see a small change of the law: the
    bond dashpot 0.1 % stronger fails at the YAML's epsilon."""
    case, y = ref
    changed = dict(rc.CASES[case])
    changed["coeff"] = changed["coeff"].replace("damp 0.1", "damp 0.1001")
    assert changed["coeff"] != rc.CASES[case]["coeff"]
    monkeypatch.setitem(rc.CASES, case, changed)
    state = rc.run_lammps_reference(case, tmp_path)
    with pytest.raises(AssertionError):
        rc.compare(state, y, y["epsilon_roundoff"], "changed damping")
