# SPDX-License-Identifier: GPL-3.0-or-later
"""`cmake --install` puts an importable package into the interpreter's
site-packages under the prefix (DCURVES_PYTHON_INSTALL_DIR), which works
from there alone: without the build tree on PYTHONPATH, and in a shared
build through its $ORIGIN-relative RPATH, after the tree was moved."""

import os
import shutil
import subprocess
import sys

import pytest

from conftest import SAMPLES


def test_installed_package_imports_and_renders(tmp_path):
    build = os.environ.get("DCURVES_BUILD_DIR")
    if not build:
        pytest.skip("DCURVES_BUILD_DIR is not set (run the tests through ctest)")
    cmake = os.environ.get("CMAKE_COMMAND", "cmake")
    site = os.environ["DCURVES_PYTHON_INSTALL_DIR"]
    shared = os.environ.get("DCURVES_SHARED") == "1"
    prefix = tmp_path / "prefix"
    # A shared build also needs its libraries (and plugins) installed.
    for component in ["python"] + (["Unspecified"] if shared else []):
        subprocess.run([cmake, "--install", build, "--prefix", prefix, "--component", component],
                       check=True, capture_output=True)
    moved = tmp_path / "moved"
    shutil.move(prefix, moved)
    package = moved / site / "dcurves"
    assert (package / "__init__.pyi").exists() and (package / "py.typed").exists()
    assert (package / "dask.py").exists()
    script = ("import dcurves, sys; assert dcurves.__file__.startswith(sys.argv[1]), dcurves.__file__; "
              "img = dcurves.load(sys.argv[2]).render(width=32); print(img.shape)")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_LIBRARY_PATH")}
    env["PYTHONPATH"] = str(moved / site)
    result = subprocess.run([sys.executable, "-c", script, str(package), str(SAMPLES / "portrait.svg")],
                            env=env, capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "(32, 32, 3)"
