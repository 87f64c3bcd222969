#!/usr/bin/env python3
"""Benchmarks at ~10k, 100k and 1M bonds: bond styles, whole step, MPI ranks, memory.

Uses the bonded hexagonal lattice deck of bench_bonds.py (one definition,
imported) and its log parser, and measures:

  1. bond style cost: bond_style mortar against harmonic (no pair forces),
     ns per bond per step from the "Bond" row of the LAMMPS timing table,
     at about 10k, 100k and 1M bonds;
  2. whole step: the same lattice with bond_style mortar + fix mortar and
     pair gran/hooke/history contacts (bonds and contacts in parallel, as in
     the compression deck), against the same packing with contacts only
     (the bonds created, then removed by delete_bonds, so the atoms, the
     neighbour lists and the contacts are the same); ns per particle-step of
     the "Loop time";
  3. strong scaling of the bonded whole step at ~100k particles, 1 against
     2 MPI ranks: efficiency = T1 / (2 T2) of the loop time;
  4. peak memory: LAMMPS's "Per MPI rank memory allocation" (max over ranks,
     of the timed run) and the max RSS of /usr/bin/time -v, for the bond
     style runs; memory per bond = slope of a straight-line fit against the
     number of bonds, with the worst deviation from that line.

Every figure is the fastest of --repeat runs (interleaved over variants, so
that a change of machine load hits all of them); wall times on a shared
machine are noisy, instruction counts (tools/bench/instructions.py) are not.

    /usr/bin/python3 tools/bench/bench_scaling.py                 # ~10 min
    /usr/bin/python3 tools/bench/bench_scaling.py --sizes 10k,100k --repeat 2
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_bonds  # noqa: E402  (the lattice deck and the log parser)
from mortar_analysis import thermo  # noqa: E402  (bench_bonds put tools/ on sys.path)

ROOT = bench_bonds.ROOT

# lattice sizes: nx = ny discs per row/rows, about 3 bonds per disc
SIZES = {"10k": 58, "100k": 183, "1M": 578}
SCALING_NX = 316  # 316 x 316 = ~100k particles (~300k bonds)
BOND_STEPS = 3.0e8  # bond-steps per timed run (1M: 300 steps; fewer are dominated by noise) (steps = this / bonds, at least MIN_STEPS)
MIN_STEPS = 100

# contacts between touching lattice neighbours (diameter 1 = spacing 1):
# Hooke normal stiffness = the bonds' kn, kt = 2/7 kn, friction 0.5, no damping
GRAN = (f"pair_style      gran/hooke/history {bench_bonds.KN} NULL 0.0 NULL 0.5 0\n"
        "pair_coeff      * *\n")
NO_PAIR = "pair_style      none\n"
BOUNDARY = "boundary        m m p\n"
DIAMETER = "set             group all diameter 1.0\n"
TIMED_MARK = "# no pair forces in the timed runs\n"
MAXRSS = re.compile(r"Maximum resident set size \(kbytes\): (\d+)")


def make_deck(style, nx, steps, warmup, contacts=False, remove_bonds=False, temp=1e-3, seed=84923):
    text = bench_bonds.deck(style, nx, (nx + 1) // 2, steps, warmup, temp, seed)
    for needle in (NO_PAIR, TIMED_MARK):
        if needle not in text:
            raise RuntimeError(f"bench_bonds.DECK changed: no {needle!r}")
    # per-section CPU use (%CPU column): the machine is shared, so the
    # figures below are CPU times (wall x %CPU) next to the wall times
    text = text.replace(TIMED_MARK, "timer           full\n" + TIMED_MARK)
    if contacts:
        # a periodic, slightly overlapping packing (diameter 1.02 at spacing 1):
        # every lattice neighbour stays in contact with or without bonds, so the
        # bonded and the contacts-only run evaluate the same contacts (an
        # unconfined contacts-only lattice would fly apart and touch less)
        for old, new in ((BOUNDARY, "boundary        p p p\n"),
                         (DIAMETER, "set             group all diameter 1.02\n")):
            if old not in text:
                raise RuntimeError(f"bench_bonds.DECK changed: no {old!r}")
            text = text.replace(old, new)
        text = text.replace(NO_PAIR, GRAN)
    if remove_bonds:
        text = text.replace(TIMED_MARK, "delete_bonds    all multi remove special\n" + TIMED_MARK)
    return text


def run(args, name, deck, np_, workdir):
    path = os.path.join(workdir, f"in.{name}")
    log = os.path.join(workdir, f"log.{name}")
    with open(path, "w") as f:
        f.write(deck)
    cmd, env = bench_bonds.lammps_command(args.lmp, path, log, np_, args.mpirun)
    if os.path.exists("/usr/bin/time"):
        cmd = ["/usr/bin/time", "-v"] + cmd
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=workdir, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, universal_newlines=True)
    wall = time.perf_counter() - t0
    text = open(log).read() if os.path.exists(log) else ""
    if proc.returncode != 0:
        # a complete log (its closing line written) counts, with a note
        if "Total wall time" not in text:
            raise RuntimeError(f"{name} failed:\n" + "\n".join((proc.stdout or text).splitlines()[-20:]))
        print(f"note: {name} exited with {proc.returncode} after a complete log: "
              + " | ".join(proc.stdout.splitlines()[-3:])[:300], flush=True)
    r = bench_bonds.parse_log(text)
    mem = [loop.memory_mb for loop in thermo.loops(text) if loop.memory_mb is not None]
    r["mem_max_mb"] = mem[-1][2] if mem else None
    r["mem_avg_mb"] = mem[-1][1] if mem else None
    m = MAXRSS.search(proc.stdout)
    r["maxrss_mb"] = int(m.group(1)) / 1024.0 if m else None
    cpu = [loop.cpu_use for loop in thermo.loops(text) if loop.cpu_use is not None]
    r["cpu_use"] = cpu[-1] if cpu else None
    # timer full: "Section | min | avg | max | %varavg | %CPU | %total"
    r["cpu_s"] = {name: row["avg time"] * row["%CPU"] / 100.0
                  for name, row in r["timing"].items()
                  if row.get("avg time") is not None and row.get("%CPU") is not None}
    r["loop_cpu"] = r["loop"] * (r["cpu_use"] or 100.0) / 100.0 / r["ranks"] * r["ranks"]
    r["wall"] = wall
    r["ns_particle_step_wall"] = 1e9 * r["loop"] * r["ranks"] / (r["atoms"] * r["steps"])
    r["ns_particle_step"] = 1e9 * r["loop_cpu"] * r["ranks"] / (r["atoms"] * r["steps"])
    if r["bonds"]:
        r["ns_bond_step_wall"] = 1e9 * (r["Bond"] or 0.0) * r["ranks"] / (r["bonds"] * r["steps"])
        r["ns_bond_step"] = 1e9 * r["cpu_s"].get("Bond", r["Bond"] or 0.0) * r["ranks"] / (r["bonds"] * r["steps"])
    return r


def fastest(runs, key):
    best = {}
    for name, r in runs:
        if name not in best or r[key] < best[name][key]:
            best[name] = r
    return best


def steps_for(nx, bond_steps=BOND_STEPS):
    return max(MIN_STEPS, int(round(bond_steps / (3.0 * nx * nx), -1)))


def linear_fit(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    dev = max(abs(y - (a + b * x)) / y for x, y in zip(xs, ys))
    return a, b, dev


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", default="10k,100k,1M")
    p.add_argument("--repeat", type=int, default=3, help="runs per variant, fastest counts")
    p.add_argument("--bond-steps", type=float, default=BOND_STEPS,
                   help="bond-steps per timed run (steps = this / bonds, at least 100)")
    p.add_argument("--scaling-steps", type=int, default=200, help="timed steps of the scaling runs")
    p.add_argument("--parts", default="bonds,step,scaling", help="subset of bonds,step,scaling")
    p.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp-mortar"))
    p.add_argument("--mpirun", default=shutil.which("mpirun") or "mpirun")
    p.add_argument("--json", default=os.path.join(ROOT, "docs", "figures", "bench_scaling.json"))
    p.add_argument("--markdown", help="write the tables (markdown) to this file")
    p.add_argument("--keep", metavar="DIR")
    p.add_argument("--resume", action="store_true",
                   help="keep the sizes and parts already in --json, run the missing ones")
    args = p.parse_args()
    sizes = args.sizes.split(",")
    parts = args.parts.split(",")
    workdir = args.keep or tempfile.mkdtemp(prefix="bench_scaling.")
    os.makedirs(workdir, exist_ok=True)
    load0 = os.getloadavg()
    out = {"machine": {"cores": os.cpu_count(), "load_at_start": load0}, "bonds": {}, "step": {},
           "scaling": {}}
    if args.resume and os.path.exists(args.json):
        old = json.load(open(args.json))
        for k in ("bonds", "step", "scaling"):
            out[k] = old.get(k, {})
        out["bonds"].pop("fit", None)
    t_start = time.time()
    try:
        for size in sizes:
            if all(size in out[k] for k in ("bonds", "step") if k in parts):
                continue
            nx = SIZES[size]
            steps = steps_for(nx, args.bond_steps)
            rep = args.repeat
            variants = {}
            if "bonds" in parts:
                for style in ("harmonic", "mortar"):
                    variants[f"bond_{style}"] = make_deck(style, nx, steps, 10)
            if "step" in parts:
                variants["step_bonded"] = make_deck("mortar", nx, steps, 10, contacts=True)
                variants["step_contacts"] = make_deck("harmonic", nx, steps, 10, contacts=True,
                                                      remove_bonds=True)
            runs = []
            for k in range(rep):
                for name, deck in variants.items():
                    r = run(args, f"{size}_{name}", deck, 1, workdir)
                    runs.append((name, r))
                    print(f"{size:5s} {name:14s} #{k}: atoms {r['atoms']} bonds {r['bonds']} steps {r['steps']} "
                          f"loop {r['loop']:.3f} s Bond {r['Bond'] or 0:.3f} s Pair {r['Pair'] or 0:.3f} s "
                          f"mem {r['mem_max_mb']} MB rss {r['maxrss_mb']:.1f} MB cpu {r['cpu_use']}%", flush=True)
            best_loop = fastest(runs, "loop")
            best_bond = fastest([x for x in runs if x[0].startswith("bond_")], "Bond")
            if "bonds" in parts:
                out["bonds"][size] = {s: best_bond[f"bond_{s}"] for s in ("harmonic", "mortar")}
            if "step" in parts:
                out["step"][size] = {"bonded": best_loop["step_bonded"],
                                     "contacts": best_loop["step_contacts"]}
            os.makedirs(os.path.dirname(args.json), exist_ok=True)
            json.dump(out, open(args.json, "w"), indent=1)
        if "scaling" in parts and not out["scaling"]:
            nx = SCALING_NX
            steps = args.scaling_steps
            deck = make_deck("mortar", nx, steps, 10, contacts=True)
            runs = []
            for k in range(args.repeat):
                for np_ in (1, 2):
                    r = run(args, f"scaling_np{np_}", deck, np_, workdir)
                    runs.append((np_, r))
                    print(f"scaling np {np_} #{k}: atoms {r['atoms']} bonds {r['bonds']} loop {r['loop']:.3f} s "
                          f"Bond {r['Bond']:.3f} Pair {r['Pair']:.3f} Comm {r['Comm']:.3f} "
                          f"mem/rank {r['mem_max_mb']} MB cpu {r['cpu_use']}%", flush=True)
            best = fastest(runs, "loop")
            out["scaling"] = {"np1": best[1], "np2": best[2],
                              "efficiency": best[1]["loop"] / (2.0 * best[2]["loop"]),
                              "efficiency_cpu": best[1]["ns_particle_step"] / best[2]["ns_particle_step"],
                              "all_loops": {str(n): [r["loop"] for m, r in runs if m == n] for n in (1, 2)}}
    finally:
        if not args.keep:
            shutil.rmtree(workdir, ignore_errors=True)
    out["machine"]["load_at_end"] = os.getloadavg()
    out["machine"]["runtime_s"] = time.time() - t_start

    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    json.dump(out, open(args.json, "w"), indent=1)
    md = []
    if out["bonds"]:
        md.append("| bonds | discs | steps | harmonic ns/bond/step (CPU) | mortar ns/bond/step (CPU) | ratio | "
                  "harmonic mem (MB) | mortar mem (MB) | mortar max RSS (MB) |")
        md.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for size, d in out["bonds"].items():
            h, m = d["harmonic"], d["mortar"]
            d["ratio"] = m["ns_bond_step"] / h["ns_bond_step"]
            md.append(f"| {m['bonds']} | {m['atoms']} | {m['steps']} | {h['ns_bond_step']:.2f} | "
                      f"{m['ns_bond_step']:.2f} | {d['ratio']:.2f} | {h['mem_max_mb']:.1f} | "
                      f"{m['mem_max_mb']:.1f} | {m['maxrss_mb']:.1f} |")
        if len(out["bonds"]) >= 2:
            md.append("")
            for style in ("harmonic", "mortar"):
                xs = [d[style]["bonds"] for d in out["bonds"].values()]
                out.setdefault("memory_fit", {})
                for key, label in (("mem_max_mb", "LAMMPS allocation"), ("maxrss_mb", "max RSS")):
                    ys = [d[style][key] for d in out["bonds"].values()]
                    a, b, dev = linear_fit(xs, ys)
                    out["memory_fit"][f"{style}_{key}"] = {
                        "intercept_mb": a, "bytes_per_bond": b * 1048576, "max_rel_dev": dev}
                    md.append(f"- {style}, {label}: {a:.1f} MB + {b * 1048576:.0f} bytes x bonds "
                              f"(worst deviation from the line {100 * dev:.1f} %)")
    if out["step"]:
        md.append("")
        md.append("| bonds | discs | steps | contacts-only ns/particle/step (CPU) | bonded ns/particle/step (CPU) | ratio | "
                  "bonded: Bond / Pair / Modify / Comm share |")
        md.append("|---:|---:|---:|---:|---:|---:|---|")
        for size, d in out["step"].items():
            b, c = d["bonded"], d["contacts"]
            d["ratio"] = b["ns_particle_step"] / c["ns_particle_step"]
            shares = " / ".join(f"{100 * (b.get(k) or 0) / b['loop']:.0f}%"
                                for k in ("Bond", "Pair", "Modify", "Comm"))
            md.append(f"| {b['bonds']} | {b['atoms']} | {b['steps']} | {c['ns_particle_step']:.1f} | "
                      f"{b['ns_particle_step']:.1f} | {d['ratio']:.2f} | {shares} |")
    if out["scaling"]:
        s = out["scaling"]
        md.append("")
        md.append("| ranks | discs | bonds | steps | loop (s) | ns/particle/step (core) | Bond (s) | Pair (s) | "
                  "Comm (s) | mem/rank (MB) |")
        md.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for key in ("np1", "np2"):
            r = s[key]
            md.append(f"| {r['ranks']} | {r['atoms']} | {r['bonds']} | {r['steps']} | {r['loop']:.3f} | "
                      f"{r['ns_particle_step']:.1f} | {r['Bond']:.3f} | {r['Pair']:.3f} | {r['Comm']:.3f} | "
                      f"{r['mem_max_mb']:.1f} |")
        md.append("")
        md.append(f"2-rank efficiency T1 / (2 T2) = {s['efficiency']:.2f} of the wall loop times; "
                  f"{s['efficiency_cpu']:.2f} of the core CPU times (MPI busy-waits count as CPU time); "
                  f"CPU use {s['np1']['cpu_use']}% (1 rank), {s['np2']['cpu_use']}% (2 ranks). (loop times of all runs: "
                  f"1 rank {', '.join(f'{x:.2f}' for x in s['all_loops']['1'])} s; "
                  f"2 ranks {', '.join(f'{x:.2f}' for x in s['all_loops']['2'])} s)")
    md.append("")
    md.append(f"Load average at start / end: {load0[0]:.2f} / {out['machine']['load_at_end'][0]:.2f}; "
              f"benchmark runtime {out['machine']['runtime_s']:.0f} s.")
    text = "\n".join(md) + "\n"
    print(text)
    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    json.dump(out, open(args.json, "w"), indent=1)
    if args.markdown:
        open(args.markdown, "w").write(text)


if __name__ == "__main__":
    main()
