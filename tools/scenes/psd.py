"""Particle-size distributions (gravel gradings) for the packing builder.

A grading is given the way a concrete technologist gives it: by *mass*
(area, in 2D) passing a sieve of size d, P(d) in [0, 1].  The builder
needs a *number* distribution: in 2D the area of a disc is pi d^2/4, so the
number density of diameters is n(d) ~ (dP/dd) / d^2.  Diameters are drawn
by inverting the cumulative number distribution numerically on a fine
log-spaced grid (deterministic for a given numpy Generator).

Specification strings (command line ``--psd``):

  mono:D                      all diameters D
  uniform:DMIN,DMAX           diameters uniform (by number) in [DMIN, DMAX]
  fuller:DMIN,DMAX[,Q]        truncated Fuller/Talbot grading by mass,
                              P(d) = (d^Q - DMIN^Q)/(DMAX^Q - DMIN^Q), Q = 0.5 default
  sieve:D1=P1,D2=P2,...       grading table: sieve size (m) = fraction passing
                              by mass (0..1 or 0..100 %), increasing; P
                              linear in log d between sieves

Sizes are in metres.
"""
from __future__ import annotations

import math

import numpy as np


class Grading:
    """A diameter distribution: mass-passing curve P(d) on [dmin, dmax]."""

    def __init__(self, kind, dmin, dmax, passing=None, spec=""):
        if not (dmin > 0 and dmax >= dmin):
            raise ValueError(f"grading needs 0 < dmin <= dmax (got {dmin}, {dmax})")
        self.kind = kind
        self.dmin = float(dmin)
        self.dmax = float(dmax)
        self.passing = passing   # callable P(d) (mass fraction passing), None for mono/uniform
        self.spec = spec
        self._grid = None

    # number-weighted cumulative distribution on a grid
    def _cdf(self):
        if self._grid is None:
            d = np.geomspace(self.dmin, self.dmax, 4001)
            if self.kind == "uniform":
                F = (d - self.dmin) / (self.dmax - self.dmin)
            else:
                P = self.passing(d)
                dm = 0.5 * (d[1:] + d[:-1])
                dn = np.diff(P) / dm ** 2          # number ~ mass / d^2 (2D)
                F = np.concatenate([[0.0], np.cumsum(np.maximum(dn, 0.0))])
                F /= F[-1]
            self._grid = (d, F)
        return self._grid

    def sample(self, rng, n):
        """n diameters drawn with numpy Generator rng."""
        if self.kind == "mono" or self.dmax == self.dmin:
            return np.full(n, self.dmin)
        u = rng.random(n)
        d, F = self._cdf()
        return np.interp(u, F, d)

    def mean_area(self):
        """Mean disc area (number-weighted)."""
        if self.kind == "mono" or self.dmax == self.dmin:
            return math.pi * self.dmin ** 2 / 4
        d, F = self._cdf()
        dm = 0.5 * (d[1:] + d[:-1])
        return float(np.sum(np.diff(F) * math.pi * dm ** 2 / 4))

    def describe(self):
        return self.spec or f"{self.kind}:{self.dmin},{self.dmax}"


def parse(spec: str) -> Grading:
    """Grading from a specification string (see module doc)."""
    kind, _, rest = spec.partition(":")
    kind = kind.strip().lower()
    try:
        if kind == "mono":
            d = float(rest)
            return Grading("mono", d, d, spec=spec)
        if kind == "uniform":
            a, b = (float(v) for v in rest.split(","))
            return Grading("uniform", a, b, spec=spec)
        if kind == "fuller":
            vals = [float(v) for v in rest.split(",")]
            a, b = vals[0], vals[1]
            q = vals[2] if len(vals) > 2 else 0.5
            P = lambda d: (d ** q - a ** q) / (b ** q - a ** q)  # noqa: E731
            return Grading("fuller", a, b, P, spec=spec)
        if kind == "sieve":
            pairs = []
            for item in rest.split(","):
                ds, ps = item.split("=")
                pairs.append((float(ds), float(ps)))
            pairs.sort()
            ds = np.array([p[0] for p in pairs])
            ps = np.array([p[1] for p in pairs])
            if ps.max() > 1.0:
                ps = ps / 100.0
            if len(ds) < 2 or np.any(np.diff(ps) < 0):
                raise ValueError("sieve: need >= 2 sieves with non-decreasing passing")
            # the distribution spans from the first sieve with P > 0 ... the first with P = 1
            ps = (ps - ps[0]) / (ps[-1] - ps[0])
            lo, hi = ds[0], ds[-1]
            P = lambda d: np.interp(np.log(d), np.log(ds), ps)  # noqa: E731
            return Grading("sieve", lo, hi, P, spec=spec)
    except (ValueError, IndexError) as exc:
        raise ValueError(f"bad grading {spec!r}: {exc}") from None
    raise ValueError(f"unknown grading kind {kind!r} in {spec!r} (mono, uniform, fuller, sieve)")
