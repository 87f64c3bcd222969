"""Material properties of a specimen test of inputs/compression/in.compression
(compression or direct tension), from the files the deck writes.

E and nu come from an affine fit of the disc displacements in the middle
of the specimen (discs of type 1 between 20 % and 80 % of the height),
between the first atom dump and each dump of the elastic stage: u = G X + c
(least squares), eps_xx = G[0,0], eps_yy = G[1,1]; the stress of a dump is
the mean platen force over the width, from the dumped forces of the platen
discs (types 2 and 3). E = slope of stress against eps_yy, nu = -eps_xx /
eps_yy. The platen-gap strain of the deck would include the platen
contacts; the fit does not. The peak, the strain at the peak and the shape
of the curve come from stress_strain.txt (curve_metrics).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .bonddump import read_breaklog
from .dumpfile import read_columns, scan_file
from .errors import AnalysisError, require_file
from .thermo import read_table

ELASTIC_SHARE = 0.4     # the elastic stage: stress up to 0.4 x the peak (fib MC2010 5.1.7.2: Eci
                        # is the tangent at the origin; 0.4 fcm bounds the linear range)


def curve_metrics(ss: np.ndarray, H: float, W: float) -> dict[str, float]:
    """Measures of a stress_strain.txt table (columns strain, stress MPa,
    broken, tension, shear[, dissipated J]) of a specimen H high, W wide
    (m; 1 m thick), in the loading sense:

    peak (Pa), strain_at_peak; E0 (Pa): least-squares slope of the
    platen curve over the points before the peak with 0.05-0.3 x peak
    (the initial modulus, same strain measure as the secant);
    secant_ratio = (peak/strain_at_peak)/E0; post13 = stress at 1.3 x
    strain_at_peak / peak (linear interpolation; if the record ends
    earlier: its last stress / peak); work (J/m^2) = H x integral of
    stress d strain over the whole record = work of the platens per
    crack area W x 1 m (the fracture energy of a tension test that ends
    with one crack across the width and the stress back at 0);
    residual = last stress / peak (a G_F is only complete near 0);
    dissipated (J/m^2) = f_m[7] at the end / W (bonds' own dissipation,
    the cross-check)."""
    ss = np.asarray(ss, dtype=float)
    e, s = ss[:, 0], ss[:, 1] * 1e6
    i = int(np.argmax(s))
    peak, ep = float(s[i]), float(e[i])
    pre = (np.arange(len(s)) <= i) & (s >= 0.05 * peak) & (s <= 0.3 * peak)
    E0 = float(np.polyfit(e[pre], s[pre], 1)[0]) if pre.sum() >= 3 else float("nan")
    e13 = 1.3 * ep
    post = slice(i, len(e))
    if e[-1] >= e13:
        post13 = float(np.interp(e13, e[post], s[post])) / peak
    else:
        post13 = float(s[-1]) / peak
    work = float(H * np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(e)))
    out = dict(peak_Pa=peak, strain_at_peak=ep, E0=E0,
               secant_ratio=(peak / ep) / E0 if ep > 0 else float("nan"),
               post13=post13, work=work, residual=float(s[-1]) / peak)
    if ss.shape[1] > 5:
        out["dissipated"] = float(ss[-1, 5]) / W
    return out


def notched_metrics(m: dict, W: float, ligament: float) -> dict[str, float]:
    """The notched tension test's measures from curve_metrics m of a
    specimen W wide with a ligament (m) between its notches: GF (J/m^2,
    platen work per ligament area), GF_dissipated (f_m[7] likewise) and
    ft_net (Pa, peak force per ligament)."""
    share = ligament / W
    out = dict(ligament=ligament, GF=float(m["work"]) / share, ft_net=float(m["peak_Pa"]) / share)
    if "dissipated" in m:
        out["GF_dissipated"] = float(m["dissipated"]) / share
    return out


def atom_dumps(workdir: str | Path) -> list[Path]:
    """The deck's atoms.STEP.dump files in step order."""
    files = list(Path(workdir).glob("atoms.*.dump"))
    step = lambda p: int(re.findall(r"atoms\.(\d+)\.dump", p.name)[0])  # noqa: E731
    return sorted(files, key=step)


def _by_id(path: Path) -> dict[str, np.ndarray]:
    frames = scan_file(path, "atom dump")
    cols = read_columns(frames[-1])
    if "id" not in cols:
        raise AnalysisError("atom dump without an id column", path)
    order = np.argsort(cols["id"])
    return {c: v[order] for c, v in cols.items()}


def elastic_fit(workdir: str | Path, W: float, H: float, sign: int,
                smax: float | None = None) -> tuple[float, float, np.ndarray]:
    """(E, nu, points) from the dumps of a run in workdir; sign = +1
    compression, -1 tension (stress and strain > 0 in the loading sense).
    With smax (Pa, the peak of the test) only the snapshots up to 0.4 smax
    count as elastic: softening bonds bend the curve before any breaks.
    points: rows (step, axial strain, lateral strain, stress Pa)."""
    log = read_breaklog(Path(workdir) / "breaks.log")
    steps = log.columns["step"]
    first_break = int(steps.min()) if len(steps) else None
    files = atom_dumps(workdir)
    if len(files) < 2:
        raise AnalysisError("fewer than 2 atom dumps (atoms.STEP.dump): no elastic stage to fit",
                            workdir)
    a0 = _by_id(files[0])
    sel = (a0["type"] == 1) & (a0["y"] > 0.2 * H) & (a0["y"] < 0.8 * H)
    X = np.column_stack([a0["x"][sel], a0["y"][sel], np.ones(sel.sum())])
    pts = []
    for f in files[1:]:
        step = int(re.findall(r"atoms\.(\d+)\.dump", f.name)[0])
        if first_break is not None and step >= first_break:
            break
        a = _by_id(f)
        if len(a["id"]) != len(a0["id"]) or np.any(a["id"] != a0["id"]):
            raise AnalysisError("atom dumps hold different atoms: the fit needs the same discs",
                                f)
        u = np.column_stack([a["x"][sel] - a0["x"][sel], a["y"][sel] - a0["y"][sel]])
        G, *_ = np.linalg.lstsq(X, u, rcond=None)
        exx, eyy = G[0, 0], G[1, 1]
        stress = sign * 0.5 * (a["fy"][a["type"] == 3].sum() - a["fy"][a["type"] == 2].sum()) / W
        if smax is not None and stress > ELASTIC_SHARE * smax:
            break
        pts.append((step, sign * -eyy, sign * -exx, stress))
    pts = np.array(pts)
    if len(pts) < 2:
        raise AnalysisError(f"fewer than 2 elastic snapshots (first break at step {first_break}); "
                            f"lower estage", workdir)
    # skip the first snapshot (velocity ramp transient), fit through the rest
    use = pts[1:] if len(pts) > 2 else pts
    E = float(np.polyfit(use[:, 1], use[:, 3], 1)[0])
    nu = float(np.mean(-use[:, 2] / use[:, 1]))
    return E, nu, pts


@dataclass(frozen=True)
class SpecimenTest:
    """What the deck's log says of its test: mode, width, height (m) and,
    for a notched tension test (-var notch), the ligament (m) between the
    two notches (None without a notch)."""

    mode: str
    W: float
    H: float
    ligament: float | None = None

    @staticmethod
    def from_log(path: str | Path) -> "SpecimenTest":
        path = require_file(path, "LAMMPS log")
        text = Path(path).read_text(errors="replace")
        m = re.search(r"^specimen: .*W = (\S+) m, H0 = (\S+) m", text, re.M)
        t = re.search(r"^test: (compression|tension)\b", text, re.M)
        if not m or not t:
            raise AnalysisError("not a log of inputs/compression/in.compression (no 'test:' and "
                                "'specimen: ... W = .. m, H0 = .. m' lines)", path)
        n = re.search(r"^notch: .*ligament (\S+) m", text, re.M)
        return SpecimenTest(t.group(1), float(m.group(1)), float(m.group(2)),
                            float(n.group(1)) if n else None)


def measure(workdir: str | Path) -> dict[str, float | str]:
    """E, nu, the peak (ft or fc) and the curve's shape of a run directory
    of in.compression (log.lammps, stress_strain.txt, atoms.*.dump,
    breaks.log).  A notched tension test gives instead GF (J/m^2, platen
    work per ligament area), GF_dissipated (f_m[7] likewise) and ft_net
    (Pa, peak force per ligament)."""
    workdir = Path(workdir)
    test = SpecimenTest.from_log(workdir / "log.lammps")
    ss = read_table(require_file(workdir / "stress_strain.txt", "stress-strain table")).data
    if ss.ndim != 2 or len(ss) < 3:
        raise AnalysisError("stress-strain table with fewer than 3 rows", workdir / "stress_strain.txt")
    out: dict[str, float | str] = dict(mode=test.mode, W=test.W, H=test.H)
    out.update(curve_metrics(ss, test.H, test.W))
    if test.ligament is not None:
        # the notches sit in the fitted middle of the specimen: no E, nu
        out.update(notched_metrics(out, test.W, test.ligament))
        return out
    sign = 1 if test.mode == "compression" else -1
    E, nu, _ = elastic_fit(workdir, test.W, test.H, sign, smax=float(out["peak_Pa"]))
    out.update(E=E, nu=nu)
    out["fc" if test.mode == "compression" else "ft"] = out["peak_Pa"]
    return out


def draw_curve(workdir: str | Path, m: dict, out: str | Path, dpi: float = 150.0) -> Path:
    """The stress-strain curve of the run with its peak, the initial
    modulus and the secant to the peak."""
    from . import draw
    ss = read_table(Path(workdir) / "stress_strain.txt").data
    e, s = ss[:, 0] * 1e3, ss[:, 1]
    fig = draw.new_figure(6.0, 4.2, dpi)
    ax = fig.add_subplot(111)
    ax.plot(e, s, color="black", lw=1.3, label=f"{m['mode']} test")
    ep, peak = float(m["strain_at_peak"]) * 1e3, float(m["peak_Pa"]) / 1e6
    ax.plot([ep], [peak], "o", ms=8, mfc="none", mec=draw.TENSION_COLOR, mew=2,
            label=f"peak {peak:.2f} MPa at {ep:.3g}e-3")
    if np.isfinite(m["E0"]):
        x = np.array([0.0, 1.1 * peak / (float(m["E0"]) / 1e9)])
        ax.plot(x, x * float(m["E0"]) / 1e9, color="#999999", lw=0.8, ls="--",
                label=f"initial modulus {float(m['E0']) / 1e9:.1f} GPa")
        ax.plot([0.0, ep], [0.0, peak], color=draw.SHEAR_COLOR, lw=0.8, ls=":",
                label=f"secant to the peak ({float(m['secant_ratio']):.2f} x initial)")
    ax.set_xlabel("strain (1e-3)")
    ax.set_ylabel("stress (MPa)")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return draw.save(fig, out)
