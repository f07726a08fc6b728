"""Shared fixtures: running the `coaxprop` command as a user would, and the reference data folder."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
DATA = TESTS / "data"
SRC = TESTS.parent / "src"


@pytest.fixture
def run_cli():
    """run_cli(*args, cwd=None) -> CompletedProcess of `python -m coaxprop ARGS`.

    Uses the interpreter running the tests with src/ first on PYTHONPATH, so the tests exercise this
    checkout whether or not the package is installed.
    """

    def run(*args, cwd=None, timeout=120):
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join([str(SRC)] + [p for p in [env.get("PYTHONPATH")] if p])
        env.pop("COAXPROP_DEBUG", None)  # a traceback must never reach the user
        env["MPLBACKEND"] = "Agg"
        return subprocess.run([sys.executable, "-m", "coaxprop", *map(str, args)], cwd=cwd, env=env,
                              capture_output=True, text=True, timeout=timeout)

    return run


@pytest.fixture
def data_dir() -> Path:
    """tests/data: reference data copied into the repository, with their sources in README.md."""
    return DATA
