"""pytest configuration of the LAMMPS-level tests: makes mortar_testlib
importable and fails early (not skips) when lmp-mortar is missing."""
import os
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import mortar_testlib as mt  # noqa: E402


@pytest.fixture(scope="session")
def lmp_binary():
    assert mt.LMP.exists(), f"lmp-mortar not found at {mt.LMP}; build the project first"
    return mt.LMP


@pytest.fixture
def wd(tmp_path, lmp_binary):
    """A fresh working directory for one LAMMPS run (binary checked)."""
    return tmp_path
