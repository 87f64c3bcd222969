"""pytest configuration of the LIGGGHTS tests: makes lgtest and
contact_model importable and fails early (not skips) when a binary is missing."""
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import lgtest  # noqa: E402


@pytest.fixture(scope="session", autouse=True)
def binaries():
    assert lgtest.LIG.exists(), f"liggghts-mortar not found at {lgtest.LIG}; build the project"
    assert lgtest.LMP.exists(), f"lmp-mortar not found at {lgtest.LMP}; build the project"
