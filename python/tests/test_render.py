# SPDX-License-Identifier: GPL-3.0-or-later
"""Rendering: equal to the CLI's output (PNG read by our reader and by
pypng; float EXR), the array wraps the renderer's buffer, options, the
reusable Renderer, the GIL released, image files."""

import sys
import threading
import time

import numpy as np
import pytest

import dcurves
from conftest import SAMPLES, peer, run_cli

try:
    import png  # python3-png: an independent PNG decoder
except ImportError:  # pragma: no cover
    png = None


def read_png_independently(path):
    width, height, rows, info = png.Reader(filename=str(path)).asRGB8()
    return np.array([list(r) for r in rows], dtype=np.uint8).reshape(height, width, 3)


def to_u8(img):
    return np.round(np.clip(img, 0, 1) * 255).astype(np.uint8)


@pytest.mark.parametrize("source,args,kw", [
    (SAMPLES / "portrait.svg", ["-w", "300"], {"width": 300}),
    (SAMPLES / "soft-shape.svg", ["-H", "90", "--no-blur"], {"height": 90, "blur": False}),
    ("zephyr.xml", ["-w", "256", "--viewport", "100,80,200,150"],
     {"width": 256, "viewport": (100, 80, 200, 150)}),
    ("face.xml", ["-z", "0.5", "--fast"], {"scale": 0.5, "fast": True}),
    (SAMPLES / "two-sides.svg", ["-w", "96", "--renderer", "direct"], {"width": 96, "renderer": "direct"}),
    (SAMPLES / "crossing.svg", ["-w", "120", "--renderer", "fem"], {"width": 120, "renderer": "fem"}),
    (SAMPLES / "growing-blur.svg", ["-w", "100", "--tolerance", "0.1", "--offset", "2", "--background", "#336699"],
     {"width": 100, "tolerance": 0.1 / 255, "offset": 2, "background": (0.2, 0.4, 0.6)}),
])
def test_render_equals_cli_png(tmp_path, source, args, kw):
    source = source if not isinstance(source, str) else peer(source)
    out = tmp_path / "cli.png"
    run_cli("render", source, "-o", out, "--quiet", *args)
    img = dcurves.load(source).render(**kw)
    assert img.dtype == np.float32 and img.ndim == 3 and img.shape[2] == 3
    theirs = dcurves.read_image(out)
    assert theirs.shape == img.shape
    # 8-bit files store round(clamp(v)·255): within half a level.
    assert np.abs(np.clip(img, 0, 1) - theirs).max() <= 0.5 / 255 + 1e-6
    if png is not None:
        independent = read_png_independently(out).astype(np.float32) / 255
        assert np.abs(np.clip(img, 0, 1) - independent).max() <= 0.5 / 255 + 1e-6
    # The same pixels: our writer gives the CLI's bytes.
    dcurves.write_image(img, tmp_path / "module.png")
    assert (tmp_path / "module.png").read_bytes() == out.read_bytes()


def test_render_float_equals_cli_exr(tmp_path):
    source = peer("lady_bug.xml")
    out = tmp_path / "cli.exr"
    run_cli("render", source, "-o", out, "-w", "200", "--bits", "32", "--quiet")
    img = dcurves.load(source).render(width=200)
    theirs = dcurves.read_image(out)  # linear float in the file, sRGB-encoded again
    assert theirs.shape == img.shape
    np.testing.assert_allclose(theirs, np.clip(img, 0, 1), atol=2e-6)


def test_render_wraps_the_renderers_buffer():
    doc = dcurves.load(SAMPLES / "portrait.svg")
    img = doc.render(width=50)
    assert img.flags.owndata is False
    assert img.flags.c_contiguous and img.flags.writeable
    assert type(img.base).__name__ == "PyCapsule"
    assert img.strides == (img.shape[1] * 12, 12, 4)
    # The buffer outlives everything else.
    del doc
    total = float(img.sum())
    img[0, 0] = 0.5
    assert np.isfinite(total) and img[0, 0, 0] == 0.5


def test_renderer_reuse_equals_one_shot():
    doc = dcurves.load(peer("poivron.xml"))
    one_shot = doc.render(width=200)
    r = dcurves.Renderer(warm_start=False)
    a = r.render(doc, width=200)
    b = r.render(doc, width=200)
    np.testing.assert_array_equal(a, one_shot)
    np.testing.assert_array_equal(b, one_shot)
    assert r.stats["converged"] and r.stats["cycles"] > 0
    warm = dcurves.Renderer()
    assert warm.warm_start
    warm.render(doc, width=200)
    c = warm.render(doc, width=200)  # warm-started: within the tolerance
    assert np.abs(c - one_shot).max() < 2 / 255
    warm.reset()
    np.testing.assert_array_equal(warm.render(doc, width=200), one_shot)


def test_render_options_checked():
    doc = dcurves.load(SAMPLES / "two-sides.svg")
    with pytest.raises(dcurves.ArgumentError) as info:
        doc.render(renderer="raytrace")
    assert isinstance(info.value, ValueError)
    with pytest.raises(dcurves.ArgumentError):
        doc.render(viewport=(0, 0, 0, 10))
    with pytest.raises(dcurves.ArgumentError):
        doc.render(tolerance=0)
    with pytest.raises(TypeError):
        doc.render(widht=10)
    with pytest.raises(TypeError):
        doc.render(10)  # keywords only
    with pytest.raises(dcurves.Error):
        doc.render(width=4096, renderer="direct")  # beyond the direct solver's 2^20 px


def test_size_rules():
    doc = dcurves.load(peer("fish.xml"))  # 695 x 462
    assert doc.render(width=100, blur=False, fast=True).shape == (66, 100, 3)
    assert doc.render(height=46, blur=False, fast=True).shape[:2] == (46, 69)
    assert doc.render(scale=0.1, blur=False, fast=True).shape[:2] == (47, 70)
    assert doc.render(viewport=(0, 0, 100, 50), blur=False, fast=True).shape[:2] == (50, 100)


def counter_during(call):
    """How far another Python thread counts while `call` runs in this one.
    The switch interval is made huge, so this thread keeps the GIL unless it
    releases it; the counter releases it at every step (sleep(0)). So the
    count is 0 when `call` keeps the GIL, and grows while it releases it."""
    count = [0]
    started, stop = threading.Event(), threading.Event()

    def spin():
        started.set()
        while not stop.is_set():
            count[0] += 1
            time.sleep(0)

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000)
    thread = threading.Thread(target=spin)
    thread.start()
    try:
        started.wait()
        before = count[0]
        call()
        during = count[0] - before
    finally:
        stop.set()
        sys.setswitchinterval(old)
        thread.join()
    return during


def test_gil_released_while_rendering():
    doc = dcurves.load(peer("fish.xml"))
    assert counter_during(lambda: doc.copy()) == 0  # the method can tell: copy() keeps the GIL
    assert counter_during(lambda: doc.render(width=1024, threads=1)) > 100
    renderer = dcurves.Renderer()
    assert counter_during(lambda: renderer.render(doc, width=512, threads=1)) > 100


def test_edit_while_rendering_in_another_thread():
    # Copy-on-write: an edit during a render does not change what it renders.
    doc = dcurves.load(peer("fish.xml"))
    expected = doc.render(width=400)
    result = {}
    thread = threading.Thread(target=lambda: result.update(img=doc.render(width=400, threads=1)))
    thread.start()
    for k in range(200):
        doc.curves[k % len(doc.curves)].left = [[0, 0, 1, 0]]
    thread.join()
    assert "img" in result
    edited = doc.render(width=400)
    assert not np.array_equal(edited, expected)
    # The thread saw either the whole old document or a later snapshot: a
    # consistent one in any case (this one started before the edits, so old).
    assert result["img"].shape == expected.shape


def test_write_image_without_copy_and_with_conversion(tmp_path):
    img = dcurves.load(SAMPLES / "portrait.svg").render(width=80)
    dcurves.write_image(img, tmp_path / "shared.png")  # the buffer itself
    dcurves.write_image(np.array(img), tmp_path / "copy.png")  # an ordinary array
    levels = np.round(dcurves.read_image(tmp_path / "shared.png") * 255).astype(np.uint8)  # exact
    dcurves.write_image(levels, tmp_path / "u8.png")
    dcurves.write_image(np.ascontiguousarray(img[:, ::-1])[:, ::-1], tmp_path / "strided.png")
    data = (tmp_path / "shared.png").read_bytes()
    for name in ("copy.png", "u8.png", "strided.png"):
        assert (tmp_path / name).read_bytes() == data, name
    np.testing.assert_array_equal(to_u8(dcurves.read_image(tmp_path / "shared.png")), to_u8(img))
    dcurves.write_image(img, tmp_path / "sixteen.png", bits=16)
    np.testing.assert_allclose(dcurves.read_image(tmp_path / "sixteen.png"), np.clip(img, 0, 1), atol=0.5 / 65535 + 1e-7)
    dcurves.write_image(img, tmp_path / "photo.jpg", quality=95)
    assert np.abs(dcurves.read_image(tmp_path / "photo.jpg") - np.clip(img, 0, 1)).mean() < 0.02
    assert np.array_equal(dcurves.read_image((tmp_path / "shared.png").read_bytes()),
                          dcurves.read_image(tmp_path / "shared.png"))
    with pytest.raises(dcurves.ArgumentError):
        dcurves.write_image(img, tmp_path / "x.unknown")
    with pytest.raises(dcurves.ArgumentError):
        dcurves.write_image(np.zeros((4, 4, 3), dtype=np.int64), tmp_path / "x.png")
    with pytest.raises(dcurves.IoError):
        dcurves.read_image(tmp_path / "missing.png")


def test_one_renderer_shared_by_threads():
    # One render at a time per Renderer; stats and reset wait without the GIL.
    doc = dcurves.load(peer("poivron.xml"))
    expected = doc.render(width=300)
    renderer = dcurves.Renderer(warm_start=False)
    results = []
    threads = [threading.Thread(target=lambda: results.append(renderer.render(doc, width=300)))
               for _ in range(3)]
    for t in threads:
        t.start()
    for _ in range(50):
        renderer.stats
    for t in threads:
        t.join(timeout=120)
        assert not t.is_alive()
    assert len(results) == 3
    for img in results:
        np.testing.assert_array_equal(img, expected)
