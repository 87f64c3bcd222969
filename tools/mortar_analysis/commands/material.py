"""``material``: the material properties a specimen test of
inputs/compression/in.compression measured, from its run directory
(log.lammps, stress_strain.txt, atoms.*.dump, breaks.log): E and nu from
an affine fit of the disc displacements in the elastic stage, the peak (fc
in compression, ft in tension), the strain at the peak, the secant modulus
at the peak over the initial modulus, the stress at 1.3 x the peak strain;
and the stress-strain figure. See docs/analysis.md.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from .. import material


def add_parser(sub, parents) -> None:
    p = sub.add_parser("material", parents=parents, help="E, nu, ft or fc, strain at the peak "
                       "and the stress-strain figure of a compression-deck run",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("rundir", help="directory the deck ran in")
    p.add_argument("-o", "--out", help="figure (default RUNDIR/stress_strain.png)")
    p.add_argument("--json", metavar="FILE", help="write the measures as JSON")
    p.add_argument("--dpi", type=float, default=150.0)
    p.set_defaults(func=main)


def report_lines(m: dict) -> list[str]:
    if "ligament" in m:
        return [f"notched tension test of a specimen {m['W']:g} m x {m['H']:g} m, "
                f"ligament {m['ligament']:g} m:",
                f"  G_F {m['GF']:8.1f} J/m^2 (platen work per ligament area; "
                f"bonds' own dissipation {m.get('GF_dissipated', float('nan')):.1f})",
                f"  ft_net {m['ft_net'] / 1e6:6.2f} MPa (peak force per ligament; nominal "
                f"{m['peak_Pa'] / 1e6:.2f} MPa)",
                f"  stress at the end / peak {m['residual']:.3f} (G_F is complete near 0)"]
    peak = "fc" if m["mode"] == "compression" else "ft"
    return [f"{m['mode']} test of a specimen {m['W']:g} m x {m['H']:g} m:",
            f"  E  {m['E'] / 1e9:8.2f} GPa   (affine fit of the disc displacements, elastic stage)",
            f"  nu {m['nu']:8.3f}",
            f"  {peak} {m['peak_Pa'] / 1e6:8.2f} MPa   (peak stress)",
            f"  strain at the peak {m['strain_at_peak']:.3e}",
            f"  secant modulus at the peak / initial modulus {m['secant_ratio']:.3f}",
            f"  stress at 1.3 x the peak strain / peak {m['post13']:.3f}"]


def main(args: argparse.Namespace) -> int:
    m = material.measure(args.rundir)
    print("\n".join(report_lines(m)))
    out = Path(args.out) if args.out else Path(args.rundir) / "stress_strain.png"
    print(material.draw_curve(args.rundir, m, out, args.dpi))
    if args.json:
        Path(args.json).write_text(json.dumps(m, indent=1) + "\n")
    return 0
