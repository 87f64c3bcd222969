#!/usr/bin/env python3
"""The numbers docs/experiments.md quotes for a frame run.

From a run directory of inputs/frame/in.frame (as written by `python3 -m
scenes experiments --only frame`, or a test's work directory): where the
concrete bonds start to soften first (feet, corners: the regions of
tests/lammps/test_experiments_frame.py; bond dumps with the history column
n1) and where the first breaks are, the break counts, the largest load and
the beam's drift at the end.

    /usr/bin/python3 tools/bench/frame_numbers.py out/frame [--small]
"""
import argparse
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "lammps"))
import experiments_common as ec  # noqa: E402  (the tests' measures, one copy)
from mortar_analysis.thermo import read_table  # noqa: E402  (tools/ is on sys.path via ec)
from test_experiments_frame import regions  # noqa: E402  (the test's regions, one copy)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("rundir")
    p.add_argument("--small", action="store_true")
    args = p.parse_args(argv)
    v = ec.scene_vars("frame", small=args.small)
    onset, b = ec.damage_onset(args.rundir), ec.broken_bonds(args.rundir)
    ro, rb = regions(onset["x"], onset["y"], v), regions(b["x"], b["y"], v)
    order = np.argsort(b["step"], kind="stable")
    sb = b["step"][order]
    for k in ro:
        s0 = int(onset["step"][ro[k]].min()) if ro[k].any() else None
        s1 = int(b["step"][rb[k]].min()) if rb[k].any() else None
        print(f"{k}: first softening bond at step {s0}, first break at step {s1}, "
              f"{int(rb[k].sum())} breaks")
    print(f"first softening bond anywhere at step {int(onset['step'][0])}; {len(sb)} breaks "
          f"({int(np.sum(b['mode'] == 1))} tension), the first at step {int(sb[0])}")
    import re
    log = open(os.path.join(args.rundir, "log.lammps")).read()
    m = re.search(r"^load: F = (\S+) N/m x t/(\S+) s \(elastic cracking estimate Fcr = (\S+) N/m\); "
                  r"dt = (\S+) s", log, re.M)
    if m:
        F1, t1, Fcr, dt = (float(g) for g in m.groups())
        for what, step in (("first softening bond", int(onset["step"][0])), ("first break", int(sb[0]))):
            F = F1 * step * dt / t1
            print(f"{what}: F = {F / 1e3:.1f} kN/m = {F / Fcr:.2f} x the elastic cracking estimate "
                  f"{Fcr / 1e3:.1f} kN/m")
    ld = read_table(os.path.join(args.rundir, "load_disp.txt")).data
    print(f"largest load {ld[:, 1].max() / 1e3:.1f} kN/m; at the end F {ld[-1, 1] / 1e3:.1f} kN/m, "
          f"beam drift {1e3 * ld[-1, 2]:.1f} mm ({ld[-1, 2] / v['H'] * 100:.1f} % of H)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
