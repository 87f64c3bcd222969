#!/usr/bin/env python3
"""What bends the compression curve? The calibration's compression test
(tools/calibrate/tests.py run_test: the compression deck on the default r15
random packing, the calibrated material of calibrated.r15.in) with some
coefficients changed, point by point; optionally the tension test too (its
G_F). One row per point: fc, the strain at the peak, the secant ratio, the
stress at 1.3 x the peak strain, the broken bonds; with --tension ft and
G_F. The sweep of docs/materials.md ("Concrete: the compression curve").

    /usr/bin/python3 tools/bench/shape_sweep.py --np 2 --rate 0.1 \\
        --point crush_c=0 --point crush_c=6 crs_c=0.23 --point crush_c=6 crs_c=0.23 kg_c=0.06 \\
        --json docs/figures/shape_sweep_r15.json --markdown -

Each --point is KEY=VALUE ... of the coefficients of inputs/materials/
materials.in (index variables; crush_c 0 turns crushing off).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from calibrate.__main__ import TARGET_SOFT  # noqa: E402
from calibrate.tests import run_test  # noqa: E402  (the calibration's tests)

COLUMNS = (("fc", "fc (MPa)", 1e-6), ("strain_at_peak", "strain at fc (1e-3)", 1e3),
           ("secant_ratio", "secant / E0", 1.0), ("post13", "stress at 1.3 x / fc", 1.0),
           ("broken", "broken (compression)", 1.0), ("ft", "ft (MPa)", 1e-6),
           ("GF", "G_F (J/m^2)", 1.0), ("GF_notched", "G_F notched (J/m^2)", 1.0))


def parse_point(words: list[str]) -> dict[str, float]:
    point = {}
    for w in words:
        k, sep, v = w.partition("=")
        try:
            point[k] = float(v)
        except ValueError:
            raise SystemExit(f"shape_sweep: --point {w!r}: expected KEY=NUMBER") from None
        if not sep or not k:
            raise SystemExit(f"shape_sweep: --point {w!r}: expected KEY=NUMBER")
    return point


def run_point(point: dict[str, float], rate: float, np_: int, tension: bool,
              scene: dict[str, str] | None = None, notch: float = 0.0) -> dict:
    var = {k: repr(v) for k, v in point.items()}
    var.update(scene or {})
    var["ft_c"] = repr(TARGET_SOFT["ft"])
    t0 = time.time()
    com = run_test("compression", dict(var, epost=2e-4), np_=np_, range_=1.5, rate=rate)
    row = dict(point=point, fc=com["peak_Pa"], strain_at_peak=com["strain_at_peak"],
               secant_ratio=com["secant_ratio"], post13=com["post13"], broken=com["broken"],
               E_compression=com["E"], seconds=round(time.time() - t0, 1))
    if tension:
        ten = run_test("tension", var, np_=np_, range_=1.5, rate=rate, wpost=3e-4)
        row.update(ft=ten["peak_Pa"], GF=ten["work"], E_tension=ten["E"])
    if notch > 0:
        nt = run_test("tension", var, np_=np_, range_=1.5, rate=rate, wpost=3e-4, notch=notch)
        row.update(GF_notched=nt["GF"], GF_notched_dissipated=nt["GF_dissipated"],
                   ft_net_notched=nt["ft_net"], notched_residual=nt["residual"])
    row["seconds"] = round(time.time() - t0, 1)
    return row


def markdown(rows: list[dict]) -> str:
    keys = sorted({k for r in rows for k in r["point"]})
    cols = [c for c in COLUMNS if any(c[0] in r for r in rows)]
    head = "| " + " | ".join(keys + [c[1] for c in cols]) + " |"
    lines = [head, "|" + "---:|" * (len(keys) + len(cols))]
    for r in rows:
        cells = [f"{r['point'][k]:g}" if k in r["point"] else "(calibrated)" for k in keys]
        cells += [f"{r[c[0]] * c[2]:.3g}" if c[0] in r else "" for c in cols]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--point", nargs="+", action="append", required=True, metavar="KEY=VALUE")
    ap.add_argument("--rate", type=float, default=0.1, help="strain rate (1/s)")
    ap.add_argument("--np", type=int, default=2, help="MPI ranks")
    ap.add_argument("--tension", action="store_true", help="also the tension test (ft, G_F)")
    ap.add_argument("--notch", type=float, default=0.0, metavar="D",
                    help="also the double-edge notched tension test of notch depth D x W per side "
                         "(G_F of one crack: GF_notched, per ligament area)")
    ap.add_argument("--data", type=Path, help="another packing of the specimen's size (a tools/scenes "
                    "data file, e.g. of other disc sizes: python3 -m scenes build specimen --range "
                    "1.5 --psd ...); needs --sinc")
    ap.add_argument("--sinc", type=Path, help="its scene include")
    ap.add_argument("--json", type=Path, help="write the rows here")
    ap.add_argument("--markdown", help="write the table here (- = stdout)")
    args = ap.parse_args(argv)
    points = [parse_point(p) for p in args.point]
    if (args.data is None) != (args.sinc is None):
        ap.error("--data and --sinc go together")
    scene = None
    if args.data:
        for f in (args.data, args.sinc):
            if not f.is_file():
                ap.error(f"{f}: no such file")
        scene = dict(data=str(args.data.resolve()), sinc=str(args.sinc.resolve()))
    rows = []
    for n, p in enumerate(points, start=1):
        row = run_point(p, args.rate, args.np, args.tension, scene, args.notch)
        rows.append(row)
        print(f"[{n}/{len(points)}] {p}: fc {row['fc'] / 1e6:.2f} MPa, strain at fc "
              f"{row['strain_at_peak']:.3e}, secant {row['secant_ratio']:.3f}, post13 "
              f"{row['post13']:.3f}" + (f", ft {row['ft'] / 1e6:.2f} MPa, G_F {row['GF']:.0f}"
                                        if args.tension else "") +
              (f", notched G_F {row['GF_notched']:.0f}" if args.notch > 0 else "") +
              f" ({row['seconds']} s)",
              flush=True)
        if args.json:
            args.json.write_text(json.dumps(dict(rate=args.rate, ranks=args.np, scene=scene, rows=rows),
                                            indent=1) + "\n")
    table = markdown(rows)
    if args.markdown == "-":
        print(table)
    elif args.markdown:
        Path(args.markdown).write_text(table + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
