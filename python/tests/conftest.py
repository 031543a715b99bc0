# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared fixtures of the Python module's tests (run by ctest: Python.*).

The environment comes from python/CMakeLists.txt: PYTHONPATH = the build
tree's package, DCURVES_CLI = the CLI built beside it, DCURVES_SOURCE_DIR.
The 2008 files are read from ../shared/peer-samples/orzan2008 beside the
checkout (or $DCURVES_PEER_SAMPLES), the photos from scripts/setup's cache
($DCURVES_DATA/opencv, default ~/.cache/dcurves/opencv)."""

import os
import pathlib
import subprocess

import pytest

np = pytest.importorskip("numpy", reason="numpy is missing (Debian: python3-numpy)")

SOURCE_DIR = pathlib.Path(os.environ.get("DCURVES_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
SAMPLES = SOURCE_DIR / "samples"
PEER = pathlib.Path(os.environ.get("DCURVES_PEER_SAMPLES",
                                   SOURCE_DIR.parent / "shared" / "peer-samples" / "orzan2008"))
DATA = pathlib.Path(os.environ.get("DCURVES_DATA", pathlib.Path.home() / ".cache" / "dcurves"))


def cli_path():
    path = os.environ.get("DCURVES_CLI")
    if not path:
        pytest.skip("DCURVES_CLI is not set (run the tests through ctest)")
    return path


def run_cli(*args, ok=True):
    """Runs the CLI; returns the CompletedProcess (checked when ok)."""
    result = subprocess.run([cli_path()] + [str(a) for a in args], capture_output=True, text=True,
                            check=False)
    if ok:
        assert result.returncode == 0, result.stderr
    return result


def peer(name):
    path = PEER / name
    if not path.exists():
        pytest.skip(f"peer sample {path} absent")
    return path


def photo(name="fruits.jpg"):
    path = DATA / "opencv" / name
    if not path.exists():
        pytest.skip(f"{path} absent (scripts/setup fetches it)")
    return path


@pytest.fixture
def cli():
    return cli_path()
