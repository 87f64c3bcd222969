"""The scene builder (tools/scenes) is deterministic and its packings are
dense and overlap-free; the shipped data files are what it builds."""
import sys

import numpy as np

import mortar_testlib as mt

sys.path.insert(0, str(mt.ROOT / "tools"))
from scenes import builder, packing, psd  # noqa: E402


def test_rebuild_matches_shipped_small_specimen(tmp_path):
    a = builder.build("specimen", small=True, seed=1)
    builder.write(a, tmp_path, "specimen.small")
    new = (tmp_path / "data.specimen.small").read_text().splitlines()[1:]
    old = (mt.ROOT / "inputs" / "compression" / "data.specimen.small").read_text().splitlines()[1:]
    if debian_codename() == "bookworm":
        # the platform the shipped files were built on: bit for bit
        assert new == old          # everything but the title line (the command)
        return
    # elsewhere (Debian 13: numpy 2, glibc 2.41) the packing's last bits
    # differ and the random packing then takes another course: the same
    # statistics are required instead
    sn = builder.read_stats(tmp_path / "data.specimen.small")
    so = builder.read_stats(mt.ROOT / "inputs" / "compression" / "data.specimen.small")
    print({k: (sn[k], so[k]) for k in ("atoms", "bonds", "phi_packing", "coordination", "dmean")})
    for k in ("grading", "packing", "region", "seed", "max_bonds_per_atom", "rattlers_dropped"):
        assert sn[k] == so[k], k
    for k in ("atoms_type2", "atoms_type3"):            # platen rows: deterministic
        assert abs(sn[k] - so[k]) <= 2, k
    assert abs(sn["atoms"] / so["atoms"] - 1) < 0.01
    assert abs(sn["bonds"] / so["bonds"] - 1) < 0.02
    assert abs(sn["phi_packing"] - so["phi_packing"]) < 0.005
    assert abs(sn["coordination"] / so["coordination"] - 1) < 0.02
    assert abs(sn["dmean"] / so["dmean"] - 1) < 0.01
    assert sn["min_gap_over_d"] >= 0


def debian_codename():
    try:
        for line in open("/etc/os-release"):
            if line.startswith("VERSION_CODENAME="):
                return line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    return ""


def test_dense_no_overlap_and_grading():
    g = psd.parse("fuller:2e-3,4e-3")
    p = packing.random_packing(g, 0.03, 0.03, seed=3)
    # jammed random packings of such gradings reach 0.82-0.85 in 2D
    assert 0.82 < p.phi < 0.86, p.phi
    L = np.array([0.03, 0.03])
    dx = p.x[:, None, :] - p.x[None, :, :]
    dx = packing.min_image(dx, L)                   # periodic images
    d = np.hypot(dx[..., 0], dx[..., 1]) + np.eye(len(p.x))
    s = p.r[:, None] + p.r[None, :]
    assert np.min(d - s) >= -1e-12                  # no overlap at all
    # the drawn radii are kept to within 2 % (one common factor)
    assert abs(p.info["radius_factor"] - 1) < 0.02
    assert 2e-3 * 0.97 < 2 * p.r.min() and 2 * p.r.max() < 4e-3 * 1.03


def test_shipped_files_statistics():
    for deck, stem in (("compression", "specimen"), ("compression", "specimen.r15"),
                       ("wall", "wall"), ("rc_wall", "rc_wall"),
                       ("rc_wall_short", "rc_wall_short"), ("frame", "frame"),
                       ("wall_frame", "wall_frame")):
        for suffix in ("", ".small"):
            name = f"data.{stem}{suffix}" if not stem.endswith(".r15") else \
                f"data.{stem[:-4]}{suffix}.r15"
            st = builder.read_stats(mt.ROOT / "inputs" / deck / name)
            # the RC walls have three bars (straight chains of touching discs
            # pinned during the packing): the discs jam looser along them
            # (the wall effect); the packings stop at 0.820-0.834 (one bar:
            # 0.836-0.840)
            bars = st.get("atoms_type5", 0) > 0
            assert st["phi_packing"] > (0.815 if bars else 0.83), (deck, name, st["phi_packing"])
            assert st["min_gap_over_d"] >= 0.0, (deck, name)
            # bonds per disc: range 1.1 (tol 0.1) 4-5.5; range 1.5 (tol 0.5,
            # bonds to the second neighbours too) 5.3-6.5 (measured 5.37 in
            # the small frame's narrow columns, 5.8-6.1 elsewhere)
            lo, hi = (4.0, 5.5) if st["tol"] < 0.2 else (5.3, 6.5)
            assert lo < st["coordination"] < hi, (deck, name, st["coordination"])
            header, sections = mt.data_file_counts(mt.ROOT / "inputs" / deck / name)
            assert header["atoms"] == st["atoms"] == len(sections["Atoms"])
            assert header["bonds"] == st["bonds"] == len(sections["Bonds"])
