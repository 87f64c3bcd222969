#!/usr/bin/env python3
"""Evidence for issue 11 part 6: which mechanism lets the calibrated
concrete fail in compression by shear and crushing, not only by tension
splitting (docs/mechanism.md).

For every case it rebuilds the compression specimen with tools/scenes into a
scratch directory (the shipped inputs/ files are never touched), runs the
compression deck (inputs/compression/in.compression -var packing random,
calibrated concrete of inputs/materials) in direct tension and in
compression, and measures E and nu (affine fit of the elastic snapshots, as
tools/calibrate does), ft, fc, fc/ft, the strains at the peaks and the
modes of the broken bonds (tension / shear, up to the peak and at the end of
the run).  Compression is run at the calibrated cohesion ratio and at the
other ratios of --cr, so that the table shows whether fc responds to the
cohesion at all.

Cases:
  * interaction range R (--ranges): bonds between every pair whose centre
    distance is <= R x (Ri + Rj) (python3 -m scenes build --range R);
  * per-bond strength scatter (--scatter): the concrete bonds are spread at
    random over K bond types (7..6+K) whose Ft and c are the calibrated
    values times factors of mean 1 (K equal-probability quantiles of a
    uniform or Weibull law); the bond_coeff of those types come from an
    extra material include (-var minc, inputs/materials/scene.in).

    /usr/bin/python3 tools/bench/mechanism_study.py                      # the docs' table
    /usr/bin/python3 tools/bench/mechanism_study.py --ranges 1.1 1.3 --scatter none --cr
    /usr/bin/python3 tools/bench/mechanism_study.py --default --seeds 1 --ranges 1.1 1.5

Results: OUT/results.json (every run) and OUT/results.md (the table).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(os.environ.get("MORTAR_ROOT") or Path(__file__).resolve().parents[2])
sys.path.insert(0, str(ROOT / "tools"))
from calibrate.tests import run_test  # noqa: E402  (the virtual tension/compression tests)
from mortar_analysis.thermo import read_table  # noqa: E402
from scenes import builder  # noqa: E402

CONCRETE = 1          # bond type of concrete in every scene (docs/scenes.md)
N_SCENE_BOND_TYPES = 6


def calibrated_coefficients() -> dict[str, float]:
    """vp_c, vs_c, kt_c, cr_c, mu_c of inputs/materials/calibrated.in."""
    out = {}
    for line in (ROOT / "inputs" / "materials" / "calibrated.in").read_text().splitlines():
        m = re.match(r"variable\s+(\w+)\s+index\s+(\S+)", line)
        if m:
            out[m.group(1)] = float(m.group(2))
    return out


# ---------------------------------------------------------------------------
# strength scatter


def scatter_factors(spec: str, k: int) -> np.ndarray:
    """K strength factors of mean 1: the midpoint quantiles (n - 1/2)/K of
    the law `spec`: 'uniform:W' (uniform in [1-W, 1+W]) or 'weibull:M'
    (Weibull of modulus M)."""
    kind, _, par = spec.partition(":")
    u = (np.arange(k) + 0.5) / k
    if kind == "uniform":
        w = float(par)
        if not 0 <= w < 1:
            raise ValueError(f"uniform half-width must be in [0, 1): {spec}")
        f = 1.0 - w + 2.0 * w * u
    elif kind == "weibull":
        m = float(par)
        f = (-np.log1p(-u)) ** (1.0 / m)
    else:
        raise ValueError(f"scatter must be none, uniform:W or weibull:M, not {spec!r}")
    return f / f.mean()


def apply_scatter(data: Path, out: Path, factors: np.ndarray, seed: int) -> dict[str, Any]:
    """Copy data file `data` to `out` with its concrete bonds spread at random
    (numpy Generator(seed)) over the bond types 7..6+K; returns the counts."""
    lines = data.read_text().splitlines()
    k = len(factors)
    rng = np.random.default_rng(seed)
    i = lines.index("Bonds")
    n_bt = next(n for n, ln in enumerate(lines) if ln.endswith(" bond types"))
    lines[n_bt] = f"{N_SCENE_BOND_TYPES + k} bond types"
    counts = np.zeros(k, int)
    for n in range(i + 2, len(lines)):
        f = lines[n].split()
        if len(f) == 4 and int(f[1]) == CONCRETE:
            t = int(rng.integers(k))
            counts[t] += 1
            f[1] = str(N_SCENE_BOND_TYPES + 1 + t)
            lines[n] = " ".join(f)
    out.write_text("\n".join(lines) + "\n")
    return dict(types=k, counts=counts.tolist())


def scatter_include(path: Path, factors: np.ndarray) -> None:
    """bond_coeff of the scatter types: concrete stiffness, Ft and c scaled."""
    out = ["# strength scatter of the concrete bonds (tools/bench/mechanism_study.py):",
           "# types 7.. = concrete with Ft and c times the factors below"]
    for n, f in enumerate(factors):
        out.append(f"bond_coeff {N_SCENE_BOND_TYPES + 1 + n} vp ${{vp_c}} vs ${{vs_c}} "
                   f"tension $({f:.6f}*v_Ft_c) cohesion $({f:.6f}*v_c_c) friction ${{mu_c}} "
                   "damp ${zeta}")
    path.write_text("\n".join(out) + "\n")


# ---------------------------------------------------------------------------
# one case


@dataclass
class Case:
    range_: float
    scatter: str = "none"
    seed: int = 1

    @property
    def name(self) -> str:
        s = f"R{self.range_:g}_s{self.seed}"
        return s if self.scatter == "none" else s + "_" + self.scatter.replace(":", "")


@dataclass
class Result:
    case: dict
    bonds: int = 0
    coordination: float = 0.0
    tension: dict = field(default_factory=dict)
    compression: dict = field(default_factory=dict)      # cr -> measures
    seconds: float = 0.0


def build_specimen(case: Case, small: bool, out: Path) -> tuple[Path, dict]:
    """Build (or reuse) the specimen of `case` in out/; returns (sdir, stats)."""
    stem = "specimen.small" if small else "specimen"
    sdir = out / f"spec_R{case.range_:g}_s{case.seed}"
    if not (sdir / f"data.{stem}").exists():
        a = builder.build("specimen", small=small, seed=case.seed,
                          tol=builder.tol_for_range(case.range_))
        builder.write(a, sdir, stem, f"python3 -m scenes build specimen{' --small' if small else ''}"
                      f" --seed {case.seed} --range {case.range_:g}")
    return sdir, builder.read_stats(sdir / f"data.{stem}")


def peak_modes(rundir: Path) -> dict[str, float]:
    """Strain at the peak and the breaks (total, tension, shear) up to it."""
    ss = read_table(rundir / "stress_strain.txt").data
    ipk = int(np.argmax(ss[:, 1]))
    return dict(strain_at_peak=float(ss[ipk, 0]), broken_at_peak=float(ss[ipk, 2]),
                tension_at_peak=float(ss[ipk, 3]), shear_at_peak=float(ss[ipk, 4]))


def measure(mode: str, var: dict[str, Any], small: bool, np_: int, rundir: Path) -> dict:
    r = run_test(mode, var, small=small, np_=np_, keep=str(rundir))
    r.update(peak_modes(rundir))
    keep = ("E", "nu", "peak_Pa", "first_break_stress", "strain_at_peak", "broken", "tension",
            "shear", "broken_at_peak", "tension_at_peak", "shear_at_peak")
    return {k: float(r[k]) for k in keep}


def run_case(case: Case, args: argparse.Namespace, coef: dict[str, float]) -> Result:
    t0 = time.time()
    out = Path(args.out)
    sdir, st = build_specimen(case, not args.default, out)
    stem = "specimen.small" if not args.default else "specimen"
    var: dict[str, Any] = dict(sdir=sdir, mdir=ROOT / "inputs" / "materials", rate=args.rate)
    bonds = st["bonds_type1"]
    if case.scatter != "none":
        f = scatter_factors(case.scatter, args.types)
        sc_dir = out / f"spec_{case.name}"
        sc_dir.mkdir(parents=True, exist_ok=True)
        apply_scatter(sdir / f"data.{stem}", sc_dir / f"data.{stem}", f, seed=1000 + case.seed)
        (sc_dir / f"{stem}.scene.in").write_text((sdir / f"{stem}.scene.in").read_text())
        scatter_include(sc_dir / "scatter.in", f)
        var.update(sdir=sc_dir, minc=sc_dir / "scatter.in")
    res = Result(case=asdict(case), bonds=int(bonds), coordination=float(st["coordination"]))
    rd = out / "runs" / case.name
    res.tension = measure("tension", var, not args.default, args.np, rd / "tension")
    ft = res.tension["peak_Pa"]
    print(f"  {case.name}: tension ft {ft / 1e6:.2f} MPa, E {res.tension['E'] / 1e9:.1f} GPa",
          flush=True)
    for cr in args.cr or [coef["cr_c"]]:
        m = measure("compression", dict(var, cr_c=cr), not args.default, args.np,
                    rd / f"compression_cr{cr:g}")
        m["fc_over_ft"] = m["peak_Pa"] / ft
        res.compression[f"{cr:g}"] = m
        print(f"  {case.name}: cr {cr:g}: fc {m['peak_Pa'] / 1e6:.2f} MPa, fc/ft "
              f"{m['fc_over_ft']:.2f}, breaks at peak {m['tension_at_peak']:.0f} T / "
              f"{m['shear_at_peak']:.0f} S, at end {m['tension']:.0f} T / {m['shear']:.0f} S",
              flush=True)
    res.seconds = round(time.time() - t0, 1)
    return res


# ---------------------------------------------------------------------------
# report


def markdown(results: list[Result], args: argparse.Namespace, coef: dict[str, float]) -> str:
    crs = args.cr or [coef["cr_c"]]
    head = ["| range R | scatter | seed | concrete bonds | z | E tension / compression (GPa) | "
            "ft (MPa) | strain at ft (1e-3) |"
            + "".join(f" fc (MPa) cr {cr:g} | fc/ft | strain at fc (1e-3) | shear share at peak / end |"
                      for cr in crs),
            "|" + "---|" * (8 + 4 * len(crs))]
    rows = []
    for r in results:
        c, t = r.case, r.tension
        Ec = r.compression[f"{crs[0]:g}"]["E"]
        row = (f"| {c['range_']:g} | {c['scatter']} | {c['seed']} | {r.bonds} | "
               f"{r.coordination:.2f} | {t['E'] / 1e9:.1f} / {Ec / 1e9:.1f} | "
               f"{t['peak_Pa'] / 1e6:.2f} | "
               f"{t['strain_at_peak'] * 1e3:.3f} |")
        for cr in crs:
            m = r.compression[f"{cr:g}"]
            sp = m["shear_at_peak"] / max(m["broken_at_peak"], 1)
            se = m["shear"] / max(m["broken"], 1)
            row += (f" {m['peak_Pa'] / 1e6:.2f} | {m['fc_over_ft']:.2f} | "
                    f"{m['strain_at_peak'] * 1e3:.3f} | {100 * sp:.0f} % / {100 * se:.0f} % |")
        rows.append(row)
    note = summary(results, crs) + (f"\n{'default' if args.default else 'small'} specimen, {args.np} MPI rank(s), rate "
            f"{args.rate:g} /s, calibrated concrete (vp_c {coef['vp_c']:g}, vs_c {coef['vs_c']:g}, "
            f"kt_c {coef['kt_c']:g}, mu_c {coef['mu_c']:g}); E = affine fit of the elastic "
            "snapshots (tools/calibrate), in tension and in compression (cr as the first "
            "fc column: the contacts of touching discs add to the bonds in compression), E in the "
            "means = their mean; shear share = bonds broken in shear / all broken bonds.\n")
    return "\n".join(head + rows) + "\n" + note


def summary(results: list[Result], crs: list[float]) -> str:
    """Means over the packing seeds of each (range, scatter): E, ft, fc/ft at
    each cohesion ratio, the strain at fc, and the response of fc to the
    cohesion d ln fc / d ln cr between the first two ratios."""
    groups: dict[tuple, list[Result]] = {}
    for r in results:
        groups.setdefault((r.case["range_"], r.case["scatter"]), []).append(r)
    head = ("\nMeans over the seeds (min-max in brackets):\n\n| range R | scatter | seeds | "
            "E (GPa) | ft (MPa) |" + "".join(f" fc/ft cr {cr:g} |" for cr in crs)
            + f" strain at fc cr {crs[0]:g} (1e-3) |"
            + (f" d ln fc / d ln cr ({crs[0]:g} vs {crs[1]:g}) |" if len(crs) > 1 else "")
            + "\n|" + "---|" * (6 + len(crs) + (len(crs) > 1)) + "\n")

    def fmt(v: list[float], f: str = ".2f") -> str:
        return (f"{np.mean(v):{f}}" if len(v) == 1
                else f"{np.mean(v):{f}} ({min(v):{f}}-{max(v):{f}})")

    rows = []
    for (R, sc), rs in groups.items():
        E = [0.5 * (r.tension["E"] + r.compression[f"{crs[0]:g}"]["E"]) / 1e9 for r in rs]  # mean
        row = (f"| {R:g} | {sc} | {len(rs)} | {fmt(E, '.1f')} | "
               f"{fmt([r.tension['peak_Pa'] / 1e6 for r in rs])} |")
        for cr in crs:
            row += f" {fmt([r.compression[f'{cr:g}']['fc_over_ft'] for r in rs], '.1f')} |"
        row += f" {fmt([r.compression[f'{crs[0]:g}']['strain_at_peak'] * 1e3 for r in rs])} |"
        if len(crs) > 1:
            el = [math.log(r.compression[f"{crs[0]:g}"]["peak_Pa"]
                           / r.compression[f"{crs[1]:g}"]["peak_Pa"]) / math.log(crs[0] / crs[1])
                  for r in rs]
            row += f" {fmt(el)} |"
        rows.append(row)
    return head + "\n".join(rows) + "\n"


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                epilog=__doc__.split("\n\n", 1)[1],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="/tmp/mechanism_study", help="scratch directory")
    p.add_argument("--default", action="store_true", help="the default specimen (not the small)")
    p.add_argument("--np", type=int, default=2, help="MPI ranks")
    p.add_argument("--rate", type=float, default=0.1, help="nominal strain rate (the deck's default)")
    p.add_argument("--seeds", type=int, nargs="+", default=[1], help="packing seeds")
    p.add_argument("--ranges", type=float, nargs="*", default=[1.1, 1.2, 1.3, 1.5],
                   help="interaction ranges R (bond when distance <= R (Ri + Rj)); 1.1 = today")
    p.add_argument("--scatter", nargs="*", default=["uniform:0.5", "weibull:3", "weibull:1.5"],
                   help="strength scatters (uniform:W, weibull:M), at --scatter-range")
    p.add_argument("--scatter-range", type=float, nargs="+", default=[1.1],
                   help="ranges at which the scatters are run")
    p.add_argument("--types", type=int, default=8, help="bond types of a scatter")
    p.add_argument("--fresh", action="store_true",
                   help="do not merge the results already in OUT/results.json")
    p.add_argument("--cr", type=float, nargs="*", default=None,
                   help="cohesion ratios c/Ft of the compression runs (default: the calibrated "
                        "value and 3)")
    a = p.parse_args(argv)
    if a.cr is None:
        a.cr = [calibrated_coefficients()["cr_c"], 3.0]
    a.scatter = [s for s in a.scatter if s != "none"]
    return a


def previous_results(path: Path, args: argparse.Namespace, cases: list[Case]) -> list[Result]:
    """The results of an earlier run into the same --out (same specimen size,
    ranks, rate, scatter types and cohesion ratios) for the cases this run
    does not repeat, so that the table grows run by run (--fresh: start anew)."""
    if args.fresh or not path.exists():
        return []
    old = json.loads(path.read_text())
    same = all(old["args"].get(k) == getattr(args, k)
               for k in ("default", "np", "rate", "types", "cr"))
    if not same:
        print(f"{path}: other settings, its results are not merged (use another --out)")
        return []
    names = {c.name for c in cases}
    keep = [Result(**r) for r in old["results"] if Case(**r["case"]).name not in names]
    if keep:
        print(f"{path}: keeping {len(keep)} earlier results")
    return keep


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    coef = calibrated_coefficients()
    cases = [Case(R, "none", s) for s in args.seeds for R in args.ranges]
    cases += [Case(R, sc, s) for s in args.seeds for R in args.scatter_range for sc in args.scatter]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results: list[Result] = previous_results(out / "results.json", args, cases)
    t0 = time.time()
    for n, case in enumerate(cases, 1):
        print(f"[{n}/{len(cases)}] {case.name} ({time.time() - t0:.0f} s)", flush=True)
        results.append(run_case(case, args, coef))
        results.sort(key=lambda r: (r.case["scatter"] != "none", r.case["scatter"],
                                    r.case["range_"], r.case["seed"]))
        record = dict(args={k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()},
                      calibrated=coef, machine=f"{os.cpu_count()} cores",
                      results=[asdict(r) for r in results])
        (out / "results.json").write_text(json.dumps(record, indent=1))
        (out / "results.md").write_text(markdown(results, args, coef))
    print(markdown(results, args, coef))
    print(f"wrote {out / 'results.json'} and {out / 'results.md'} ({time.time() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
