"""python3 -m calibrate: measure and adjust the concrete bond coefficients.

(python3 -m calibrate steel|interface|joints: the virtual tests of the
other materials, tools/calibrate/virtual.py.)

Each iteration runs the virtual direct tension test and the uniaxial
compression test (inputs/compression/in.compression, -var packing random,
-var range R) with the current coefficients, measures E, nu (affine fit of
the elastic snapshots, stress up to 0.4 x the peak), ft and fc (peak
stresses), and with --range 1.5 (softening bonds) also the fracture energy
G_F of a third test, the double-edge notched tension test (--notch 0.1:
work of the platens per ligament area, f_m[7] as the cross-check; the
notch localises one crack, as the laboratory's G_F; --notch 0 takes the
unnotched test's platen work, which also counts the damage spread over the
specimen before the crack localises) and the shape of the compression
curve (strain at the peak, secant modulus at the peak / initial modulus,
stress at 1.3 x the peak strain / fc; the compression test slows to
--slow 0.25 x the rate at its first broken bond, so that the post-peak
branch is quasi-static), and updates

  vp_c  <- vp_c sqrt(E_target / E)                 (E ~ kn ~ vp^2)
  vs_c  from ks/kn: the affine relation nu(k) = (1 - k)/(3 + k), k = ks/kn,
        shifted by the measured offset, solved for the target nu
  kt_c  <- kt_c ft_target / ft                     (ft ~ bond tension)
  cr_c  <- secant on fc(cr) once two values exist, else cr fc_target/fc,
           clamped to [1, 30]; if fc does not respond to cr (compression
           failure by tension breaks), cr is kept and this is reported
  kg_c  <- the secant of GF(kg_c) through the last iteration with another
           kg_c, else kg_c GF_target / GF (GF ~ work of separation of the
           bonds a crack cuts, G_n = kg_c gf_c dmean)   [softening]
  crush_c <- 0.85 crush_c while the secant modulus at the compression peak is
           above 0.7 x the initial modulus (the crushing force of the bonds /
           Ft, bond_coeff crush: a lower one crushes more bonds before the
           peak and bends the curve; crs_c, its hardening slope, is kept:
           docs/materials.md has the sweep that chose both)   [softening]
  kgs_c    kept (the shear energy never acts in these tests: every bond
           that breaks in compression breaks in tension)
  knee_c, kneeo_c kept (the shape of the bonds' softening: linear, or the
           bilinear shape of fib MC2010 with --start knee_c=0.2 kneeo_c=0.2)

and writes the result to inputs/materials/calibrated.in (range 1.1) or
calibrated.r15.in (range 1.5; index variables, included first by
materials.in) and a JSON record of every iteration (calibration.json,
calibration.r15.json).
"""
from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

from .tests import ROOT, run_test

DEFAULT = dict(vp_c=4000.0, vs_c=2300.0, kt_c=1.0, cr_c=3.0, mu_c=0.3)
TARGET = dict(E=27.5e9, nu=0.2, ft=2.5e6, fc=30e6)
# interaction range 1.5 with softening bonds (issue 12): the coefficients
# add kg_c, kgs_c (soft_c = 1); the targets add the fracture energy and the
# shape of the compression curve.  E 30 GPa, nu 0.2, ft 2.6 MPa (fctm of
# C25/30, fib MC2010 Table 5.1-2 / EN 1992-1-1 Table 3.1), GF 137 N/m (fib
# MC2010 eq. 5.1-9, 73 fcm^0.18 with fcm 33 MPa), fc 30 MPa (fc/ft 11.5).
# knee_c, kneeo_c: the bilinear softening of the bonds (bond_coeff knee,
# kneeopen; knee_c 0 = linear), set with --start, kept by the update rule
DEFAULT_SOFT = dict(vp_c=3066.0, vs_c=2190.0, kt_c=0.403, cr_c=3.5, mu_c=0.3, kg_c=0.08,
                    kgs_c=1.0, soft_c=1, crush_c=6.0, crs_c=0.23, knee_c=0.0, kneeo_c=0.2)
TARGET_SOFT = dict(E=30e9, nu=0.2, ft=2.6e6, fc=30e6, GF=137.0)
# bands of issue 12: |value - target| <= tol, or a bound
TOL = dict(E=3e9, nu=0.02, ft=0.2e6, GF=30.0)
BOUNDS = dict(fc_ft=(">=", 10.0), strain_at_peak=(">=", 1.5e-3), secant_ratio=("<=", 0.7),
              post13=(">=", 0.5))
SHAPE = ("strain_at_peak", "secant_ratio", "post13")


def nu_affine(k):
    return (1.0 - k) / (3.0 + k)


def k_for_nu(nu):
    # inverse of nu = (1 - k)/(3 + k)
    return (1.0 - 3.0 * nu) / (1.0 + nu)


def measure(coef, small, np_, ft_target, range_=1.1, rate=0.2, wpost=3e-4, notch=0.0,
            slow=0.0):
    """One tension and one compression test; wpost (m) is the crack opening
    the tension test follows after its failure (range 1.5: the softening
    tail of G_F; linear softening of a 137 N/m, 2.6 MPa crack ends at
    2 GF/ft = 0.105 mm).  notch > 0 (softening bonds): G_F from a third
    test, the double-edge notched tension test of notch depth notch x W
    per side (platen work per ligament area: the energy of the one crack
    the notch localises, as the laboratory's G_F); GF_unnotched is then the
    unnotched test's platen work per W, which counts the damage spread over
    the specimen before the crack localises (docs/materials.md).  slow > 0:
    the compression test goes on at slow x rate from its first broken bond
    (the deck's rslow): its post-peak branch at a quasi-static rate (at 0.1
    /s the branch ends later than at 0.025 /s, docs/materials.md)."""
    var = {k: repr(float(v)) for k, v in coef.items()}
    var["ft_c"] = repr(float(ft_target))
    soft = coef.get("soft_c", 0) > 0
    t0 = time.time()
    ten = run_test("tension", var, small=small, np_=np_, range_=range_, rate=rate,
                   wpost=wpost if soft else None)
    t1 = time.time()
    cvar = dict(var, epost=2e-4) if soft else dict(var)
    if slow > 0:
        cvar["rslow"] = repr(slow * rate)
    com = run_test("compression", cvar, small=small, np_=np_, range_=range_, rate=rate)
    t2 = time.time()
    m = dict(E=0.5 * (ten["E"] + com["E"]), E_tension=ten["E"], E_compression=com["E"],
             nu=com["nu"], nu_tension=ten["nu"], ft=ten["peak_Pa"], fc=com["peak_Pa"],
             fc_first_break=com["first_break_stress"],
             compression_broken=dict(total=com["broken"], tension=com["tension"],
                                     shear=com["shear"]),
             seconds=dict(tension=round(t1 - t0, 1), compression=round(t2 - t1, 1)),
             dirs=[ten["dir"], com["dir"]])
    m["fc_ft"] = m["fc"] / m["ft"]
    for k in ("strain_at_peak", "E0", "secant_ratio", "post13"):
        m[k] = com[k]
    m["GF"] = ten["work"]
    m["GF_dissipated"] = ten.get("dissipated", float("nan"))
    if soft and notch > 0:
        t3 = time.time()
        nt = run_test("tension", var, small=small, np_=np_, range_=range_, rate=rate,
                      wpost=wpost, notch=notch)
        m["seconds"]["notched"] = round(time.time() - t3, 1)
        m["dirs"].append(nt["dir"])
        m.update(GF_unnotched=m["GF"], GF_unnotched_dissipated=m["GF_dissipated"],
                 GF=nt["GF"], GF_dissipated=nt["GF_dissipated"], notch=notch,
                 ft_net_notched=nt["ft_net"], notched_residual=nt["residual"])
    m["tension_residual"] = ten["residual"]
    m["tension_strain_at_peak"] = ten["strain_at_peak"]
    m["tension_broken"] = dict(total=ten["broken"], tension=ten["tension"], shear=ten["shear"])
    return m


def verdict(m, tgt):
    """{name: (value, target text, reached)} for the targets of issue 12."""
    out = {}
    for k, tol in TOL.items():
        if k in tgt and k in m:
            out[k] = (m[k], f"{tgt[k]:.4g} +- {tol:.3g}", abs(m[k] - tgt[k]) <= tol)
    for k, (op, b) in BOUNDS.items():
        if k in m:
            ok = m[k] >= b if op == ">=" else m[k] <= b
            out[k] = (m[k], f"{op} {b:g}", bool(ok))
    return out


def kg_update(coef, m, tgt, history):
    """kg_c for the target G_F: the secant through the last iteration with
    another kg_c (the notched test's G_F is not proportional to kg_c: part
    of the platens' work goes to damping and to bonds that soften beside
    the crack), else proportional; the step is kept within a factor 2."""
    kg, gf = coef["kg_c"], m["GF"]
    prev = [h for h in history if abs(h["coef"]["kg_c"] - kg) > 1e-12 and h["meas"].get("GF", 0) > 0]
    new = kg * tgt["GF"] / gf
    if prev:
        kg0, gf0 = prev[-1]["coef"]["kg_c"], prev[-1]["meas"]["GF"]
        slope = (gf - gf0) / (kg - kg0)
        if slope > 0:
            new = kg + (tgt["GF"] - gf) / slope
    return min(max(new, 0.5 * kg), 2.0 * kg)


def update(coef, m, tgt, history):
    new = dict(coef)
    new["vp_c"] = coef["vp_c"] * math.sqrt(tgt["E"] / m["E"])
    k = (coef["vs_c"] / coef["vp_c"]) ** 2
    offset = m["nu"] - nu_affine(k)
    k_new = min(max(k_for_nu(tgt["nu"] - offset), 0.02), 1.0)
    new["vs_c"] = new["vp_c"] * math.sqrt(k_new)
    new["kt_c"] = coef["kt_c"] * tgt["ft"] / m["ft"]
    # fc: predicted from the new kt alone (fc ~ kt when tension breaks dominate), then cr
    fc_kt = m["fc"] * new["kt_c"] / coef["kt_c"]
    prev = [h for h in history if abs(h["coef"]["cr_c"] - coef["cr_c"]) > 1e-9]
    if prev:
        h = prev[-1]
        # fc per unit kt against cr (secant); a weak or negative response means
        # the compression failure is governed by tension breaks: keep the
        # larger cohesion tried (it does not hurt) and report it
        y0 = h["meas"]["fc"] / h["coef"]["kt_c"]
        y1 = m["fc"] / coef["kt_c"]
        x0, x1 = h["coef"]["cr_c"], coef["cr_c"]
        elasticity = ((y1 - y0) / y1) / ((x1 - x0) / x1)
        if elasticity < 0.1:
            new["cr_c"] = max(x0, x1)
            new["note_cr"] = ("fc does not respond to the cohesion ratio (d ln fc / d ln cr = "
                              f"{elasticity:.2f}): tension breaks govern")
        else:
            new["cr_c"] = x1 + (tgt["fc"] / new["kt_c"] - y1) * (x1 - x0) / (y1 - y0)
    else:
        new["cr_c"] = coef["cr_c"] * tgt["fc"] / fc_kt
    new["cr_c"] = min(max(new["cr_c"], 1.0), 30.0)
    if "kg_c" in coef and "GF" in tgt and m.get("GF", 0) > 0:
        new["kg_c"] = kg_update(coef, m, tgt, history)
    # the bend of the compression curve before its peak follows the crushing
    # force of the bonds: a lower crush_c crushes more of them before the
    # peak (docs/materials.md, the sweep); the shear energy (kgs_c) does not
    # act there, every compression break being a tension break
    if coef.get("crush_c", 0) > 0 and "secant_ratio" in m:
        bound = BOUNDS["secant_ratio"][1]
        if m["secant_ratio"] > bound:
            new["crush_c"] = coef["crush_c"] * 0.85
            new["note_crush"] = (f"secant ratio {m['secant_ratio']:.3f} > {bound}: crush_c "
                                 f"{coef['crush_c']:.3g} -> {new['crush_c']:.3g}")
    return new


def write_include(path, coef, meas, tgt, small, history, held=()):
    lines = ["# Calibrated concrete bond coefficients (written by tools/calibrate;",
             f"# {time.strftime('%Y-%m-%d')}, {'small' if small else 'default'} specimen of "
             "inputs/compression, random packing).",
             "# Included first by materials.in; 'index' variables: -var wins over these.",
             "# target  : " + ", ".join(f"{k} {v:.4g}" for k, v in tgt.items()),
             "# reached : " + ", ".join(f"{k} {meas[k]:.4g}" for k in tgt),
             f"# (best of the iterations; compression breaks {meas['compression_broken']})",
             f"# iterations: {len(history)}"]
    if held:
        lines.append("# held at their starting values (--hold): " + ", ".join(held))
    if meas.get("notch", 0) > 0:
        lines.append(f"# G_F: the double-edge notched tension test, notch {meas['notch']:g} x W "
                     f"per side (unnotched platen work {meas['GF_unnotched']:.4g} J/m^2)")
    if "GF" in meas:
        v = verdict(meas, tgt)
        lines.append("# issue 12 targets: " + "; ".join(
            f"{k} {val:.4g} ({t}: {'reached' if ok else 'MISSED'})" for k, (val, t, ok) in v.items()))
    for k in coef:
        if k.startswith("note"):
            continue
        lines.append(f"variable {k:5s} index {float(coef[k])!r}")    # round-trip: a deck run repeats the iteration
    # the bond tension is kt_c x dmean x ft_c: the tests ran with the target
    # ft, so a deck reproduces them only with it
    lines.append(f"variable ft_c  index {tgt['ft']:.6g}")
    Path(path).write_text("\n".join(lines) + "\n")


def main(argv=None):
    import sys
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in ("steel", "interface", "joints", "figures"):
        # the virtual tests of steel, interface and joints (tools/calibrate/virtual.py)
        from . import virtual
        return virtual.main(argv)
    if argv and argv[0] == "rcwalls":
        # the small RC walls with the materials and their variants (rcwalls.py)
        from . import rcwalls
        return rcwalls.main(argv)
    ap = argparse.ArgumentParser(prog="python3 -m calibrate", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--small", action="store_true", help="small specimen (quick)")
    ap.add_argument("--iter", type=int, default=3, help="adjustment iterations")
    ap.add_argument("--np", type=int, default=2, help="MPI ranks")
    ap.add_argument("--target", nargs="*", default=[], metavar="KEY=VALUE",
                    help="targets E, nu, ft, fc (SI); defaults " +
                         ", ".join(f"{k}={v:g}" for k, v in TARGET.items()))
    ap.add_argument("--start", nargs="*", default=[], metavar="KEY=VALUE",
                    help="starting coefficients vp_c vs_c kt_c cr_c mu_c")
    ap.add_argument("--hold", nargs="*", default=[], metavar="KEY",
                    help="coefficients kept at their starting value (e.g. kg_c: the bonds' "
                         "tension energy, when the compression curve's post-peak branch is "
                         "preferred over G_F; the record says which were held)")
    ap.add_argument("--measure-only", action="store_true", help="measure, do not adjust")
    ap.add_argument("--range", type=float, default=1.1,
                    help="interaction range of the specimen: 1.1 (data.specimen, brittle bonds) "
                         "or 1.5 (data.specimen.r15, softening bonds, the targets of issue 12)")
    ap.add_argument("--rate", type=float, default=None,
                    help="strain rate (1/s) of both tests; default 0.2 (range 1.1), 0.1 (1.5: "
                         "quasi-static within 3 %%, docs/materials.md)")
    ap.add_argument("--wpost", type=float, default=3e-4,
                    help="crack opening (m) the tension test follows after its failure (G_F)")
    ap.add_argument("--notch", type=float, default=None, metavar="D",
                    help="G_F from the double-edge notched tension test, notch depth D x W per "
                         "side; default 0.1 with --range 1.5 (the ratio of RILEM TC 162-TDF), "
                         "0 = the unnotched test's platen work (the calibrations before session 7)")
    ap.add_argument("--slow", type=float, default=None, metavar="F",
                    help="the compression test goes on at F x rate from its first broken bond "
                         "(its post-peak branch quasi-static); default 0.25 with --range 1.5, "
                         "0 = the constant rate")
    ap.add_argument("--write", default=None, help="default inputs/materials/calibrated[.r15].in")
    ap.add_argument("--record", default=None,
                    help="default inputs/materials/calibration[.r15].json")
    args = ap.parse_args(argv)
    soft = abs(args.range - 1.1) > 1e-9
    sfx = f".r{round(10 * args.range)}" if soft else ""
    mat = ROOT / "inputs" / "materials"
    write = args.write or str(mat / f"calibrated{sfx}.in")
    record = args.record or str(mat / f"calibration{sfx}.json")
    rate = args.rate if args.rate is not None else (0.1 if soft else 0.2)
    notch = args.notch if args.notch is not None else (0.1 if soft else 0.0)
    if not 0.0 <= notch < 0.5:
        ap.error(f"--notch {notch}: the notch depth per side must be in [0, 0.5) x W")
    slow = args.slow if args.slow is not None else (0.25 if soft else 0.0)
    if not 0.0 <= slow <= 1.0:
        ap.error(f"--slow {slow}: the rate factor after the first break must be in [0, 1] (0 = off)")
    tgt = dict(TARGET_SOFT if soft else TARGET)
    for kv in args.target:
        k, v = kv.split("=")
        tgt[k] = float(v)
    base = DEFAULT_SOFT if soft else DEFAULT
    coef = dict(base)
    for kv in args.start:
        k, _, v = kv.partition("=")
        if k not in base:
            ap.error(f"--start {kv}: unknown coefficient {k!r} (expected one of {', '.join(base)})")
        coef[k] = float(v)
    for k in args.hold:
        if k not in base:
            ap.error(f"--hold {k}: unknown coefficient (expected one of {', '.join(base)})")
    history = []

    def save_record():
        Path(record).write_text(json.dumps(dict(target=tgt, small=args.small, range=args.range,
                                                rate=rate, wpost=args.wpost, notch=notch,
                                                slow=slow, held=args.hold, history=history),
                                           indent=1, default=float))
    n = 1 if args.measure_only else args.iter + 1
    for it in range(n):
        m = measure({k: coef[k] for k in base}, args.small, args.np, tgt["ft"], range_=args.range,
                    rate=rate, wpost=args.wpost, notch=notch, slow=slow)
        history.append(dict(iteration=it, coef=dict(coef), meas=m))
        print(f"iteration {it}: " + ", ".join(f"{k} {coef[k]:.4g}" for k in base) + " -> " +
              f"E {m['E'] / 1e9:.2f} GPa, nu {m['nu']:.3f}, ft {m['ft'] / 1e6:.2f} MPa, "
              f"fc {m['fc'] / 1e6:.2f} MPa (first break {m['fc_first_break'] / 1e6:.2f} MPa; "
              f"breaks {m['compression_broken']}), {m['seconds']}", flush=True)
        if soft:
            v = verdict(m, tgt)
            history[-1]["verdict"] = {k: dict(value=val, target=t, reached=ok)
                                      for k, (val, t, ok) in v.items()}
            print("  " + "; ".join(f"{k} {val:.4g} ({t}: {'ok' if ok else 'MISSED'})"
                                   for k, (val, t, ok) in v.items()) +
                  f"; GF from f_m[7] {m['GF_dissipated']:.4g} J/m^2, tension residual "
                  f"{m['tension_residual']:.3f}" +
                  (f"; notched test (notch {notch:g} W per side), unnotched GF "
                   f"{m['GF_unnotched']:.4g} J/m^2" if "GF_unnotched" in m else ""), flush=True)
        save_record()      # after every iteration (a long calibration may be stopped)
        if it < n - 1:
            new = update(coef, m, tgt, history)
            new.update({k: coef[k] for k in args.hold})
            for k in [k for k in new if k.startswith("note")]:
                print("  " + new.pop(k))
                history[-1].setdefault("notes", []).append(k)
            coef = new
    def err(h):
        return sum(((h["meas"][k] - tgt[k]) / tgt[k]) ** 2 for k in tgt)
    # the last iteration (E, nu, ft converge; fc may not respond, see the notes);
    # with the targets of issue 12: the iteration that misses the fewest
    # targets, the last of those
    best = history[-1]
    if soft:
        best = min(reversed(history), key=lambda h: sum(not v["reached"]
                                                        for v in h["verdict"].values()))
    print(f"best: iteration {best['iteration']}")
    if not args.measure_only:
        write_include(write, best["coef"], best["meas"], tgt, args.small, history, args.hold)
        print(f"wrote {write}")
    save_record()
    print(f"wrote {record}")


if __name__ == "__main__":
    main()
