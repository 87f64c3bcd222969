"""pytest configuration of the reference-data tests: makes refcase (and
through it mortar_testlib, lgtest) importable, fails early when lmp-mortar
is missing."""
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import refcase as rc  # noqa: E402


@pytest.fixture(scope="session", autouse=True)
def lmp_binary():
    assert rc.mt.LMP.exists(), f"lmp-mortar not found at {rc.mt.LMP}; build the project first"


@pytest.fixture(scope="module", params=sorted(rc.CASES))
def ref(request):
    """(case name, the case's YAML reference as refcase.read_yaml gives it)."""
    path = rc.yaml_path(request.param)
    assert path.exists(), f"{path} missing: run tests/reference/regenerate.py"
    return request.param, rc.read_yaml(path)
