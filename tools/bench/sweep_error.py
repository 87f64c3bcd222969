#!/usr/bin/env python3
"""Speed against error of the compression test: time step and resolution sweep.

For each resolution (number of discs across the same specimen width W, so
disc size a = W / nx) and each time-step fraction dtfrac (dt = dtfrac x
f_m[5], fix mortar's critical time step) this runs

  * the compression deck inputs/compression/in.compression as it is (damped,
    zeta = 0.1, loaded to failure): wall time, elastic modulus E (linear fit
    of the stress-strain curve over strain 4e-5 .. 1.6e-4, below the first
    break) and peak strength (max of stress_strain.txt);
  * the same deck undamped (zeta = 0) in its elastic stage only (emax 2e-4,
    no break): the energy balance
        residual = W_platens + W_gravity - (KE + KE_rot + E_bond + E_contact)
    relative to W_platens, with W_platens = trapezoidal integral of the
    platen power -(F_top v_top + F_bot v_bot) over every step, E_bond the
    bond style's spring energy, E_contact = fn^2/(2 kn) + ft^2/(2 kt) over the
    gran/hooke/history contacts (compute pair/local, the style tallies none).

The undamped deck is the compression deck itself with a block of energy
diagnostics inserted before its loading runs (read at run time: the specimen
is defined once, in inputs/compression/).

Errors:
  * time-step error: |X(dtfrac) - X(dtfrac_min)| / |X(dtfrac_min)| at the same
    resolution (the smallest dtfrac is the converged reference);
  * resolution error: |X(nx, dtfrac_min) - X(nx_max, dtfrac_min)| / |X(nx_max,
    dtfrac_min)|, the finest resolution at the smallest dt being the reference.
    Note that a lattice model's peak strength depends on the resolution
    physically (size effect of the discrete microstructure), so this is the
    difference to the finest discretisation, not a convergence proof;
  * energy: |residual| / W_platens of each run itself (exact = 0 without
    friction slip), and its dt error |residual(dtfrac) - residual(dtfrac_min)|
    / W_platens (friction slip at the contacts dissipates for any dt).

Outputs docs/speed_vs_error.md (tables, generated section) and
docs/figures/speed_vs_error.png; raw numbers in JSON (--json).

    /usr/bin/python3 tools/bench/sweep_error.py              # ~10 min on 2 busy cores
    /usr/bin/python3 tools/bench/sweep_error.py --quick      # 2 resolutions x 3 dt
"""
import argparse
import json
import math
import os
import re
from concurrent.futures import ThreadPoolExecutor
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_bonds  # noqa: E402  (ROOT, the run command)
from mortar_analysis import dumpfile, thermo  # noqa: E402  (bench_bonds put tools/ on sys.path)

ROOT = bench_bonds.ROOT
DECK = os.path.join(ROOT, "inputs", "compression", "in.compression")

# inserted before the loading runs of the compression deck (energy runs only)
ENERGY_BLOCK = """\
# ---- inserted by tools/bench/sweep_error.py: energy diagnostics ----
compute         kes spec ke
compute         ers spec erotate/sphere
compute         pl all pair/local force p4
variable        pw equal -(fcm(ptop,y)*vcm(ptop,y)+fcm(pbot,y)*vcm(pbot,y))
variable        egrav equal mass(spec)*9.81*xcm(spec,y)
variable        stp equal step
fix             wint all ave/time 1 1 1 v_pw v_stp ave running
thermo_style    custom step time v_ep v_stress f_m[1] f_m[2] ebond c_kes c_ers f_wint[1] f_wint[2] v_pw v_egrav
thermo_modify   norm no flush yes
print           "EGRAV0 $(v_egrav:%.12e)"
"""
# inserted after the first loading stage: contact list and energy terms
ENERGY_END = """\
dump            econ all local 1 contacts.txt c_pl[1] c_pl[2]
dump_modify     econ format float %.12e
run             0 post no
undump          econ
print           "ENERGY $(step) $(dt:%.12e) $(ebond:%.12e) $(c_kes:%.12e) $(c_ers:%.12e) $(f_wint[1]:%.12e) $(f_wint[2]:%.12e) $(v_pw:%.12e) $(v_egrav:%.12e) $(v_stress:%.6e)"
"""

RUN_RAMP = re.compile(r"^run\s+\$\{nramp\}\s*$", re.M)
RUN_LOAD = re.compile(r"^run\s+\$\{nsteps\}\s+upto\s*$", re.M)


def deck_text():
    """The committed compression deck (git HEAD), else the file: a snapshot,
    so that edits of inputs/ while the sweep runs do not reach the runs."""
    try:
        rel = os.path.relpath(DECK, ROOT)
        text = subprocess.run(["git", "-C", ROOT, "show", f"HEAD:{rel}"], check=True,
                              capture_output=True, text=True).stdout
        rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], check=True,
                             capture_output=True, text=True).stdout.strip()
        return text, f"{rel} at commit {rev}"
    except (OSError, subprocess.CalledProcessError):
        return open(DECK).read(), DECK


def energy_deck(text):
    m = RUN_RAMP.search(text)
    if not m:
        raise RuntimeError("in.compression: no 'run ${nramp}' line to insert the energy block before")
    text = text[:m.start()] + ENERGY_BLOCK + text[m.start():]
    m = RUN_LOAD.search(text)
    if not m:
        raise RuntimeError("in.compression: no 'run ${nsteps} upto' line")
    return text[:m.end()] + "\n" + ENERGY_END + text[m.end():]


def run_deck(args, deck_path, workdir, variables):
    os.makedirs(workdir, exist_ok=True)
    cmd = [args.lmp, "-in", deck_path, "-log", "log.lammps", "-screen", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=workdir, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    _, status, ru = os.wait4(proc.pid, 0)  # this child's own CPU time (runs may overlap)
    proc.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - t0
    cpu = ru.ru_utime + ru.ru_stime
    log = open(os.path.join(workdir, "log.lammps")).read()
    if proc.returncode != 0:
        raise RuntimeError(f"run failed in {workdir}:\n" + "\n".join(log.splitlines()[-15:]))
    return wall, cpu, log


def loop_time(log):
    return sum(loop.seconds for loop in thermo.loops(log))


def fit_modulus(curve, lo=4e-5, hi=1.6e-4):
    pts = [(e, s) for e, s in curve if lo <= e <= hi]
    n = len(pts)
    if n < 5:
        return float("nan")
    me = sum(e for e, _ in pts) / n
    ms = sum(s for _, s in pts) / n
    sxx = sum((e - me) ** 2 for e, _ in pts)
    sxy = sum((e - me) * (s - ms) for e, s in pts)
    return sxy / sxx / 1e3  # MPa per unit strain -> GPa


def read_curve(workdir):
    t = thermo.read_table(os.path.join(workdir, "stress_strain.txt"))
    return [(float(e), float(s)) for e, s in t.data[:, :2]]


def contact_energy(workdir, kn, kt):
    """fn^2/(2kn) + ft^2/(2kt) of the last snapshot of contacts.txt."""
    frames = dumpfile.scan_file(os.path.join(workdir, "contacts.txt"), "contact dump")
    last = dumpfile.read_rows(frames[-1])[:, :2] if frames else np.zeros((0, 2))
    return float(np.sum(last[:, 0] ** 2 / (2 * kn) + last[:, 1] ** 2 / (2 * kt))), len(last)


def point(args, nx, dtfrac, workdir, main_path, energy_path):
    a = args.width / nx
    common = {"nx": nx, "a": f"{a:.9e}", "dtfrac": dtfrac, "estage": 1.0, "nstages": 1}
    res = {"nx": nx, "a": a, "dtfrac": dtfrac}
    # 1. the deck as it is (damped), to failure
    best = None
    for rep in range(args.repeat):
        d = os.path.join(workdir, f"nx{nx}_f{dtfrac}_main{rep}")
        wall, cpu, log = run_deck(args, main_path, d, dict(common, epost=2e-5))
        if best is None or cpu < best[1]:
            best = (wall, cpu, log, d)
    wall, cpu, log, d = best
    curve = read_curve(d)
    res["wall"] = wall
    res["cpu"] = cpu
    res["loop"] = loop_time(log)
    res["E"] = fit_modulus(curve)
    res["peak"] = max(s for _, s in curve)
    m = re.search(r"specimen: (\d+) discs", log)
    res["discs"] = int(m.group(1)) if m else None
    res["steps"] = sum(loop.steps for loop in thermo.loops(log))
    # the deck's 'run 0' (thermo step f_m[1] f_m[5] bonds): intact bonds at step 0
    setup = [b for b in thermo.parse_log(log) if b.names[:2] == ["Step", "f_m[1]"] and len(b.data)]
    res["bonds"] = int(setup[0].col("f_m[1]")[0]) if setup else None
    # 2. undamped elastic stage: energy balance
    d = os.path.join(workdir, f"nx{nx}_f{dtfrac}_energy")
    ewall, _, log = run_deck(args, energy_path, d, dict(common, zeta=0, emax=2e-4, epost=1e-6))
    res["energy_wall"] = ewall
    g0 = float(re.search(r"^EGRAV0 (\S+)", log, re.M).group(1))
    v = [float(x) for x in re.search(r"^ENERGY (.*)$", log, re.M).group(1).split()]
    step, dt, ebond, ke, erot, pavg, savg, pw, egrav, stress = v
    n = int(step)
    k0 = round(2 * savg - n)  # first sampled step (mean of k0..n = (k0 + n)/2)
    nsamp = n - k0 + 1
    wplat = dt * (pavg * nsamp - 0.5 * pw)  # trapezoid; P = 0 at step 0 (velocity ramp)
    kn = math.pi * 2400.0 * 4000.0 ** 2 / 4.0  # the deck's kcon, kcont
    kt = kn * (2300.0 / 4000.0) ** 2
    econ, ncon = contact_energy(d, kn, kt)
    wgrav = -(egrav - g0)
    stored = ke + erot + ebond + econ
    res.update({"W_platens": wplat, "W_gravity": wgrav, "E_kin": ke, "E_rot": erot,
                "E_bond": ebond, "E_contact": econ, "contacts": ncon,
                "energy_residual": (wplat + wgrav - stored),
                "energy_error": abs(wplat + wgrav - stored) / abs(wplat),
                "energy_stress": stress})
    if not args.keep:
        shutil.rmtree(os.path.join(workdir, f"nx{nx}_f{dtfrac}_energy"), ignore_errors=True)
        for rep in range(args.repeat):
            shutil.rmtree(os.path.join(workdir, f"nx{nx}_f{dtfrac}_main{rep}"), ignore_errors=True)
    return res


def errors(results):
    fracs = sorted({r["dtfrac"] for r in results})
    nxs = sorted({r["nx"] for r in results})
    at = {(r["nx"], r["dtfrac"]): r for r in results}
    fine = at[(nxs[-1], fracs[0])]
    for r in results:
        ref = at[(r["nx"], fracs[0])]
        for q in ("E", "peak"):
            r[f"{q}_dt_error"] = abs(r[q] - ref[q]) / abs(ref[q])
            r[f"{q}_res_error"] = abs(ref[q] - fine[q]) / abs(fine[q])
        # energy: the residual itself should vanish; friction slip at the
        # contacts dissipates physically, so the dt error is the change of the
        # residual against the smallest dt at the same resolution
        r["energy_dt_error"] = abs(r["energy_residual"] - ref["energy_residual"]) / abs(r["W_platens"])
    return fracs, nxs, at


def write_markdown(path, results, fracs, nxs, at, args, machine):
    out = []
    out.append("<!-- generated by tools/bench/sweep_error.py: do not edit between the markers -->")
    out.append(f"Specimen width W = {args.width} m, height ~2 W, rate {0.1} 1/s (the deck's default);"
               f" resolutions nx = {', '.join(map(str, nxs))} discs across W. {machine}")
    out.append("")
    out.append("| nx | a (mm) | discs | bonds | dtfrac | steps | CPU (s) | wall (s) | E (GPa) | E dt-err | peak (MPa) | peak dt-err | energy residual | energy dt-err | E res-err | peak res-err |")
    out.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for nx in nxs:
        for f in fracs:
            r = at.get((nx, f))
            if r is None:
                continue
            out.append(f"| {nx} | {1e3 * r['a']:.3f} | {r['discs']} | {r['bonds']} | {f} | {r['steps']} | "
                       f"{r['cpu']:.2f} | {r['wall']:.2f} | {r['E']:.3f} | {r['E_dt_error']:.1e} | {r['peak']:.3f} | "
                       f"{r['peak_dt_error']:.1e} | {r['energy_error']:.1e} | {r['energy_dt_error']:.1e} | "
                       f"{r['E_res_error']:.1e} | "
                       f"{r['peak_res_error']:.1e} |")
    out.append("")
    out.append("Energy terms of the undamped elastic-stage runs (J per m of thickness, at strain 2e-4):")
    out.append("")
    out.append("| nx | dtfrac | W platens | W gravity | E kin | E rot | E bond | E contact | residual | rel. |")
    out.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for nx in nxs:
        for f in fracs:
            r = at.get((nx, f))
            if r is None:
                continue
            out.append(f"| {nx} | {f} | {r['W_platens']:.6g} | {r['W_gravity']:.3g} | {r['E_kin']:.4g} | "
                       f"{r['E_rot']:.3g} | {r['E_bond']:.6g} | {r['E_contact']:.4g} | "
                       f"{r['energy_residual']:.3g} | {r['energy_error']:.1e} |")
    out.append("<!-- end generated -->")
    text = "\n".join(out) + "\n"
    begin, end = "<!-- generated by tools/bench/sweep_error.py", "<!-- end generated -->"
    if os.path.exists(path):
        old = open(path).read()
        i, j = old.find(begin), old.find(end)
        if i >= 0 and j > i:
            text = old[:i] + text.rstrip("\n") + old[j + len(end):]
            if not text.endswith("\n"):
                text += "\n"
        else:
            text = old.rstrip("\n") + "\n\n" + text
    else:
        text = "# Speed against error\n\n" + text
    with open(path, "w") as f:
        f.write(text)


def plot(path, results, fracs, nxs, at):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    keys = [("E_dt_error", "elastic modulus: dt error"), ("peak_dt_error", "peak strength: dt error"),
            ("energy_error", "energy residual (undamped elastic stage)")]
    floor = 1e-10
    for ax, (key, title) in zip(axes, keys):
        for nx in nxs:
            pts = [at[(nx, f)] for f in fracs if (nx, f) in at]
            if key != "energy_error":
                pts = [p for p in pts if p["dtfrac"] != fracs[0]]
            x = [p["cpu"] for p in pts]
            y = [max(p[key], floor) for p in pts]
            line, = ax.loglog(x, y, "o-", label=f"nx = {nx}")
            if key == "energy_error":
                q = [p for p in pts if p["dtfrac"] != fracs[0]]
                ax.loglog([p["cpu"] for p in q], [max(p["energy_dt_error"], floor) for p in q], "s--",
                          mfc="none", color=line.get_color(), label=f"nx = {nx}: dt error")
            for p, xi, yi in zip(pts, x, y):
                ax.annotate(f"{p['dtfrac']}", (xi, yi), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
        if key != "energy_error":
            for nx in nxs:
                r = at[(nx, fracs[0])]
                if nx != nxs[-1]:
                    res_key = key.replace("dt_error", "res_error")
                    ax.axhline(max(r[res_key], floor), ls=":", lw=0.8, color="grey")
            ax.text(0.02, 0.02, "dotted: resolution error of coarser nx", transform=ax.transAxes,
                    fontsize=7, color="grey")
        ax.set_xlabel("CPU time of the run to failure (s, 1 rank)")
        ax.set_ylabel("relative error")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Compression test: error against CPU time (labels: dt / dt_crit)", fontsize=11)
    fig.tight_layout()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    fig.savefig(path, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--nx", default="10,14,20", help="resolutions: discs across W (default 10,14,20)")
    p.add_argument("--dtfrac", default="0.05,0.1,0.2,0.4,0.6,0.8",
                   help="dt / dt_crit values, the smallest is the reference")
    p.add_argument("--width", type=float, default=0.04, help="specimen width W (m, default 0.04)")
    p.add_argument("--repeat", type=int, default=1, help="runs of the main deck, fastest counts")
    p.add_argument("--quick", action="store_true", help="nx 10,14 and dtfrac 0.05,0.2,0.8")
    p.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp-mortar"))
    p.add_argument("--json", default=os.path.join(ROOT, "docs", "figures", "speed_vs_error.json"))
    p.add_argument("--markdown", default=os.path.join(ROOT, "docs", "speed_vs_error.md"))
    p.add_argument("--png", default=os.path.join(ROOT, "docs", "figures", "speed_vs_error.png"))
    p.add_argument("--keep", metavar="DIR", help="keep the run directories in DIR")
    p.add_argument("--jobs", type=int, default=1, help="runs at once (default 1)")
    p.add_argument("--resume", action="store_true",
                   help="keep the points already in --json, run the missing ones")
    p.add_argument("--from-json", metavar="FILE", help="only redo the table and plot from FILE")
    args = p.parse_args()
    if args.quick:
        args.nx, args.dtfrac = "10,14", "0.05,0.2,0.8"
    nxs = [int(x) for x in args.nx.split(",")]
    fracs = [float(x) for x in args.dtfrac.split(",")]
    load = os.getloadavg()[0]
    sharing = ("no other jobs" if load < 1.5 else "shared with other jobs: wall times carry noise")
    machine = (f"Machine: {os.cpu_count()} cores, load average at start {load:.2f} ({sharing}).")
    if args.from_json:
        data = json.load(open(args.from_json))
        results, machine = data["results"], data.get("machine", machine)
    else:
        workdir = args.keep or tempfile.mkdtemp(prefix="sweep_error.")
        os.makedirs(workdir, exist_ok=True)
        text, source = deck_text()
        mdeck = os.path.join(workdir, "in.compression")
        edeck = os.path.join(workdir, "in.compression_energy")
        with open(mdeck, "w") as f:
            f.write(text)
        with open(edeck, "w") as f:
            f.write(energy_deck(text))
        machine += f" Deck: {source}."
        results = []
        if args.resume and os.path.exists(args.json):
            results = json.load(open(args.json))["results"]
        os.makedirs(os.path.dirname(args.json), exist_ok=True)
        todo = [(nx, fr) for nx in sorted(nxs, reverse=True) for fr in fracs
                if not any(r["nx"] == nx and r["dtfrac"] == fr for r in results)]
        try:
            # --jobs runs at once: each run's CPU time is its own (wait4), the
            # wall time then includes the sharing of the cores
            with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
                futures = [pool.submit(point, args, nx, fr, workdir, mdeck, edeck) for nx, fr in todo]
                for fut in futures:
                    r = fut.result()
                    results.append(r)
                    json.dump({"machine": machine, "width": args.width, "results": results},
                              open(args.json, "w"), indent=1)
                    print(f"nx {r['nx']:3d} dtfrac {r['dtfrac']:5.2f}: cpu {r['cpu']:7.2f} s wall {r['wall']:7.2f} s"
                          f"  E {r['E']:.4f} GPa  peak {r['peak']:.3f} MPa  energy err {r['energy_error']:.2e}",
                          flush=True)
        finally:
            if not args.keep:
                shutil.rmtree(workdir, ignore_errors=True)
        os.makedirs(os.path.dirname(args.json), exist_ok=True)
        json.dump({"machine": machine, "width": args.width, "results": results},
                  open(args.json, "w"), indent=1)
    fracs, nxs, at = errors(results)
    write_markdown(args.markdown, results, fracs, nxs, at, args, machine)
    plot(args.png, results, fracs, nxs, at)
    print(f"wrote {args.markdown}, {args.png}, {args.json}")


if __name__ == "__main__":
    main()
