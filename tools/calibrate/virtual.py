"""Virtual tests of the steel, the steel-concrete interface and the masonry
joints (issue 12, part 2): geometries, runs of the decks of
inputs/materials/virtual/ and the measures taken from their curves.

  steel      in.steel on a chain of bar discs (data.bar): fy (intersection
             of the elastic and the hardening line fits), ft = peak stress,
             ft/fy, the strain at rupture (last point before the break)
  interface  in.pullout (data.pullout): mean bond stress (force on the
             fixed block / bar surface psurf_s Lb x 1 m) against the slip, read
             at the points of the MC2010 curve
  joints     in.couplet (data.couplet, tools/scenes build couplet): tensile
             strength of the joint and of the blocks (joint bonds as
             concrete bonds), shear strength at precompressions, the
             Mohr-Coulomb fit tau = c + mu sigma

The closed-form targets these are compared with are in targets_*().
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .tests import ROOT, mt  # (mortar_testlib: run_lammps; tools/ on sys.path)
from scenes import builder  # noqa: E402
from scenes import scenes as sc  # noqa: E402

VDIR = ROOT / "inputs" / "materials" / "virtual"
DB = 0.02          # m, bar diameter of the rc_wall scenes (tools/scenes DEFAULTS)
NBAR = 11          # discs of the steel test bar: 10 bonds, 0.2 m
NEMB = 5           # embedded bar discs of the pull-out test: Lb = 5 db (RILEM RC6 bonded length)


# ---------------------------------------------------------------------------
# geometries (deterministic, regular): written like tools/scenes files


def _assembly(name, x, r, atype, bonds, vars_, notes):
    x = np.asarray(x, float)
    r = np.asarray(r, float)
    atype = np.asarray(atype, int)
    bonds = np.asarray(bonds, int).reshape(-1, 3)
    dm = 2 * float(r.max())
    box = (x[:, 0].min() - 2 * dm, x[:, 0].max() + 2 * dm, x[:, 1].min() - 2 * dm,
           x[:, 1].max() + 2 * dm, -0.5 * dm, 0.5 * dm)
    st = dict(scene=name, atoms=int(len(x)), bonds=int(len(bonds)), dmin=float(2 * r.min()),
              dmax=dm, dmean=float(np.mean(2 * r)))
    for t in range(1, sc.N_ATOM_TYPES + 1):
        st[f"atoms_type{t}"] = int(np.sum(atype == t))
    for t in range(1, sc.N_BOND_TYPES + 1):
        st[f"bonds_type{t}"] = int(np.sum(bonds[:, 2] == t))
    v = dict(vars_)
    v.update(dmin=st["dmin"], dmax=st["dmax"], dmean=st["dmean"], natoms=st["atoms"],
             nbonds=st["bonds"])
    return builder.Assembly(name, x, r, atype, np.zeros(len(x), int), bonds, box, st, v, notes)


def bar_assembly(nbar: int = NBAR, db: float = DB) -> builder.Assembly:
    """A straight vertical chain of nbar touching steel discs of diameter
    db, steel bonds (type 4) between neighbours."""
    if nbar < 3:
        raise ValueError(f"the steel test bar needs at least 3 discs, not {nbar}")
    if not db > 0:
        raise ValueError(f"bar diameter must be > 0, not {db}")
    y = db * np.arange(nbar)
    x = np.column_stack([np.zeros(nbar), y])
    bonds = [(k, k + 1, sc.BT["steel"]) for k in range(nbar - 1)]
    return _assembly("bar", x, np.full(nbar, 0.5 * db), np.full(nbar, sc.AT["steel"]), bonds,
                     dict(db=db, nbar=nbar),
                     "steel test bar: a chain of nbar steel discs (type 5) of diameter db, "
                     "steel bonds (type 4)")


def pullout_assembly(nemb: int = NEMB, db: float = DB) -> builder.Assembly:
    """A bar of nemb + 1 steel discs (diameter db) along y; the lower nemb
    each have a concrete disc of the same diameter on either side (x = +-db,
    the block, held fixed by the deck) with one interface bond (type 5) to
    it; concrete discs bonded to their vertical neighbours (type 1); bar
    discs by steel bonds (type 4).  The last bar disc sticks out of the
    block (loaded end)."""
    if nemb < 1:
        raise ValueError(f"the pull-out test needs at least 1 embedded bar disc, not {nemb}")
    if not db > 0:
        raise ValueError(f"bar diameter must be > 0, not {db}")
    nb = nemb + 1
    xs, types, bonds = [], [], []
    for k in range(nb):
        xs.append((0.0, k * db))
        types.append(sc.AT["steel"])
    for k in range(nb - 1):
        bonds.append((k, k + 1, sc.BT["steel"]))
    for side in (-1.0, 1.0):
        first = len(xs)
        for k in range(nemb):
            xs.append((side * db, k * db))
            types.append(sc.AT["concrete"])
            bonds.append((k, len(xs) - 1, sc.BT["steelcon"]))
            if k > 0:
                bonds.append((len(xs) - 2, len(xs) - 1, sc.BT["concrete"]))
        assert len(xs) - first == nemb
    types = np.array(types)
    bonds = np.array(bonds)
    nif = builder.interface_bonds_per_bar_disc(types, bonds)
    return _assembly("pullout", xs, np.full(len(xs), 0.5 * db), types, bonds,
                     dict(db=db, nemb=nemb, nif=nif),
                     "pull-out test: a bar of nemb + 1 steel discs, the lower nemb with one "
                     "concrete disc on each side (interface bonds type 5), the block held fixed")


def write_geometries(outdir: Path = VDIR) -> list[Path]:
    """data.bar / bar.scene.in and data.pullout / pullout.scene.in."""
    out = []
    for a in (bar_assembly(), pullout_assembly()):
        data, inc = builder.write(a, outdir, a.name, "python3 -m calibrate geometry")
        out += [data, inc]
    return out


# ---------------------------------------------------------------------------
# targets in closed form


def targets_steel(fy=500e6, k=1.08, eu=0.05, E=200e9) -> dict:
    """B500B (EN 1992-1-1 Annex C): fy, ft/fy, rupture strain; the hardening
    slope h = (k - 1) ey/(eu - ey) of materials.in."""
    ey = fy / E
    return dict(fy=fy, ft_fy=k, eu=eu, E=E, ft=k * fy, harden=(k - 1) * ey / (eu - ey))


def mc2010_tau(s, fcm=33.0, s1=1e-3, s2=2e-3, s3=10e-3, rf=0.4, alpha=0.4):
    """fib MC2010 eq. 6.1-5 to 6.1-8, Table 6.1-1 (good bond, pull-out):
    bond stress (Pa) at the slips s (m)."""
    s = np.abs(np.asarray(s, float))
    tmax = 2.5e6 * math.sqrt(fcm)
    tf = rf * tmax
    return np.where(s <= s1, tmax * (s / s1) ** alpha,
                    np.where(s <= s2, tmax,
                             np.where(s <= s3, tmax - (tmax - tf) * (s - s2) / (s3 - s2), tf)))


def targets_interface(fcm=33.0, s1=1e-3, s2=2e-3, s3=10e-3, rf=0.4) -> dict:
    tmax = 2.5e6 * math.sqrt(fcm)
    return dict(tau_max=tmax, tau_f=rf * tmax, s1=s1, s2=s2, s3=s3, fcm=fcm)


# ---------------------------------------------------------------------------
# runs


def run_deck(deck, wd, variables=None, np_=1, timeout=1800, files=None):
    """Run inputs/materials/virtual/<deck> in wd (sdir = VDIR)."""
    var = dict(sdir=VDIR)
    var.update(variables or {})
    return mt.run_lammps((VDIR / deck).read_text(), wd, np_=np_, variables=var,
                         timeout=timeout, name=deck, files=files)


def read_curve(path) -> np.ndarray:
    rows = [ln.split() for ln in Path(path).read_text().splitlines()
            if ln.strip() and not ln.startswith("#")]
    return np.array(rows, dtype=float)


def measure_steel(curve: np.ndarray, E: float, fy_guess: float) -> dict:
    """curve: strain, stress (Pa), broken, inelastic.  fy = the stress at
    the intersection of the elastic line (least squares through the origin
    on the points below 0.8 fy_guess) and the hardening line (least squares
    on the points between 2 and 0.9 x the rupture strain, or 10 ey);
    ft = the peak stress; eu = the strain of the last point before the
    first break."""
    e, s, broken = curve[:, 0], curve[:, 1], curve[:, 2]
    brk = np.nonzero(broken > 0)[0]
    if len(brk) == 0:
        raise RuntimeError("the steel test bar did not rupture (raise emax)")
    pre = slice(0, brk[0])
    e0, s0 = e[pre], s[pre]
    eu = float(e0[-1])
    el = (s0 > 0) & (s0 < 0.8 * fy_guess)
    if el.sum() < 3:
        raise RuntimeError("fewer than 3 elastic points on the steel curve (lower nprint)")
    Em = float(np.sum(e0[el] * s0[el]) / np.sum(e0[el] ** 2))
    ey = fy_guess / E
    hz = (e0 > max(2 * ey, 0.1 * eu)) & (e0 < 0.9 * eu)
    if hz.sum() < 3:
        raise RuntimeError("fewer than 3 hardening points on the steel curve")
    slope, icpt = np.polyfit(e0[hz], s0[hz], 1)
    ex = icpt / (Em - slope)
    fy = float(Em * ex)
    ft = float(s0.max())
    return dict(fy=fy, ft=ft, ft_fy=ft / fy, eu=eu, E=Em, hardening_modulus=float(slope),
                harden=float(slope / Em), strain_at_peak=float(e0[np.argmax(s0)]),
                inelastic_bonds=int(curve[brk[0] - 1, 3]), points=int(len(e0)))


def measure_interface(curve: np.ndarray, tgt: dict) -> dict:
    """curve: slip, loaded-end slip, force, tau (Pa).  tau_max = peak mean
    bond stress and its slip; the mean stress on the plateau (s1..s2), at
    s1, in the middle of the decay, and the residual (mean over s3..end);
    the rms deviation from the MC2010 curve over the record, / tau_max."""
    s, tau = curve[:, 0], curve[:, 3]
    i = int(np.argmax(tau))
    s1, s2, s3 = tgt["s1"], tgt["s2"], tgt["s3"]
    plateau = (s >= s1) & (s <= s2)
    resid = s >= s3
    if plateau.sum() < 2 or resid.sum() < 2:
        raise RuntimeError(f"the pull-out record ends at slip {s[-1]:.3g} m: it must pass "
                           f"s3 = {s3:.3g} m (raise smax)")
    ref = mc2010_tau(s, tgt["fcm"], s1, s2, s3, tgt["tau_f"] / tgt["tau_max"])
    mid = 0.5 * (s2 + s3)
    return dict(tau_max=float(tau[i]), slip_at_peak=float(s[i]),
                tau_at_s1=float(np.interp(s1, s, tau)),
                tau_plateau=float(np.mean(tau[plateau])),
                tau_mid_decay=float(np.interp(mid, s, tau)),
                tau_mid_decay_target=float(mc2010_tau(mid, tgt["fcm"], s1, s2, s3,
                                                      tgt["tau_f"] / tgt["tau_max"])),
                tau_f=float(np.mean(tau[resid])),
                tau_at_s3=float(np.interp(s3, s, tau)),
                rms_over_tau_max=float(np.sqrt(np.mean((tau - ref) ** 2)) / tgt["tau_max"]),
                slip_end=float(s[-1]),
                loaded_end_minus_mean_slip=float(np.max(np.abs(curve[:, 1] - s))))


def measure_couplet(curve: np.ndarray) -> dict:
    """curve: u, stress (Pa), sigma (Pa), broken, mode-broken.  The peak
    stress, its displacement, the broken bonds at the end."""
    u, s = curve[:, 0], curve[:, 1]
    i = int(np.argmax(s))
    return dict(peak=float(s[i]), u_at_peak=float(u[i]), sigma_mean=float(np.mean(curve[i:, 2])),
                broken=int(curve[-1, 3]))


def mohr_coulomb(sigma, tau) -> tuple[float, float]:
    """Least-squares line tau = c + mu sigma: (c, mu)."""
    mu, c = np.polyfit(np.asarray(sigma, float), np.asarray(tau, float), 1)
    return float(c), float(mu)


def pullout_geometric_tau(s, tgt: dict, kn_b: float, db: float = DB, nif: float = 2.0,
                          alpha: float = 0.4, psurf: float = 4.0) -> np.ndarray:
    """The mean bond stress the pull-out geometry gives in closed form: a
    bar disc that slides by s past a fixed concrete disc beside it (centre
    distance r0 = db) turns the bond line by phi, tan phi = s/r0; the
    bond's tangential slip is the integral of r0/r ds, us = r0 asinh(s/r0)
    (< s), its bond-slip force F(us) acts along the turned tangent (axial
    share cos phi), and the normal spring kn_b, stretched by
    r - r0 = sqrt(r0^2 + s^2) - r0, adds fn sin phi.  Per bar disc nif bonds
    over the surface psurf db x 1 m (materials.in psurf_s):
        tau(s) = nif [F(us) cos phi + kn_b (r - r0) sin phi] / (psurf db)."""
    s = np.abs(np.asarray(s, float))
    r0 = db
    r = np.hypot(r0, s)
    us = r0 * np.arcsinh(s / r0)
    ab = psurf * db / nif
    F = mc2010_tau(us, tgt["fcm"], tgt["s1"], tgt["s2"], tgt["s3"],
                   tgt["tau_f"] / tgt["tau_max"], alpha) * ab
    return nif * (F * r0 / r + kn_b * (r - r0) * s / r) / (psurf * db)


# ---------------------------------------------------------------------------
# python3 -m calibrate steel|interface|joints

import argparse  # noqa: E402
import json  # noqa: E402
import os  # noqa: E402
import platform  # noqa: E402
import re  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

KINDS = ("steel", "interface", "joints", "figures")
FIGDIR = ROOT / "docs" / "figures"
MAT = ROOT / "inputs" / "materials"
# tolerances of the verdicts (relative; docs/materials.md, tests/lammps/test_materials_*.py)
TOL_STEEL = dict(fy=0.02, ft_fy=0.01, eu=0.05)
TOL_INTERFACE = dict(tau_max=0.10, tau_plateau=0.10, tau_mid_decay=0.10, tau_f=0.10)
TOL_GEOMETRIC = 0.02      # measured curve against pullout_geometric_tau, / tau_max


def calibrated_value(name: str, path: Path = MAT / "calibrated.in") -> float:
    m = re.search(rf"variable\s+{name}\s+index\s+(\S+)", Path(path).read_text())
    if not m:
        raise KeyError(f"{path}: no variable {name}")
    return float(m.group(1))


def table_value(name: str) -> float:
    """The default of an index variable of materials.in."""
    return calibrated_value(name, MAT / "materials.in")


def _machine() -> dict:
    return dict(node=platform.node(), system=platform.platform(), cpus=os.cpu_count(),
                python=platform.python_version())


def _verdict(meas: dict, tgt: dict, tol: dict) -> dict:
    out = {}
    for k, t in tol.items():
        err = (meas[k] - tgt[k]) / tgt[k]
        out[k] = dict(value=meas[k], target=tgt[k], rel_error=err, tol=t, reached=abs(err) <= t)
    return out


def _positive(name, x):
    if not (x > 0 and math.isfinite(x)):
        raise SystemExit(f"calibrate: {name} must be a finite number > 0, not {x!r}")


def run_steel(args, wd: Path) -> dict:
    fy, k, eu = args.fy, args.ftfy, args.eu
    E = table_value("E_s")
    _positive("--fy", fy)
    if not (k > 1 and math.isfinite(k)):
        raise SystemExit(f"calibrate: --ftfy must be > 1 (hardening), not {k!r}")
    if not (eu > fy / E and math.isfinite(eu)):
        raise SystemExit(f"calibrate: --eu must exceed the yield strain fy/E = {fy / E:.4g}, "
                         f"not {eu!r}")
    tgt = targets_steel(fy, k, eu, E)
    t0 = time.time()
    run_deck("in.steel", wd, dict(fy_s=fy, ftfy_s=k, eu_s=eu, emax=1.4 * eu), np_=args.np)
    m = measure_steel(read_curve(wd / "curve.txt"), E, fy)
    m["seconds"] = round(time.time() - t0, 1)
    c = read_curve(wd / "curve.txt")
    curve = dict(strain=c[::2, 0].tolist(), stress=c[::2, 1].tolist(), broken=c[::2, 2].tolist())
    return dict(target=tgt, measured=m, verdict=_verdict(m, tgt, TOL_STEEL), curve=curve)


def run_interface(args, wd: Path) -> dict:
    _positive("--fcm", args.fcm)
    _positive("--s3", args.s3)
    s1, s2 = table_value("s1_s"), table_value("s2_s")
    if not args.s3 > s2:
        raise SystemExit(f"calibrate: --s3 must exceed s2 = {s2:g} m, not {args.s3!r}")
    tgt = targets_interface(args.fcm, s1, s2, args.s3, table_value("rf_s"))
    t0 = time.time()
    run_deck("in.pullout", wd, dict(fcm_c=args.fcm, s3_s=args.s3, smax=1.3 * args.s3),
             np_=args.np)
    c = read_curve(wd / "curve.txt")
    m = measure_interface(c, tgt)
    m["seconds"] = round(time.time() - t0, 1)
    # the closed form of the disc geometry (bond line turning with the slip)
    ms, mc = (table_value(n) * math.pi * (0.5 * DB) ** 2 for n in ("rho_s", "rho_c"))
    kn_b = table_value("knb_s") * (2 * ms * mc / (ms + mc)) * calibrated_value("vp_c") ** 2 / DB ** 2
    psurf = table_value("psurf_s")
    geo = pullout_geometric_tau(c[:, 0], tgt, kn_b, psurf=psurf)
    m["geometric_rms_over_tau_max"] = float(np.sqrt(np.mean((c[:, 3] - geo) ** 2)) / tgt["tau_max"])
    m["geometric_tau_f"] = float(np.mean(geo[c[:, 0] >= tgt["s3"]]))
    m["kn_b"] = kn_b
    m["psurf"] = psurf
    v = _verdict(m, dict(tgt, tau_plateau=tgt["tau_max"],
                         tau_mid_decay=m["tau_mid_decay_target"]), TOL_INTERFACE)
    v["geometric_rms_over_tau_max"] = dict(value=m["geometric_rms_over_tau_max"], target=0.0,
                                           tol=TOL_GEOMETRIC,
                                           reached=m["geometric_rms_over_tau_max"] <= TOL_GEOMETRIC)
    curve = dict(slip=c[::5, 0].tolist(), tau=c[::5, 3].tolist())
    return dict(target=tgt, measured=m, verdict=v, curve=curve)


def _couplet(wd, mode, sigma, joint, np_):
    run_deck("in.couplet", wd, dict(mode=mode, sigma=sigma, joint=joint), np_=np_)
    m = measure_couplet(read_curve(wd / "curve.txt"))
    recs = mt.parse_breaklog(wd / "breaks.log")
    m["broken_joint"] = int(sum(1 for r in recs if int(r["type"]) == 2))
    m["broken_concrete"] = int(sum(1 for r in recs if int(r["type"]) == 1))
    return m


def run_joints(args, wd: Path) -> dict:
    sig = [float(x) for x in args.sigma]
    if len(sig) < 2 or len(set(sig)) < 2:
        raise SystemExit("calibrate: --sigma needs at least 2 different precompressions (Pa)")
    if any(not (s >= 0 and math.isfinite(s)) for s in sig):
        raise SystemExit(f"calibrate: --sigma values must be >= 0 (compression), not {sig}")
    t0 = time.time()
    out = dict(tension={}, shear={})
    for joint, name in ((1, "joint"), (0, "block")):
        out["tension"][name] = _couplet(wd / f"tension_{name}", "tension", 0.0, joint, args.np)
        out["shear"][name] = [dict(sigma=s, **_couplet(wd / f"shear_{name}_{s:g}", "shear", s,
                                                       joint, args.np)) for s in sig]
    fit = {}
    for name in ("joint", "block"):
        c, mu = mohr_coulomb(sig, [r["peak"] for r in out["shear"][name]])
        fit[name] = dict(c=c, mu=mu)
    ftj, ftb = out["tension"]["joint"]["peak"], out["tension"]["block"]["peak"]
    tgt = dict(ft_j=table_value("ft_j"), fv_j=table_value("fv_j"), mu_j=table_value("mu_j"),
               ft_c=table_value("ft_c"))
    tgt["ratio"] = tgt["ft_j"] / tgt["ft_c"]
    meas = dict(ft_j=ftj, ft_block=ftb, ratio=ftj / ftb, c_j=fit["joint"]["c"],
                mu_j=fit["joint"]["mu"], c_block=fit["block"]["c"], mu_block=fit["block"]["mu"],
                joint_bonds=int(re.search(r"bonds_type2\": (\d+)",
                                          (VDIR / "data.couplet").read_text()).group(1)),
                seconds=round(time.time() - t0, 1),
                kt_j_suggested=tgt["ft_j"] / ftj)
    verdict = {k: dict(value=meas[m_], target=tgt[t_], rel_error=(meas[m_] - tgt[t_]) / tgt[t_])
               for k, m_, t_ in (("ft_j", "ft_j", "ft_j"), ("fv_j", "c_j", "fv_j"),
                                 ("mu_j", "mu_j", "mu_j"), ("ratio", "ratio", "ratio"))}
    return dict(target=tgt, measured=meas, verdict=verdict, runs=out)


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="python3 -m calibrate steel|interface|joints",
        description="Virtual tests of the steel (in.steel), the steel-concrete interface "
                    "(in.pullout) and the masonry joints (in.couplet) with the material table "
                    "(inputs/materials/materials.in); measured against closed-form targets, "
                    "recorded in inputs/materials/calibration.<kind>.json (docs/materials.md).")
    ap.add_argument("kind", choices=KINDS)
    ap.add_argument("--np", type=int, default=1, help="MPI ranks (default 1)")
    ap.add_argument("--record", default=None,
                    help="JSON record (default inputs/materials/calibration.<kind>.json)")
    ap.add_argument("--keep", default=None, help="run directory (default: a temporary one)")
    ap.add_argument("--fy", type=float, default=None, help="steel: yield stress, Pa (table fy_s)")
    ap.add_argument("--ftfy", type=float, default=None, help="steel: ft/fy (table ftfy_s)")
    ap.add_argument("--eu", type=float, default=None, help="steel: rupture strain (table eu_s)")
    ap.add_argument("--fcm", type=float, default=None,
                    help="interface: concrete fcm, MPa (table fcm_c)")
    ap.add_argument("--s3", type=float, default=None, help="interface: s3, m (table s3_s)")
    ap.add_argument("--sigma", nargs="+", default=["0.2e6", "0.6e6", "1.0e6"],
                    help="joints: precompressions of the shear tests, Pa (EN 1052-3: 0.2, 0.6, "
                         "1.0 MPa)")
    args = ap.parse_args(argv)
    if args.np < 1:
        raise SystemExit(f"calibrate: --np must be >= 1, not {args.np}")
    for opt, var in (("fy", "fy_s"), ("ftfy", "ftfy_s"), ("eu", "eu_s"), ("fcm", "fcm_c"),
                     ("s3", "s3_s")):
        if getattr(args, opt) is None:
            setattr(args, opt, table_value(var))
    try:
        args.sigma = [float(s) for s in args.sigma]
    except ValueError:
        raise SystemExit(f"calibrate: --sigma takes numbers (Pa), not {args.sigma}")
    if args.kind == "figures":
        return figures(FIGDIR)
    wd = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix=f"calib_{args.kind}_"))
    wd.mkdir(parents=True, exist_ok=True)
    rec = dict(kind=args.kind, date=time.strftime("%Y-%m-%d"), ranks=args.np, machine=_machine(),
               lammps_version=mt.LAMMPS_VERSION, command="python3 -m calibrate " +
               " ".join(argv if argv is not None else __import__("sys").argv[2:]))
    rec.update(dict(steel=run_steel, interface=run_interface, joints=run_joints)[args.kind](args, wd))
    rec["dir"] = str(wd)
    path = Path(args.record) if args.record else MAT / f"calibration.{args.kind}.json"
    path.write_text(json.dumps(rec, indent=1, default=float) + "\n")
    for k, v in rec["verdict"].items():
        flag = "" if "reached" not in v else ("  reached" if v["reached"] else "  MISSED")
        print(f"{args.kind}: {k} {v['value']:.5g} (target {v['target']:.5g}"
              + (f", rel. error {v['rel_error']:+.2%}" if "rel_error" in v else "") + f"){flag}")
    print(f"wrote {path}")
    return rec


def figures(outdir: Path = FIGDIR) -> list[Path]:
    """docs/figures/materials_{steel,bondslip,joints}.png from the records
    calibration.{steel,interface,joints}.json (python3 -m calibrate figures)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    recs = {}
    for k in ("steel", "interface", "joints"):
        path = MAT / f"calibration.{k}.json"
        if not path.exists():
            raise SystemExit(f"calibrate figures: {path} missing: run python3 -m calibrate {k}")
        recs[k] = json.loads(path.read_text())
    out = []
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    # steel: stress-strain against the bilinear target
    r = recs["steel"]
    t, c = r["target"], r["curve"]
    e = np.array(c["strain"])
    s = np.array(c["stress"])
    keep = np.array(c["broken"]) == 0
    ey = t["fy"] / t["E"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(100 * e[keep], s[keep] / 1e6, "b-", lw=2, label="virtual test (in.steel)")
    ax.plot([0, 100 * ey, 100 * t["eu"]], [0, t["fy"] / 1e6, t["ft"] / 1e6], "k--",
            label="target: fy 500 MPa, ft/fy 1.08 at 5 % (B500B)")
    ax.plot([100 * r["measured"]["eu"]], [r["measured"]["ft"] / 1e6], "rx", ms=10,
            label=f"rupture at {100 * r['measured']['eu']:.2f} %")
    ax.set_xlabel("strain (%)")
    ax.set_ylabel("stress = force / db (MPa)")
    ax.set_ylim(0, 620)
    ax.legend(loc="lower right")
    ax.set_title("steel bond type 4: stress-strain of the bar")
    fig.tight_layout()
    out.append(outdir / "materials_steel.png")
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)
    # interface: bond stress-slip against MC2010 and the geometric closed form
    r = recs["interface"]
    t, c = r["target"], r["curve"]
    s = np.array(c["slip"])
    tau = np.array(c["tau"])
    ss = np.linspace(0, s.max(), 400)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(1e3 * s, tau / 1e6, "b-", lw=2, label="virtual pull-out (in.pullout)")
    ax.plot(1e3 * ss, mc2010_tau(ss, t["fcm"], t["s1"], t["s2"], t["s3"],
                                 t["tau_f"] / t["tau_max"]) / 1e6, "k--",
            label="fib MC2010 Table 6.1-1 (good bond, pull-out)")
    ax.plot(1e3 * ss, pullout_geometric_tau(ss, t, r["measured"]["kn_b"],
                                            psurf=r["measured"]["psurf"]) / 1e6, "g:", lw=2,
            label="closed form of the disc geometry")
    ax.set_xlabel("slip (mm)")
    ax.set_ylabel("mean bond stress (MPa)")
    ax.set_ylim(0, 1.15 * t["tau_max"] / 1e6)
    ax.legend(loc="upper right")
    ax.set_title(f"interface bond type 5, fcm {t['fcm']:g} MPa")
    fig.tight_layout()
    out.append(outdir / "materials_bondslip.png")
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)
    # joints: peak shear stress against precompression, tensile strengths at 0
    r = recs["joints"]
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, col in (("joint", "r"), ("block", "b")):
        pts = r["runs"]["shear"][name]
        sg = np.array([p["sigma"] for p in pts])
        pk = np.array([p["peak"] for p in pts])
        cf, mu = mohr_coulomb(sg, pk)
        ax.plot(sg / 1e6, pk / 1e6, col + "o", label=f"{name}: shear, c {cf / 1e6:.2f} MPa, "
                f"mu {mu:.2f}")
        xs = np.array([0, sg.max()])
        ax.plot(xs / 1e6, (cf + mu * xs) / 1e6, col + "-")
        ft = r["runs"]["tension"][name]["peak"]
        ax.plot([0], [ft / 1e6], col + "s", mfc="none", ms=9, label=f"{name}: tension {ft / 1e6:.2f} MPa")
    tg = r["target"]
    xs = np.array([0, 1.0])
    ax.plot(xs, tg["fv_j"] / 1e6 + tg["mu_j"] * xs, "k--",
            label=f"table: fv_j {tg['fv_j'] / 1e6:g} MPa + mu_j {tg['mu_j']:g} sigma")
    ax.set_xlabel("precompression sigma (MPa)")
    ax.set_ylabel("peak stress (MPa)")
    ax.set_xlim(-0.05, 1.1)
    ax.set_ylim(0, 3.6)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("couplet (in.couplet): joint against blocks")
    fig.tight_layout()
    out.append(outdir / "materials_joints.png")
    fig.savefig(out[-1], dpi=110)
    plt.close(fig)
    for p in out:
        print(f"wrote {p}")
    return out
