"""Run the six experiment decks and make the figures of docs/experiments.md.

    cd tools && python3 -m scenes experiments [--small] [--np 2] [--skip-run]
                                             [--only wall rc_wall ...]

Each deck runs in out/<deck>/ (out/<deck>.small/ with --small) through
build/lmp-mortar under mpirun; the wall time, the particle and bond counts
and the final break counts go to out/<deck>/run.json.  The figures are made
with tools/mortar_analysis (issue 4) from those outputs:

  docs/figures/<deck>_stages.png   intact springs at 5 stages (seed Figs. 2-7:
                                   broken springs are missing)
  docs/figures/<deck>_cracks.png   broken springs drawn across, red tension, blue shear
  docs/figures/<deck>_forces.png   normal-force distribution (rc_wall, rc_wall_short;
                                   seed Fig. 6b)
  docs/figures/<deck>_curve.png    load-displacement (stress-strain for compression)
  docs/figures/<deck>_steel.png    the bars coloured by plastic strain at the end (rc_wall,
                                   rc_wall_short; counts in out/<deck>/steel.json)
"""
from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(os.environ.get("MORTAR_ROOT") or Path(__file__).resolve().parents[2])   # the checkout
if str(ROOT / "tools") not in sys.path:
    sys.path.insert(0, str(ROOT / "tools"))
from mortar_analysis.bonddump import read_breaklog  # noqa: E402  (the one reader of outputs)
from mortar_analysis.thermo import loops  # noqa: E402
LMP = ROOT / "build" / "lmp-mortar"
DECKS = ["compression", "frame", "wall", "wall_frame", "rc_wall", "rc_wall_short"]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1", OMP_NUM_THREADS="1")


def deck_vars(deck, small):
    v = {"small": 1 if small else 0, "sdir": str(ROOT / "inputs" / deck)}
    if deck == "compression":
        v["packing"] = "random"
        v["range"] = 1.5                          # the calibrated concrete (calibrated.r15.in)
        v["tfall"] = 0.01 if small else 0.02      # let the separated pieces fall a little
    return v


def run_deck(deck, small, np_, out):
    out.mkdir(parents=True, exist_ok=True)
    for f in out.glob("*.dump"):
        f.unlink()
    cmd = ["mpirun", "--oversubscribe", "-np", str(np_), str(LMP),
           "-in", str(ROOT / "inputs" / deck / f"in.{deck}"), "-nocite"]
    for k, v in deck_vars(deck, small).items():
        cmd += ["-var", k, str(v)]
    t0 = time.time()
    with open(out / "screen.txt", "w") as fh:
        subprocess.run(cmd, cwd=out, env=ENV, stdout=fh, stderr=subprocess.STDOUT, check=True)
    wall = time.time() - t0
    log = (out / "log.lammps").read_text()
    runs = loops(log)
    end = [ln for ln in log.splitlines() if ln.startswith("end:")]
    rec = dict(deck=deck, small=small, ranks=np_, wall_seconds=round(wall, 1),
               steps=sum(r.steps for r in runs), atoms=runs[-1].atoms if runs else 0,
               end=end[-1] if end else "", command=" ".join(cmd))
    (out / "run.json").write_text(json.dumps(rec, indent=1))
    print(f"{deck}{' (small)' if small else ''}: {rec['atoms']} discs, {rec['steps']} steps, "
          f"{wall:.1f} s on {np_} ranks; {rec['end']}", flush=True)
    return rec


def _steps(out):
    files = list(out.glob("atoms.*.dump"))
    return sorted(int(re.findall(r"atoms\.(\d+)\.dump", f.name)[0]) for f in files)


def _pick(steps, out, n=5):
    """n stages: the start, the last snapshot before the first break, the
    first snapshots by which a third and two thirds of the breaks have
    happened, the end (equally spaced snapshots if that gives fewer)."""
    if len(steps) <= n:
        return steps
    brk = []
    log = out / "breaks.log"
    if log.exists():
        brk = sorted(int(s) for s in read_breaklog(log).columns["step"])
    picked = {steps[0], steps[-1]}
    if brk:
        before = [s for s in steps if s < brk[0]]
        if before:
            picked.add(before[-1])
        for frac in (1 / 3, 2 / 3):
            target = brk[min(len(brk) - 1, int(frac * len(brk)))]
            after = [s for s in steps if s >= target]
            if after:
                picked.add(after[0])
    for k in range(n):                         # fill up with equally spaced snapshots
        if len(picked) >= n:
            break
        picked.add(steps[round(k * (len(steps) - 1) / (n - 1))])
    return sorted(picked)[:n] if len(picked) > n else sorted(picked)


def analysis(args, out, cwd=None):
    cmd = [sys.executable, "-m", "mortar_analysis"] + args + ["--quiet"]
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tools"))
    r = subprocess.run(cmd, cwd=cwd or out, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        print(f"  mortar_analysis {' '.join(args[:1])} failed:\n{r.stderr[-2000:]}")
    return r.returncode == 0


def figures(deck, small, out, figdir):
    figdir.mkdir(parents=True, exist_ok=True)
    stem = {"compression": "specimen"}.get(deck, deck) + (".small" if small else "")
    if deck == "compression":
        stem += ".r15"
    data = ROOT / "inputs" / deck / f"data.{stem}"
    tag = deck + ("_small" if small else "")
    steps = _pick(_steps(out), out)
    common = ["--data", str(data), "--dump", "atoms.*.dump", "--bonds", "bonds.*.dump",
              "--breaks", "breaks.log", "--log", "log.lammps"]
    st = ",".join(str(s) for s in steps)
    analysis(["figures"] + common + ["--stages", st, "--kinds", "springs",
                                     "-o", str(figdir / f"{tag}_stages.png")], out)
    analysis(["figures"] + common + ["--stages", st, "--kinds", "cracks",
                                     "-o", str(figdir / f"{tag}_cracks.png")], out)
    if deck.startswith("rc_wall"):
        # colour scale clipped at about the concrete bond strength (the bar's
        # bonds carry ~10x more and would wash out the concrete)
        analysis(["figures"] + common + ["--stages", st, "--kinds", "forces", "--fmax", "1.5e5",
                                         "-o", str(figdir / f"{tag}_forces.png")], out)
        # the bars coloured by plastic strain at the end; counts to steel.json
        analysis(["steel", "--data", "start.data", "--bonds", "bonds.*.dump", "--breaks",
                  "breaks.log", "--json", "steel.json", "-o", str(figdir / f"{tag}_steel.png")],
                 out)
    if deck == "compression":
        analysis(["curve", "--table", "stress_strain.txt", "--x", "strain", "--y", "stress_MPa",
                  "--xscale", "1e3", "--xlabel", "nominal strain (1e-3)",
                  "--ylabel", "nominal stress (MPa)", "--title", "compression test",
                  "-o", str(figdir / f"{tag}_curve.png")], out)
    else:
        analysis(["curve", "--table", "load_disp.txt", "--x", "ux_m",
                  "--y", "F_N_per_m" if deck != "frame" else "F_N_per_m",
                  "--xscale", "1e3", "--yscale", "1e-3", "--peak", "abs",
                  "--xlabel", "beam displacement (mm)", "--ylabel", "horizontal load (kN per m)",
                  "--title", deck, "-o", str(figdir / f"{tag}_curve.png")], out)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m scenes experiments")
    ap.add_argument("--small", action="store_true")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--skip-run", action="store_true", help="only the figures, from out/")
    ap.add_argument("--no-figures", action="store_true")
    ap.add_argument("--only", nargs="*", default=DECKS)
    ap.add_argument("--out", default=str(ROOT / "out"))
    ap.add_argument("--figdir", default=str(ROOT / "docs" / "figures"))
    args = ap.parse_args(argv)
    for deck in args.only:
        out = Path(args.out) / (deck + (".small" if args.small else ""))
        if not args.skip_run:
            run_deck(deck, args.small, args.np, out)
        if not args.no_figures:
            figures(deck, args.small, out, Path(args.figdir))


if __name__ == "__main__":
    main()
