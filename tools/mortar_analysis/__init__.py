"""mortar_analysis: analysis of runs of the mortar extension of LAMMPS
(2D discs joined by breakable mortar springs).

Reads the LAMMPS data file (topology and bonds, through MDAnalysis), the
atom dumps, the extension's bond dumps and breakage logs, and the LAMMPS
log, and makes the pictures and tables a study of the fracture needs:
stage figures, crack statistics, fragments, load curves, movies.
Command line: ``python3 -m mortar_analysis SUBCOMMAND ...`` (see
docs/analysis.md).
"""
from .errors import AnalysisError
from .dumpfile import DumpIndex, FrameInfo, read_columns
from .datafile import Topology, read_data
from .bonddump import BondDump, BreakSet, read_breaks
from .trajectory import AtomTrajectory, Snapshot
from .network import BondState, Fragments, find_fragments, components
from .run import Run, RunFiles

__all__ = ["AnalysisError", "DumpIndex", "FrameInfo", "read_columns", "Topology", "read_data",
           "BondDump", "BreakSet", "read_breaks", "AtomTrajectory", "Snapshot", "BondState",
           "Fragments", "find_fragments", "components", "Run", "RunFiles"]
__version__ = "1.0"
