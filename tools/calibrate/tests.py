"""The virtual tests: run the compression deck in tension and compression
mode on a random packing and measure E, nu, ft, fc.  The measures (E
and nu from an affine fit of the disc displacements in the elastic stage,
the peak and the shape of the curve) are mortar_analysis.material's, also
behind `python3 -m mortar_analysis material RUNDIR`.
"""
from __future__ import annotations

import os
import re
import sys
import tempfile
import time
from pathlib import Path


ROOT = Path(os.environ.get("MORTAR_ROOT") or Path(__file__).resolve().parents[2])   # the checkout
sys.path.insert(0, str(ROOT / "tests" / "lammps"))
import mortar_testlib as mt  # noqa: E402  (run_lammps)
from mortar_analysis.thermo import read_table  # noqa: E402  (tools/ is on sys.path via mortar_testlib)
from mortar_analysis.material import (  # noqa: E402,F401  (the one copy; callers import them from here too)
    SpecimenTest, curve_metrics, elastic_fit, notched_metrics)

DECK = ROOT / "inputs" / "compression" / "in.compression"


def scene_stem(small, range_):
    """The data-file stem the deck reads for -var small, -var range."""
    stem = "specimen" + (".small" if small else "")
    return stem if abs(range_ - 1.1) < 1e-9 else f"{stem}.r{round(10 * range_)}"


def scene_include(small, range_):
    text = (ROOT / "inputs" / "compression" / f"{scene_stem(small, range_)}.scene.in").read_text()
    return {m.group(1): float(m.group(2))
            for m in re.finditer(r"variable s_(\w+) equal (\S+)", text)}


def run_test(mode, variables, small=False, np_=2, keep=None, timeout=3600, range_=1.1,
             rate=0.2, wpost=None, notch=0.0):
    """Run the deck in `mode` (tension|compression) with material variables
    {name: value} on the specimen of interaction range range_ at the
    strain rate `rate` (1/s); return dict(E, nu, peak, first_break_stress,
    the curve_metrics, dir).  wpost (m): platen travel after the failure
    (stress below half the peak) = the crack opening the tension test
    follows to measure the fracture energy (default: the deck's epost).
    notch > 0 (tension): the double-edge notched test of the deck (-var
    notch, inputs/compression/notch.in); E and nu are then not measured
    (the notch is in the fitted part) and GF (J/m^2) = the platen work per
    ligament area W (1 - 2 notch) x 1 m, GF_dissipated likewise from f_m[7],
    ft_net the peak force per ligament (mortar_analysis notched_metrics)."""
    wd = Path(keep) if keep else Path(tempfile.mkdtemp(prefix=f"calib_{mode}_"))
    s = scene_include(small, range_)
    var = dict(packing="random", mode=mode, small=1 if small else 0, range=range_,
               sdir=ROOT / "inputs" / "compression",
               estage=1.0e-5 if mode == "tension" else 4.0e-5, emax=8e-3,
               rate=rate)
    if wpost is not None:
        var["epost"] = wpost / s["H"]
    if notch > 0:
        var["notch"] = notch
    var.update(variables)
    for attempt in (1, 2):      # one retry: the shared build directory may be relinking
        try:
            run = mt.run_lammps(DECK.read_text(), wd, np_=np_, variables=var, timeout=timeout,
                                name="in.compression")
            break
        except mt.LammpsError:
            if attempt == 2:
                raise
            time.sleep(30)
    # the deck reads its data relative to sdir; W and H from the scene include
    sign = 1 if mode == "compression" else -1
    ss = read_table(wd / "stress_strain.txt").data
    peak = float(ss[:, 1].max())
    E, nu = (float("nan"),) * 2 if notch > 0 else \
        elastic_fit(wd, s["W"], s["H"], sign, smax=peak * 1e6)[:2]
    brk = ss[ss[:, 2] > 0]
    first = float(brk[0, 1]) if len(brk) else float("nan")
    out = dict(E=E, nu=nu, peak=peak, first_break_stress=first * 1e6, dir=str(wd),
               broken=run.last("f_m[2]"), tension=run.last("f_m[3]"), shear=run.last("f_m[4]"),
               rate=rate, range=range_)
    out.update(curve_metrics(ss, s["H"], s["W"]))
    if notch > 0:
        # the ligament as the deck printed it (notch.in)
        ligament = SpecimenTest.from_log(wd / "log.lammps").ligament
        out.update(notch=notch, **notched_metrics(out, s["W"], ligament))
    return out
