"""Shared test set-up: NeuralFoil polars are cached in a temporary folder for the whole session
(never in the user's ~/.cache), so the first test that needs a polar generates it and the rest read it."""
import os

import pytest

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")


@pytest.fixture(scope="session", autouse=True)
def polar_cache(tmp_path_factory):
    folder = str(tmp_path_factory.mktemp("coaxprop-cache"))
    old = os.environ.get("COAXPROP_CACHE_DIR")
    os.environ["COAXPROP_CACHE_DIR"] = folder
    yield folder
    if old is None:
        os.environ.pop("COAXPROP_CACHE_DIR", None)
    else:
        os.environ["COAXPROP_CACHE_DIR"] = old
