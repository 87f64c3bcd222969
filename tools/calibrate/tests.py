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
ELASTIC_SHARE = 0.4     # the elastic stage: stress up to 0.4 x the peak (fib MC2010 5.1.7.2: Eci
                        # is the tangent at the origin; 0.4 fcm bounds the linear range)


def scene_stem(small, range_):
    """The data-file stem the deck reads for -var small, -var range."""
    stem = "specimen" + (".small" if small else "")
    return stem if abs(range_ - 1.1) < 1e-9 else f"{stem}.r{round(10 * range_)}"


def scene_include(small, range_):
    text = (ROOT / "inputs" / "compression" / f"{scene_stem(small, range_)}.scene.in").read_text()
    return {m.group(1): float(m.group(2))
            for m in re.finditer(r"variable s_(\w+) equal (\S+)", text)}


def curve_metrics(ss, H, W):
    """Measures of a stress_strain.txt table (columns strain, stress MPa,
    broken, tension, shear[, dissipated J]) of a specimen H high, W wide
    (m; 1 m thick), in the loading sense:

    peak (Pa), strain_at_peak; E0 (Pa): least-squares slope of the
    platen curve over the points before the peak with 0.05-0.3 x peak
    (the initial modulus, same strain measure as the secant);
    secant_ratio = (peak/strain_at_peak)/E0; post13 = stress at 1.3 x
    strain_at_peak / peak (linear interpolation; if the record ends
    earlier: its last stress / peak); work (J/m^2) = H x integral of
    stress d strain over the whole record = work of the platens per
    crack area W x 1 m (the fracture energy of a tension test that ends
    with one crack across the width and the stress back at 0);
    residual = last stress / peak (a G_F is only complete near 0);
    dissipated (J/m^2) = f_m[7] at the end / W (bonds' own dissipation,
    the cross-check)."""
    ss = np.asarray(ss, dtype=float)
    e, s = ss[:, 0], ss[:, 1] * 1e6
    i = int(np.argmax(s))
    peak, ep = float(s[i]), float(e[i])
    pre = (np.arange(len(s)) <= i) & (s >= 0.05 * peak) & (s <= 0.3 * peak)
    E0 = float(np.polyfit(e[pre], s[pre], 1)[0]) if pre.sum() >= 3 else float("nan")
    e13 = 1.3 * ep
    post = slice(i, len(e))
    if e[-1] >= e13:
        post13 = float(np.interp(e13, e[post], s[post])) / peak
    else:
        post13 = float(s[-1]) / peak
    work = float(H * np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(e)))
    out = dict(peak_Pa=peak, strain_at_peak=ep, E0=E0,
               secant_ratio=(peak / ep) / E0 if ep > 0 else float("nan"),
               post13=post13, work=work, residual=float(s[-1]) / peak)
    if ss.shape[1] > 5:
        out["dissipated"] = float(ss[-1, 5]) / W
    return out


def elastic_fit(workdir, W, H, sign, smax=None):
    """(E, nu, points) from the dumps of a run in workdir; sign = +1
    compression, -1 tension (stress and strain > 0 in the loading sense).
    With smax (Pa, the peak of the test) only the snapshots up to 0.4 smax
    count as elastic: softening bonds bend the curve before any breaks."""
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
        if smax is not None and stress > ELASTIC_SHARE * smax:
            break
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


def run_test(mode, variables, small=False, np_=2, keep=None, timeout=3600, range_=1.1,
             rate=0.2, wpost=None):
    """Run the deck in `mode` (tension|compression) with material variables
    {name: value} on the specimen of interaction range range_ at the
    strain rate `rate` (1/s); return dict(E, nu, peak, first_break_stress,
    the curve_metrics, dir).  wpost (m): platen travel after the failure
    (stress below half the peak) = the crack opening the tension test
    follows to measure the fracture energy (default: the deck's epost)."""
    wd = Path(keep) if keep else Path(tempfile.mkdtemp(prefix=f"calib_{mode}_"))
    s = scene_include(small, range_)
    var = dict(packing="random", mode=mode, small=1 if small else 0, range=range_,
               sdir=ROOT / "inputs" / "compression",
               estage=1.0e-5 if mode == "tension" else 4.0e-5, emax=8e-3,
               rate=rate)
    if wpost is not None:
        var["epost"] = wpost / s["H"]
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
    E, nu, pts = elastic_fit(wd, s["W"], s["H"], sign, smax=peak * 1e6)
    brk = ss[ss[:, 2] > 0]
    first = float(brk[0, 1]) if len(brk) else float("nan")
    out = dict(E=E, nu=nu, peak=peak, first_break_stress=first * 1e6, dir=str(wd),
               broken=run.last("f_m[2]"), tension=run.last("f_m[3]"), shear=run.last("f_m[4]"),
               rate=rate, range=range_)
    out.update(curve_metrics(ss, s["H"], s["W"]))
    return out
