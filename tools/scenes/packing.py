"""Dense disc packings in 2D.

``random_packing`` builds a dense random polydisperse packing in a periodic
rectangular box by *jamming*: discs drawn from a grading are placed at random
(uniform, numpy Generator seeded by the user: deterministic) at an area
fraction just above jamming, the harmonic overlap energy
sum 1/2 (overlap)^2 is minimised with FIRE (Bitzek et al., PRL 97, 170201,
2006) until the forces balance, and all radii are then scaled by the one
factor that removes the largest remaining overlap.  The result has *no
overlap at all* (every gap >= 0, the tightest pair touching) and a packing
fraction close to random close packing of the grading (about 0.82-0.85 for
gravel-like gradings in 2D); it is reported by ``Packing.phi``.

Discs can be *pinned* (a steel bar, say): they take part in the overlap
energy but do not move, so the random discs jam around them.

``hex_packing`` is the regular option: a triangular lattice of spacing a,
diameters drawn from the grading and clipped to at most a (so no overlap).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree


@dataclass
class Packing:
    x: np.ndarray            # (N, 2) centres [m]
    r: np.ndarray            # (N,) radii [m]
    box: tuple               # (xlo, xhi, ylo, yhi) of the periodic box [m]
    pinned: np.ndarray       # (N,) bool
    tag: np.ndarray          # (N,) int: 0 random, >0 user tag of pinned discs
    info: dict = field(default_factory=dict)

    @property
    def phi(self):
        xlo, xhi, ylo, yhi = self.box
        return float(np.sum(math.pi * self.r ** 2) / ((xhi - xlo) * (yhi - ylo)))


def _pairs(tree, cut):
    p = tree.query_pairs(cut, output_type="ndarray")
    if len(p) == 0:
        return np.zeros((0, 2), dtype=np.int64)
    p = np.sort(p, axis=1)
    return p[np.lexsort((p[:, 1], p[:, 0]))]


def min_image(d, L):
    """Closest periodic image of separations d in a box of edges L, in
    float64 and bit-for-bit reproducible (the packings are): not MDAnalysis's
    minimize_vectors, which keeps the box in float32."""
    return d - L * np.round(d / L)


def _forces(x, r, pairs, L):
    i, j = pairs[:, 0], pairs[:, 1]
    d = min_image(x[j] - x[i], L)
    dist = np.sqrt(np.einsum("ij,ij->i", d, d))
    ov = r[i] + r[j] - dist
    m = ov > 0
    f = np.zeros_like(x)
    if np.any(m):
        im, jm = i[m], j[m]
        fv = (ov[m] / dist[m])[:, None] * d[m]
        N = len(x)
        for k in (0, 1):
            f[:, k] = np.bincount(jm, fv[:, k], N) - np.bincount(im, fv[:, k], N)
    e = 0.5 * float(np.sum(ov[m] ** 2))
    return f, e, dist, ov


def fire_relax(x, r, pinned, L, ftol=1e-7, max_iter=40000, verbose=False):
    """Minimise the harmonic overlap energy (unit stiffness, lengths in the
    units of x) with FIRE; pinned discs do not move.  Returns x, energy,
    iterations."""
    x = x.copy()
    L = np.asarray(L, float)
    free = ~pinned
    v = np.zeros_like(x)
    rmax = float(r.max())
    skin = 0.3 * rmax
    cut = 2 * rmax + skin
    dt, dtmax, alpha, a0, nmin, nneg = 0.05, 0.5, 0.1, 0.1, 5, 0
    xref = x.copy()
    tree = cKDTree(np.mod(x, L), boxsize=L)
    pairs = _pairs(tree, cut)
    it = 0
    e = 0.0
    for it in range(1, max_iter + 1):
        if np.max(np.abs(min_image(x - xref, L))) > 0.45 * skin:
            x = np.mod(x, L)
            xref = x.copy()
            pairs = _pairs(cKDTree(x, boxsize=L), cut)
        f, e, _, _ = _forces(x, r, pairs, L)
        f[~free] = 0.0
        fmax = float(np.max(np.abs(f))) if len(f) else 0.0
        if fmax < ftol:
            break
        P = float(np.sum(f * v))
        if P > 0:
            vn = math.sqrt(float(np.sum(v * v)))
            fn = math.sqrt(float(np.sum(f * f)))
            v = (1 - alpha) * v + alpha * vn * f / fn
            nneg += 1
            if nneg > nmin:
                dt = min(dt * 1.1, dtmax)
                alpha *= 0.99
        else:
            v[:] = 0.0
            dt *= 0.5
            alpha = a0
            nneg = 0
        v += f * dt
        v[~free] = 0.0
        x += v * dt
        if verbose and it % 2000 == 0:
            print(f"  FIRE {it}: E = {e:.3e}, fmax = {fmax:.2e}")
    return np.mod(x, L), e, it


# the final common radius factor of a sound jammed packing is 0.987-1.001
# (every shipped scene); below this the overlaps forced a loose packing
MIN_RADIUS_FACTOR = 0.95


def random_packing(grading, width, height, seed, phi0=0.84, pinned=None, pinned_tag=None,
                   origin=(0.0, 0.0), verbose=False, phi_start=0.80, tol_phi=2e-3,
                   max_iter=8000):
    """Jammed random packing of `grading` in a periodic box width x height.

    pinned: (M, 3) array of (x, y, r) discs that do not move (absolute
    coordinates); pinned_tag: (M,) ints carried to Packing.tag.
    phi0: area fraction drawn (the number of discs); the packing is then
    compressed from phi_start until it jams, so that the final radii are the
    drawn ones times ``info['radius_factor']``, close to 1 when phi0 is close
    to the jamming fraction."""
    rng = np.random.default_rng(seed)
    L = np.array([width, height], float)
    org = np.asarray(origin, float)
    area = width * height
    pin = np.zeros((0, 3)) if pinned is None else np.asarray(pinned, float).reshape(-1, 3)
    pin_area = float(np.sum(math.pi * pin[:, 2] ** 2))
    # draw diameters until the free area fraction is phi0
    need = phi0 * area - pin_area
    n_est = int(need / grading.mean_area() * 1.2) + 10
    d = grading.sample(rng, n_est)
    cum = np.cumsum(math.pi * d ** 2 / 4)
    n = int(np.searchsorted(cum, need)) + 1
    while n > len(d):                      # (never for a sane estimate)
        d = np.concatenate([d, grading.sample(rng, n_est)])
        cum = np.cumsum(math.pi * d ** 2 / 4)
        n = int(np.searchsorted(cum, need)) + 1
    d = d[:n]
    # larger discs first (stable order, easier to read data files)
    d = np.sort(d)[::-1]
    xr = rng.random((n, 2)) * L
    x = np.concatenate([pin[:, :2] - org, xr])
    r = np.concatenate([pin[:, 2], d / 2])
    pinned_mask = np.concatenate([np.ones(len(pin), bool), np.zeros(n, bool)])
    tag = np.concatenate([np.zeros(len(pin), int) if pinned_tag is None else
                          np.asarray(pinned_tag, int), np.zeros(n, int)])
    # work in units of the mean diameter
    scale = float(np.mean(2 * r))
    xs, rs, Ls = x / scale, r / scale, L / scale
    # jam by compression: relax at phi_start (quick, unjammed), then grow all
    # radii in steps of dphi, relaxing each time, until the relaxed state keeps
    # an overlap energy (jammed); then bisect the last step a few times.
    phi_free = float(np.sum(math.pi * rs[~pinned_mask] ** 2)) / (Ls[0] * Ls[1])
    phi_pin = pin_area / area
    def radii(ph):
        g = math.sqrt((ph - phi_pin) / phi_free)
        return np.where(pinned_mask, rs, rs * g), g
    total_it = 0
    ph_lo, ph_hi, dphi = phi_start, None, 0.01
    rr, g = radii(ph_lo)
    xs, e, it = fire_relax(xs, rr, pinned_mask, Ls, max_iter=max_iter)
    total_it += it
    x_lo, x_hi = xs, None
    for _ in range(200):
        ph = ph_lo + dphi if ph_hi is None else 0.5 * (ph_lo + ph_hi)
        rr, g = radii(ph)
        xt, e, it = fire_relax(x_lo, rr, pinned_mask, Ls, max_iter=max_iter)
        total_it += it
        jammed = e / n > 1e-10
        if verbose:
            print(f"  phi {ph:.5f}: E/N = {e / n:.3e} after {it} FIRE steps"
                  f" -> {'jammed' if jammed else 'free'}")
        if jammed:
            ph_hi, x_hi = ph, xt
        else:
            ph_lo, x_lo = ph, xt
        if ph_hi is not None and ph_hi - ph_lo < tol_phi:
            break
    if x_hi is None:
        raise RuntimeError("packing did not jam below phi = %.3f" % ph_lo)
    xs = x_hi
    rs, grow = radii(ph_hi)
    rs = np.where(pinned_mask, rs, rs / grow)   # drawn radii again; grow applied below
    # remove every overlap by one common radius factor
    tree = cKDTree(xs, boxsize=Ls)
    pairs = _pairs(tree, 2 * float(rs.max()) * grow * 1.01)
    dvec = min_image(xs[pairs[:, 1]] - xs[pairs[:, 0]], Ls)
    dist = np.hypot(dvec[:, 0], dvec[:, 1])
    rg = np.where(pinned_mask, rs, rs * grow)
    s = float(np.min(dist / (rg[pairs[:, 0]] + rg[pairs[:, 1]]))) if len(pairs) else 1.0
    s = min(s, 1.0) * (1.0 - 1e-9)
    f = grow * s                            # final radius = drawn radius * f
    if f < MIN_RADIUS_FACTOR:
        # one deep overlap (a free disc wedged against pinned discs) would
        # shrink every free disc: a loose packing, not the grading's
        raise ValueError(
            f"random packing: removing the overlaps would shrink every free disc to {f:.3f} of "
            f"its jammed size (< {MIN_RADIUS_FACTOR}): discs are wedged against the pinned "
            f"discs (bars); the gaps between them are too narrow for the grading "
            f"(largest disc {2 * float(r.max()):.4g} m)")
    r_final = np.where(pinned_mask, r, r * f)
    # pinned discs keep their radius: they may have overlapped less; check
    xfin = xs * scale + org
    pk = Packing(x=xfin, r=r_final, box=(org[0], org[0] + width, org[1], org[1] + height),
                 pinned=pinned_mask, tag=tag,
                 info=dict(method="random", seed=seed, grading=grading.describe(),
                           n=len(r_final), radius_factor=f, fire_iterations=total_it,
                           phi0=phi0))
    _remove_pinned_overlaps(pk)
    pk.info["phi"] = pk.phi
    return pk


def _remove_pinned_overlaps(pk):
    """Random discs that overlap a pinned disc (possible because pinned
    discs are not shrunk) are shrunk just enough to touch it."""
    if not np.any(pk.pinned):
        return
    L = np.array([pk.box[1] - pk.box[0], pk.box[3] - pk.box[2]])
    xs = np.mod(pk.x - [pk.box[0], pk.box[2]], L)
    tree = cKDTree(xs, boxsize=L)
    pairs = _pairs(tree, 2 * float(pk.r.max()))
    d = min_image(xs[pairs[:, 1]] - xs[pairs[:, 0]], L)
    dist = np.hypot(d[:, 0], d[:, 1])
    for (i, j), dd in zip(pairs, dist):
        if pk.r[i] + pk.r[j] > dd:
            if pk.pinned[i] and pk.pinned[j]:
                continue
            k, o = (j, i) if pk.pinned[i] else (i, j)
            pk.r[k] = min(pk.r[k], (dd - pk.r[o]) * (1 - 1e-9)) if pk.pinned[o] else pk.r[k]


def hex_packing(grading, width, height, seed, spacing=None, origin=(0.0, 0.0)):
    """Triangular lattice filling width x height (rows along x); spacing a
    defaults to the grading's dmax; diameters drawn from the grading and
    clipped to a.  Not periodic-consistent at the box edge in y unless
    height is a multiple of a sqrt(3)."""
    rng = np.random.default_rng(seed)
    a = float(spacing or grading.dmax)
    h = a * math.sqrt(0.75)
    nx = int(round(width / a))
    ny = int(round(height / h))
    if ny % 2:
        ny += 1
    jj, ii = np.mgrid[0:ny, 0:nx]
    x = (ii + 0.5 * (jj % 2) + 0.25) * a + origin[0]
    y = (jj + 0.5) * h + origin[1]
    pts = np.column_stack([x.ravel(), y.ravel()])
    d = np.minimum(grading.sample(rng, len(pts)), a)
    box = (origin[0], origin[0] + nx * a, origin[1], origin[1] + ny * h)
    pk = Packing(x=pts, r=d / 2, box=box, pinned=np.zeros(len(pts), bool),
                 tag=np.zeros(len(pts), int),
                 info=dict(method="hex", seed=seed, grading=grading.describe(), n=len(pts),
                           spacing=a))
    pk.info["phi"] = pk.phi
    return pk
