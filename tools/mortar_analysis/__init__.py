"""mortar_analysis: analysis of runs of the mortar extension of LAMMPS
(2D discs joined by breakable mortar springs).

Reads the LAMMPS data file (topology and bonds, through MDAnalysis), the
atom dumps, the extension's bond dumps and breakage logs, and the LAMMPS
or LIGGGHTS log (the project's one reader of these files: the tests and
tools/calibrate, scenes and bench use it too), and makes the pictures and
tables a study of the fracture needs:
stage figures, crack statistics, fragments, load curves, movies.
Command line: ``python3 -m mortar_analysis SUBCOMMAND ...`` (see
docs/analysis.md).
"""
from .errors import AnalysisError
from .dumpfile import DumpIndex, FrameInfo, minimum_image, read_columns, read_rows, scan_file
from .datafile import DataLayout, Topology, read_data, read_layout
from .bonddump import BondDump, BreakLog, BreakSet, read_breaklog, read_breaks
from .thermo import Loop, Table, loops, parse_log, read_log_blocks, read_table, timing_breakdown
from .trajectory import AtomTrajectory, Snapshot
from .network import BondState, Fragments, find_fragments, components, match_breaks
from .run import Run, RunFiles

__all__ = ["AnalysisError", "DumpIndex", "FrameInfo", "minimum_image", "read_columns",
           "read_rows", "scan_file", "DataLayout", "Topology", "read_data", "read_layout",
           "BondDump", "BreakLog", "BreakSet", "read_breaklog", "read_breaks", "Loop", "Table",
           "loops", "parse_log", "read_log_blocks", "read_table", "timing_breakdown",
           "AtomTrajectory", "Snapshot", "BondState", "Fragments", "find_fragments",
           "components", "match_breaks", "Run", "RunFiles"]
__version__ = "1.0"
