"""The interaction range of the scene builder (python3 -m scenes build
--range R, docs/mechanism.md): a pair is bonded when its centre distance is
at most R x (Ri + Rj), i.e. --tol R-1.  The bonds found are those of a
brute-force search over all pairs, on the discs of the shipped small
specimen and on a specimen built with --range."""
from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(os.environ.get("MORTAR_ROOT", Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(ROOT / "tools"))

from scenes import __main__ as cli  # noqa: E402
from scenes import builder  # noqa: E402

SMALL = ROOT / "inputs" / "compression" / "data.specimen.small"


def read_data(path: Path):
    """(x (N, 2), r (N,), type (N,), bonds {(i, j): type}) of a scene data
    file, 0-based atom indices in file order (the builder writes ids 1..N)."""
    lines = path.read_text().splitlines()
    a, b = lines.index("Atoms # hybrid"), lines.index("Bonds") if "Bonds" in lines else None
    atoms = [ln.split() for ln in lines[a + 2:(b if b else len(lines))] if ln.strip()]
    ids = np.array([int(f[0]) for f in atoms])
    assert (ids == np.arange(1, len(ids) + 1)).all()
    x = np.array([[float(f[2]), float(f[3])] for f in atoms])
    r = np.array([0.5 * float(f[5]) for f in atoms])
    t = np.array([int(f[1]) for f in atoms])
    bonds = {}
    for ln in lines[b + 2:] if b else []:
        f = ln.split()
        if len(f) == 4:
            i, j = sorted((int(f[2]) - 1, int(f[3]) - 1))
            bonds[(i, j)] = int(f[1])
    return x, r, t, bonds


def brute_force_pairs(x, r, range_):
    """Every pair i < j with |xi - xj| <= range_ (ri + rj): the full N x N
    distance matrix, no tree."""
    d = np.hypot(x[:, None, 0] - x[None, :, 0], x[:, None, 1] - x[None, :, 1])
    i, j = np.nonzero(np.triu(d <= range_ * (r[:, None] + r[None, :]), k=1))
    return set(zip(i.tolist(), j.tolist()))


def specimen_rule(ti, tj):
    """The bond rule of the specimen scene (docs/scenes.md): concrete-concrete
    -> 1 (concrete), concrete-platen -> 6 (glue), platen-platen -> none."""
    if ti == 1 and tj == 1:
        return 1
    if 1 in (ti, tj):
        return 6
    return 0


def test_tol_for_range():
    assert builder.tol_for_range(1.1) == pytest.approx(0.1)
    assert builder.tol_for_range(1.5) == pytest.approx(0.5)
    with pytest.raises(ValueError, match="range must be >= 1"):
        builder.tol_for_range(0.9)


@pytest.mark.parametrize("range_", [1.1, 1.2, 1.3, 1.5])
def test_find_bonds_equals_brute_force(range_):
    x, r, _, _ = read_data(SMALL)
    pairs, gaps = builder.find_bonds(x, r, builder.tol_for_range(range_))
    expected = brute_force_pairs(x, r, range_)
    found = {tuple(p) for p in pairs.tolist()}
    print(f"range {range_}: {len(found)} pairs of {len(x)} discs")
    assert found == expected
    s = r[pairs[:, 0]] + r[pairs[:, 1]]
    assert np.all(gaps <= (range_ - 1) * s * (1 + 1e-12))


def test_shipped_bonds_are_range_1_1():
    # the shipped file is the default range 1.1 (tol 0.1): its bonds are the
    # brute-force pairs within 1.1 (Ri + Rj) that the specimen rule keeps
    x, r, t, bonds = read_data(SMALL)
    expected = {}
    for i, j in brute_force_pairs(x, r, 1.1):
        bt = specimen_rule(t[i], t[j])
        if bt:
            expected[(i, j)] = bt
    assert bonds == expected


def test_range_counts_grow():
    x, r, _, _ = read_data(SMALL)
    n = [len(builder.find_bonds(x, r, builder.tol_for_range(R))[0]) for R in (1.1, 1.3, 1.5)]
    assert n[0] < n[1] < n[2]


def test_cli_range_is_tol(monkeypatch, tmp_path):
    seen = {}

    class Stop(Exception):
        pass

    def fake_build(*args, **kw):
        seen.update(kw)
        raise Stop

    monkeypatch.setattr(builder, "build", fake_build)
    with pytest.raises(Stop):
        cli.main(["build", "specimen", "--small", "--range", "1.35", "-o", str(tmp_path)])
    assert seen["tol"] == pytest.approx(0.35)
    with pytest.raises(Stop):
        cli.main(["build", "specimen", "--small", "-o", str(tmp_path)])
    assert seen["tol"] == pytest.approx(0.1)          # the default range 1.1
    with pytest.raises(SystemExit):                     # one or the other
        cli.main(["build", "specimen", "--range", "1.3", "--tol", "0.3"])


def test_built_specimen_at_range(tmp_path):
    # a specimen built with --range 1.3: its bonds are the brute-force pairs
    # within 1.3 (Ri + Rj) under the specimen rule, and the deck include
    # carries s_range (read by inputs/materials/scene.in for the ghost cutoff)
    cli.main(["build", "specimen", "--small", "--range", "1.3", "-o", str(tmp_path)])
    x, r, t, bonds = read_data(tmp_path / "data.specimen.small")
    expected = {}
    for i, j in brute_force_pairs(x, r, 1.3):
        bt = specimen_rule(t[i], t[j])
        if bt:
            expected[(i, j)] = bt
    assert bonds == expected
    st = builder.read_stats(tmp_path / "data.specimen.small")
    assert st["tol"] == pytest.approx(0.3)
    assert st["bonds"] == len(expected)
    inc = (tmp_path / "specimen.small.scene.in").read_text()
    assert "variable s_range equal 1.3\n" in inc
    # the default range writes no s_range (the shipped includes stay as built)
    assert "s_range" not in (ROOT / "inputs" / "compression" / "specimen.small.scene.in").read_text()


def test_wedged_packing_is_refused(tmp_path):
    # inner bars 0.12 m from the faces of the small rc_wall_short (20-40 mm
    # discs, 25 mm bars 0.07 m from the edge bars): the free discs wedge
    # against the bars, and removing the overlaps would shrink them all to
    # 0.84 of their size (a packing fraction of 0.60): an error, no file
    with pytest.raises(SystemExit) as exc:
        cli.main(["build", "rc_wall_short", "--small", "--range", "1.5", "--set", "cedge=0.12",
                  "-o", str(tmp_path)])
    msg = str(exc.value)
    assert msg.startswith("scenes build rc_wall_short: random packing: removing the overlaps "
                          "would shrink every free disc to 0.8"), msg
    assert "wedged against the pinned discs" in msg
    assert not list(tmp_path.iterdir())
