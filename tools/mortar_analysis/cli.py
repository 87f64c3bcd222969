"""Command line: ``python3 -m mortar_analysis SUBCOMMAND [options]``."""
from __future__ import annotations

import argparse
import sys
from typing import Sequence

from .errors import AnalysisError

SUBCOMMANDS = ("figures", "cracks", "fragments", "curve", "material", "movie", "summary", "steel")


def build_parser() -> argparse.ArgumentParser:
    from .commands import common, cracks, curve, figures, fragments, material, movie, steel, summary
    parser = argparse.ArgumentParser(
        prog="python3 -m mortar_analysis",
        description="Analysis of runs of the LAMMPS mortar extension: stage figures, crack "
        "statistics, fragments, load curves, material properties, movies. See docs/analysis.md.")
    sub = parser.add_subparsers(dest="command", metavar="SUBCOMMAND")
    sub.required = True
    parents = [common.input_parser()]
    for mod in (figures, cracks, fragments, curve, material, movie, summary, steel):
        mod.add_parser(sub, parents)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except AnalysisError as exc:
        print(f"mortar_analysis {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # pragma: no cover - output piped into head
        return 0
