"""``summary``: what the files hold, and a per-frame table of the bond
network.

For every frame (of the bond dump, else of the atom dump, else the thermo
steps of the log): the intact springs counted in the bond dump
(``intact_dump``), the data file's springs minus the breaks up to that step
(``intact_breaks``), the breaks up to it (total, tension, shear), the number
of connected fragments of the spring graph, and with --log the fix's own
count f_ID[1] at that step (``intact_thermo``). Columns that cannot be
computed from the given files are left empty. Prints the table (or writes
it with --csv) and reports any frame where the counts disagree. Needs no
atom positions: it streams only the bond dump's frame headers.
"""
from __future__ import annotations

import argparse
import re
import sys

import numpy as np

from ..bonddump import SHEAR, TENSION
from ..errors import AnalysisError
from ..network import components, intact_mask
from ..run import Run
from ..thermo import read_log_blocks, thermo_table
from ..trajectory import progress_bar
from . import common


def thermo_intact_column(log: str, name: str | None) -> str:
    """The thermo column of the fix's intact count: `name`, or the first
    f_ID[1] whose ID also has f_ID[2] (fix mortar's global vector)."""
    if name:
        return name
    cols = {n for b in read_log_blocks(log) for n in b.names}
    for n in sorted(cols):
        m = re.fullmatch(r"f_(\w+)\[1\]", n)
        if m and f"f_{m.group(1)}[2]" in cols:
            return n
    raise AnalysisError("no f_ID[1] thermo column of fix mortar in the log (give "
                        "--thermo-column)", log)


def frame_table(run: Run, thermo_column: str | None = None, fragments: bool = True,
                progress: bool | None = None) -> list[dict]:
    if run.bond_dump is not None:
        steps = run.bond_dump.index.steps
    elif run.has_dumps:
        steps = run.atom_index.steps
    elif run.files.log:
        steps = thermo_table(run.files.log, ["Step"]).col("Step").astype(np.int64)
    else:
        raise AnalysisError("summary needs a bond dump, an atom dump or a log for its steps")
    have_top = bool(run.files.data or run.files.dumps)
    top = run.topology if have_top else None
    th = None
    if run.files.log:
        col = thermo_intact_column(run.files.log, thermo_column)
        t = thermo_table(run.files.log, ["Step", col])
        th = dict(zip(t.col("Step").astype(np.int64).tolist(), t.col(col).tolist()))
    b = run.breaks
    rows = []
    for step in progress_bar(steps, len(steps), "summary", progress):
        step = int(step)
        row: dict = {"step": step}
        bd = run.bond_dump
        row["intact_dump"] = bd.index.at(step).count if bd is not None and bd.has(step) else ""
        mask = None
        if top is not None and run.has_breaks:
            mask = intact_mask(top, b, step)
            row["intact_breaks"] = int(np.count_nonzero(mask))
        else:
            row["intact_breaks"] = ""
        if run.has_breaks:
            sel = b.step <= step
            row["broken"] = int(np.count_nonzero(sel))
            row["tension"] = int(np.count_nonzero(sel & (b.mode == TENSION)))
            row["shear"] = int(np.count_nonzero(sel & (b.mode == SHEAR)))
        else:
            row["broken"] = row["tension"] = row["shear"] = ""
        if fragments and top is not None and (mask is not None or row["intact_dump"] != ""):
            if mask is not None:
                pairs = top.bonds[mask]
            else:
                st = run.bonds_at(step)
                pairs = st.pairs
            idx = np.column_stack([top.index(pairs[:, 0]), top.index(pairs[:, 1])]) \
                if len(pairs) else np.empty((0, 2), np.int64)
            body = run.body_mask()
            lab = components(top.natoms, idx)
            if body is not None:
                lab = lab[body]
            row["fragments"] = int(len(np.unique(lab)))
        else:
            row["fragments"] = ""
        row["intact_thermo"] = ("" if th is None or step not in th else int(round(th[step])))
        rows.append(row)
    return rows


def disagreements(rows: list[dict]) -> list[tuple[int, dict]]:
    bad = []
    for r in rows:
        vals = {k: r[k] for k in ("intact_dump", "intact_breaks", "intact_thermo") if r[k] != ""}
        if len(set(vals.values())) > 1:
            bad.append((r["step"], vals))
    return bad


def describe(run: Run) -> list[str]:
    out = []
    if run.files.data:
        t = run.topology
        out.append(f"data file {run.files.data}: {t.natoms} atoms, {len(t.bonds)} bonds, "
                   f"timestep {t.timestep} (read with MDAnalysis)")
    if run.has_dumps:
        ix = run.atom_index
        f0 = ix.frames[0]
        out.append(f"atom dump {ix.label}: {len(ix)} frames, steps {ix.steps_text()}, "
                   f"{f0.count} atoms, columns {' '.join(f0.columns)}")
    if run.bond_dump is not None:
        ix = run.bond_dump.index
        out.append(f"bond dump {ix.label}: {len(ix)} frames, steps {ix.steps_text()}")
    if run.has_breaks:
        b = run.breaks
        out.append(f"breaks {b.label}: {len(b)} broken springs "
                   f"({int(np.sum(b.mode == TENSION))} tension, {int(np.sum(b.mode == SHEAR))} "
                   f"shear)" + (f", steps {int(b.step[0])} to {int(b.step[-1])}" if len(b) else ""))
    return out


def add_parser(sub, parents) -> None:
    p = sub.add_parser("summary", parents=parents, help="what the files hold; per-frame intact "
                       "springs, breaks, fragments (and the fix's thermo count)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--thermo-column", help="thermo column of the fix's intact count (default: "
                   "the f_ID[1] of fix mortar)")
    p.add_argument("--no-fragments", action="store_true", help="skip the fragment count")
    p.add_argument("--csv", metavar="FILE", help="write the table here instead of printing it")
    p.add_argument("--check", action="store_true", help="exit status 1 if the counts disagree")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    run = common.run_from_args(args)
    for line in describe(run):
        print(line)
    rows = frame_table(run, args.thermo_column, not args.no_fragments, args.progress)
    if args.csv:
        print(common.write_csv(args.csv, rows))
    else:
        keys = list(rows[0]) if rows else []
        print(" ".join(f"{k:>13}" for k in keys))
        for r in rows:
            print(" ".join(f"{str(r[k]):>13}" for k in keys))
    bad = disagreements(rows)
    if bad:
        for step, vals in bad[:10]:
            print(f"mortar_analysis summary: counts disagree at step {step}: {vals}",
                  file=sys.stderr)
        return 1 if args.check else 0
    if any(r["intact_thermo"] != "" for r in rows):
        print(f"intact-spring counts agree with the thermo column at all {len(rows)} frames")
    return 0
