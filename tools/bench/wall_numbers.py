#!/usr/bin/env python3
"""The masonry walls' joints at interaction range 1.5, and the numbers
docs/experiments.md quotes for a wall / wall_frame run.

  joints   calibrate the joint factor kt_j of the walls' scenes at range 1.5
           on the virtual couplet built at that range
           (inputs/materials/virtual/data.couplet.r15: `cd tools && python3 -m
           scenes build couplet --range 1.5 --name couplet.r15 -o
           ../inputs/materials/virtual`): a direct tension test with the
           table's factor (kt_j = kt_c), kt_j <- kt_c ft_j/ft_measured (the
           peak of a line of brittle bonds is proportional to their
           strength), a check run with the new factor, and the direct shear
           tests at 0.2, 0.6, 1.0 MPa (tau = c + mu sigma), and the blocks'
           tensile strength (the joint bonds made concrete bonds).  Writes
           inputs/materials/joints.r15.in (kt_j, included by the wall decks
           for scenes of range 1.5) and the record
           inputs/materials/calibration.joints.r15.json.
  measure  from a run directory of inputs/wall or inputs/wall_frame (as
           `python3 -m scenes experiments --only wall wall_frame` writes
           them): breaks by type and mode, the diagonal families in each half
           cycle (the measure of tests/lammps/test_experiments_wall.py), the
           peak loads, and the order of joint sliding and diagonal cracking
           in the push: the time at which an end bed joint has slid by 0.02
           mm (the slip columns of load_disp.txt), the times of the first
           and 5th shear failures of the end bed joints' bonds and of the
           first and 5th diagonal stair-step joint breaks, and the slips at
           the 5th diagonal break.

    /usr/bin/python3 tools/bench/wall_numbers.py joints
    /usr/bin/python3 tools/bench/wall_numbers.py measure out/wall [--scene wall]
"""
import argparse
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path


ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "lammps"))
sys.path.insert(0, str(ROOT / "tools"))
import mortar_testlib as mt  # noqa: E402
import test_experiments_wall as tw  # noqa: E402  (the test's measures, one copy)
from calibrate import virtual as cv  # noqa: E402  (couplet deck runner, Mohr-Coulomb fit)

MAT = ROOT / "inputs" / "materials"
DATA = cv.VDIR / "data.couplet.r15"
SINC = cv.VDIR / "couplet.r15.scene.in"
SIGMAS = (0.2e6, 0.6e6, 1.0e6)


def couplet(wd, mode, sigma=0.0, kt_j=None, data=DATA):
    var = dict(data=data, sinc=SINC, mode=mode, sigma=sigma, joint=1)
    if kt_j is not None:
        var["kt_j"] = kt_j
    cv.run_deck("in.couplet", wd, var)
    m = cv.measure_couplet(cv.read_curve(Path(wd) / "curve.txt"))
    recs = mt.parse_breaklog(Path(wd) / "breaks.log")
    m["broken_joint"] = sum(1 for r in recs if int(r["type"]) == 2)
    m["broken_concrete"] = sum(1 for r in recs if int(r["type"]) == 1)
    return m


def block_data(wd):
    """The couplet with its joint bonds made concrete bonds (type 2 -> 1 in
    the Bonds section): the blocks' own strength with the concrete's full
    law (softening, crushing), which in.couplet's -var joint 0 (coefficients
    of the range-1.1 table on bond type 2) does not give at range 1.5."""
    head, bonds = DATA.read_text().split("\nBonds\n", 1)
    lines = []
    for ln in bonds.splitlines():
        f = ln.split()
        if len(f) == 4 and f[1] == "2":
            f[1] = "1"
            ln = " ".join(f)
        lines.append(ln)
    path = Path(wd) / "data.couplet.r15.block"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(head + "\nBonds\n" + "\n".join(lines) + "\n")
    return path


def couplet_with(wd: Path, kt_j: float) -> dict:
    """The couplet with the joint factor kt_j: tension, direct shear at
    SIGMAS with its Mohr-Coulomb fit (c, mu), and the blocks alone (the
    joint bonds made concrete)."""
    ten = couplet(wd / "tension_ktj", "tension", kt_j=kt_j)
    shear = [dict(sigma=s, **couplet(wd / f"shear_{s:g}", "shear", s, kt_j=kt_j)) for s in SIGMAS]
    c, mu = cv.mohr_coulomb(SIGMAS, [r["peak"] for r in shear])
    block = couplet(wd / "tension_block", "tension", data=block_data(wd / "block"))
    return dict(tension=ten, shear=shear, c=c, mu=mu, block=block)


def check_joints(kt_j: float) -> int:
    """The couplet's joint tensile strength, its direct-shear fit and the
    blocks' strength with the given kt_j and the current concrete (is a
    joint factor still right after the concrete was recalibrated?)."""
    m = couplet_with(Path(tempfile.mkdtemp(prefix="wall_joints_check_")), kt_j)
    ft_j = cv.table_value("ft_j")
    ten, c, mu, block = m["tension"], m["c"], m["mu"], m["block"]
    print(f"kt_j {kt_j:.5g} (kt_c {cv.calibrated_value('kt_c', MAT / 'calibrated.r15.in'):.4f}): "
          f"ft_j {ten['peak'] / 1e6:.3f} MPa (target {ft_j / 1e6:g}); shear fit c {c / 1e6:.3f} MPa, "
          f"mu {mu:.3f}; blocks {block['peak'] / 1e6:.3f} MPa; joint / blocks "
          f"{ten['peak'] / block['peak']:.3f}")
    return 0


def joints(args):
    if not DATA.exists():
        raise SystemExit(f"{DATA} missing: cd tools && python3 -m scenes build couplet --range 1.5 "
                         "--name couplet.r15 -o ../inputs/materials/virtual")
    wd = Path(tempfile.mkdtemp(prefix="wall_joints_"))
    t0 = time.time()
    kt_c = cv.calibrated_value("kt_c", MAT / "calibrated.r15.in")
    ft_j = cv.table_value("ft_j")
    first = couplet(wd / "tension_ktc", "tension")
    kt_j = kt_c * ft_j / first["peak"]
    m = couplet_with(wd, kt_j)
    check, shear, c, mu, block = m["tension"], m["shear"], m["c"], m["mu"], m["block"]
    rec = dict(kind="joints at range 1.5 (the wall scenes)", date=time.strftime("%Y-%m-%d"),
               ranks=1, machine=dict(node=platform.node(), cpus=os.cpu_count()),
               command="python3 tools/bench/wall_numbers.py joints", data=str(DATA.relative_to(ROOT)),
               kt_c=kt_c, target=dict(ft_j=ft_j, fv_j=cv.table_value("fv_j"), mu_j=cv.table_value("mu_j")),
               tension_with_kt_c=first, kt_j=kt_j, tension_with_kt_j=check,
               shear_with_kt_j=shear, fit=dict(c=c, mu=mu), tension_block=block,
               ratio=check["peak"] / block["peak"], seconds=round(time.time() - t0, 1),
               dir=str(wd))
    (MAT / "calibration.joints.r15.json").write_text(json.dumps(rec, indent=1, default=float) + "\n")
    (MAT / "joints.r15.in").write_text(
        "# Joint factor of the masonry walls' scenes at interaction range 1.5 (written by\n"
        "# tools/bench/wall_numbers.py joints; record calibration.joints.r15.json): the\n"
        f"# couplet of the walls' grading at range 1.5 reached ft_j {first['peak'] / 1e6:.3f} MPa with\n"
        f"# kt_j = kt_c = {kt_c:.4f}; with kt_j below {check['peak'] / 1e6:.3f} MPa (target {ft_j / 1e6:g}).\n"
        "# Included by inputs/wall/in.wall and inputs/wall_frame/in.wall_frame when the\n"
        "# scene include sets s_range 1.5 ('index': -var kt_j wins).\n"
        f"variable kt_j  index {kt_j:.6g}\n")
    print(f"kt_c {kt_c:.4f}: ft_j {first['peak'] / 1e6:.3f} MPa ({first['broken_joint']} joint bonds break)")
    print(f"kt_j {kt_j:.4f}: ft_j {check['peak'] / 1e6:.3f} MPa (target {ft_j / 1e6:g}); "
          f"shear fit c {c / 1e6:.3f} MPa, mu {mu:.3f} (targets {cv.table_value('fv_j') / 1e6:g}, "
          f"{cv.table_value('mu_j'):g}); concrete bonds broken in shear: "
          f"{[r['broken_concrete'] for r in shear]}")
    print(f"blocks (joint bonds made concrete): ft {block['peak'] / 1e6:.3f} MPa "
          f"({block['broken_concrete']} concrete bonds break); joint / blocks "
          f"{check['peak'] / block['peak']:.3f}")
    print(f"wrote {MAT / 'joints.r15.in'}, {MAT / 'calibration.joints.r15.json'} ({rec['seconds']} s)")
    return 0


def measure(args):
    d = Path(args.rundir)
    scene = args.scene or ("wall_frame" if "wall_frame" in d.name else "wall")
    r = tw.measures(d, scene)
    print(f"{scene} ({d}): {r['breaks']} breaks: joints {r['joint']}, blocks {r['block']}, "
          f"frame {r['frame']}; shear {r['shear']}; first break {1e3 * r['t_first'] :.2f} ms "
          f"(precompression ends at {1e3 * r['tpre']:.2f} ms)")
    print(f"load: max {r['Fmax'] / 1e3:.0f} kN/m, min {r['Fmin'] / 1e3:.0f} kN/m")
    print(f"inside the wall, F > 0: '\\' {r['push'][0]} / '/' {r['push'][1]} "
          f"(ratio {r['push'][0] / max(r['push'][1], 1):.2f});  F < 0: '/' {r['pull'][1]} / "
          f"'\\' {r['pull'][0]} (ratio {r['pull'][1] / max(r['pull'][0], 1):.2f})")
    s = r["sequence"]
    print(f"push, ms after the precompression: an end bed joint slid by {tw.SLIP * 1e3:g} mm at "
          f"{s['slide']}; end bed joints' shear failures 1st {s['shear_fail'][0]}, 5th "
          f"{s['shear_fail'][1]} ({s['n_shear_fail']} in the push); diagonal '\\' joint breaks "
          f"1st {s['diag'][0]}, 5th {s['diag'][1]} ({s['n_diag']} in the push); slips (base, top) "
          f"at the 5th diagonal break {s['slip_at_diag']} mm")
    details(d, scene, r, args.at)
    return 0


def details(d, scene, r, at_ms):
    """The docs' finer numbers: load and displacement at the first break;
    at the given times after the precompression, the breaks of the two end
    bed joints (of their joint bonds at the start) and the diagonal joint
    breaks so far; the joint slips at the push's amplitude and their
    largest values in the push; for wall_frame where the frame broke."""
    import numpy as np
    import experiments_common as ec
    small = ec.scene_vars(scene, small=True)["natoms"] == tw.count_atoms(d)
    v = ec.scene_vars(scene, small=small)
    b, t, F = tw.phases(d)
    _, period, tpre = tw.load_times(d)
    ld = mt.table(d / "load_disp.txt")
    t1 = r["t_first"]
    print(f"first break: F {np.interp(t1, ld[:, 0], ld[:, 1]) / 1e3:.0f} kN/m, "
          f"ux {np.interp(t1, ld[:, 0], ld[:, 2]) * 1e3:.3f} mm")
    y0, y1 = tw.end_bed_joints(scene, v)
    ca = ec.crack_angle(b["angle"])
    joint = b["type"] == 2
    ends = [joint & (np.abs(b["y"] - y) < 0.02) for y in (y0, y1)]
    diag = joint & (b["y"] > y0 + 0.05) & (b["y"] < y1 - 0.05) & (ca > 105) & (ca < 165)
    if scene == "wall_frame":
        diag &= (b["x"] > 0.0) & (b["x"] < v["W"])
    nb = end_joint_bonds(d, (y0, y1))
    for ms in at_ms:
        tt = tpre + ms * 1e-3
        m = t <= tt
        print(f"{ms:g} ms after the precompression (F {np.interp(tt, ld[:, 0], ld[:, 1]) / 1e3:.0f} "
              f"kN/m, ux {np.interp(tt, ld[:, 0], ld[:, 2]) * 1e3:.3f} mm): bed joint y = {y0:g}: "
              f"{int(np.sum(ends[0] & m))} of {nb[0]} bonds broken ({int(np.sum(ends[0] & m & (b['mode'] == 2)))} "
              f"in shear), y = {y1:g}: {int(np.sum(ends[1] & m))} of {nb[1]} "
              f"({int(np.sum(ends[1] & m & (b['mode'] == 2)))} in shear); diagonal '\\' joint breaks "
              f"{int(np.sum(diag & m))}")
    if ld.shape[1] >= 8:
        push = (ld[:, 0] > tpre) & (ld[:, 0] < tpre + 0.5 * period)
        i = int(np.argmax(np.where(push, ld[:, 2], -np.inf)))
        print(f"slips at the push's amplitude (ux {ld[i, 2] * 1e3:.3f} mm): base {ld[i, 6] * 1e3:.3f} mm, "
              f"top {ld[i, 7] * 1e3:.3f} mm; largest in the push: {np.abs(ld[push, 6]).max() * 1e3:.3f}, "
              f"{np.abs(ld[push, 7]).max() * 1e3:.3f} mm")
    if scene == "wall_frame":
        f = b["type"] == 3
        col = f & ((b["x"] < 0.0) | (b["x"] > v["W"]))
        print(f"frame breaks {int(f.sum())}: columns {int(col.sum())} (within 0.15 m of the base "
              f"{int(np.sum(col & (b['y'] < 0.15)))}, in the top 0.15 m below the beam "
              f"{int(np.sum(col & (b['y'] > v['H'] - 0.15)))}), beam {int(np.sum(f & (b['y'] > v['H'])) - np.sum(col & (b['y'] > v['H'])))}")


def end_joint_bonds(d, heights):
    """Joint bonds (type 2) of start.data whose midpoints lie within 0.02 m
    of each height."""
    txt = (d / "start.data").read_text()
    atoms = txt.split("\nAtoms")[1].split("\nVelocities")[0].strip().splitlines()[1:]
    y = {int(f[0]): float(f[3]) for f in (ln.split() for ln in atoms) if len(f) > 3}
    counts = [0] * len(heights)
    for ln in txt.split("\nBonds")[1].strip().splitlines():
        f = ln.split()
        if len(f) == 4 and f[1] == "2":
            ym = 0.5 * (y[int(f[2])] + y[int(f[3])])
            for k, h in enumerate(heights):
                counts[k] += abs(ym - h) < 0.02
    return counts


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    j = sub.add_parser("joints", help="calibrate kt_j on the range-1.5 couplet")
    j.add_argument("--check", type=float, default=None, metavar="KT_J",
                   help="only measure the couplet with this kt_j (tension, direct shear, the "
                        "blocks) with the current concrete; writes nothing")
    m = sub.add_parser("measure", help="numbers of a wall or wall_frame run directory")
    m.add_argument("rundir")
    m.add_argument("--scene", choices=["wall", "wall_frame"], default=None,
                   help="default: wall_frame if the directory's name says so, else wall")
    m.add_argument("--at", type=float, nargs="*", default=[4.0, 6.0], metavar="MS",
                   help="times after the precompression (ms) for the break counts (default 4 6)")
    args = p.parse_args(argv)
    if args.cmd == "measure":
        if not (Path(args.rundir) / "breaks.log").exists():
            p.error(f"{args.rundir}: no breaks.log: not a wall run directory")
        return measure(args)
    if args.check is not None:
        if not args.check > 0:
            p.error(f"--check {args.check}: kt_j must be > 0")
        return check_joints(args.check)
    return joints(args)


if __name__ == "__main__":
    sys.exit(main())
