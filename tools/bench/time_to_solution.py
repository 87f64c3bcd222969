#!/usr/bin/env python3
"""Time to solution of the compression test, as speed against error (issue 12,
parts 3 and 4).

The default compression run (inputs/compression/in.compression, random
packing of interaction range 1.5, the calibrated concrete of
inputs/materials/calibrated.r15.in, 2 MPI ranks) is loaded to 1.5 x its own
peak strain (deck variable emult 1.5, no post-failure stage: epost 0) with
each speed-up alone and combined:

  * a faster constant rate (the deck's default 0.1 /s, 0.05 /s);
  * density scaling (deck variable mscale k: masses x k at the same
    stiffnesses and damping ratios, dt x sqrt(k));
  * Cundall's local damping (deck variable cundall: fix damping/cundall);
  * a rate that slows down near the peak (deck variables rslow, swbreak,
    rpost: the fast rate up to the first broken bond, then rslow, and with
    rpost the fast rate again once the stress has fallen below half its peak);
  * a larger time-step fraction (dtfrac 0.8 instead of 0.5);

and compared with a slow reference (constant 0.0125 /s; its convergence is
the 0.025 /s row). Per run: wall time and CPU time on `--np` ranks, the
machine's load average before and after; fc (peak stress), the strain at the
peak, the initial modulus, and the post-peak curve error = RMS and max of
|stress - stress_ref| / fc_ref over the reference's strains in
[eps_p,ref, 1.5 eps_p,ref] (the run's curve interpolated; past its own end
it is held at its last stress). Each run is tools/calibrate/tests.py
run_test (the calibration's compression test, whose curve_metrics give fc
and the peak strain).

    /usr/bin/python3 tools/bench/time_to_solution.py --np 2 \\
        --json docs/figures/time_to_solution.json --markdown docs/figures/time_to_solution.md

`--cases a,b` runs a subset (names below, `--list`); `--repeat N` takes the
best wall time of N runs; `--from-json FILE` only rewrites the table; with
`--workdir DIR` an interrupted study continues (runs with a run.json are kept).
CPU time is read from the LAMMPS log (sum over runs of loop time x CPU use x
ranks: the time-stepping loops, not the set-up), so it is the run's own even
when other jobs share the machine; with --jobs 1 the json also has
cpu_total_s (user + system of all the run's processes, set-up included).
"""
from __future__ import annotations

import argparse
import concurrent.futures
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
RANGE = 1.5
# fixed output of every run: the loading stops at 1.5 x the peak strain, no
# post-failure stage; snapshots every 1e-4 of strain (run_test's elastic fit
# needs two below 0.4 fc; the deck's own 2.5e-4 gives one)
COMMON = {"emult": 1.5, "epost": 0, "estage": 1.0e-4}


@dataclass(frozen=True)
class Case:
    name: str
    label: str
    rate: float
    variables: dict[str, float] = field(default_factory=dict)
    near_peak_rate: float | None = None     # rate at the peak (rslow), default rate
    default: bool = True                    # in the default --cases (the others: by name)

    @property
    def final_rate(self) -> float:
        return self.near_peak_rate if self.near_peak_rate is not None else self.rate


REFERENCE = "r0125"
CASES: tuple[Case, ...] = (
    Case("r0125", "reference: rate 0.0125 /s", 0.0125),
    Case("r025", "rate 0.025 /s (reference convergence)", 0.025),
    Case("r05", "rate 0.05 /s", 0.05),
    Case("r1", "rate 0.1 /s (deck default)", 0.1),
    Case("m16r0125", "density x16 at 0.0125 /s (= 0.05 /s)", 0.0125, {"mscale": 16}, default=False),
    Case("m16r025", "density x16 at 0.025 /s (= 0.1 /s)", 0.025, {"mscale": 16}),
    Case("c7r1", "damping/cundall 0.7, 0.1 /s", 0.1, {"cundall": 0.7}),
    Case("c7r4", "damping/cundall 0.7, 0.4 /s", 0.4, {"cundall": 0.7}),
    Case("dt8r1", "dtfrac 0.8, 0.1 /s", 0.1, {"dtfrac": 0.8}),
    Case("s1to025", "0.1 /s, 0.025 /s from the first break", 0.1, {"rslow": 0.025},
         near_peak_rate=0.025),
    Case("s2to05", "0.2 /s, 0.05 /s from the first break", 0.2, {"rslow": 0.05},
         near_peak_rate=0.05),
    Case("s2to05dt8", "0.2 -> 0.05 /s at the first break, dtfrac 0.8", 0.2,
         {"rslow": 0.05, "dtfrac": 0.8}, near_peak_rate=0.05),
    Case("s2to05p2", "0.2 /s, 0.05 /s from the first break, 0.2 /s after the failure", 0.2,
         {"rslow": 0.05, "rpost": 0.2}, near_peak_rate=0.05),
    Case("s2to05p2dt8", "0.2 -> 0.05 -> 0.2 /s (first break, failure), dtfrac 0.8", 0.2,
         {"rslow": 0.05, "rpost": 0.2, "dtfrac": 0.8}, near_peak_rate=0.05),
    Case("s1to025dt8", "0.1 -> 0.025 /s at the first break, dtfrac 0.8", 0.1,
         {"rslow": 0.025, "dtfrac": 0.8}, near_peak_rate=0.025, default=False),
    Case("s1to00625", "0.1 -> 0.00625 /s at the first break (quarter rate of s1to025)", 0.1,
         {"rslow": 0.00625}, near_peak_rate=0.00625, default=False),
    Case("s1to00625dt8", "0.1 -> 0.00625 /s at the first break, dtfrac 0.8 (quarter of s1to025dt8)",
         0.1, {"rslow": 0.00625, "dtfrac": 0.8}, near_peak_rate=0.00625, default=False),
)
BY_NAME = {c.name: c for c in CASES}


def loadavg() -> float:
    return round(os.getloadavg()[0], 2)


def log_cpu_seconds(log: str) -> float:
    """CPU seconds of a LAMMPS log: sum over its runs of loop time x CPU use x
    ranks ('Loop time of T on N procs ...' then 'C% CPU use with N MPI tasks')."""
    total = 0.0
    for m in re.finditer(r"Loop time of (\S+) on (\d+) procs.*?\n\s*\n?([\d.]+)% CPU use", log, re.S):
        total += float(m.group(1)) * int(m.group(2)) * float(m.group(3)) / 100.0
    return total


def run_case(case: Case, small: bool, np_: int, workdir: Path) -> dict[str, Any]:
    """One run (tools/calibrate run_test, compression mode) with timing."""
    from calibrate.tests import run_test   # after MORTAR_LMP is set (main)
    var = dict(COMMON)
    var.update(case.variables)
    workdir.mkdir(parents=True, exist_ok=True)
    load0 = loadavg()
    t0 = time.perf_counter()
    res = run_test("compression", var, small=small, np_=np_, keep=workdir, range_=RANGE,
                   rate=case.rate, timeout=7200)
    wall = time.perf_counter() - t0
    log = (workdir / "log.lammps").read_text()
    steps = sum(int(s) for s in re.findall(r"Loop time of \S+ on \d+ procs for (\d+) steps", log))
    sw = re.search(r"rate switch to \S+ /s at step (\d+), strain (\S+), stress (\S+) MPa", log)
    return dict(name=case.name, label=case.label, rate=case.rate, final_rate=case.final_rate,
                variables=var, wall_s=round(wall, 2), cpu_s=round(log_cpu_seconds(log), 2),
                steps=steps, load_before=load0, load_after=loadavg(),
                fc_Pa=res["peak_Pa"], strain_at_peak=res["strain_at_peak"], E_Pa=res["E"],
                E0_Pa=res["E0"], post13=res["post13"], broken=res["broken"],
                switch_strain=float(sw.group(2)) if sw else None,
                switch_stress_MPa=float(sw.group(3)) if sw else None,
                dir=str(workdir))


def curve(run: dict[str, Any]) -> np.ndarray:
    return np.loadtxt(Path(run["dir"]) / "stress_strain.txt", ndmin=2)[:, :2]


def drop_strain(c: np.ndarray) -> float:
    """The first strain after the peak at which the stress is below half the
    peak (the deck's failure criterion); nan if it never is."""
    i = int(np.argmax(c[:, 1]))
    below = np.nonzero(c[i:, 1] < 0.5 * c[i, 1])[0]
    return float(c[i + below[0], 0]) if below.size else float("nan")


def errors(run: dict[str, Any], ref: dict[str, Any], ref_curve: np.ndarray,
           run_curve: np.ndarray) -> dict[str, float]:
    """Relative errors of fc, the strain at the peak and E, the shift of the
    drop (the strain at which the stress falls below half the peak, relative
    to the reference's peak strain) and the post-peak curve error against
    the reference (see the module docstring)."""
    fc, ep = ref["fc_Pa"], ref["strain_at_peak"]
    e_ref, s_ref = ref_curve[:, 0], ref_curve[:, 1] * 1e6
    win = (e_ref >= ep) & (e_ref <= 1.5 * ep)
    order = np.argsort(run_curve[:, 0], kind="stable")
    s_run = np.interp(e_ref[win], run_curve[order, 0], run_curve[order, 1] * 1e6)
    d = np.abs(s_run - s_ref[win]) / fc
    return dict(fc_err=(run["fc_Pa"] - fc) / fc, strain_err=(run["strain_at_peak"] - ep) / ep,
                drop_err=(drop_strain(run_curve) - drop_strain(ref_curve)) / ep,
                E_err=(run["E_Pa"] - ref["E_Pa"]) / ref["E_Pa"],
                post_rms=float(np.sqrt(np.mean(d ** 2))) if d.size else float("nan"),
                post_max=float(d.max()) if d.size else float("nan"))


def score(row: dict[str, Any]) -> float:
    """The error used to choose: |fc err| + |peak-strain err| + |drop shift| +
    post-peak RMS (the sum: the largest alone would be the post-peak RMS,
    which scatters with the failure of one realisation)."""
    return abs(row["fc_err"]) + abs(row["strain_err"]) + abs(row["drop_err"]) + row["post_rms"]


def choose(rows: list[dict[str, Any]], budget_s: float,
           ref_name: str = REFERENCE) -> dict[str, Any] | None:
    """The run with the smallest score among those within the wall budget whose
    peak is within 3 % of the peak at a quarter of their near-peak rate (a
    quarter-rate run in the table, or the reference if that is the quarter)."""
    ok = []
    for r in rows:
        # the cost at one throughput for all runs (the machine is shared: the
        # measured walls depend on what else runs)
        if r["name"] == ref_name or r["wall_quiet_s"] > budget_s:
            continue
        q = quarter_change(r, rows)
        if q is not None and abs(q) <= 0.03:
            ok.append(r)
    return min(ok, key=score) if ok else None


def quarter_change(row: dict[str, Any], rows: list[dict[str, Any]]) -> float | None:
    """(fc - fc4) / fc4, fc4 the peak of the same run at a quarter of its
    near-peak rate: the same variables with rslow / 4 (or rate / 4 at a
    constant rate), else the stricter constant rate final_rate / 4 from the
    start; None if neither is in the table."""
    def key(r: dict[str, Any], div: float) -> tuple:
        v = dict(r["variables"])
        rate = r["rate"]
        if "rslow" in v:
            v["rslow"] = round(v["rslow"] / div, 12)
        else:
            rate = rate / div
        return round(rate, 12), tuple(sorted(v.items()))

    want = key(row, 4.0)
    # density scaling x k at rate r is the run at r sqrt(k) (docs/speed_vs_error.md)
    equivalent = row["final_rate"] * float(row["variables"].get("mscale", 1.0)) ** 0.5
    plain = (round(equivalent / 4, 12), tuple(sorted(COMMON.items())))
    for target in (want, plain):
        for r in rows:
            if r is not row and key(r, 1.0) == target:
                return (row["fc_Pa"] - r["fc_Pa"]) / r["fc_Pa"]
    return None


def typical_throughput(rows: list[dict[str, Any]]) -> float:
    """Median steps per wall second of the runs."""
    return float(np.median([r["steps"] / r["wall_s"] for r in rows]))


def analyse(runs: list[dict[str, Any]], ref_name: str = REFERENCE,
            throughput: float | None = None) -> list[dict[str, Any]]:
    """The runs with their errors against the run named ref_name."""
    by = {r["name"]: r for r in runs}
    if ref_name not in by:
        raise SystemExit(f"the reference {ref_name} is not among the runs")
    ref = by[ref_name]
    ref_curve = curve(ref)
    rows = []
    order = {c.name: k for k, c in enumerate(CASES)}    # the table in the order of CASES
    for r in sorted(runs, key=lambda r: order.get(r["name"], len(order))):
        row = dict(r)
        row.update(errors(r, ref, ref_curve, curve(r)))
        row["score"] = score(row)
        rows.append(row)
    # the machine is shared: the median throughput of the study (steps per
    # wall second, each run at its best repeat), its typical state, turns
    # each run's steps into the wall time it would take at that throughput
    best = throughput or typical_throughput(rows)
    for row in rows:
        row["quarter_change"] = quarter_change(row, rows)
        row["wall_quiet_s"] = round(row["steps"] / best, 1)
    return rows


def pct(x: float | None, digits: int = 2) -> str:
    return "" if x is None or x != x else f"{100 * x:+.{digits}f} %"


def markdown(res: dict[str, Any]) -> str:
    rows = res["rows"]
    at = "the given throughput" if res.get("throughput_given") else "median throughput"
    head = (f"| run | rate at the peak (1/s) | steps | wall (s) | wall at {at} (s) | CPU (s) | load | fc (MPa) | fc err "
            "| eps_p (1e-3) | eps_p err | E err | drop shift / eps_p | post-peak RMS | post-peak max | fc vs quarter rate | score |")
    lines = [head, "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(
            f"| {r['label']} | {r['final_rate']:g} | {r['steps']} | {r['wall_s']:.1f} | "
            f"{r['wall_quiet_s']:.1f} | "
            f"{r['cpu_s']:.1f} | {r['load_before']:.1f}-{r['load_after']:.1f} | "
            f"{r['fc_Pa'] / 1e6:.3f} | {pct(r['fc_err'])} | {1e3 * r['strain_at_peak']:.4f} | "
            f"{pct(r['strain_err'])} | {pct(r['E_err'])} | {r['drop_err']:+.3f} | {r['post_rms']:.4f} | "
            f"{r['post_max']:.4f} | {pct(r['quarter_change'])} | {r['score']:.3f} |")
    text = "\n".join(lines) + "\n"
    ch = res.get("chosen")
    if ch:
        text += (f"\nChosen (smallest |fc err| + |eps_p err| + |drop shift| + post-peak RMS within "
                 f"{res['budget_s']:g} s wall at "
                 f"{'the throughput given' if res.get('throughput_given') else 'the study' + chr(39) + 's median throughput'} "
                 f"({res.get('throughput', float('nan')):.0f} steps/s; best "
                 f"{res.get('throughput_best', float('nan')):.0f}), with its peak "
                 f"within 3 % of the peak at a quarter of its near-peak rate): "
                 f"**{ch}**\n")
    return text


def git_rev() -> str:
    try:
        return subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                              capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--np", type=int, default=2, help="MPI ranks per run")
    p.add_argument("--small", action="store_true", help="the small specimen (-var small 1)")
    p.add_argument("--cases", default=",".join(c.name for c in CASES if c.default),
                   help="comma-separated case names (the reference is always run); default: "
                        "all but the slow extras of --list")
    p.add_argument("--list", action="store_true", help="list the cases and exit")
    p.add_argument("--reference", default=REFERENCE,
                   help=f"the case the errors are measured against (default {REFERENCE}; r025, "
                        "half its cost, when the machine is busy: the two agree to 0.04 %% in fc)")
    p.add_argument("--repeat", type=int, default=1, help="runs per case; the best wall time counts")
    p.add_argument("--jobs", type=int, default=1,
                   help="cases run at once (>1 inflates wall times: CPU times stay the run's own)")
    p.add_argument("--budget", type=float, default=120.0,
                   help="wall-time budget (s) of the choice, at the throughput below")
    p.add_argument("--throughput", type=float, default=None,
                   help="steps per second that turn each run's steps into its wall time for the "
                        "choice (default: the median of the study's runs)")
    p.add_argument("--workdir", default=None, help="run directories (default: a new temporary one)")
    p.add_argument("--lmp", default=None, help="lmp-mortar (default $MORTAR_LMP or build/lmp-mortar)")
    p.add_argument("--from-json", default=None, help="only analyse/rewrite from a json of this script")
    p.add_argument("--json")
    p.add_argument("--markdown")
    p.add_argument("--doc", default=None,
                   help=f"also replace the text between the markers {DOC_BEGIN!r} and {DOC_END!r} "
                        "of this file (docs/speed_vs_error.md)")
    args = p.parse_args(argv)
    if args.list:
        for c in CASES:
            print(f"{c.name:14s} {c.label}  (rate {c.rate:g}, {c.variables})"
                  + ("" if c.default else "  [extra]"))
        return 0
    if args.np < 1 or args.repeat < 1 or args.jobs < 1:
        p.error("--np, --repeat and --jobs must be >= 1")
    names = [n for n in args.cases.split(",") if n]
    unknown = [n for n in names if n not in BY_NAME]
    if unknown:
        p.error(f"unknown case(s) {unknown}; --list shows them")
    if args.reference not in BY_NAME:
        p.error(f"--reference {args.reference}: unknown case; --list shows them")
    if args.reference not in names:
        names.insert(0, args.reference)
    if args.lmp:
        os.environ["MORTAR_LMP"] = str(Path(args.lmp).resolve())
    sys.path.insert(0, str(ROOT / "tools"))

    if args.from_json:   # the stored errors (the run directories may be gone)
        old = json.loads(Path(args.from_json).read_text())
        rows = old["rows"]
        meta = {k: v for k, v in old.items() if k not in ("rows", "chosen")}
        if args.throughput:   # the cost of each run at another throughput
            for r in rows:
                r["wall_quiet_s"] = round(r["steps"] / args.throughput, 1)
            meta["throughput"] = args.throughput
            meta["throughput_given"] = True
    else:
        base = Path(args.workdir or tempfile.mkdtemp(prefix="tts_"))
        meta = dict(date=time.strftime("%Y-%m-%d %H:%M"), commit=git_rev(), ranks=args.np,
                    small=args.small, cores=os.cpu_count(), jobs=args.jobs, repeat=args.repeat,
                    range=RANGE, budget_s=args.budget, reference=args.reference, material="inputs/materials/calibrated.r15.in",
                    load_start=loadavg())
        # the reference once: its wall time is not compared
        jobs = [(BY_NAME[n], k) for n in names for k in range(1 if n == args.reference else args.repeat)]

        def one(job: tuple[Case, int]) -> dict[str, Any]:
            c, k = job
            wd = base / f"{c.name}.{k}"
            if (wd / "run.json").exists():    # --workdir of an interrupted study: kept runs
                return json.loads((wd / "run.json").read_text())
            ru0 = resource.getrusage(resource.RUSAGE_CHILDREN) if args.jobs == 1 else None
            r = run_case(c, args.small, args.np, wd)
            if ru0 is not None:   # all processes of the run, set-up included (only when alone)
                ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                r["cpu_total_s"] = round(ru1.ru_utime + ru1.ru_stime - ru0.ru_utime - ru0.ru_stime, 2)
            (wd / "run.json").write_text(json.dumps(r, indent=1) + "\n")
            print(f"{c.name} [{k}]: fc {r['fc_Pa'] / 1e6:.3f} MPa at {r['strain_at_peak']:.4e}, "
                  f"{r['wall_s']:.1f} s wall, {r['cpu_s']:.1f} s CPU, load {r['load_before']}"
                  f"-{r['load_after']}", flush=True)
            return r

        with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as ex:
            done = list(ex.map(one, jobs))
        runs = []
        for n in names:   # best of the repeats (the runs are deterministic: same curve)
            mine = [r for r in done if r["name"] == n]
            # and repeats kept in the work directory from an earlier --repeat
            mine += [json.loads(f.read_text()) for f in sorted(base.glob(f"{n}.*/run.json"))
                     if int(f.parent.suffix[1:]) >= len(mine)]
            best = min(mine, key=lambda r: r["wall_s"])
            best["wall_all_s"] = [r["wall_s"] for r in mine]
            runs.append(best)
        meta["load_end"] = loadavg()
        rows = analyse(runs, ref_name=args.reference, throughput=args.throughput)
        meta["throughput"] = round(args.throughput or typical_throughput(rows), 1)
        meta["throughput_best"] = round(max(r["steps"] / r["wall_s"] for r in rows), 1)
    chosen = choose(rows, meta["budget_s"], ref_name=meta.get("reference", REFERENCE))
    res = dict(meta, rows=rows, chosen=chosen["name"] if chosen else None)
    text = markdown(res)
    print(text)
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1) + "\n")
    if args.markdown:
        Path(args.markdown).write_text(text)
    if args.doc:
        write_doc(Path(args.doc), res, text)
    return 0


DOC_BEGIN = "<!-- generated by tools/bench/time_to_solution.py: do not edit between the markers -->"
DOC_END = "<!-- end generated: time_to_solution -->"


def write_doc(path: Path, res: dict[str, Any], table: str) -> None:
    """Replace the generated block of a markdown file with the table and the
    conditions of the study."""
    doc = path.read_text()
    if DOC_BEGIN not in doc or DOC_END not in doc:
        raise SystemExit(f"{path}: no markers {DOC_BEGIN!r} ... {DOC_END!r}")
    rows = res["rows"]
    loads = [x for r in rows for x in (r["load_before"], r["load_after"])]
    reps = ", ".join(f"{r['name']} {len(r['wall_all_s'])} x" for r in rows
                     if len(r.get("wall_all_s", [])) > 1)
    head = (f"Default specimen{' (small)' if res.get('small') else ''}, range {res.get('range')}, "
            f"{res.get('material')}; {res.get('ranks')} MPI ranks per run, one run at a time; "
            f"machine: {res.get('cores')} cores shared with other sessions, 1-minute load average "
            f"{min(loads):.1f} to {max(loads):.1f} during the runs (per run in the table); wall "
            f"times best of the repeats ({reps or 'none'}; every wall time in the json, "
            f"`wall_all_s`), the others run once; throughput "
            f"{'for the choice (given)' if res.get('throughput_given') else 'median'} "
            f"{res.get('throughput'):.0f}, "
            f"best {res.get('throughput_best', float('nan')):.0f} steps/s; errors against "
            f"{res.get('reference', REFERENCE)}; table written "
            f"{res.get('date')}, commit {res.get('commit')}.\n\n")
    a, b = doc.index(DOC_BEGIN) + len(DOC_BEGIN), doc.index(DOC_END)
    path.write_text(doc[:a] + "\n" + head + table + doc[b:])


if __name__ == "__main__":
    raise SystemExit(main())
