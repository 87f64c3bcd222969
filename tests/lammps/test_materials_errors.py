"""Bad input to python3 -m calibrate steel|interface|joints and to the
geometries of the virtual tests: a clear error, no run."""
import pytest

import mortar_testlib as mt  # noqa: F401  (tools/ on the path)
from calibrate import virtual
from calibrate.__main__ import main as calibrate_main


@pytest.mark.parametrize("argv, words", [
    (["steel", "--fy", "-1"], "--fy must be a finite number > 0"),
    (["steel", "--ftfy", "1.0"], "--ftfy must be > 1"),
    (["steel", "--eu", "0.002"], "--eu must exceed the yield strain"),
    (["interface", "--fcm", "0"], "--fcm must be a finite number > 0"),
    (["interface", "--s3", "1.5e-3"], "--s3 must exceed s2"),
    (["joints", "--sigma", "0.5e6"], "--sigma needs at least 2 different"),
    (["joints", "--sigma", "0.5e6", "-0.5"], "--sigma values must be >= 0"),
    (["joints", "--sigma", "a", "b"], "--sigma takes numbers"),
    (["steel", "--np", "0"], "--np must be >= 1"),
])
def test_bad_options(argv, words, tmp_path):
    with pytest.raises(SystemExit) as exc:
        calibrate_main(argv + ["--keep", str(tmp_path), "--record", str(tmp_path / "r.json")])
    assert words in str(exc.value)
    assert not (tmp_path / "r.json").exists()


def test_unknown_kind(capsys):
    with pytest.raises(SystemExit):
        virtual.main(["concrete"])
    assert "invalid choice" in capsys.readouterr().err


def test_bad_geometries():
    with pytest.raises(ValueError, match="at least 3 discs"):
        virtual.bar_assembly(nbar=2)
    with pytest.raises(ValueError, match="at least 1 embedded"):
        virtual.pullout_assembly(nemb=0)
    with pytest.raises(ValueError, match="diameter must be > 0"):
        virtual.bar_assembly(db=0.0)


def test_shipped_geometries_are_what_the_generator_writes(tmp_path):
    virtual.write_geometries(tmp_path)
    for name in ("data.bar", "bar.scene.in", "data.pullout", "pullout.scene.in"):
        assert (tmp_path / name).read_text() == (virtual.VDIR / name).read_text(), name


def test_shipped_bar_scenes_carry_their_interface_bond_count():
    """s_nif of the rc_wall includes (materials.in: the bar surface per
    interface bond) is the count of the data file: type-5 bonds per bar disc
    that has any (scenes.builder.interface_bonds_per_bar_disc)."""
    import re

    import numpy as np
    from mortar_analysis.datafile import read_data
    from scenes.builder import interface_bonds_per_bar_disc
    for deck, stem in (("rc_wall", "rc_wall"), ("rc_wall", "rc_wall.small"),
                       ("rc_wall_short", "rc_wall_short"), ("rc_wall_short", "rc_wall_short.small")):
        top = read_data(mt.ROOT / "inputs" / deck / f"data.{stem}", use_mdanalysis=False)
        index = {int(i): k for k, i in enumerate(top.ids)}
        bonds = np.array([[index[int(i)], index[int(j)], int(t)]
                          for (i, j), t in zip(top.bonds, top.bond_types)])
        types = np.asarray(top.types)
        n5 = int(np.sum(bonds[:, 2] == 5))
        bar = np.unique(bonds[bonds[:, 2] == 5][:, :2].ravel())
        bar = bar[types[bar] == 5]
        nif = interface_bonds_per_bar_disc(types, bonds)
        assert nif == pytest.approx(n5 / len(bar))
        inc = (mt.ROOT / "inputs" / deck / f"{stem}.scene.in").read_text()
        assert float(re.search(r"s_nif equal (\S+)", inc).group(1)) == pytest.approx(nif, rel=1e-8)


def test_rcwalls_unknown_variant(tmp_path):
    with pytest.raises(SystemExit) as exc:
        calibrate_main(["rcwalls", "--only", "nonsense", "--record", str(tmp_path / "r.json")])
    assert "unknown variant" in str(exc.value) and "table" in str(exc.value)
    assert not (tmp_path / "r.json").exists()


@pytest.mark.parametrize("argv, words", [
    (["--range", "1.5", "--notch", "0.5"], "--notch 0.5: the notch depth per side must be in [0, 0.5)"),
    (["--range", "1.5", "--notch", "-0.1"], "--notch -0.1: the notch depth per side must be in [0, 0.5)"),
    (["--range", "1.5", "--slow", "1.5"], "--slow 1.5: the rate factor after the first break must be in [0, 1]"),
    (["--range", "1.5", "--slow", "-0.25"], "--slow -0.25: the rate factor after the first break must be in [0, 1]"),
])
def test_bad_concrete_options(argv, words, tmp_path, capsys):
    # the concrete calibration refuses them before any run
    with pytest.raises(SystemExit):
        calibrate_main(argv + ["--record", str(tmp_path / "r.json")])
    assert words in capsys.readouterr().err
    assert not (tmp_path / "r.json").exists()
