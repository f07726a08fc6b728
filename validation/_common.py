"""Shared bits of the validation scripts: finding coaxprop and the reference data, writing figures.

The reference data are the copies in tests/data (sources in tests/data/README.md).
"""
from __future__ import annotations

import csv
import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DATA = ROOT / "tests" / "data"
OUT = HERE / "out"

try:  # the installed package, or this checkout's src/ when run from a clone
    import coaxprop  # noqa: F401
except ImportError:  # pragma: no cover
    sys.path.insert(0, str(ROOT / "src"))


def read_csv(path):
    import numpy as np

    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def out_path(name: str) -> str:
    os.makedirs(OUT, exist_ok=True)
    return str(OUT / name)
