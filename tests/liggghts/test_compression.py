"""The compression experiment in LIGGGHTS (inputs/compression/
in.compression.liggghts) against the LAMMPS deck (in.compression), small
specimen (-var small 1: 12 x 28 discs, 929 bonds), at 1 and 2 MPI ranks.

Same packing (both decks build it from the same lattice and position hash)
and coefficients. Expected, with the tolerance and its reason:
  * elastic stiffness and the stress before the first break: the same to
    1e-6 relative. The bonds are computed identically; what is left comes
    from the contacts of the end discs with the platens, where the stock
    contact laws differ by design (tangential lever arm R - delta/2 in
    LIGGGHTS, Coulomb cap of the tangential dashpot; see
    test_contacts_crosscheck.py). Measured: 4e-8.
  * with those differences switched off (frictionless contacts, no
    dashpots: the same deck edits in both engines) the stress before the
    first break agrees to round-off (bound 3e-9), i.e. as closely as each engine agrees
    with itself on 1 and 2 ranks (measured 5e-10 and 6e-10 after 27 000
    steps).
  * the same first breaks (step, bond), the same number of bonds broken at
    the peak within 5 %, the peak stress within 1 %, the bonds broken at the
    end within 10 %: after the first breaks the cascade is chaotic, as it is
    between 1 and 2 ranks of one engine.
"""
import re

import numpy as np
import pytest

import lgtest as lg

LMP_DECK = lg.ROOT / "inputs" / "compression" / "in.compression"
LIG_DECK = lg.ROOT / "inputs" / "compression" / "in.compression.liggghts"


def run_deck(engine, workdir, np_=1, variables=None, deck=None):
    deck = deck or (LIG_DECK if engine == "liggghts" else LMP_DECK)
    v = {"small": 1}
    v.update(variables or {})
    r = lg.run(engine, None, workdir, np_=np_, variables=v, input_path=deck, timeout=900,
               logname="log.txt")
    ss = lg.table(workdir / "stress_strain.txt")
    return dict(run=r, ss=ss, breaks=lg.parse_breaklog(workdir / "breaks.log"))


def align(a, b):
    """Rows of stress_strain a and b taken at the same step (same strain to
    round-off: the platens are moved by fix move in both)."""
    ia, ib = [], []
    j = 0
    for i in range(len(b)):
        while j < len(a) and a[j, 0] < b[i, 0] - 1e-12 * max(1e-9, abs(b[i, 0])):
            j += 1
        if j < len(a) and abs(a[j, 0] - b[i, 0]) <= 1e-12 * max(1e-9, abs(b[i, 0])):
            ia.append(j)
            ib.append(i)
    return a[ia], b[ib]


def prebreak(a, b):
    """Aligned samples before the first break in either, with stress > 1 MPa."""
    a, b = align(a, b)
    first = np.argmax((a[:, 2] > 0) | (b[:, 2] > 0))
    assert first > 100
    keep = np.abs(a[:first, 1]) > 1.0
    return a[:first][keep], b[:first][keep]


def stiffness(ss):
    m = (ss[:, 0] > 0.05e-3) & (ss[:, 0] < 0.2e-3) & (ss[:, 2] == 0)
    return np.polyfit(ss[m, 0], ss[m, 1], 1)[0] * 1e6      # Pa


def final_counts(run):
    m = re.findall(r"^end: .*broken (\S+) \(tension (\S+), shear (\S+)\)", run.log, re.M)
    assert m, "no end line"
    return [float(x) for x in m[-1]]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("compression")
    out = {}
    for key, eng, n in (("lmp1", "lammps", 1), ("lig1", "liggghts", 1), ("lig2", "liggghts", 2)):
        out[key] = run_deck(eng, base / key, np_=n)
    return out


def test_same_specimen_and_timestep(runs):
    for key in ("lmp1", "lig1", "lig2"):
        log = runs[key]["run"].log
        assert "specimen: 336 discs, 36 platen discs" in log, key
    assert "created 929 bonds of type 1" in runs["lig1"]["run"].log
    dt = {k: float(re.search(r"^bonds: .*dt = (\S+) s", runs[k]["run"].log, re.M).group(1))
          for k in runs}
    assert abs(dt["lig1"] - dt["lmp1"]) < 1e-12 * dt["lmp1"]
    assert dt["lig2"] == dt["lig1"]


@pytest.mark.parametrize("key", ["lig1", "lig2"])
def test_elastic_stage_same_as_lammps(runs, key):
    a, b = prebreak(runs["lmp1"]["ss"], runs[key]["ss"])
    rel = np.abs(a[:, 1] - b[:, 1]) / np.abs(a[:, 1])
    assert rel.max() < 1e-6, rel.max()
    E_lmp, E_lig = stiffness(runs["lmp1"]["ss"]), stiffness(runs[key]["ss"])
    assert 30e9 < E_lmp < 45e9                         # concrete-like (README: ~37 GPa)
    assert abs(E_lig - E_lmp) < 1e-6 * E_lmp, (E_lig, E_lmp)


@pytest.mark.parametrize("key", ["lig1", "lig2"])
def test_first_breaks_peak_and_counts(runs, key):
    la, lg_ = runs["lmp1"]["breaks"], runs[key]["breaks"]
    first = [(b["step"], b["id1"], b["id2"], b["mode"]) for b in la[:2]]
    assert first == [(b["step"], b["id1"], b["id2"], b["mode"]) for b in lg_[:2]]
    for p, q in zip(la[:2], lg_[:2]):
        assert abs(p["fn"] - q["fn"]) < 1e-6 * abs(p["fn"])
    a, b = align(runs["lmp1"]["ss"], runs[key]["ss"])
    ia, ib = np.argmax(a[:, 1]), np.argmax(b[:, 1])
    peak_a, peak_b = a[ia, 1], b[ib, 1]
    assert 25.0 < peak_a < 50.0
    assert abs(peak_b - peak_a) < 0.01 * peak_a, (peak_a, peak_b)
    assert abs(b[ib, 2] - a[ia, 2]) <= 0.05 * a[ia, 2], (a[ia, 2:], b[ib, 2:])
    ca, cb = final_counts(runs["lmp1"]["run"]), final_counts(runs[key]["run"])
    assert ca[0] > 500                                  # the specimen did fail
    assert abs(cb[0] - ca[0]) <= 0.10 * ca[0], (ca, cb)
    assert cb[1] + cb[2] == cb[0]


def test_frictionless_contacts_agree_to_roundoff(tmp_path):
    """Both decks with the contact friction 0 and no dashpots (zeta 0): the
    contact laws then coincide, and the stress before the first break agrees
    to round-off: within 10 x the spread of LAMMPS between 1 and 2 ranks."""
    decks = {}
    for eng, src in (("lammps", LMP_DECK), ("liggghts", LIG_DECK)):
        text = src.read_text()
        assert "variable xmu     equal 0.5" in text
        path = tmp_path / f"in.{eng}.mu0"
        path.write_text(text.replace("variable xmu     equal 0.5", "variable xmu     equal 0.0"))
        decks[eng] = path
    v = {"zeta": 0, "emax": 3e-4, "epost": 1e-6}
    lmp1 = run_deck("lammps", tmp_path / "lmp1", variables=v, deck=decks["lammps"])
    lmp2 = run_deck("lammps", tmp_path / "lmp2", np_=2, variables=v, deck=decks["lammps"])
    lig1 = run_deck("liggghts", tmp_path / "lig1", variables=v, deck=decks["liggghts"])
    a, b = prebreak(lmp1["ss"], lig1["ss"])
    rel_engines = (np.abs(a[:, 1] - b[:, 1]) / np.abs(a[:, 1])).max()
    a2, c2 = prebreak(lmp1["ss"], lmp2["ss"])
    rel_ranks = (np.abs(a2[:, 1] - c2[:, 1]) / np.abs(a2[:, 1])).max()
    assert rel_engines < 3e-9 and rel_engines < 10 * max(rel_ranks, 1e-13), \
        (rel_engines, rel_ranks)
    assert [(x["step"], x["id1"], x["id2"]) for x in lmp1["breaks"][:3]] == \
        [(x["step"], x["id1"], x["id2"]) for x in lig1["breaks"][:3]]


def test_random_packing_as_in_lammps(tmp_path):
    """The random-packing specimen (-var packing random: the tools/scenes data
    file and the calibrated concrete of in.compression's random path) in
    liggghts-mortar, whose fix mortar takes the data file's bonds over,
    against lmp-mortar: the same bonds and time step, the elastic stage to
    the contact-law difference (measured 5e-5), the stiffness to 2e-5
    (measured 3e-6: contacts that open and close again), the
    same first breaks (a step apart at most: the threshold is crossed at
    round-off distance), the peak within 1 %."""
    v = {"packing": "random", "sdir": str(lg.ROOT / "inputs" / "compression")}
    lmp = run_deck("lammps", tmp_path / "lmp", variables=v)
    lig = run_deck("liggghts", tmp_path / "lig", variables=v)
    assert "1007 bonds of the data file are mortar bonds now" in lig["run"].log
    dt = [float(re.search(r"^bonds: .*dt = (\S+) s", r["run"].log, re.M).group(1))
          for r in (lmp, lig)]
    assert abs(dt[1] - dt[0]) < 1e-12 * dt[0]
    a, b = prebreak(lmp["ss"], lig["ss"])
    assert len(a) > 100
    elastic = (np.abs(a[:, 1] - b[:, 1]) / np.abs(a[:, 1])).max()
    assert elastic < 2e-4
    E_lmp, E_lig = stiffness(lmp["ss"]), stiffness(lig["ss"])
    assert abs(E_lig - E_lmp) < 2e-5 * E_lmp, (E_lig, E_lmp)
    first_a = [(x["id1"], x["id2"], x["mode"]) for x in lmp["breaks"][:3]]
    first_b = [(x["id1"], x["id2"], x["mode"]) for x in lig["breaks"][:3]]
    assert first_a == first_b
    assert all(abs(x["step"] - y["step"]) <= 1 for x, y in zip(lmp["breaks"][:3], lig["breaks"][:3]))
    a, b = align(lmp["ss"], lig["ss"])
    assert abs(b[:, 1].max() - a[:, 1].max()) < 0.01 * a[:, 1].max()
    # the figures docs/liggghts.md quotes (pytest -s)
    print(f"random packing: elastic stage {elastic:.2g}, stiffness "
          f"{abs(E_lig - E_lmp) / E_lmp:.2g}, peak LAMMPS {a[:, 1].max():.6g} MPa, "
          f"LIGGGHTS {b[:, 1].max():.6g} MPa")
