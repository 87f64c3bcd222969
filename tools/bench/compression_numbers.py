#!/usr/bin/env python3
"""The numbers docs/experiments.md quotes for a compression run.

From a run directory of inputs/compression/in.compression (as written by
`python3 -m scenes experiments --only compression`): the first break as a
fraction of the peak, the nominal modulus (slope of the stress-strain curve
from a quarter of the first-break strain to the first break), the peak and
its strain, the strain over which the stress drops to 5 % of the peak, the
number and modes of the breaks, and the orientation of their crack segments
(within 30 deg of the horizontal, 30-75 deg, steeper); and the shape of
the curve as the calibration measures it (mortar_analysis.material
curve_metrics): the initial modulus E0 (slope between 0.05 and 0.3 x the
peak), the secant modulus at the peak / E0, the stress at 1.1 x and 1.3 x the
peak strain / peak, and the strain from the peak to where the stress falls
below half of it.

    /usr/bin/python3 tools/bench/compression_numbers.py out/compression
"""
import argparse
import os
import sys

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "lammps"))
import experiments_common as ec  # noqa: E402  (break records and crack angles, one copy)
from mortar_analysis.material import curve_metrics  # noqa: E402  (tools/ is on sys.path via ec)
from mortar_analysis.thermo import read_table  # noqa: E402


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("rundir", help="directory with stress_strain.txt, breaks.log and atoms.*.dump")
    args = p.parse_args(argv)
    path = os.path.join(args.rundir, "stress_strain.txt")
    if not os.path.exists(path):
        p.error(f"{path} not found: is {args.rundir} a compression run directory?")
    ss = read_table(path).data
    strain, stress, broken = ss[:, 0], ss[:, 1], ss[:, 2]
    ipk, first = int(np.argmax(stress)), int(np.argmax(broken > 0))
    elastic = (strain > 0.25 * strain[first]) & (np.arange(len(strain)) < first)
    modulus = np.polyfit(strain[elastic], stress[elastic], 1)[0]
    after = np.nonzero((np.arange(len(strain)) > ipk) & (stress < 0.05 * stress[ipk]))[0]
    print(f"first break at {stress[first]:.2f} MPa = {stress[first] / stress[ipk]:.3f} x peak")
    print(f"nominal modulus {modulus / 1e3:.2f} GPa")
    print(f"peak {stress[ipk]:.2f} MPa at strain {strain[ipk]:.3e}")
    if len(after):
        print(f"drop to 5 % of the peak within {strain[after[0]] - strain[ipk]:.2e} of strain")
    m = curve_metrics(ss, 1.0, 1.0)
    print(f"initial modulus E0 {m['E0'] / 1e9:.2f} GPa (0.05-0.3 x peak), secant at the peak "
          f"{m['secant_ratio']:.3f} x E0")
    post = slice(ipk, len(strain))
    s11 = np.interp(1.1 * strain[ipk], strain[post], stress[post]) / stress[ipk]
    half = np.nonzero((np.arange(len(strain)) > ipk) & (stress < 0.5 * stress[ipk]))[0]
    print(f"stress at 1.1 x the peak strain {s11:.3f} x peak, at 1.3 x {m['post13']:.3f} x peak"
          + (f"; below half the peak {strain[half[0]] - strain[ipk]:.2e} of strain after it"
             if len(half) else "; never below half the peak"))
    b = ec.broken_bonds(args.rundir)
    crack = ec.crack_angle(b["angle"])
    tilt = np.minimum(crack, 180.0 - crack)
    print(f"{len(tilt)} breaks: {int(np.sum(b['mode'] == 1))} tension, {int(np.sum(b['mode'] == 2))} shear")
    print(f"crack segments: {100 * np.mean(tilt < 30):.0f} % within 30 deg of the horizontal, "
          f"{100 * np.mean((tilt >= 30) & (tilt < 75)):.0f} % 30-75 deg, "
          f"{100 * np.mean(tilt >= 75):.0f} % steeper")
    return 0


if __name__ == "__main__":
    sys.exit(main())
