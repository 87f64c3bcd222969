"""python3 -m calibrate rcwalls: the small RC walls (inputs/rc_wall,
inputs/rc_wall_short, -var small 1, 1 rank) with the material table and
variants of its steel and interface variables, measured as
tests/lammps/test_experiments_rc_wall.py measures them (experiments_common),
plus the bonds with inelastic history (f_m[8]), the steel bonds with plastic
elongation at the end (fix mortar's bond list, column n1, dumped after the
deck's last step) and the largest interface force / Fmax_b.  Record: docs/figures/rc_walls_materials.json
(docs/materials.md, "The RC walls with the new steel and interface").
"""
from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np

from .tests import ROOT, mt
import experiments_common as ec  # noqa: E402  (tests/lammps on sys.path via calibrate.tests)

# name -> -var settings; "pushover" = a monotonic ramp to 4 x 5e-3 H (bars to yield?)
VARIANTS = {
    "table": {},
    "old interface (bslip_s 0)": dict(bslip_s=0),
    "strip faces (psurf_s 2)": dict(psurf_s=2.0),
    "stiff interface normal (knb_s 1)": dict(knb_s=1.0),
    "pushover, table": dict(load="ramp", udrift=5e-3),
    "pushover, bslip_s 0": dict(load="ramp", udrift=5e-3, bslip_s=0),
}
DECKS = ("rc_wall", "rc_wall_short")
HISTORY_DUMP = """
undump          atoms
undump          bonds
dump            hist all local ${nbonds} hist.*.dump f_m_bonds[7] f_m_bonds[8] f_m_bonds[10]
dump_modify     hist first yes
run             0 post no
"""


def steel_yielded(wd) -> int:
    """Steel bonds (type 4) with plastic elongation (n1 != 0) in the last
    history snapshot hist.*.dump (columns: type, n1, s1)."""
    files = ec.dump_files(wd, "hist")
    rows = np.loadtxt(files[-1], skiprows=9, ndmin=2)
    return int(np.sum((rows[:, 0] == 4) & (rows[:, 1] != 0))) if len(rows) else 0


def interface_force_ratio(wd, name, variables) -> float:
    """Largest |fs| / Fmax_b of the interface bonds (type 5) over the bond
    snapshots of a run (bonds.*.dump: id1 id2 x y fn fs type), Fmax_b =
    tau_max psurf_s db / n_if of materials.in; nan for the old interface."""
    from .virtual import table_value
    if float(variables.get("bslip_s", 1)) == 0:
        return float("nan")
    sv = ec.scene_vars(name)
    fcm = float(variables.get("fcm_c", table_value("fcm_c")))
    psurf = float(variables.get("psurf_s", table_value("psurf_s")))
    fmax = 2.5e6 * fcm ** 0.5 * psurf * sv["db"] / sv["nif"]
    worst = 0.0
    for f in ec.dump_files(wd, "bonds"):
        rows = np.loadtxt(f, skiprows=9, ndmin=2)
        if len(rows):
            iface = rows[rows[:, 6] == 5]
            if len(iface):
                worst = max(worst, float(np.abs(iface[:, 5]).max()))
    return worst / fmax


def run_one(name, wd, variables):
    # the deck as it is, plus a last snapshot of the bond histories (fix
    # mortar's bond list, current at the deck's last step: a multiple of
    # nbonds): type and n1 (steel: plastic elongation; bond-slip: 0)
    text = (ec.INPUTS / name / f"in.{name}").read_text() + HISTORY_DUMP
    var = dict(small=1, sdir=ec.INPUTS / name)
    var.update(variables)
    t0 = time.time()
    run = mt.run_lammps(text, wd, np_=1, variables=var, timeout=1200, name=f"in.{name}")
    ld = np.loadtxt(wd / "load_disp.txt")
    i = int(np.argmax(np.abs(ld[:, 1])))
    m = ec.rc_wall_measures(wd, name)
    m.update(peak_force_kN=float(abs(ld[i, 1]) / 1e3), ux_at_peak_mm=float(ld[i, 2] * 1e3),
             max_ux_mm=float(np.abs(ld[:, 2]).max() * 1e3),
             inelastic=int(run.last("f_m[8]")), steel_yielded=steel_yielded(wd),
             seconds=round(time.time() - t0, 1))
    # on the rising branch F = Fmax (s/s1)^alpha: the slip of that force
    # (an estimate at the snapshots; >= 1 means the plateau was reached)
    m["interface_fs_over_fmax"] = interface_force_ratio(wd, name, variables)
    from .virtual import table_value
    r = m["interface_fs_over_fmax"]
    m["interface_slip_estimate_mm"] = (1e3 * table_value("s1_s") * r ** (1 / table_value("al_s"))
                                       if r == r and r < 1 else float("nan"))
    return m


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m calibrate rcwalls", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["rcwalls"])
    ap.add_argument("--only", nargs="*", default=None, metavar="VARIANT",
                    help="variants to run (default all): " + "; ".join(VARIANTS))
    ap.add_argument("--record", default=str(ROOT / "docs" / "figures" / "rc_walls_materials.json"))
    args = ap.parse_args(argv)
    names = args.only if args.only else list(VARIANTS)
    bad = [n for n in names if n not in VARIANTS]
    if bad:
        raise SystemExit(f"calibrate rcwalls: unknown variant(s) {bad}; known: {list(VARIANTS)}")
    top = Path(tempfile.mkdtemp(prefix="rcwalls_"))
    rec = dict(date=time.strftime("%Y-%m-%d"), ranks=1, lammps_version=mt.LAMMPS_VERSION,
               results={})
    if Path(args.record).exists():       # --only: update the variants run, keep the others
        rec["results"] = json.loads(Path(args.record).read_text()).get("results", {})
    for k, n in enumerate(names):
        rec["results"][n] = dict(variables=VARIANTS[n])
        for deck in DECKS:
            wd = top / f"v{k}_{deck}"
            wd.mkdir()
            m = run_one(deck, wd, VARIANTS[n])
            rec["results"][n][deck] = m
            print(f"{n:34s} {deck:14s} " + ", ".join(f"{a} {b:.4g}" if isinstance(b, float)
                                                      else f"{a} {b}" for a, b in m.items()),
                  flush=True)
        Path(args.record).write_text(json.dumps(rec, indent=1) + "\n")
    print(f"wrote {args.record}")
    return rec
