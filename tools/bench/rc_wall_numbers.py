#!/usr/bin/env python3
"""The numbers docs/experiments.md quotes for an rc_wall / rc_wall_short run.

From a run directory of inputs/<deck>/in.<deck> (as written by `python3 -m
scenes experiments --only rc_wall rc_wall_short`, or a test's work
directory): the broken concrete bonds of the wall (without the layers at the
base and under the beam) and how they fall left / right of the mid-width bar
(beyond 1.5 db: whole halves; and within 0.1 W of the bar), the band at the
mid-width bar's top over its height share, the steel bonds yielded /
ruptured at the end (mortar_analysis steel), the interface breaks, the
peak loads of the push and of the pull.  The measures are those of
tests/lammps/test_experiments_rc_wall.py (experiments_common).

    /usr/bin/python3 tools/bench/rc_wall_numbers.py out/rc_wall rc_wall
    /usr/bin/python3 tools/bench/rc_wall_numbers.py out/rc_wall_short rc_wall_short --ytop-of rc_wall_short
"""
import argparse
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "lammps"))
import experiments_common as ec  # noqa: E402  (the tests' measures, one copy)
from mortar_analysis.thermo import read_table  # noqa: E402  (tools/ is on sys.path via ec)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("rundir")
    p.add_argument("deck", choices=["rc_wall", "rc_wall_short"])
    p.add_argument("--small", action="store_true", help="the run is of the small version")
    p.add_argument("--ytop-of", choices=["rc_wall", "rc_wall_short"],
                   help="measure the band at the bar top of this scene (default: the run's)")
    args = p.parse_args(argv)
    v = ec.scene_vars(args.deck, small=args.small)
    b = ec.broken_bonds(args.rundir)
    H = v["H"]
    c = (b["type"] == 1) & (b["y"] > 0.06 * H) & (b["y"] < 0.97 * H)
    xb, db = v["xbar"], v["db"]
    left, right = int(np.sum(c & (b["x"] < xb - 1.5 * db))), int(np.sum(c & (b["x"] > xb + 1.5 * db)))
    nl, nr = ec.rc_wall_sides_near_bar(b, c, v, reach=0.1)
    ytop = ec.scene_vars(args.ytop_of or args.deck, small=args.small)["ybar1"]
    ratio, extent = ec.rc_wall_band_share(b, c, v, ytop)
    s = ec.steel_yield(args.rundir)
    ld = read_table(os.path.join(args.rundir, "load_disp.txt")).data
    print(f"{len(b['step'])} breaks: {int(np.sum(b['mode'] == 1))} tension, "
          f"{int(np.sum(b['mode'] == 2))} shear; by type "
          + ", ".join(f"{t}: {int(np.sum(b['type'] == t))}" for t in np.unique(b["type"])))
    print(f"concrete breaks in the wall {int(c.sum())}: left {left} ({left / max(c.sum(), 1):.2f}),"
          f" right {right} ({right / max(c.sum(), 1):.2f}) of the mid-width bar; within 0.1 W of it "
          f"{nl} left, {nr} right")
    print(f"band from 0.05 H below to 0.2 H above y = {ytop:.3f} m: {ratio:.2f} x its height "
          f"share, x-extent {extent:.2f} m")
    print(f"steel: {s['yielded']} of {s['steel_bonds']} bonds yielded, largest plastic strain "
          f"{s['max_plastic_strain']:.2e}, {s['ruptured']} ruptured (step {s['step']})")
    # the peaks once the beam has moved by a tenth of the amplitude: the
    # cycle starts with the beam at rest and the actuator at the velocity
    # 2 pi U0/period, whose inertia force is a spike at t = tpre
    F, ux = ld[:, 1], ld[:, 2]
    u0 = np.abs(ux).max()
    push, pull = ux > 0.1 * u0, ux < -0.1 * u0
    ip, iq = np.argmax(np.where(push, F, -np.inf)), np.argmin(np.where(pull, F, np.inf))
    print(f"peak load {F[ip] / 1e6:.3f} MN/m (push, at {1e3 * ux[ip]:.2f} mm), {F[iq] / 1e6:.3f} "
          f"MN/m (pull, at {1e3 * ux[iq]:.2f} mm); the start spike {F.max() / 1e6:.3f} MN/m at "
          f"{1e3 * ux[np.argmax(F)]:.3f} mm; largest |ux| {1e3 * u0:.2f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
