"""Reference implementation, in numpy, of the two stock contact laws as the
two engines code them (2D, one pair of discs, optional floor), integrated
with the velocity Verlet of fix nve/sphere (disc inertia m R^2/2):

  lammps   : pair gran/hooke/history, fix wall/gran hooke/history
             (Debian LAMMPS 29 Sep 2021, GRANULAR/pair_gran_hooke_history.cpp)
  liggghts : pair gran model hooke/stiffness tangential history,
             surface model default (LIGGGHTS-PUBLIC 3.8.0,
             normal_model_hooke_stiffness.h, tangential_model_history.h,
             surface_model_default.h)

Same normal law in both: Fn = kn delta - m_eff gn vn. They differ by design in
  (1) the lever arm of the tangential force: LAMMPS R_i, LIGGGHTS R_i - delta/2
      (the contact point at the middle of the overlap), in the relative
      tangential velocity and in the torque;
  (2) the Coulomb cap with tangential damping: LAMMPS caps the total
      -(kt us + m_eff gt vt) at mu |Fn| and keeps the dashpot while sliding;
      LIGGGHTS compares kt |us| alone with mu |Fn|, drops the dashpot while
      sliding and adds it, uncapped, while sticking.
  (3) the tangential history after a separation: LAMMPS zeroes it as soon as
      the discs no longer overlap; LIGGGHTS 3.8.0 zeroes it only in
      surfacesClose(), which pair_gran_base.h calls for r < f radsum with the
      contact distance factor f = 1 unless a model asks for more, i.e. never:
      the old displacement is kept, and applied again at a new contact, for
      as the neighbour list is not rebuilt (neigh_gran.cpp carries a history
      over a rebuild only for pairs that overlap at that moment).
      The model reproduces this with LIGGGHTS's neighbour rules: a rebuild
      when some disc has moved more than skin/2 since the last one, pairs
      listed within radsum + skin.
With gt = 0, (2) vanishes; for a single collision (3) does not arise, and
the laws differ only by (1), of relative size delta/(2R).

LAMMPS 4Feb2025 (Debian 13) codes fix wall/gran hooke/history through its
GranularModel ("classic" model: hooke, linear_history_classic,
mass_velocity, GRANULAR/granular_model.cpp, gran_sub_mod_tangential.cpp),
whose tangential spring is scaled by the contact radius a = sqrt(delta R)
(contact_radius_flag = 1): Fs = -(kt a us + m gt vt), and a capped history is
set back with kt alone: us = -(Fs_capped + m gt vt)/kt.  Its pair
gran/hooke/history is the 29Sep2021 law.  MORTAR_LAMMPS_VERSION (YYYYMMDD,
set by the test environment) selects the wall law; 0 or unset = 29Sep2021.
"""
import os

import numpy as np

LAMMPS_VERSION = int(os.environ.get("MORTAR_LAMMPS_VERSION") or 0)
# fix wall/gran hooke/history with the contact-radius scaled tangential spring
WALL_CONTACT_RADIUS = LAMMPS_VERSION > 20210929


def simulate(model, atoms, c, dt, nsteps, every=1, floor=None, gravity=0.0, skin=None,
             wall_contact_radius=None, drop_separated=False):
    """atoms: list of dicts (x, y, r, m, vx, vy, wz); c: kn kt gn gt mu;
    floor: y of a horizontal wall; gravity: g along -y; skin: the neighbour
    skin of the engine run (needed for LIGGGHTS's history, (3) above);
    drop_separated: the pairs' history follows LAMMPS's rule (3) whatever the
    model (LIGGGHTS with fix mortar, which zeroes it).
    Returns {step: (x (n,2), v (n,2), w (n,))} every `every` steps."""
    # the LAMMPS wall law: None = the one of the LAMMPS under test
    wall_scaled = WALL_CONTACT_RADIUS if wall_contact_radius is None else wall_contact_radius
    n = len(atoms)
    x = np.array([[a["x"], a["y"]] for a in atoms], float)
    v = np.array([[a.get("vx", 0.0), a.get("vy", 0.0)] for a in atoms], float)
    w = np.array([a.get("wz", 0.0) for a in atoms], float)
    m = np.array([a["m"] for a in atoms], float)
    R = np.array([a["r"] for a in atoms], float)
    inertia = 0.5 * m * R * R
    shear = {}
    out = {}
    skin_ = 0.0 if skin is None else skin
    hold = {"x": x.copy(), "pairs": set()}

    def build():
        # neigh_gran.cpp: pairs within radsum + skin are listed; a history is
        # carried over only for a listed pair that overlaps at the rebuild
        hold["x"] = x.copy()
        pairs, overlapping = set(), set()
        for i in range(n):
            for j in range(i + 1, n):
                r = np.hypot(*(x[i] - x[j]))
                if r <= R[i] + R[j] + skin_:
                    pairs.add((i, j))
                if r < R[i] + R[j]:
                    overlapping.add((i, j))
        hold["pairs"] = pairs
        for key in list(shear):
            if key[0] != "w" and key not in overlapping:
                del shear[key]

    def maybe_rebuild():
        d = x - hold["x"]
        if np.max(np.sum(d * d, axis=1)) > 0.25 * skin_ * skin_:
            build()

    def forces(update):
        f = np.zeros((n, 2))
        t = np.zeros(n)
        for i in range(n):
            for j in range(i + 1, n):
                if skin is None or (i, j) in hold["pairs"]:
                    pair(i, j, f, t, update)
            if floor is not None:
                wall(i, f, t, update)
        if gravity:
            f[:, 1] -= m * gravity
        return f, t

    def tangential(key, meff, fn_total, vtr, en, update, kt, gt, mu, a=None):
        sh = shear.get(key, np.zeros(2))
        if update:
            sh = sh + vtr * dt
        sh = sh - (sh @ en) * en          # rotate into the tangent plane
        if model == "lammps" and a is not None:
            # LAMMPS 4Feb2025 wall: spring kt a, history reset with kt
            fs = -(kt * a * sh) - meff * gt * vtr
            fsm = np.hypot(*fs)
            cap = mu * abs(fn_total)
            if fsm > cap:
                if np.hypot(*sh) != 0.0:
                    fs = fs * (cap / fsm)
                    sh = -(fs + meff * gt * vtr) / kt
                else:
                    fs = np.zeros(2)
        elif model == "lammps":
            fs = -(kt * sh + meff * gt * vtr)
            fsm = np.hypot(*fs)
            cap = mu * abs(fn_total)
            if fsm > cap:
                if np.hypot(*sh) != 0.0:
                    sh = (cap / fsm) * (sh + meff * gt * vtr / kt) - meff * gt * vtr / kt
                    fs = fs * (cap / fsm)
                else:
                    fs = np.zeros(2)
        else:
            fs = -kt * sh
            fsm = kt * np.hypot(*sh)
            cap = mu * abs(fn_total)
            if fsm > cap:
                if np.hypot(*sh) != 0.0:
                    fs = fs * (cap / fsm)
                    sh = -fs / kt
                else:
                    fs = np.zeros(2)
            else:
                fs = fs - meff * gt * vtr
        if update or key in shear:
            shear[key] = sh
        return fs

    def pair(i, j, f, t, update):
        d = x[i] - x[j]
        r = np.hypot(*d)
        radsum = R[i] + R[j]
        if r >= radsum:
            if model == "lammps" or drop_separated:
                shear.pop((i, j), None)
            return
        en = d / r
        delta = radsum - r
        meff = m[i] * m[j] / (m[i] + m[j])
        vr = v[i] - v[j]
        vn = vr @ en
        vt = vr - vn * en
        if model == "lammps":
            ci, cj = R[i], R[j]
        else:
            ci, cj = R[i] - 0.5 * delta, R[j] - 0.5 * delta
        wr = (ci * w[i] + cj * w[j]) / r
        # v_t - (w x d) in 2D: (vt1 + d_y wr, vt2 - d_x wr)
        vtr = np.array([vt[0] + d[1] * wr, vt[1] - d[0] * wr])
        fn = c["kn"] * delta - meff * c["gn"] * vn
        fs = tangential((i, j), meff, fn, vtr, en, update, c["kt"], c["gt"], c["mu"])
        fi = fn * en + fs
        f[i] += fi
        f[j] -= fi
        tor = en[0] * fs[1] - en[1] * fs[0]
        t[i] -= ci * tor
        t[j] -= cj * tor

    def wall(i, f, t, update):
        d = np.array([0.0, x[i][1] - floor])
        r = abs(d[1])
        if r >= R[i]:
            shear.pop(("w", i), None)
            return
        en = d / r
        delta = R[i] - r
        meff = m[i]
        vr = v[i]
        vn = vr @ en
        vt = vr - vn * en
        ci = R[i] if model == "lammps" else R[i] - 0.5 * delta
        wr = ci * w[i] / r
        vtr = np.array([vt[0] + d[1] * wr, vt[1] - d[0] * wr])
        fn = c["kn"] * delta - meff * c["gn"] * vn
        a = np.sqrt(delta * R[i]) if (model == "lammps" and wall_scaled) else None
        fs = tangential(("w", i), meff, fn, vtr, en, update, c["kt"], c["gt"], c["mu"], a)
        f[i] += fn * en + fs
        t[i] -= ci * (en[0] * fs[1] - en[1] * fs[0])

    build()
    f, t = forces(False)
    out[0] = (x.copy(), v.copy(), w.copy())
    for step in range(1, nsteps + 1):
        v += 0.5 * dt * f / m[:, None]
        x += dt * v
        w += 0.5 * dt * t / inertia
        if skin is not None:
            maybe_rebuild()
        f, t = forces(True)
        v += 0.5 * dt * f / m[:, None]
        w += 0.5 * dt * t / inertia
        if step % every == 0:
            out[step] = (x.copy(), v.copy(), w.copy())
    return out
