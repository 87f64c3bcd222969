"""Helpers of the experiment tests (tests/lammps/test_experiments_*.py):
run a deck of inputs/<name>/ in its small version through mortar_testlib,
and measure the crack pattern from the breakage log and the first atom dump.
"""
from __future__ import annotations

import glob
import re
from pathlib import Path

import numpy as np

import mortar_testlib as mt

INPUTS = mt.ROOT / "inputs"


def run_deck(name, workdir, np_=2, timeout=600, deck=None, **variables):
    """Run inputs/<name>/in.<deck or name> (small version unless small=0 is
    given) in workdir; returns the mortar_testlib.Run."""
    deck = deck or name
    var = dict(small=1, sdir=INPUTS / name)
    var.update(variables)
    text = (INPUTS / name / f"in.{deck}").read_text()
    return mt.run_lammps(text, workdir, np_=np_, variables=var, timeout=timeout,
                         name=f"in.{deck}")


def dump_files(workdir, kind="atoms"):
    files = glob.glob(str(Path(workdir) / f"{kind}.*.dump"))
    return sorted(files, key=lambda f: int(re.findall(rf"{kind}\.(\d+)\.dump", f)[0]))


def broken_bonds(workdir):
    """Broken bonds with their geometry at the start: dict of arrays
    step, x, y (midpoint at the break), mode (1 tension, 2 shear), type,
    angle (bond direction from the horizontal, degrees, 0..180), and
    xi, yi, xj, yj (initial centres)."""
    recs = mt.parse_breaklog(Path(workdir) / "breaks.log")
    a0 = mt.dump_by_id(dump_files(workdir)[0])
    index = {int(i): k for k, i in enumerate(a0["id"])}
    out = {k: [] for k in ("step", "x", "y", "mode", "type", "angle", "xi", "yi", "xj", "yj",
                           "fn", "fs")}
    for r in recs:
        i, j = index[r["id1"]], index[r["id2"]]
        xi, yi, xj, yj = a0["x"][i], a0["y"][i], a0["x"][j], a0["y"][j]
        ang = np.degrees(np.arctan2(yj - yi, xj - xi)) % 180.0
        for k, v in (("step", r["step"]), ("x", r["x"]), ("y", r["y"]),
                     ("mode", 1 if r["mode"] == "tension" else 2), ("type", r["type"]),
                     ("angle", ang), ("xi", xi), ("yi", yi), ("xj", xj), ("yj", yj),
                     ("fn", r["fn"]), ("fs", r["fs"])):
            out[k].append(v)
    return {k: np.array(v) for k, v in out.items()}


def crack_angle(bond_angle):
    """Orientation of the crack segment a broken bond stands for (the
    segment between the two discs, perpendicular to the bond), degrees from
    the horizontal in 0..180."""
    return (np.asarray(bond_angle) + 90.0) % 180.0


def scene_vars(name, small=True):
    """The s_* variables of a scene include as floats."""
    stem = {"compression": "specimen"}.get(name, name) + (".small" if small else "")
    text = (INPUTS / name / f"{stem}.scene.in").read_text()
    return {m.group(1): float(m.group(2))
            for m in re.finditer(r"variable s_(\w+) equal (\S+)", text)}
