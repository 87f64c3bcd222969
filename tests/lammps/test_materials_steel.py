"""Virtual tensile test of the reinforcing steel (issue 12, part 2):
inputs/materials/virtual/in.steel, a chain of bar discs with the material
table's bond type 4 (B500B: yield, linear kinematic hardening, rupture),
pulled to rupture through tools/calibrate (python3 -m calibrate steel).

Closed-form targets (EN 1992-1-1 Annex C, class B): fy = 500 MPa,
ft/fy = 1.08 at the rupture strain eu = 5 %, E = 200 GPa; the hardening
slope of materials.in h = (k - 1) ey/(eu - ey).  Tolerances (docs/materials.md):
fy 2 %, ft/fy 1 %, eu 5 %, E and h 1 %.
"""
import json

import pytest

import mortar_testlib as mt  # noqa: F401  (tools/ on the path)
from calibrate import virtual


@pytest.fixture(scope="module")
def record(tmp_path_factory):
    wd = tmp_path_factory.mktemp("steel")
    return virtual.main(["steel", "--keep", str(wd / "run"), "--record", str(wd / "rec.json")])


def test_steel_yield_hardening_rupture_against_class_b(record):
    m, t = record["measured"], record["target"]
    assert m["fy"] == pytest.approx(t["fy"], rel=virtual.TOL_STEEL["fy"])
    assert m["ft_fy"] == pytest.approx(1.08, rel=virtual.TOL_STEEL["ft_fy"])
    assert m["eu"] == pytest.approx(0.05, rel=virtual.TOL_STEEL["eu"])
    # the elastic and hardening slopes of the record: E and h E of the table
    assert m["E"] == pytest.approx(200e9, rel=0.01)
    assert m["harden"] == pytest.approx(t["harden"], rel=0.01)
    assert t["harden"] == pytest.approx(0.08 * 2.5e-3 / (0.05 - 2.5e-3))
    assert all(v["reached"] for v in record["verdict"].values())


def test_steel_bar_yields_before_it_ruptures(record):
    """Every bond of the bar has plastic history before the rupture (f_m[8]),
    and the rupture is a tension break of steel bonds at ft = 1.08 fy db."""
    run = record["dir"]
    assert record["measured"]["inelastic_bonds"] == virtual.NBAR - 1
    recs = mt.parse_breaklog(f"{run}/breaks.log")
    assert recs and all(r["mode"] == "tension" and int(r["type"]) == 4 for r in recs)
    fy_db = 500e6 * virtual.DB
    for r in recs:
        assert float(r["fn"]) == pytest.approx(1.08 * fy_db, rel=0.01)


def test_steel_other_class(tmp_path):
    """The law follows its inputs: fy 400 MPa, ft/fy 1.15, eu 7.5 % (class C)."""
    rec = virtual.main(["steel", "--fy", "400e6", "--ftfy", "1.15", "--eu", "0.075", "--keep",
                        str(tmp_path / "run"), "--record", str(tmp_path / "rec.json")])
    m = rec["measured"]
    assert m["fy"] == pytest.approx(400e6, rel=0.02)
    assert m["ft_fy"] == pytest.approx(1.15, rel=0.01)
    assert m["eu"] == pytest.approx(0.075, rel=0.05)
    assert json.loads((tmp_path / "rec.json").read_text())["kind"] == "steel"
