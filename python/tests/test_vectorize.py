# SPDX-License-Identifier: GPL-3.0-or-later
"""vectorize(): the same document as `dcurves vectorize` on the same pixels
and options, whatever the array's type and layout; options checked."""

import numpy as np
import pytest

import dcurves
from conftest import photo, run_cli
from test_render import counter_during

try:
    import png  # python3-png
except ImportError:  # pragma: no cover
    png = None


@pytest.fixture(scope="module")
def small_photo():
    """fruits.jpg (opencv-doc) at 1/6 size, as uint8 (H, W, 3)."""
    full = dcurves.read_image(photo("fruits.jpg"))
    return np.round(full[::6, ::6] * 255).astype(np.uint8)  # exact: the JPEG's levels


def cli_vectorize(tmp_path, pixels, *args, name="in.png"):
    source = tmp_path / name
    dcurves.write_image(pixels, source)
    out = tmp_path / "cli.svg"
    run_cli("vectorize", source, "-o", out, "--quiet", *args)
    return out


CUSTOM_ARGS = ["--scales", "12", "--despeckle", "8", "--color-fit", "3", "--min-lifetime", "2",
               "--no-blur", "--alphamax", "0.8", "--no-opticurve", "--canny-high", "0.08",
               "--color-tolerance", "3", "--threads", "1"]
CUSTOM = dict(scales=12, despeckle=8, color_fit=3, min_lifetime=2, blur=False, alphamax=0.8,
              opticurve=False, canny_high=0.08, color_tolerance=3, threads=1)


def test_defaults_match_cli(tmp_path, small_photo):
    out = cli_vectorize(tmp_path, small_photo)
    doc = dcurves.vectorize(small_photo)
    assert (doc.width, doc.height) == (small_photo.shape[1], small_photo.shape[0])
    assert len(doc.curves) > 10
    assert doc.to_svg() == out.read_text()


def test_options_match_cli(tmp_path, small_photo):
    out = cli_vectorize(tmp_path, small_photo, *CUSTOM_ARGS)
    doc = dcurves.vectorize(small_photo, **CUSTOM)
    assert doc.to_svg() == out.read_text()
    assert all(c.blur.shape == (0, 2) for c in doc.curves)  # blur=False
    assert doc.to_svg() != dcurves.vectorize(small_photo, color_fit=3, threads=1).to_svg()


def test_preview_matches_cli(tmp_path, small_photo):
    out = cli_vectorize(tmp_path, small_photo, "--color-fit", "0", "--preview")
    doc = dcurves.vectorize(small_photo, color_fit=0)
    doc.save(tmp_path / "py.svg", preview=True)
    assert (tmp_path / "py.svg").read_bytes() == out.read_bytes()
    assert doc.to_svg(preview=True) == out.read_text()


def test_types_and_layouts_give_the_same_document(small_photo):
    reference = dcurves.vectorize(small_photo, color_fit=2).to_svg()
    as_float = small_photo.astype(np.float32) / 255
    variants = {
        "float32": as_float,
        "float64": small_photo.astype(np.float64) / 255,
        "uint16": small_photo.astype(np.uint16) * 257,
        "rgba opaque": np.dstack([small_photo, np.full(small_photo.shape[:2], 255, np.uint8)]),
        "fortran order": np.asfortranarray(small_photo),
        "list": small_photo.tolist(),
    }
    for name, image in variants.items():
        if name == "list":
            image = np.asarray(image, dtype=np.uint8)
        assert dcurves.vectorize(image, color_fit=2).to_svg() == reference, name
    # A slice (non-contiguous view) reads through its strides.
    big = np.zeros((small_photo.shape[0] * 2, small_photo.shape[1] * 3, 4), np.float32)
    big[::2, 1::3, 2::-1] = as_float  # channels reversed, every other row, every third column
    view = big[::2, 1::3, 2::-1]
    assert not view.flags.c_contiguous
    assert dcurves.vectorize(view, color_fit=2).to_svg() == reference


@pytest.mark.skipif(png is None, reason="python3-png is missing")
def test_alpha_and_grey_as_the_cli_reads_them(tmp_path, small_photo):
    h, w, _ = small_photo.shape
    alpha = np.tile(np.linspace(0, 255, w).round().astype(np.uint8), (h, 1))
    rgba = np.dstack([small_photo, alpha])
    with open(tmp_path / "rgba.png", "wb") as f:
        png.Writer(w, h, greyscale=False, alpha=True).write(f, rgba.reshape(h, w * 4).tolist())
    run_cli("vectorize", tmp_path / "rgba.png", "-o", tmp_path / "rgba.svg", "--quiet",
            "--color-fit", "2", "--background", "#204060")
    doc = dcurves.vectorize(rgba, color_fit=2, background=(0x20 / 255, 0x40 / 255, 0x60 / 255))
    assert doc.to_svg() == (tmp_path / "rgba.svg").read_text()
    grey = small_photo[:, :, 1].copy()
    with open(tmp_path / "grey.png", "wb") as f:
        png.Writer(w, h, greyscale=True).write(f, grey.tolist())
    run_cli("vectorize", tmp_path / "grey.png", "-o", tmp_path / "grey.svg", "--quiet", "--color-fit", "2")
    assert dcurves.vectorize(grey, color_fit=2).to_svg() == (tmp_path / "grey.svg").read_text()


def test_read_image_then_vectorize_is_the_cli(tmp_path, small_photo):
    # What the Inkscape extension's module backend does.
    out = cli_vectorize(tmp_path, small_photo, "--color-fit", "2")
    img = dcurves.read_image(tmp_path / "in.png")
    assert dcurves.vectorize(img, color_fit=2).to_svg() == out.read_text()


def test_options_checked(small_photo):
    with pytest.raises(TypeError, match="unexpected keyword argument 'scale'"):
        dcurves.vectorize(small_photo, scale=3)
    with pytest.raises(TypeError):
        dcurves.vectorize(small_photo, scales=2.5)
    with pytest.raises(TypeError):
        dcurves.vectorize(small_photo, blur=1)
    with pytest.raises(TypeError):
        dcurves.vectorize(small_photo, min_lifetime="long")
    with pytest.raises(dcurves.ArgumentError):
        dcurves.vectorize(small_photo, despeckle=-1)
    with pytest.raises(dcurves.ArgumentError):
        dcurves.vectorize(small_photo, scales=0)
    with pytest.raises(dcurves.ArgumentError):
        dcurves.vectorize(small_photo[:, :, :0])
    with pytest.raises(dcurves.ArgumentError):
        dcurves.vectorize(small_photo.astype(np.int64))
    with pytest.raises(dcurves.ArgumentError):
        dcurves.vectorize(np.zeros((0, 5, 3), np.uint8))
    with pytest.raises(dcurves.ArgumentError):
        dcurves.vectorize(np.zeros(10, np.uint8))
    with pytest.raises(dcurves.LimitError):
        dcurves.vectorize(np.broadcast_to(np.zeros((1, 1, 3), np.uint8), (40000, 1, 3)))


def test_gil_released_while_vectorizing(small_photo):
    assert counter_during(lambda: dcurves.vectorize(small_photo, color_fit=1, threads=1)) > 100
