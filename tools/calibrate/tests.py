"""The virtual tests: run the compression deck in tension and compression
mode on a random packing and measure E, nu, ft, fc.

E and nu come from an affine fit of the disc displacements in the middle
of the specimen (discs of type 1 between 20 % and 80 % of the height),
between the first atom dump and each dump of the elastic stage (before the
first break): u = G X + c (least squares), eps_xx = G[0,0], eps_yy =
G[1,1]; the stress of a dump is the mean platen force over the width,
from the dumped forces of the platen discs.  E = slope of stress against
eps_yy, nu = -eps_xx / eps_yy.  (The platen-gap strain of the deck would
include the platen contacts; the fit does not.)  ft and fc are the peak
stresses of stress_strain.txt.
"""
from __future__ import annotations

import os
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(os.environ.get("MORTAR_ROOT") or Path(__file__).resolve().parents[2])   # the checkout
sys.path.insert(0, str(ROOT / "tests" / "lammps"))
import mortar_testlib as mt  # noqa: E402  (run_lammps; dumps and breaks as mortar_analysis reads them)
import experiments_common as ec  # noqa: E402  (the dump files of a run, the scene variables)
from mortar_analysis.thermo import read_table  # noqa: E402  (tools/ is on sys.path via mortar_testlib)

DECK = ROOT / "inputs" / "compression" / "in.compression"


def elastic_fit(workdir, W, H, sign):
    """(E, nu, points) from the dumps of a run in workdir; sign = +1
    compression, -1 tension (stress and strain > 0 in the loading sense)."""
    recs = mt.parse_breaklog(Path(workdir) / "breaks.log")
    first_break = min((r["step"] for r in recs), default=None)
    files = ec.dump_files(workdir)
    a0 = mt.dump_by_id(files[0])
    sel = (a0["type"] == 1) & (a0["y"] > 0.2 * H) & (a0["y"] < 0.8 * H)
    X = np.column_stack([a0["x"][sel], a0["y"][sel], np.ones(sel.sum())])
    pts = []
    for f in files[1:]:
        step = int(re.findall(r"atoms\.(\d+)\.dump", f)[0])
        if first_break is not None and step >= first_break:
            break
        a = mt.dump_by_id(f)
        u = np.column_stack([a["x"][sel] - a0["x"][sel], a["y"][sel] - a0["y"][sel]])
        G, *_ = np.linalg.lstsq(X, u, rcond=None)
        exx, eyy = G[0, 0], G[1, 1]
        ftop = a["fy"][a["type"] == 3].sum()
        fbot = a["fy"][a["type"] == 2].sum()
        stress = sign * 0.5 * (ftop - fbot) / W
        pts.append((step, sign * -eyy, sign * -exx, stress))
    pts = np.array(pts)
    if len(pts) < 2:
        raise RuntimeError(f"{workdir}: fewer than 2 elastic snapshots (first break at step "
                           f"{first_break}); lower estage")
    # skip the first snapshot (velocity ramp transient), fit through the rest
    use = pts[1:] if len(pts) > 2 else pts
    E = float(np.polyfit(use[:, 1], use[:, 3], 1)[0])
    nu = float(np.mean(-use[:, 2] / use[:, 1]))
    return E, nu, pts


def run_test(mode, variables, small=False, np_=2, keep=None, timeout=3600):
    """Run the deck in `mode` (tension|compression) with material variables
    {name: value}; return dict(E, nu, peak, first_break_stress, dir)."""
    wd = Path(keep) if keep else Path(tempfile.mkdtemp(prefix=f"calib_{mode}_"))
    var = dict(packing="random", mode=mode, small=1 if small else 0,
               sdir=ROOT / "inputs" / "compression",
               estage=1.0e-5 if mode == "tension" else 4.0e-5, emax=6e-3,
               rate=0.2)   # quasi-static still: the deck's rate study, 0.05-0.2 /s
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
    s = ec.scene_vars("compression", small)
    sign = 1 if mode == "compression" else -1
    E, nu, pts = elastic_fit(wd, s["W"], s["H"], sign)
    ss = read_table(wd / "stress_strain.txt").data
    peak = float(ss[:, 1].max())
    brk = ss[ss[:, 2] > 0]
    first = float(brk[0, 1]) if len(brk) else float("nan")
    return dict(E=E, nu=nu, peak=peak, first_break_stress=first * 1e6, dir=str(wd),
                strain_at_peak=float(ss[np.argmax(ss[:, 1]), 0]),
                broken=run.last("f_m[2]"), tension=run.last("f_m[3]"), shear=run.last("f_m[4]"),
                peak_Pa=peak * 1e6)
