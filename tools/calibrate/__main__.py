"""python3 -m calibrate: measure and adjust the concrete bond coefficients.

Each iteration runs the virtual direct tension test and the uniaxial
compression test (inputs/compression/in.compression, -var packing random)
with the current coefficients, measures E, nu (affine fit of the elastic
snapshots), ft and fc (peak stresses), and updates

  vp_c  <- vp_c sqrt(E_target / E)                 (E ~ kn ~ vp^2)
  vs_c  from ks/kn: the affine relation nu(k) = (1 - k)/(3 + k), k = ks/kn,
        shifted by the measured offset, solved for the target nu
  kt_c  <- kt_c ft_target / ft                     (ft ~ bond tension)
  cr_c  <- secant on fc(cr) once two values exist, else cr fc_target/fc,
           clamped to [1, 30]; if fc does not respond to cr (compression
           failure by tension breaks), cr is kept and this is reported

and writes the result to inputs/materials/calibrated.in (index variables,
included first by materials.in) and a JSON record of every iteration.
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


def nu_affine(k):
    return (1.0 - k) / (3.0 + k)


def k_for_nu(nu):
    # inverse of nu = (1 - k)/(3 + k)
    return (1.0 - 3.0 * nu) / (1.0 + nu)


def measure(coef, small, np_, ft_target):
    var = {k: repr(float(v)) for k, v in coef.items()}
    var["ft_c"] = repr(float(ft_target))
    t0 = time.time()
    ten = run_test("tension", var, small=small, np_=np_)
    t1 = time.time()
    com = run_test("compression", var, small=small, np_=np_)
    t2 = time.time()
    return dict(E=0.5 * (ten["E"] + com["E"]), E_tension=ten["E"], E_compression=com["E"],
                nu=com["nu"], nu_tension=ten["nu"], ft=ten["peak_Pa"], fc=com["peak_Pa"],
                fc_first_break=com["first_break_stress"],
                compression_broken=dict(total=com["broken"], tension=com["tension"],
                                        shear=com["shear"]),
                seconds=dict(tension=round(t1 - t0, 1), compression=round(t2 - t1, 1)),
                dirs=[ten["dir"], com["dir"]])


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
    return new


def write_include(path, coef, meas, tgt, small, history):
    lines = ["# Calibrated concrete bond coefficients (written by tools/calibrate;",
             f"# {time.strftime('%Y-%m-%d')}, {'small' if small else 'default'} specimen of "
             "inputs/compression, random packing).",
             "# Included first by materials.in; 'index' variables: -var wins over these.",
             "# target  : " + ", ".join(f"{k} {v:.4g}" for k, v in tgt.items()),
             "# reached : " + ", ".join(f"{k} {meas[k]:.4g}" for k in tgt),
             f"# (best of the iterations; compression breaks {meas['compression_broken']})",
             f"# iterations: {len(history)}"]
    for k in ("vp_c", "vs_c", "kt_c", "cr_c", "mu_c"):
        lines.append(f"variable {k:5s} index {coef[k]:.6g}")
    Path(path).write_text("\n".join(lines) + "\n")


def main(argv=None):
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
    ap.add_argument("--measure-only", action="store_true", help="measure, do not adjust")
    ap.add_argument("--write", default=str(ROOT / "inputs" / "materials" / "calibrated.in"))
    ap.add_argument("--record", default=str(ROOT / "inputs" / "materials" / "calibration.json"))
    args = ap.parse_args(argv)
    tgt = dict(TARGET)
    for kv in args.target:
        k, v = kv.split("=")
        tgt[k] = float(v)
    coef = dict(DEFAULT)
    for kv in args.start:
        k, v = kv.split("=")
        coef[k] = float(v)
    history = []
    n = 1 if args.measure_only else args.iter + 1
    for it in range(n):
        m = measure({k: coef[k] for k in DEFAULT}, args.small, args.np, tgt["ft"])
        history.append(dict(iteration=it, coef=dict(coef), meas=m))
        print(f"iteration {it}: " + ", ".join(f"{k} {coef[k]:.4g}" for k in DEFAULT) + " -> " +
              f"E {m['E'] / 1e9:.2f} GPa, nu {m['nu']:.3f}, ft {m['ft'] / 1e6:.2f} MPa, "
              f"fc {m['fc'] / 1e6:.2f} MPa (first break {m['fc_first_break'] / 1e6:.2f} MPa; "
              f"breaks {m['compression_broken']}), {m['seconds']}", flush=True)
        if it < n - 1:
            new = update(coef, m, tgt, history)
            for k in [k for k in new if k.startswith("note")]:
                print("  " + new.pop(k))
                history[-1].setdefault("notes", []).append(k)
            coef = new
    def err(h):
        return sum(((h["meas"][k] - tgt[k]) / tgt[k]) ** 2 for k in tgt)
    # the last iteration (E, nu, ft converge; fc may not respond, see the notes)
    best = history[-1]
    print(f"best: iteration {best['iteration']}")
    if not args.measure_only:
        write_include(args.write, best["coef"], best["meas"], tgt, args.small, history)
        print(f"wrote {args.write}")
    Path(args.record).write_text(json.dumps(dict(target=tgt, small=args.small,
                                                 history=history), indent=1, default=float))
    print(f"wrote {args.record}")


if __name__ == "__main__":
    main()
