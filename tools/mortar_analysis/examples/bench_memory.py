#!/usr/bin/python3
"""Memory and time of mortar_analysis on a large synthetic run.

Writes a synthetic run of N discs (default 100,000, a hexagonal patch) over
F frames (default 200): a data file, one atom dump with all frames (rows
shuffled in every frame as MPI runs write them; x y z radius vx vy vz), a
breakage log (a crack opening across the patch from left to right plus
scattered breaks) and a bond dump every --bond-every frames (default 10),
consistent with the breaks. Then runs each subcommand in a fresh process
under /usr/bin/time -v and reports its peak resident memory and wall time;
the same subcommand on F/10 frames shows that memory does not grow with the
number of frames.

    /usr/bin/python3 tools/mortar_analysis/examples/bench_memory.py --dir /tmp/bench
    ... --n 20000 --frames 40        (a quicker run)

The generated files (about 1.9 GB for the defaults) are deleted at the end
unless --keep is given.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
TOOLS = HERE.parents[1]
sys.path.insert(0, str(TOOLS))

from mortar_analysis import synth  # noqa: E402


def generate(d: Path, n: int, frames: int, bond_every: int, seed: int = 7) -> dict:
    t0 = time.time()
    nx = int(round(math.sqrt(n / 0.866)))
    ny = int(math.ceil(n / nx))
    pos = synth.hex_positions(nx, ny)[:n]
    rng = np.random.default_rng(seed)
    ids = np.arange(1, n + 1)
    types = np.ones(n, np.int64)
    radius = 0.5 * (1.0 - 0.1 * rng.random(n))
    mass = 2400.0 * math.pi * radius ** 2
    bonds = synth.lattice_bonds(pos, 1.02)
    synth.write_data(d / "big.data", ids, types, pos, radius, mass, bonds,
                     order=rng.permutation(n))
    # breaks: a horizontal crack at mid-height running left to right over
    # frames 10%..70% of the run, and 1 % of all bonds at random times
    y_cut = 0.5 * (pos[:, 1].max() + pos[:, 1].min())
    a, b = bonds[:, 0], bonds[:, 1]
    crack = (pos[a, 1] < y_cut) != (pos[b, 1] < y_cut)
    mid = 0.5 * (pos[a] + pos[b])
    steps = 100 * np.arange(frames)
    last = steps[-1]
    xs = (mid[:, 0] - mid[:, 0].min()) / np.ptp(mid[:, 0])
    t_break = np.where(crack, (0.1 + 0.6 * xs) * last, np.inf)
    scatter = rng.random(len(bonds)) < 0.01
    t_break[scatter & ~crack] = rng.random(int(np.sum(scatter & ~crack))) * last
    broken = np.isfinite(t_break)
    bstep = np.ceil(t_break[broken]).astype(np.int64) + 1
    mode = np.where(rng.random(int(broken.sum())) < 0.7, 1, 2)
    synth.write_breaklog(d / "breaks.log", bstep, ids[a[broken]], ids[b[broken]],
                         mid[broken, 0], mid[broken, 1], mode)
    above = pos[:, 1] > y_cut
    box = ((pos[:, 0].min() - 1, pos[:, 0].max() + 1), (pos[:, 1].min() - 1,
                                                        pos[:, 1].max() + 20), (-0.5, 0.5))
    bstep_all = np.full(len(bonds), np.iinfo(np.int64).max)
    bstep_all[broken] = bstep
    with open(d / "atoms.dump", "w") as fa, open(d / "bonds.dump", "w") as fb:
        for k, s in enumerate(steps):
            p = pos.copy()
            opening = max(0.0, (s - 0.1 * last) / last) * 10.0
            p[above, 1] += opening + 1e-4 * k * (p[above, 1] - y_cut)
            vel = np.zeros((n, 2))
            vel[above, 1] = 0.01
            vel += 1e-4 * rng.standard_normal((n, 2))
            synth.write_atom_frame(fa, int(s), ids, types, p, radius, vel, rng=rng)
            if k % bond_every == 0 or k == frames - 1:
                intact = bstep_all > s
                ia, ib = a[intact], b[intact]
                m = 0.5 * (p[ia] + p[ib])
                fn = 1e3 * rng.standard_normal(len(ia))
                synth.write_bond_frame(fb, int(s), ids[ia], ids[ib], m, fn, 0.3 * fn,
                                       np.ones(len(ia), np.int64), box, rng=rng)
    sizes = {f.name: f.stat().st_size for f in d.iterdir()}
    return dict(atoms=n, bonds=len(bonds), breaks=int(broken.sum()), frames=frames,
                bond_frames=len(range(0, frames, bond_every)) + (0 if (frames - 1) % bond_every
                                                                 == 0 else 1),
                seconds=round(time.time() - t0, 1), bytes=sizes)


def measure(cmd: list[str], cwd: Path) -> dict:
    full = ["/usr/bin/time", "-v", sys.executable, "-m", "mortar_analysis"] + cmd
    env = dict(os.environ, PYTHONPATH=str(TOOLS), OMP_NUM_THREADS="1")
    t0 = time.time()
    proc = subprocess.run(full, cwd=cwd, capture_output=True, text=True, env=env)
    wall = time.time() - t0
    if proc.returncode != 0:
        print(proc.stdout[-2000:], proc.stderr[-3000:], file=sys.stderr)
    return dict(command=" ".join(cmd), rc=proc.returncode, seconds=round(wall, 1),
                **_time_v(proc.stderr))


def _time_v(text: str) -> dict:
    """Peak RSS and CPU seconds from /usr/bin/time -v."""
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
    u = re.search(r"User time \(seconds\): ([\d.]+)", text)
    s = re.search(r"System time \(seconds\): ([\d.]+)", text)
    return dict(max_rss_mb=round(int(m.group(1)) / 1024.0, 1) if m else None,
                cpu_seconds=round(float(u.group(1)) + float(s.group(1)), 1) if u and s else None)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dir", default="/tmp/mortar_analysis_bench")
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--bond-every", type=int, default=10)
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--skip-generate", action="store_true")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    d = Path(args.dir)
    d.mkdir(parents=True, exist_ok=True)
    if args.skip_generate and (d / "gen.json").exists():
        gen = json.loads((d / "gen.json").read_text())
    else:
        gen = generate(d, args.n, args.frames, args.bond_every)
        (d / "gen.json").write_text(json.dumps(gen))
    print(f"generated {gen['atoms']} atoms, {gen['bonds']} bonds, {gen['breaks']} breaks, "
          f"{gen['frames']} frames ({gen['bond_frames']} bond frames) in {gen['seconds']} s; "
          f"atoms.dump {gen['bytes']['atoms.dump'] / 1e9:.2f} GB, bonds.dump "
          f"{gen['bytes']['bonds.dump'] / 1e9:.2f} GB", flush=True)
    inp = ["--data", "big.data", "--dump", "atoms.dump", "--bonds", "bonds.dump", "--breaks",
           "breaks.log", "--no-progress", "--quiet"]
    tenth = "every:10"
    cmds = [
        ("baseline: import only", None),
        ("summary (all bond frames, --check)", ["summary", *inp, "--csv", "summary.csv",
                                                "--check"]),
        ("fragments, every 10th frame", ["fragments", *inp, "--stages", tenth, "--csv",
                                         "f10.csv", "-o", "f10.png", "--panels", "2"]),
        ("fragments, all frames", ["fragments", *inp, "--stages", "all", "--csv", "f.csv",
                                   "-o", "f.png", "--panels", "2"]),
        ("fragments, all frames, --no-mdanalysis", ["fragments", *inp, "--stages", "all",
                                                    "--csv", "f.csv", "-o", "f.png",
                                                    "--panels", "2", "--no-mdanalysis"]),
        ("cracks (bond directions from the frames)", ["cracks", *inp, "-o", "cracks.png"]),
        ("figures, 3 stages x 4 kinds (raster panels)", ["figures", *inp, "--stages", f"first,#{gen['frames'] // 2},last",
                                         "--kinds", "particles,springs,forces,cracks", "-o",
                                         "fig.png", "--dpi", "100"]),
        ("movie, 10 frames", ["movie", *inp, "--stages", "every:20", "--dpi", "80", "-o",
                              "movie.mp4"]),
        ("fragments, 10 frames, --engine mdanalysis", ["fragments", *inp, "--stages",
                                                       "every:20", "--engine", "mdanalysis",
                                                       "--csv", "fm.csv", "-o", "fm.png",
                                                       "--panels", "0"]),
        ("fragments, 10 frames, --engine native", ["fragments", *inp, "--stages",
                                                   "every:20", "--csv", "fn.csv", "-o",
                                                   "fn.png", "--panels", "0"]),
    ]
    results = []
    for label, cmd in cmds:
        if cmd is None:
            full = ["/usr/bin/time", "-v", sys.executable, "-c",
                    "import sys; sys.path.insert(0, %r); import mortar_analysis.cli as c; "
                    "c.build_parser(); import MDAnalysis, matplotlib.figure" % str(TOOLS)]
            t0 = time.time()
            proc = subprocess.run(full, capture_output=True, text=True)
            r = dict(command="(imports)", rc=proc.returncode, seconds=round(time.time() - t0, 1),
                     **_time_v(proc.stderr))
        else:
            r = measure(cmd, d)
        r["label"] = label
        results.append(r)
        print(f"  {label:48s} rc={r['rc']}  wall {r['seconds']:7.1f} s  cpu "
              f"{r['cpu_seconds']:7.1f} s  peak RSS {r['max_rss_mb']:8.1f} MB", flush=True)
    out = dict(generated=gen, results=results, python=sys.version.split()[0],
               cpus=os.cpu_count())
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1) + "\n")
    if not args.keep:
        shutil.rmtree(d)
    return 0 if all(r["rc"] == 0 for r in results) else 1


if __name__ == "__main__":
    sys.exit(main())
