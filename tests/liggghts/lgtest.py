"""Helpers of the LIGGGHTS tests: run liggghts-mortar and lmp-mortar on decks
written from one scene description, parse their logs and dumps.

Environment (set by tests/CMakeLists.txt; defaults for a manual run):
  MORTAR_LIGGGHTS  path of liggghts-mortar  (default <root>/build/liggghts-mortar)
  MORTAR_LMP       path of lmp-mortar       (default <root>/build/lmp-mortar)
  MORTAR_ROOT      repository root          (default: two levels above this file)

The same scene (discs with positions, radii, masses, velocities; contact
constants; gravity; a floor; bonds) is written as a LAMMPS deck (pair
gran/hooke/history, fix wall/gran hooke/history, bond_style mortar +
create_bonds) and as a LIGGGHTS deck (pair gran model hooke/stiffness
tangential history, fix wall/gran ... primitive, fix mortar + fix_modify),
with the constants mapped to the same physics (docs/liggghts.md).
"""
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "lammps"))
import mortar_testlib as mt  # noqa: E402  (run, parse and error helpers, one copy)

ROOT = mt.ROOT
LIG = Path(os.environ.get("MORTAR_LIGGGHTS", ROOT / "build" / "liggghts-mortar"))
LMP = mt.LMP

EngineError = mt.LammpsError
parse_breaklog = mt.parse_breaklog
table = mt.table
rel = mt.rel


def run(engine, deck, workdir, np_=1, files=None, name="in.deck", check=True, timeout=600,
        variables=None, logname="log.txt", input_path=None):
    """Run `deck` (text, written to workdir/name) or `input_path` (an existing
    deck) with engine 'liggghts' or 'lammps' in workdir; mpirun for np_ > 1.
    The result also has `blocks`: the thermo blocks as 2D arrays, columns in
    thermo_style order."""
    r = mt.run_lammps(deck, workdir, np_=np_, files=files, name=name, check=check,
                      timeout=timeout, variables=variables, logname=logname,
                      binary=LIG if engine == "liggghts" else LMP, input_path=input_path)
    r.blocks = [arr for _, arr in mt.thermo_tables(r.log or r.stdout)]
    return r


def expect_error(engine, deck, workdir, np_=1, files=None, timeout=120):
    """Run a deck that must stop with an ERROR; return the ERROR line."""
    r = run(engine, deck, workdir, np_=np_, files=files, check=False, timeout=timeout)
    text = r.stdout + "\n" + r.log + "\n" + r.stderr
    msg = mt.error_message(text)
    if msg is None:
        raise AssertionError(f"deck did not stop with an ERROR (rc={r.returncode}); tail:\n"
                             f"{mt._tail(text)}")
    return msg


def parse_dump(path):
    """Dump custom/local file: list of (step, columns, 2D array)."""
    return [(s["step"], s["columns"], s["data"]) for s in mt.parse_dump(path)]


def dump_frames(path, key="id"):
    """{step: {column: array sorted by `key`}} of a dump file."""
    out = {}
    for step, cols, data in parse_dump(path):
        if len(cols) == 0:
            out[step] = {}
            continue
        d = {c: data[:, k] for k, c in enumerate(cols)}
        if key in d:
            order = np.argsort(d[key], kind="stable")
            d = {c: v[order] for c, v in d.items()}
        out[step] = d
    return out


# ---------------------------------------------------------------------------
# scenes


class Scene:
    """Discs in the xy-plane and what acts on them.

    atoms: list of dicts id, type, x, y, r, m, vx, vy, wz
    contact: dict kn kt gn gt mu (gt = tangential damping in 1/time; the
      force is -m_eff gt v_t in both engines while sticking), or None
    floor: y of a horizontal wall (fix wall/gran), or None
    bonds: list of create requests (g1, g2, type, rmin, rmax) on groups
      'all' or 'tN' (atoms of type N); coeffs: {type: 'kn .. ks .. ...'}
    integrate: the group fix nve/sphere integrates (e.g. 't1' when the atoms
      of other types are driven by fix move in extra_lammps/extra_liggghts)
    """

    def __init__(self, atoms, box, dt, contact=None, gravity=0.0, floor=None, skin=None,
                 coeffs=None, bonds=(), units="si", ntypes=1, mortar_fix="", newton="off",
                 boundary="f f p",
                 extra_lammps="", extra_liggghts="", disc=True, integrate="all"):
        self.atoms = atoms
        self.box = box
        self.dt = dt
        self.contact = contact
        self.gravity = gravity
        self.floor = floor
        rmax = max(a["r"] for a in atoms)
        self.skin = skin if skin is not None else 0.2 * rmax
        self.coeffs = coeffs or {}
        self.bonds = list(bonds)
        self.units = units
        self.ntypes = ntypes
        self.mortar_fix = mortar_fix
        self.newton = newton          # LAMMPS only (on when there are bonds)
        self.boundary = boundary
        self.extra_lammps = extra_lammps
        self.extra_liggghts = extra_liggghts
        self.disc = disc
        self.integrate = integrate    # group integrated by fix nve/sphere (others: fix move)


def _atoms_lines(scene, engine, create=True):
    out = []
    for a in scene.atoms if create else ():
        out.append(f"create_atoms {a['type']} single {float(a['x'])!r} {float(a['y'])!r} 0.0 units box")
    for a in scene.atoms:
        w = a.get("wz", 0.0)
        rot = f"omega 0.0 0.0 {float(w)!r}" if engine == "lammps" else f"omegaz {float(w)!r}"
        out.append(f"set atom {a['id']} diameter {float(2 * a['r'])!r} mass {float(a['m'])!r} "
                   f"vx {float(a.get('vx', 0.0))!r} vy {float(a.get('vy', 0.0))!r} {rot}")
    return "\n".join(out)


def _groups(scene):
    return "\n".join(f"group t{t} type {t}" for t in range(1, scene.ntypes + 1))


def lammps_deck(scene, run_text, dump_every=None, dump_cols="id x y vx vy omegaz fx fy tqz",
                thermo_text="", data_file=None):
    """LAMMPS deck of the scene; with data_file the atoms and bonds come
    from that data file (read_data) instead of create_atoms/create_bonds."""
    lo, hi = scene.box
    c = scene.contact
    # LAMMPS: bond_style mortar requires newton_bond on
    newton = "on" if scene.coeffs else scene.newton
    lines = [f"units {scene.units}", "dimension 2", "atom_style hybrid sphere bond",
             "atom_modify map array", f"boundary {scene.boundary}", f"newton {newton}",
             "comm_modify vel yes"]
    if data_file:
        lines += [f"read_data {data_file} extra/special/per/atom 12",
                  _atoms_lines(scene, "lammps", create=False), _groups(scene)]
    else:
        lines += [f"region box block {float(lo[0])!r} {float(hi[0])!r} {float(lo[1])!r} {float(hi[1])!r} -0.5 0.5 units box",
                  f"create_box {scene.ntypes} box bond/types {max(1, len(scene.coeffs))} "
                  f"extra/bond/per/atom 8 extra/special/per/atom 12",
                  _atoms_lines(scene, "lammps"), _groups(scene)]
    if c is not None:
        lines.append(f"pair_style gran/hooke/history {float(c['kn'])!r} {float(c['kt'])!r} {float(c['gn'])!r} "
                     f"{float(c['gt'] if c['gt'] > 0 else 0.0)!r} {float(c['mu'])!r} {1 if c['gt'] > 0 else 0}")
        lines.append("pair_coeff * *")
    else:
        lines.append("pair_style zero 1.0\npair_coeff * *")
    lines.append(f"neighbor {float(scene.skin)!r} bin\nneigh_modify delay 0 every 1 check yes")
    if scene.coeffs:
        lines.append("bond_style mortar")
        for t, text in sorted(scene.coeffs.items()):
            lines.append(f"bond_coeff {t} {text}")
        lines.append("special_bonds lj/coul 0 1 1")
        for (g1, g2, t, rmin, rmax) in ([] if data_file else scene.bonds):
            lines.append(f"create_bonds many {g1} {g2} {t} {float(rmin)!r} {float(rmax)!r}")
        lines.append("special_bonds lj/coul 1 1 1")
        lines.append(f"fix m all mortar {scene.mortar_fix}")
    lines.append(f"fix nve {scene.integrate} nve/sphere" + (" disc" if scene.disc else ""))
    lines.append("fix e2d all enforce2d")
    if scene.gravity:
        lines.append(f"fix grav all gravity {float(scene.gravity)!r} vector 0 -1 0")
    if scene.floor is not None and c is not None:
        lines.append(f"fix floor all wall/gran hooke/history {float(c['kn'])!r} {float(c['kt'])!r} {float(c['gn'])!r} "
                     f"{float(c['gt'] if c['gt'] > 0 else 0.0)!r} {float(c['mu'])!r} "
                     f"{1 if c['gt'] > 0 else 0} yplane {float(scene.floor)!r} NULL")
    lines.append(f"timestep {float(scene.dt)!r}")
    lines.append(scene.extra_lammps)
    if dump_every:
        lines.append(f"dump d all custom {dump_every} atoms.dump {dump_cols}")
        lines.append("dump_modify d format float %.17g sort id")
    lines.append(thermo_text)
    lines.append(run_text)
    return "\n".join(lines) + "\n"


def liggghts_deck(scene, run_text, dump_every=None, dump_cols="id x y vx vy omegaz fx fy tqz",
                  thermo_text="", data_file=None):
    """LIGGGHTS deck of the scene; with data_file the atoms and bonds come
    from that (LAMMPS hybrid sphere bond) data file, read as atom_style
    hybrid sphere molecular, and fix mortar takes the bonds over."""
    lo, hi = scene.box
    c = scene.contact
    n = scene.ntypes

    def matrix(value):
        return " ".join([repr(float(value))] * (n * n))

    # LIGGGHTS: pair gran with history requires newton pair off
    style = "hybrid sphere molecular" if data_file else "sphere"
    lines = [f"units {scene.units}", "dimension 2", f"atom_style {style}",
             "atom_modify map array", f"boundary {scene.boundary}", "newton off",
             "communicate single vel yes"]
    if data_file:
        lines += [f"read_data {data_file}", "special_bonds lj 1 1 1",
                  _atoms_lines(scene, "liggghts", create=False), _groups(scene)]
    else:
        lines += [f"region box block {float(lo[0])!r} {float(hi[0])!r} {float(lo[1])!r} {float(hi[1])!r} -0.5 0.5 units box",
                  f"create_box {n} box", _atoms_lines(scene, "liggghts"), _groups(scene)]
    cc = c if c is not None else dict(kn=0.0, kt=0.0, gn=0.0, gt=0.0, mu=0.0)
    lines += [f"fix p1 all property/global kn peratomtypepair {n} {matrix(cc['kn'])}",
              f"fix p2 all property/global kt peratomtypepair {n} {matrix(cc['kt'])}",
              f"fix p3 all property/global gamman peratomtypepair {n} {matrix(cc['gn'])}",
              f"fix p4 all property/global gammat peratomtypepair {n} {matrix(cc['gt'])}",
              f"fix p5 all property/global coefficientFriction peratomtypepair {n} "
              f"{matrix(cc['mu'])}"]
    tdamp = "" if cc["gt"] > 0 else " tangential_damping off"
    lines.append(f"pair_style gran model hooke/stiffness tangential history{tdamp}")
    lines.append("pair_coeff * *")
    lines.append(f"neighbor {float(scene.skin)!r} bin\nneigh_modify delay 0 every 1 check yes")
    if scene.coeffs:
        lines.append(f"fix m all mortar bondtypes {max(scene.coeffs)} {scene.mortar_fix}")
        for t, text in sorted(scene.coeffs.items()):
            lines.append(f"fix_modify m bond_coeff {t} {text}")
        for (g1, g2, t, rmin, rmax) in ([] if data_file else scene.bonds):
            lines.append(f"fix_modify m create_bonds many {g1} {g2} {t} {float(rmin)!r} {float(rmax)!r}")
    lines.append(f"fix nve {scene.integrate} nve/sphere")
    lines.append("fix e2d all enforce2d")
    if scene.gravity:
        lines.append(f"fix grav all gravity {float(scene.gravity)!r} vector 0 -1 0")
    if scene.floor is not None and c is not None:
        lines.append(f"fix floor all wall/gran model hooke/stiffness tangential history "
                     f"primitive type 1 yplane {float(scene.floor)!r}{tdamp}")
    lines.append(f"timestep {float(scene.dt)!r}")
    lines.append(scene.extra_liggghts)
    if dump_every:
        ncol = len(dump_cols.split())
        fmt = " ".join(["%d"] + ["%.17g"] * (ncol - 1))
        lines.append(f"dump d all custom {dump_every} atoms.dump {dump_cols}")
        lines.append(f'dump_modify d format "{fmt}" sort id')
    lines.append(thermo_text)
    lines.append(run_text)
    return "\n".join(lines) + "\n"


def hex_patch(nx, ny, spacing, origin=(0.0, 0.0)):
    """Hexagonal patch as a list of (x, y) floats (mortar_testlib.hex_lattice)."""
    return [(float(x), float(y)) for x, y in mt.hex_lattice(nx, ny, spacing, origin)]
