"""Reference-data cases of bond_style mortar / fix mortar, in the style of
LAMMPS's unittest/force-styles: a YAML file per case holds the bond energy,
the bonds' virial, the per-atom forces and torques and fix mortar's global
vector of a stressed, partly broken disc patch at two states ("init": a
`run 0` after the loading, "run": after `run_steps` more steps), plus the
breaks and the final positions and velocities.

One description per case (CASES) writes every deck: the LAMMPS decks for
lmp-mortar and python3-lammps (read_data of a mortar_testlib lattice with
its bonds), their restart and data-file continuations, and the LIGGGHTS deck
(lgtest.Scene: create_atoms + fix_modify create_bonds). regenerate.py
rewrites the YAML from lmp-mortar at 1 rank; the tests compare every route
with it (README.md in this folder).
"""
import math
import re
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
for sub in ("lammps", "liggghts"):
    if str(HERE.parent / sub) not in sys.path:
        sys.path.insert(0, str(HERE.parent / sub))
import mortar_testlib as mt  # noqa: E402
import lgtest as lg  # noqa: E402

# ---------------------------------------------------------------------------
# the cases

# A hexagonal patch, spacing 1, discs of radius 0.42-0.48 (they never touch:
# no contacts, so both engines compute the same forces) and mass 1-1.2. The
# bottom row is held (fix move linear 0 0 0), the top row moves along x at
# `vtop` (simple shear); the rows between are integrated. vp/vs springs with
# damping, finite strengths: bonds break in tension and in shear during the
# loading, before the reference states.
#
# "shear-damped-off" is the same loading, then the bonds among atoms
# `turn_off` are turned off (delete_bonds ... multi: negative type, no force,
# history kept, counted in f_m[1] and f_m[6]) before the reference states.
# LAMMPS only: the LIGGGHTS adapter's bonds are not LAMMPS bonds.
SHEAR_DAMPED = dict(
    nx=7, ny=5, seed=11, radius=(0.42, 0.48), mass=(1.0, 1.2), cutoff=1.05,
    coeff="vp 30 vs 17 tension 1.5 cohesion 0.8 friction 0.3 damp 0.1",
    vtop=0.01, dt=0.002, skin=0.3, pre_steps=600, run_steps=100, turn_off="")
CASES = {
    "shear-damped": SHEAR_DAMPED,
    "shear-damped-off": dict(SHEAR_DAMPED, turn_off="17 18 24 25"),
}

# relative tolerances, per route (README.md: how they were measured)
EPSILON = {"same": 1e-13, "roundoff": 1e-8, "liggghts": 1e-8}


def yaml_path(name):
    return HERE / f"mortar-{name}.yaml"


def patch(case):
    """Positions (N,2), radii, masses, types (1 free, 2 bottom, 3 top),
    0-based bond pairs, box."""
    c = CASES[case] if isinstance(case, str) else case
    pos = mt.hex_lattice(c["nx"], c["ny"], 1.0)
    rng = np.random.default_rng(c["seed"])
    radius = rng.uniform(*c["radius"], len(pos))
    mass = rng.uniform(*c["mass"], len(pos))
    row = np.repeat(np.arange(c["ny"]), c["nx"])
    types = np.where(row == 0, 2, np.where(row == c["ny"] - 1, 3, 1))
    bonds = mt.neighbour_bonds(pos, c["cutoff"])
    box = ((-2.0, c["nx"] + 2.0), (-2.0, c["ny"] + 2.0), (-0.5, 0.5))
    return dict(pos=pos, radius=radius, mass=mass, types=types, bonds=bonds, box=box)


def coefficients(case):
    """(Ft, c, mu) of the case's bond_coeff (inf when not given)."""
    words = CASES[case]["coeff"].split()
    kv = dict(zip(words[::2], words[1::2]))
    return (float(kv.get("tension", "inf")), float(kv.get("cohesion", "inf")),
            float(kv.get("friction", "0")))


# ---------------------------------------------------------------------------
# LAMMPS decks (lmp-mortar, python3-lammps)

OUT_COLUMNS = "id x y vx vy omegaz fx fy tqz"


def lammps_files(case):
    p = patch(case)
    return {"patch.data": mt.lattice_data(p["pos"], p["radius"], p["mass"], p["bonds"], p["box"],
                                          types=p["types"], atom_types=3,
                                          extra_bonds_per_atom=2)}


def lammps_styles(case):
    c = CASES[case]
    return f"""pair_style      zero 1.0
pair_coeff      * *
special_bonds   lj 1 1 1
bond_style      mortar
bond_coeff      1 {c['coeff']}
neighbor        {c['skin']!r} bin
neigh_modify    delay 0 every 1 check yes
"""


def lammps_motion(case, fix="m"):
    """Integration, loading and output; the same after read_restart (fix move
    resumes from its restart state) and after read_data (fix move starts
    again at the present positions: the same motion, linear in time)."""
    c = CASES[case]
    return f"""group           free type 1
group           bottom type 2
group           top type 3
fix             nve free nve/sphere disc
fix             e2d all enforce2d
fix             bot bottom move linear 0 0 0
fix             top top move linear {c['vtop']!r} 0 0
timestep        {c['dt']!r}
compute         pb all pressure NULL bond
thermo_style    custom step ebond c_pb[1] c_pb[2] c_pb[3] c_pb[4] c_pb[5] c_pb[6] &
                f_{fix}[1] f_{fix}[2] f_{fix}[3] f_{fix}[4] f_{fix}[5] f_{fix}[6]
thermo_modify   norm no format float %.17g
thermo          100
"""


def lammps_loading(case, fix_options="log breaks.log data yes", extra=""):
    """The deck up to the loaded state (before the reference states),
    bonds turned off if the case says so; extra goes before its run command.
    (`data yes`: a write_data keeps the bonds' history.)"""
    c = CASES[case]
    return (mt.header() + "read_data       patch.data\n" + lammps_styles(case) +
            f"fix             m all mortar {fix_options}\n" + lammps_motion(case) + extra +
            f"run             {c['pre_steps']}\n" + turn_off_commands(case))


def turn_off_commands(case):
    """delete_bonds ... multi of the case's turn_off atoms. Stock LAMMPS
    writes turned-off bonds with their positive type to restart and data
    files (AtomVecBond::pack_restart_pre, AtomVec::pack_bond), so they come
    back on after read_restart / read_data and the continuation decks turn
    them off again (their r0 and us are kept, as for every bond)."""
    ids = CASES[case]["turn_off"]
    return f"group           off id {ids}\ndelete_bonds    off multi\n" if ids else ""


def reference_commands(case, dump=True):
    """`run 0` (state init), `run run_steps` (state run); with dump, each
    state's per-atom values go to init.dump / run.dump."""
    def out(tag):
        return (f"write_dump      all custom {tag}.dump {OUT_COLUMNS} "
                "modify format float %.17g sort id\n") if dump else ""
    return ("run             0\n" + out("init") +
            f"run             {CASES[case]['run_steps']}\n" + out("run"))


def restart_deck(case):
    """Continue from p.restart in a new process. The fixes come before any
    delete_bonds: that command calls lmp->init(), after which LAMMPS drops
    the restart state of fixes not yet defined (fix move would start afresh)."""
    return ("read_restart    p.restart\ncomm_modify     vel yes\n" +
            "neighbor        {skin!r} bin\nneigh_modify    delay 0 every 1 check yes\n".format(
                skin=CASES[case]["skin"]) +
            "fix             m all mortar log breaks.log\n" + lammps_motion(case) +
            turn_off_commands(case) + reference_commands(case))


def data_deck(case):
    """Read p.data (write_data with the MortarHistory section) into a fresh
    box of the same size."""
    (xlo, xhi), (ylo, yhi), (zlo, zhi) = patch(case)["box"]
    return (mt.header() +
            f"region          box block {xlo!r} {xhi!r} {ylo!r} {yhi!r} {zlo!r} {zhi!r}\n"
            "create_box      3 box bond/types 1 extra/bond/per/atom 8\n" + lammps_styles(case) +
            "fix             m all mortar log breaks.log\n"
            "read_data       p.data add append fix m NULL MortarHistory\n" +
            turn_off_commands(case) + lammps_motion(case) + reference_commands(case))


# ---------------------------------------------------------------------------
# the LIGGGHTS deck: the same patch, bonds by fix_modify create_bonds

def liggghts_scene(case):
    c = CASES[case]
    p = patch(case)
    atoms = [dict(id=k + 1, type=int(p["types"][k]), x=float(x), y=float(y),
                  r=float(p["radius"][k]), m=float(p["mass"][k]))
             for k, (x, y) in enumerate(p["pos"])]
    (xlo, xhi), (ylo, yhi), _ = p["box"]
    motion = ("fix bot t2 move linear 0 0 0\n"
              f"fix top t3 move linear {c['vtop']!r} 0 0\n")
    return lg.Scene(atoms, ((xlo, ylo), (xhi, yhi)), c["dt"], contact=None, units="lj",
                    ntypes=3, coeffs={1: c["coeff"]}, bonds=[("all", "all", 1, 0.0, c["cutoff"])],
                    mortar_fix="log breaks.log", skin=c["skin"], integrate="t1",
                    extra_liggghts=motion)


LIGGGHTS_THERMO = """compute         tt all temp
compute         pb all pressure tt fix
thermo_style    custom step f_m c_pb[1] c_pb[2] c_pb[3] c_pb[4] c_pb[5] c_pb[6] &
                f_m[1] f_m[2] f_m[3] f_m[4] f_m[5]
thermo_modify   norm no format float %.17g
thermo          100
"""


def liggghts_reference_commands(case):
    return reference_commands(case).replace(
        "modify format float %.17g sort id", 'modify format "%d' + " %.17g" * 8 + '" sort id')


def liggghts_deck(case, tail=None):
    """The whole case (tail None) or the loading followed by `tail`."""
    c = CASES[case]
    text = f"run {c['pre_steps']}\n" + (liggghts_reference_commands(case) if tail is None
                                        else tail)
    return lg.liggghts_deck(liggghts_scene(case), text, thermo_text=LIGGGHTS_THERMO)


def liggghts_restart_deck(case):
    """Continue from p.restart in a new LIGGGHTS: the contact properties,
    pair style and neighbour settings of liggghts_deck again (LIGGGHTS does
    not store them), fix mortar with the same ID (bonds and coefficients
    come from the restart), the same integration and motion."""
    c = CASES[case]
    again = [ln for ln in liggghts_deck(case).splitlines()
             if ln.startswith(("fix p", "pair_style", "pair_coeff", "neighbor", "neigh_modify"))]
    scene = liggghts_scene(case)
    return ("units lj\ndimension 2\natom_style sphere\natom_modify map array\nnewton off\n"
            "communicate single vel yes\nread_restart p.restart\n" + "\n".join(again) + "\n" +
            "fix m all mortar bondtypes 1 log breaks.log\n"
            f"fix nve {scene.integrate} nve/sphere\nfix e2d all enforce2d\n" +
            scene.extra_liggghts + f"timestep {c['dt']!r}\n" + LIGGGHTS_THERMO +
            liggghts_reference_commands(case))


# ---------------------------------------------------------------------------
# results of a run: the state dict the YAML holds

GLOBAL_KEYS = ("energy", "stress", "global_vector")


def state_from_outputs(workdir, run, engine="lammps", breaks_offset=0):
    """{'init': {...}, 'run': {...}, 'breaks': [...]} from the last two thermo
    blocks (run 0, run N), init.dump/run.dump and breaks.log of workdir.
    engine 'liggghts': energy from f_m, global vector of 5 values."""
    workdir = Path(workdir)
    blocks = [arr for _, arr in mt.thermo_tables(run.log or run.stdout)]
    out = {}
    for tag, block in (("init", blocks[-2]), ("run", blocks[-1])):
        row = block[-1]
        d = mt.dump_by_id(workdir / f"{tag}.dump")
        out[tag] = dict(step=int(row[0]), energy=float(row[1]), stress=[float(v) for v in row[2:8]],
                        global_vector=[float(v) for v in row[8:]],
                        forces=np.column_stack([d["id"], d["fx"], d["fy"]]),
                        torques=np.column_stack([d["id"], d["tqz"]]),
                        pos=np.column_stack([d["id"], d["x"], d["y"]]),
                        vel=np.column_stack([d["id"], d["vx"], d["vy"], d["omegaz"]]))
    out["breaks"] = [(b["step"] + breaks_offset, b["id1"], b["id2"], b["mode"])
                     for b in mt.parse_breaklog(workdir / "breaks.log")]
    return out


SAVE = "write_restart   p.restart\nwrite_data      p.data\n"


def run_lammps_reference(case, workdir, np_=1, save=False):
    """The whole case through lmp-mortar in one process; with save, the
    loaded state also goes to p.restart and p.data (written between the
    loading and `run 0`, which they must not disturb)."""
    run = mt.run_lammps(lammps_loading(case) + (SAVE if save else "") + reference_commands(case),
                        workdir, np_=np_, files=lammps_files(case))
    return state_from_outputs(workdir, run)


def python_state(lmp, step):
    """The reference quantities through python3-lammps's library interface:
    per-atom arrays by gather_atoms (ordered by ID on any number of ranks),
    the bond energy (thermo keyword ebond), the bonds' virial (compute pb),
    fix mortar's global vector (extract_fix)."""
    from lammps import LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR
    n = lmp.get_natoms()
    ids = np.arange(1, n + 1, dtype=float)[:, None]

    def gather(name):
        return np.ctypeslib.as_array(lmp.gather_atoms(name, 1, 3)).reshape(n, 3).copy()

    f, t, x, v, w = (gather(k) for k in ("f", "torque", "x", "v", "omega"))
    assert lmp.extract_global("ntimestep") == step
    return dict(step=step, energy=lmp.get_thermo("ebond"),
                stress=list(lmp.numpy.extract_compute("pb", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR)),
                global_vector=[lmp.extract_fix("m", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, k)
                               for k in range(6)],
                forces=np.hstack([ids, f[:, :2]]), torques=np.hstack([ids, t[:, 2:]]),
                pos=np.hstack([ids, x[:, :2]]), vel=np.hstack([ids, v[:, :2], w[:, 2:]]))


def run_python_reference(case, workdir, finalize=False):
    """The whole case through python3-lammps: lammps() + mortar_register()
    of libmortar.so, the deck by commands_string. On more than one MPI rank
    every rank calls this; rank 0 gets the state, the others None. finalize
    ends MPI too (a script under mpirun; not in a process that makes
    another lammps() afterwards)."""
    import ctypes
    import os
    from lammps import lammps
    c = CASES[case]
    workdir = Path(workdir)
    cwd = os.getcwd()
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lib = ctypes.CDLL(str(mt.LIB))
    lib.mortar_register.argtypes = [ctypes.c_void_p]
    lib.mortar_register(lmp.lmp)
    rank = lmp.extract_setting("world_rank")
    try:
        if rank == 0:       # read_data reads on rank 0 only
            for name, text in lammps_files(case).items():
                (workdir / name).write_text(text)
        os.chdir(workdir)
        lmp.commands_string(lammps_loading(case))
        lmp.command("run 0")
        state = {"init": python_state(lmp, c["pre_steps"])}
        lmp.command(f"run {c['run_steps']}")
        state["run"] = python_state(lmp, c["pre_steps"] + c["run_steps"])
        state["nprocs"] = lmp.extract_setting("world_size")
    finally:
        if finalize:
            lmp.finalize()
        else:
            lmp.close()     # closes the breakage log
        os.chdir(cwd)
    if rank != 0:
        return None
    state["breaks"] = [(b["step"], b["id1"], b["id2"], b["mode"])
                       for b in mt.parse_breaklog(workdir / "breaks.log")]
    return state


# ---------------------------------------------------------------------------
# YAML: the force-styles layout, plus torques, the fix's global vector,
# breaks, final positions and velocities

def _block(rows, fmt):
    return "! |2\n" + "".join("  " + fmt(r) + "\n" for r in rows)


def _floats(vals):
    return " ".join(f"{v: .16e}" for v in vals)


def _per_atom(arr):
    return _block(arr, lambda r: f"{int(r[0]):3d} " + _floats(r[1:]))


def write_yaml(case, state, path, lammps_version, date):
    """Write the reference; False (and the file untouched) when only the
    date would change."""
    c = CASES[case]
    p = patch(case)
    lines = ["---", f"lammps_version: {lammps_version}", f"date_generated: {date}",
             f"epsilon: {EPSILON['same']:.1e}",
             f"epsilon_roundoff: {EPSILON['roundoff']:.1e}",
             f"epsilon_liggghts: {EPSILON['liggghts']:.1e}",
             "prerequisites: ! |\n  atom hybrid sphere bond\n  bond mortar\n  fix mortar",
             'pre_commands: ! ""', 'post_commands: ! ""',
             f"input_file: refcase.py {case}",
             "case: ! |\n" + "".join(f"  {k} {v}\n" for k, v in
                                     sorted(case_parameters_text(case).items())).rstrip("\n"),
             f"natoms: {len(p['pos'])}", f"nbonds: {len(p['bonds'])}",
             "bond_style: mortar", f"bond_coeff: ! |\n  1 {c['coeff']}",
             f"init_step: {state['init']['step']}", f"run_step: {state['run']['step']}",
             "breaks: " + (_block(state["breaks"], lambda b: f"{b[0]} {b[1]} {b[2]} {b[3]}")
                           .rstrip("\n"))]
    for tag in ("init", "run"):
        s = state[tag]
        lines += [f"{tag}_energy: {s['energy']!r}",
                  f"{tag}_stress: ! |-\n  {_floats(s['stress'])}",
                  f"{tag}_global_vector: ! |-\n  {_floats(s['global_vector'])}",
                  f"{tag}_forces: " + _per_atom(s["forces"]).rstrip("\n"),
                  f"{tag}_torques: " + _per_atom(s["torques"]).rstrip("\n")]
    lines += ["run_pos: " + _per_atom(state["run"]["pos"]).rstrip("\n"),
              "run_vel: " + _per_atom(state["run"]["vel"]).rstrip("\n"), "..."]
    text = "\n".join(lines) + "\n"
    old = Path(path).read_text() if Path(path).exists() else ""
    undated = re.compile(r"^date_generated: .*$", re.M)
    if undated.sub("", old) == undated.sub("", text):
        return False        # the same data: keep the file and its date
    Path(path).write_text(text)
    return True


def _array(text):
    return np.array([[float(v) for v in ln.split()] for ln in text.strip().splitlines()])


def read_yaml(path):
    """The reference as the state dict of state_from_outputs (plus the header keys)."""
    import yaml
    y = yaml.safe_load(Path(path).read_text())
    ref = dict(y)
    for key in ("epsilon", "epsilon_roundoff", "epsilon_liggghts"):
        ref[key] = float(y[key])
    ref["case_parameters"] = {ln.split(None, 1)[0]: ln.split(None, 1)[1]
                              for ln in y["case"].strip().splitlines()}
    ref["breaks"] = [(int(t[0]), int(t[1]), int(t[2]), t[3])
                     for t in (ln.split() for ln in y["breaks"].strip().splitlines())]
    for tag in ("init", "run"):
        ref[tag] = dict(step=y[f"{tag}_step"], energy=float(y[f"{tag}_energy"]),
                        stress=[float(v) for v in y[f"{tag}_stress"].split()],
                        global_vector=[float(v) for v in y[f"{tag}_global_vector"].split()],
                        forces=_array(y[f"{tag}_forces"]), torques=_array(y[f"{tag}_torques"]))
    ref["run"]["pos"] = _array(y["run_pos"])
    ref["run"]["vel"] = _array(y["run_vel"])
    return ref


def case_parameters_text(case):
    """The case's parameters as read_yaml gives them back (strings)."""
    return {k: str(v) if str(v) else "none" for k, v in CASES[case].items()}


# ---------------------------------------------------------------------------
# comparison

FLOOR = 1e-2     # values below FLOOR x the largest |value| of their quantity
                 # are compared relative to that level (nearly cancelled sums)


def rel_errors(got, ref):
    """force-styles' relative error |a-b|/min(|a|,|b|), with the divisor kept
    at or above FLOOR x max|ref| of the quantity (0 for an all-zero one:
    then the absolute difference)."""
    got = np.asarray(got, float)
    ref = np.asarray(ref, float)
    assert got.shape == ref.shape, (got.shape, ref.shape)
    floor = FLOOR * np.max(np.abs(ref)) if ref.size else 0.0
    div = np.maximum(np.minimum(np.abs(got), np.abs(ref)), floor)
    diff = np.abs(got - ref)
    return np.where(div > 0, diff / np.where(div > 0, div, 1.0), diff)


def compare(got, ref, eps, what, tags=("init", "run"), vector_len=None, extra=("pos", "vel")):
    """Assert got (a state dict) equals ref within eps (None: no assertion);
    return {quantity: max error}.
    Per-atom arrays are matched by atom ID. vector_len limits the global vector
    (LIGGGHTS has 5 entries); its counts (entries 1-4, 6) must be equal."""
    errors = {}
    failures = []
    for tag in tags:
        g, r = got[tag], ref[tag]
        keys = ["energy", "stress", "global_vector", "forces", "torques"] + \
            [k for k in extra if k in r]
        for key in keys:
            gv, rv = g[key], r[key]
            if key == "global_vector":
                n = vector_len or len(rv)
                gv, rv = np.asarray(gv[:n]), np.asarray(rv[:n])
                counts = [k for k in range(n) if k != 4]
                if not np.array_equal(gv[counts], rv[counts]):
                    failures.append(f"{what} {tag} f_m counts {gv[counts]} != {rv[counts]}")
                gv, rv = gv[4:5], rv[4:5]
            elif key in ("forces", "torques", "pos", "vel"):
                gv, rv = np.asarray(gv), np.asarray(rv)
                if not np.array_equal(gv[:, 0], rv[:, 0]):
                    failures.append(f"{what} {tag} {key}: atom IDs differ")
                    continue
                gv, rv = gv[:, 1:], rv[:, 1:]
            err = rel_errors(gv, rv)
            errors[f"{tag}_{key}"] = float(np.max(err)) if err.size else 0.0
            if eps is not None and errors[f"{tag}_{key}"] > eps:
                k = np.unravel_index(np.argmax(err), np.shape(err))
                failures.append(f"{what} {tag}_{key}: error {errors[f'{tag}_{key}']:.3e} > "
                                f"{eps:g} at {k}: {np.asarray(gv)[k]!r} vs {np.asarray(rv)[k]!r}")
    assert not failures, "\n".join(failures)
    return errors


def break_margins(case, bonds_dump):
    """Smallest relative distance to failure of the intact bonds over the
    snapshots of a `f_m_bonds` dump (columns id1 id2 fn fs): min over bonds
    of (threshold - force)/threshold for tension and shear (seed eq. 4)."""
    ft, coh, mu = coefficients(case)
    margin = math.inf
    for snap in mt.parse_dump(bonds_dump):
        fn, fs = snap["data"][:, 2], snap["data"][:, 3]
        if math.isfinite(ft):
            margin = min(margin, float(np.min((ft - fn) / ft)))
        thr = coh + mu * np.maximum(0.0, -fn)
        margin = min(margin, float(np.min((thr - np.abs(fs)) / thr)))
    return margin


def break_exceedances(case, breaks_log):
    """Relative amount by which each break's force passed its threshold."""
    ft, coh, mu = coefficients(case)
    out = []
    for b in mt.parse_breaklog(breaks_log):
        if b["mode"] == "tension":
            out.append((b["fn"] - ft) / ft)
        else:
            thr = coh + mu * max(0.0, -b["fn"])
            out.append((abs(b["fs"]) - thr) / thr)
    return out


def lammps_version(run_text):
    m = re.search(r"LAMMPS \((.*?)\)", run_text)
    return m.group(1) if m else "unknown"
