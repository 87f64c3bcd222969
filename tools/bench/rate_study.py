#!/usr/bin/env python3
"""Is the loading quasi-static? The calibration's tension and compression
tests (tools/calibrate/tests.py run_test, the compression deck on a random
packing with the calibrated material) at a strain rate and at a quarter of
it: the peaks and the fracture energy should change by less than 3 %
(issue 12).

    /usr/bin/python3 tools/bench/rate_study.py --range 1.5 --small --rate 0.1 --np 2 \\
        --json out.json --markdown out.md

Runs the calibration's tension and compression tests (calibrate.measure,
with the calibrated material of the range) twice; prints each pair as it
ends (the slow pair takes 4x as long).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from calibrate.__main__ import TARGET, TARGET_SOFT, measure  # noqa: E402  (the calibration's tests)

# (measure of calibrate.measure, label)
MEASURES = (("ft", "ft, direct tension (Pa)"),
            ("ft_net_notched", "net strength, notched tension (Pa)"),
            ("GF", "G_F, notched tension, per ligament area (J/m^2)"),
            ("GF_unnotched", "platen work per W of the unnotched test (J/m^2)"),
            ("fc", "fc (Pa)"), ("strain_at_peak", "strain at fc"),
            ("secant_ratio", "secant at fc / E0"), ("post13", "stress at 1.3 x the peak strain / fc"))


def study(range_: float, small: bool, rate: float, np_: int, notch: float = 0.1) -> dict:
    """The calibration's tests (calibrate.measure: the calibrated material
    of the range, at the calibration's target ft; with softening bonds
    also the notched tension test of notch depth `notch`, 0 = none) at
    `rate` and rate/4."""
    soft = abs(range_ - 1.5) < 1e-9
    ft_target = (TARGET_SOFT if soft else TARGET)["ft"]
    coef = {"soft_c": 1} if soft else {}
    results: dict = {}
    for r in (rate, rate / 4):
        t0 = time.time()
        m = measure(coef, small, np_, ft_target, range_=range_, rate=r, notch=notch if soft else 0.0)
        results[r] = m
        print(f"at {r:g} /s: ft {m['ft'] / 1e6:.4g} MPa, G_F {m.get('GF', float('nan')):.4g} J/m^2, "
              f"fc {m['fc'] / 1e6:.4g} MPa, {time.time() - t0:.0f} s", flush=True)
    rows = []
    for key, label in MEASURES:
        fast, slow = results[rate].get(key), results[rate / 4].get(key)
        if fast is None or slow is None:
            continue
        rows.append(dict(measure=label, key=key, fast=fast, slow=slow,
                         change=(fast - slow) / slow if slow else float("nan")))
    return dict(range=range_, small=small, rate=rate, ranks=np_, rows=rows,
                runs={f"{r:g}": {k: v for k, v in m.items() if isinstance(v, (int, float))}
                      for r, m in results.items()})


def markdown(res: dict) -> str:
    r = res["rate"]
    lines = [f"| measure | {r:g} /s | {r / 4:g} /s | change |", "|---|---:|---:|---:|"]
    for row in res["rows"]:
        lines.append(f"| {row['measure']} | {row['fast']:.4g} | {row['slow']:.4g} | "
                     f"{100 * row['change']:+.2f} % |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--range", type=float, default=1.5, help="interaction range of the specimen")
    p.add_argument("--small", action="store_true", help="the small specimen")
    p.add_argument("--rate", type=float, default=0.1, help="strain rate (1/s); also run at rate/4")
    p.add_argument("--np", type=int, default=2)
    p.add_argument("--notch", type=float, default=0.1,
                   help="notch depth per side of the notched tension test (softening bonds; 0 = none)")
    p.add_argument("--json")
    p.add_argument("--markdown")
    args = p.parse_args(argv)
    res = study(args.range, args.small, args.rate, args.np, args.notch)
    text = markdown(res)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(res, f, indent=1)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(text)
    # issue 12's criterion is on the peaks; G_F (the softening tail) is reported
    worst = max(abs(row["change"]) for row in res["rows"]
                if row["key"] in ("ft", "fc", "ft_net_notched"))
    print(f"largest change of the peaks ft, fc (and the notched net strength): {100 * worst:.2f} % (quasi-static within 3 %: "
          f"{'yes' if worst <= 0.03 else 'no'})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
