# SPDX-License-Identifier: GPL-3.0-or-later
"""The Inkscape extension's backend (inkscape/dcurves_backend.py): the
module path and the CLI path write the same files; the choice between them
($DCURVES_EXT_BACKEND, or whether `import dcurves` works); errors. With
inkex importable, the whole extension too, both ways."""

import os
import subprocess
import sys

import numpy as np
import pytest

import dcurves
from conftest import SAMPLES, SOURCE_DIR, cli_path, photo

sys.path.insert(0, str(SOURCE_DIR / "inkscape"))
import dcurves_backend  # noqa: E402


@pytest.fixture
def backends(monkeypatch):
    monkeypatch.setenv("DCURVES", cli_path())
    monkeypatch.setenv("DCURVES_EXT_BACKEND", "module")
    module = dcurves_backend.choose()
    monkeypatch.setenv("DCURVES_EXT_BACKEND", "cli")
    cli = dcurves_backend.choose()
    assert (module.name, cli.name) == ("module", "cli")
    return module, cli


def test_choice(monkeypatch):
    monkeypatch.delenv("DCURVES_EXT_BACKEND", raising=False)
    assert isinstance(dcurves_backend.choose(), dcurves_backend.ModuleBackend)
    monkeypatch.setenv("DCURVES_EXT_BACKEND", "cli")
    assert isinstance(dcurves_backend.choose("/some/dcurves"), dcurves_backend.CliBackend)
    monkeypatch.setenv("DCURVES_EXT_BACKEND", "bogus")
    with pytest.raises(dcurves_backend.BackendError):
        dcurves_backend.choose()
    # Without the module: the CLI in auto mode, an error when it is asked for.
    monkeypatch.setitem(sys.modules, "dcurves", None)  # import dcurves raises ImportError
    monkeypatch.setenv("DCURVES_EXT_BACKEND", "auto")
    assert isinstance(dcurves_backend.choose(), dcurves_backend.CliBackend)
    monkeypatch.setenv("DCURVES_EXT_BACKEND", "module")
    with pytest.raises(dcurves_backend.BackendError, match="does not import"):
        dcurves_backend.choose()


@pytest.mark.parametrize("name,fast", [("portrait.svg", False), ("crossing.svg", True)])
def test_render_same_png(tmp_path, backends, name, fast):
    module, cli = backends
    module.render_png(str(SAMPLES / name), str(tmp_path / "module.png"), fast)
    cli.render_png(str(SAMPLES / name), str(tmp_path / "cli.png"), fast)
    assert (tmp_path / "module.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    img = dcurves.read_image(tmp_path / "module.png")
    doc = dcurves.load(SAMPLES / name)
    assert img.shape[:2] == (int(np.ceil(doc.height)), int(np.ceil(doc.width)))


@pytest.mark.parametrize("min_lifetime,preview", [(0.0, False), (3.0, True)])
def test_vectorize_same_svg(tmp_path, backends, min_lifetime, preview):
    module, cli = backends
    full = dcurves.read_image(photo("fruits.jpg"))
    dcurves.write_image(full[::5, ::5], tmp_path / "bitmap.png")
    module.vectorize(str(tmp_path / "bitmap.png"), str(tmp_path / "module.svg"), min_lifetime, preview)
    cli.vectorize(str(tmp_path / "bitmap.png"), str(tmp_path / "cli.svg"), min_lifetime, preview)
    assert (tmp_path / "module.svg").read_bytes() == (tmp_path / "cli.svg").read_bytes()
    doc = dcurves.load(tmp_path / "module.svg")
    assert (doc.preview is not None) == preview and len(doc.curves) > 0


def test_errors_both_ways(tmp_path, backends, monkeypatch):
    animation = SAMPLES / "animation" / "sunrise.svg"
    for backend in backends:
        with pytest.raises(dcurves_backend.BackendError, match=r"(?s)dcurves render failed.*animation"):
            backend.render_png(str(animation), str(tmp_path / "x.png"))
        with pytest.raises(dcurves_backend.BackendError, match="dcurves vectorize failed"):
            backend.vectorize(str(tmp_path / "missing.png"), str(tmp_path / "x.svg"))
    assert not list(tmp_path.iterdir())
    monkeypatch.setenv("DCURVES", "/nonexistent/dcurves-cli")
    missing = dcurves_backend.choose()
    with pytest.raises(dcurves_backend.BackendError,
                       match="cannot find the dcurves command-line program '/nonexistent/dcurves-cli'"):
        missing.render_png(str(SAMPLES / "portrait.svg"), str(tmp_path / "x.png"))


def inkex_dir():
    return os.environ.get("DCURVES_INKEX_DIR", "/usr/share/inkscape/extensions")


def test_whole_extension_both_ways(tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([inkex_dir(), os.environ.get("PYTHONPATH", "")]),
               DCURVES=cli_path())
    probe = subprocess.run([sys.executable, "-c", "import inkex"], env=env, capture_output=True)
    if probe.returncode != 0:
        pytest.skip(f"inkex does not import from {inkex_dir()} (Debian: inkscape python3-lxml)")
    outputs = {}
    for backend in ("module", "cli"):
        out = tmp_path / f"{backend}.svg"
        result = subprocess.run([sys.executable, "dcurves_ext.py", "--effect=render", f"--output={out}",
                                 str(SAMPLES / "portrait.svg")], cwd=SOURCE_DIR / "inkscape",
                                env=dict(env, DCURVES_EXT_BACKEND=backend), capture_output=True, text=True)
        assert result.returncode == 0, result.stderr
        outputs[backend] = out.read_bytes()
    assert outputs["module"] == outputs["cli"]
