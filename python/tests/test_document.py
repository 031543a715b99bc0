# SPDX-License-Identifier: GPL-3.0-or-later
"""Loading (paths, bytes, the 2008 XML), the curves as live views, editing,
writing (SVG round trip, atomic save, .svgz, .xml)."""

import gzip
import pathlib

import numpy as np
import pytest

import dcurves
from conftest import PEER, SAMPLES, peer, run_cli


def sample(name="two-sides.svg"):
    return SAMPLES / name


def curves_equal(a, b):
    return len(a.curves) == len(b.curves) and all(x == y for x, y in zip(a.curves, b.curves))


def test_load_path_str_pathlike_bytes_agree():
    path = sample("portrait.svg")
    by_str = dcurves.load(str(path))
    by_path = dcurves.load(path)
    data = path.read_bytes()
    assert by_str == by_path
    for source in (data, bytearray(data), memoryview(data)):
        doc = dcurves.load(source)
        assert curves_equal(doc, by_str)
        assert (doc.width, doc.height) == (by_str.width, by_str.height)
    assert dcurves.load(gzip.compress(data)) == dcurves.load(data)


def test_load_2008_xml_matches_cli_info(cli):
    path = peer("zephyr.xml")
    doc = dcurves.load(path)
    assert (doc.width, doc.height) == (512, 512)
    assert len(doc.curves) == 87
    assert [c.id for c in doc.curves[:3]] == ["c0", "c1", "c2"]
    # The same document through the CLI (convert to SVG, read back).
    svg = pathlib.Path(__import__("tempfile").mkdtemp()) / "zephyr.svg"
    run_cli("convert", path, "-o", svg)
    assert curves_equal(doc, dcurves.load(svg))
    # Bytes are sniffed as the 2008 format; format= forces one.
    assert curves_equal(dcurves.load(path.read_bytes()), doc)
    assert curves_equal(dcurves.load(path.read_bytes(), format="xml"), doc)
    with pytest.raises(dcurves.Error):
        dcurves.load(path.read_bytes(), format="svg")
    with pytest.raises(dcurves.ArgumentError):
        dcurves.load(path, format="png")


def test_every_peer_file_loads():
    for name in ("face.xml", "fish.xml", "lady_bug.xml", "poivron.xml", "zephyr.xml"):
        doc = dcurves.load(peer(name))
        assert len(doc.curves) > 0 and doc.width > 0


def test_to_xml_round_trip_keeps_geometry():
    doc = dcurves.load(sample("crossing.svg"))
    back = dcurves.load(doc.to_xml().encode())
    assert len(back.curves) == len(doc.curves)
    for a, b in zip(doc.curves, back.curves):
        np.testing.assert_allclose(a.points, b.points, atol=1e-9)
        np.testing.assert_allclose(a.left[:, 1:], b.left[:, 1:], atol=0.5 / 255 + 1e-12)


def test_svg_round_trip_is_exact(tmp_path):
    for path in list(SAMPLES.glob("*.svg")) + [peer("lady_bug.xml")]:
        doc = dcurves.load(path)
        text = doc.to_svg()
        back = dcurves.load(text.encode())
        assert curves_equal(back, doc), path
        assert (back.width, back.height) == (doc.width, doc.height)
        assert back.to_svg() == text  # deterministic
        # save() writes the same text (and .svgz its gzip).
        doc.save(tmp_path / "a.svg")
        assert (tmp_path / "a.svg").read_text() == text
        doc.save(tmp_path / "a.svgz")
        assert gzip.decompress((tmp_path / "a.svgz").read_bytes()).decode() == text
        doc.save(str(tmp_path / "a.xml"))
        assert (tmp_path / "a.xml").read_text() == doc.to_xml()


def test_save_matches_cli_convert(tmp_path):
    path = sample("portrait.svg")
    run_cli("convert", path, "-o", tmp_path / "cli.svg")
    dcurves.load(path).save(tmp_path / "py.svg")
    assert (tmp_path / "py.svg").read_bytes() == (tmp_path / "cli.svg").read_bytes()


def test_save_is_atomic_and_checked(tmp_path):
    doc = dcurves.load(sample())
    target = tmp_path / "out.svg"
    target.write_text("old")
    target.chmod(0o444)
    with pytest.raises(dcurves.IoError) as info:
        doc.save(target)
    assert isinstance(info.value, OSError)
    assert target.read_text() == "old"
    doc.save(target, force=True)
    assert dcurves.load(target) == dcurves.load(doc.to_svg().encode())
    with pytest.raises(dcurves.IoError):
        doc.save(tmp_path / "missing-folder" / "x.svg")
    with pytest.raises(dcurves.ArgumentError):
        doc.save(tmp_path / "x.png")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.svg"]  # no temporary file left


def test_curve_attributes():
    doc = dcurves.load(sample("two-sides.svg"))
    c = doc.curves[0]
    assert c.id == "s-curve"
    assert c.points.dtype == np.float64 and c.points.shape == (4, 2)
    assert c.segment_count == 1
    assert c.left.shape[1] == 4 and c.right.shape[1] == 4
    assert c.blur.shape == (0, 2)
    assert c.closed is False
    np.testing.assert_allclose(c.left_color(0), c.left[0, 1:])
    np.testing.assert_allclose(c.right_color(1), c.right[-1, 1:])
    assert c.blur_sigma(0.5) == 0
    # Arrays are read-only copies: in-place edits are refused, not lost.
    with pytest.raises(ValueError):
        c.points[0, 0] = 1
    assert "s-curve" in repr(c) and "Document" in repr(doc)


def test_edits_are_reflected_in_the_render():
    doc = dcurves.load(sample("two-sides.svg"))
    before = doc.render(width=64, blur=False)
    view = doc.curves[0]
    red = np.array([[0, 1, 0, 0], [1, 1, 0, 0]], dtype=float)
    view.left = red
    view.right = red
    np.testing.assert_array_equal(doc.curves[0].left, red)
    after = doc.render(width=64, blur=False)
    assert not np.array_equal(before, after)
    # Both sides red: the whole picture is red.
    np.testing.assert_allclose(after, np.broadcast_to([1, 0, 0], after.shape), atol=1 / 255)
    # The SVG written carries the edit.
    back = dcurves.load(doc.to_svg().encode())
    np.testing.assert_array_equal(back.curves[0].left, red)


def test_points_id_blur_lifetime_closed_edits():
    doc = dcurves.load(sample("two-sides.svg"))
    c = doc.curves[0]
    p = c.points + 10
    c.points = p
    np.testing.assert_array_equal(doc.curves[0].points, p)
    c.points = p.tolist()  # any array-like
    c.id = "renamed"
    c.blur = [[0, 1.5], [1, 3.0]]
    c.lifetime = 7.5
    back = dcurves.load(doc.to_svg().encode()).curves[0]
    assert back.id == "renamed" and back.lifetime == 7.5
    np.testing.assert_array_equal(back.blur, [[0, 1.5], [1, 3.0]])
    c.lifetime = None
    c.blur = None
    assert doc.curves[0].lifetime is None and doc.curves[0].blur.shape == (0, 2)
    with pytest.raises(ValueError):
        c.points = np.zeros((5, 2))  # not 3n+1
    with pytest.raises(ValueError):
        c.left = np.zeros((2, 3))


def test_invalid_edit_is_reported_when_used():
    doc = dcurves.load(sample("two-sides.svg"))
    doc.curves[0].left = [[1, 1, 0, 0], [0, 0, 1, 0]]  # unsorted stops
    with pytest.raises(dcurves.InvalidError):
        doc.render(width=16)
    with pytest.raises(dcurves.InvalidError):
        doc.to_svg()
    with pytest.raises(dcurves.InvalidError):
        doc.validate()
    doc.curves[0].left = [[0, 1, 0, 0]]
    doc.validate()
    assert doc.render(width=16).shape == (16, 16, 3)


def test_curve_list_structure_and_stale_views():
    doc = dcurves.load(sample("crossing.svg"))
    n = len(doc.curves)
    assert n >= 2
    ids = [c.id for c in doc.curves]
    assert [c.id for c in doc.curves[::-1]] == ids[::-1]
    assert doc.curves[-1].id == ids[-1]
    with pytest.raises(IndexError):
        doc.curves[n]
    first, last = doc.curves[0], doc.curves[n - 1]
    copy = last.copy()
    copy.id = "copy"
    doc.curves.append(copy)
    assert len(doc.curves) == n + 1 and doc.curves[n].id == "copy"
    assert last.id == ids[-1]  # append keeps views
    del doc.curves[0]
    assert [c.id for c in doc.curves] == ids[1:] + ["copy"]
    with pytest.raises(IndexError):
        first.id  # stale after a removal
    doc.curves.insert(0, copy)  # a duplicate id: invalid until renamed
    with pytest.raises(dcurves.InvalidError):
        doc.validate()
    doc.curves[0].id = "front"
    doc.validate()
    doc.curves[1] = doc.curves[0]
    assert doc.curves[1] == doc.curves[0]


def test_new_document_and_curve():
    doc = dcurves.Document(40, 30)
    assert len(doc.curves) == 0 and doc.width == 40
    img = doc.render(background=(0.25, 0.5, 0.75))
    assert img.shape == (30, 40, 3)
    np.testing.assert_allclose(img, np.broadcast_to([0.25, 0.5, 0.75], img.shape), atol=1e-6)
    c = dcurves.Curve(points=[[5, 15], [15, 5], [25, 25], [35, 15]],
                      left=[[0, 1, 1, 1]], right=[[0, 0, 0, 0]], id="wave", lifetime=3)
    doc.curves.append(c)
    c.id = "detached"  # the document holds a copy
    assert doc.curves[0].id == "wave"
    img = doc.render()
    assert img.min() < 0.2 and img.max() > 0.8
    back = dcurves.load(doc.to_svg().encode())
    assert back.curves[0] == doc.curves[0]
    assert doc.copy() == doc
    other = doc.copy()
    other.curves[0].id = "x"
    assert other != doc and doc.curves[0].id == "wave"


def test_info_and_preview(tmp_path):
    doc = dcurves.load(sample("portrait.svg"))
    info = doc.info()
    assert info["curves"] == len(doc.curves)
    assert info["segments"] == sum(c.segment_count for c in doc.curves)
    assert doc.space == "srgb"
    doc.save(tmp_path / "p.svg", preview=True, preview_size=64)
    back = dcurves.load(tmp_path / "p.svg")
    assert back.preview is not None and back.preview[:8] == b"\x89PNG\r\n\x1a\n"
    # The preview is the render at most 64 px on its longest side.
    png = tmp_path / "preview.png"
    png.write_bytes(back.preview)
    img = dcurves.read_image(png)
    assert max(img.shape[:2]) == 64
    assert "dcv:role=\"preview\"" not in back.to_svg()  # not written back unless asked


def test_load_warnings_are_python_warnings():
    import re
    import warnings
    doc = dcurves.Document(200, 100)
    doc.curves.append(dcurves.Curve(points=[[20, 20], [60, 80], [120, 10], [180, 60]],
                                    left=[[0, 1, 0, 0]], right=[[0, 0, 0, 1]], id="arc"))
    text = doc.to_svg()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a clean file warns nothing
        dcurves.load(text.encode())
    # Another editor's horizontal flip baked into d (spec §5.6): the reader
    # swaps the sides back and warns.
    mirrored = re.sub(r"(\d+),(\d+)", lambda m: f"{200 - int(m.group(1))},{m.group(2)}", text)
    with pytest.warns(dcurves.ReadWarning, match=r"<memory>:.*warning: curve 'arc'.*mirrored"):
        back = dcurves.load(mirrored.encode())
    np.testing.assert_array_equal(back.curves[0].left, doc.curves[0].right)


def test_non_contiguous_memoryview_is_refused():
    data = (SAMPLES / "two-sides.svg").read_bytes()
    with pytest.raises(BufferError):
        dcurves.load(memoryview(data)[::2])
    assert dcurves.load(memoryview(data)[:]) == dcurves.load(data)
