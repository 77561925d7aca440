"""Fixtures for the Python package's tests: ctest sets PYTHONPATH to build/python, BFSIM_EXE to
the CLI and BFSIM_SOURCE_DIR to the source tree (the defaults below serve a run by hand from the
source tree: PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/python)."""

import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("BFSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BFSIM_EXE = pathlib.Path(os.environ.get("BFSIM_EXE", SOURCE_DIR / "build" / "bfsim"))


@pytest.fixture
def scenarios():
    return SOURCE_DIR / "scenarios"


@pytest.fixture
def cli():
    """Runs the bfsim program; returns its CompletedProcess (stdout as text)."""
    if not BFSIM_EXE.exists():
        pytest.skip("the bfsim program is not built: %s" % BFSIM_EXE)

    def run(*args, check=True):
        return subprocess.run([str(BFSIM_EXE), *map(str, args)], check=check, capture_output=True, text=True)

    return run
