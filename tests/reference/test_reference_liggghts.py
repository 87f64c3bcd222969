"""The reference data of this folder (written from lmp-mortar) against the
LIGGGHTS adapter: liggghts-mortar builds the same patch itself
(create_atoms + set, fix_modify m create_bonds many; refcase.liggghts_deck)
and runs the same loading. The discs never touch, so both engines compute
the mortar law alone; they sum the bond forces in a different order, hence
the YAML's epsilon_liggghts (README.md). LIGGGHTS's global vector has the
first five entries (no turned-off bonds); its energy is fix mortar's
scalar, its bond virial compute pressure's `fix` part.
"""
import shutil

import pytest

import refcase as rc

lg = rc.lg


@pytest.fixture(scope="session", autouse=True)
def liggghts_binary():
    if not lg.LIG.exists():
        pytest.skip(f"liggghts-mortar not built ({lg.LIG}): LIGGGHTS is optional")


def lammps_bonds_only(case):
    if rc.CASES[case]["turn_off"]:
        pytest.skip("bonds turned off by delete_bonds: LAMMPS bonds only (docs/liggghts.md)")


def report(what, errors):
    print(f"{what}: " + ", ".join(f"{k} {v:.1e}" for k, v in sorted(errors.items())))


@pytest.fixture(scope="module")
def lig_runs(tmp_path_factory):
    """liggghts-mortar runs of the whole case, also saving the loaded state to
    p.restart, once per (case, ranks): {(case, np): (dir, state)}."""
    cache = {}

    def get(case, np_):
        if (case, np_) not in cache:
            wd = tmp_path_factory.mktemp(f"{case}-np{np_}")
            deck = rc.liggghts_deck(case, tail="write_restart p.restart\n" +
                                    rc.liggghts_reference_commands(case))
            run = lg.run("liggghts", deck, wd, np_=np_)
            cache[case, np_] = (wd, run, rc.state_from_outputs(wd, run))
        return cache[case, np_]
    return get


@pytest.mark.parametrize("np_", [1, 2])
def test_liggghts_against_the_reference(ref, lig_runs, np_):
    """Also: write_restart between the loading and `run 0` leaves the state alone."""
    case, y = ref
    lammps_bonds_only(case)
    _, run, state = lig_runs(case, np_)
    if np_ == 2:
        assert "2 by 1 by 1 MPI processor grid" in run.log or "1 by 2 by 1" in run.log
    errors = rc.compare(state, y, y["epsilon_liggghts"], f"liggghts-mortar {np_} rank(s)",
                        vector_len=5)
    report(f"liggghts {np_}", errors)
    assert [tuple(b) for b in state["breaks"]] == [tuple(b) for b in y["breaks"]]


@pytest.mark.parametrize("np_", [1, 2])
def test_liggghts_read_restart(ref, lig_runs, tmp_path, np_):
    """The loaded state from p.restart in a second liggghts-mortar."""
    case, y = ref
    lammps_bonds_only(case)
    wd, _, saved = lig_runs(case, np_)
    shutil.copy(wd / "p.restart", tmp_path / "p.restart")
    run = lg.run("liggghts", rc.liggghts_restart_deck(case), tmp_path, np_=np_,
                 name="in.restart", logname="log.restart")
    assert "Resetting per-atom state of Fix MORTAR_HISTORY Style MORTAR_HISTORY" in run.log
    state = rc.state_from_outputs(tmp_path, run)
    errors = rc.compare(state, y, y["epsilon_liggghts"], f"liggghts-mortar restart {np_}",
                        vector_len=5)
    report(f"liggghts restart {np_}", errors)
    before = [b for b in saved["breaks"] if b[0] <= rc.CASES[case]["pre_steps"]]
    assert before + [tuple(b) for b in state["breaks"]] == [tuple(b) for b in y["breaks"]]
