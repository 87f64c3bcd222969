"""One deck, two LAMMPS versions: inputs/compression/in.compression in its
small version (random packing, 1 rank) gives the same physics on LAMMPS
29Sep2021 (Debian 12) and 4Feb2025 (Debian 13).

The reference, tests/lammps/reference/compression_small.json, is this run
on Debian 12 (LAMMPS 29Sep2021), written by

    MORTAR_LMP=build/lmp-mortar /usr/bin/python3 tests/lammps/test_versions.py --write

Asserted on every platform against it:
  * up to the first break (the elastic stage and the velocity ramp) the
    stress-strain curve agrees to 1e-9 relative: the bonds, contacts,
    platen motion and integration are the same arithmetic;
  * the first bond breaks at the same step, in the same bond, in the same
    mode;
  * peak stress within 2 %, the strain at the peak within 5 %, and the number
    of broken bonds at the end within 10 % (after the first break the
    cracking is a chaotic process: round-off differences between the two
    builds grow, but the material response must stay the same);
  * and, as measured on both supported platforms, the whole curve and the
    break log are reproduced bit for bit (the pair, bond, fix move and
    nve/sphere arithmetic is the same in both versions with these decks:
    special_bonds 1 1 1, no fix wall/gran).  The tolerances above say how
    far a future platform may drift before the physics counts as changed;
    the exact check is the current state.
"""
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import experiments_common as ec  # noqa: E402
import mortar_testlib as mt  # noqa: E402

REFERENCE = HERE / "reference" / "compression_small.json"


def measure(wd):
    run = ec.run_deck("compression", wd, np_=1, packing="random", estage=5e-5)
    ss = np.loadtxt(run.path("stress_strain.txt"))
    recs = mt.parse_breaklog(Path(wd) / "breaks.log")
    first = min(recs, key=lambda r: (r["step"], r["id1"], r["id2"]))
    return {
        "lammps_version": mt.LAMMPS_VERSION,
        "strain": ss[:, 0].tolist(),
        "stress": ss[:, 1].tolist(),
        "broken": ss[:, 2].tolist(),
        "first_break": {k: first[k] for k in ("step", "id1", "id2", "mode")},
        "nbroken": len(recs),
        "breaks": sorted([r["step"], r["id1"], r["id2"]] for r in recs),
    }


def test_compression_same_physics_as_29Sep2021(tmp_path):
    ref = json.loads(REFERENCE.read_text())
    new = measure(tmp_path)
    s0, s1 = np.array(ref["stress"]), np.array(new["stress"])
    e0, e1 = np.array(ref["strain"]), np.array(new["strain"])
    b0 = np.array(ref["broken"])
    n = min(len(s0), len(s1))
    elastic = np.arange(n) < int(np.argmax(b0 > 0))
    assert elastic.sum() >= 10
    peak0 = s0.max()
    err = np.max(np.abs(s1[:n][elastic] - s0[:n][elastic])) / peak0
    print(f"LAMMPS {new['lammps_version']} against {ref['lammps_version']}: elastic stage "
          f"max |dstress|/peak = {err:.3g}; peak {s1.max():.6g} vs {peak0:.6g}; "
          f"broken {new['nbroken']} vs {ref['nbroken']}; first break {new['first_break']} vs {ref['first_break']}")
    assert np.allclose(e1[:n][elastic], e0[:n][elastic], rtol=1e-12, atol=0)
    assert err < 1e-9
    assert new["first_break"] == ref["first_break"]
    assert abs(s1.max() / peak0 - 1) < 0.02
    assert abs(e1[int(np.argmax(s1))] / e0[int(np.argmax(s0))] - 1) < 0.05
    assert abs(new["nbroken"] / ref["nbroken"] - 1) < 0.10
    # measured: 4Feb2025 reproduces the 29Sep2021 run bit for bit (same
    # curve, the same 392 breaks at the same steps)
    assert new["stress"] == ref["stress"] and new["breaks"] == ref["breaks"]


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: test_versions.py --write   (writes the reference from this build's lmp-mortar)")
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        data = measure(d)
    REFERENCE.write_text(json.dumps(data) + "\n")
    print(f"wrote {REFERENCE}: LAMMPS {data['lammps_version']}, {len(data['stress'])} samples, "
          f"{data['nbroken']} broken bonds")
