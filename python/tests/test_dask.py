# SPDX-License-Identifier: GPL-3.0-or-later
"""dcurves.dask on a LocalCluster of 2 worker processes: tiled renders,
photo batches and animation chunks equal their single-process results
(client=None) and the untiled render; a bad item is reported by name while
the others finish; a worker killed mid-tile is replaced and the tile
retried; bad tiles and plans raise dcurves errors."""

import os
import pathlib
import pickle

import numpy as np
import pytest

import dcurves
from conftest import SAMPLES, peer

distributed = pytest.importorskip("distributed", reason="distributed (Dask) is missing")
import dcurves.dask as dd  # noqa: E402 - after the skip

TOL = 0.5 / 255
ANIMATION = SAMPLES / "animation" / "sunrise.svg"


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=50,
                                       env={"DCURVES_THREADS": "1"})
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


def sources():
    return [SAMPLES / "portrait.svg", peer("fish.xml")]


# ---------------------------------------------------------------- tiles

@pytest.mark.parametrize("name", ["portrait.svg", "fish.xml"])
@pytest.mark.parametrize("blur", [True, False])
def test_render_tiles_equal(client, name, blur):
    path = SAMPLES / name if name.endswith(".svg") else peer(name)
    doc = dcurves.load(path)
    W = 256
    whole = doc.render(width=W, blur=blur)
    local = dd.render_tiles(path, W, tiles=(3, 2), blur=blur)
    done = []
    remote = dd.render_tiles(path, W, tiles=(3, 2), blur=blur, client=client,
                             progress=lambda k, n: done.append((k, n)))
    assert local.shape == remote.shape == whole.shape and local.dtype == np.float32
    # The same tasks in or out of process: the same pixels.
    assert np.array_equal(local, remote)
    assert np.abs(remote - whole).max() <= TOL
    assert done[-1] == (6, 6) and len(done) == 6


def test_render_tiles_to_file_and_without_plan(client, tmp_path):
    path = SAMPLES / "portrait.svg"
    out = dd.render_tiles(path, 200, tiles=(2, 2), client=client, out=tmp_path / "t.png", plan=False)
    assert out == str(tmp_path / "t.png")
    whole = dcurves.load(path).render(width=200)
    assert np.abs(dcurves.read_image(out) - np.clip(whole, 0, 1)).max() <= TOL + 0.5 / 255 + 1e-6


def test_tile_errors():
    doc = dcurves.load(SAMPLES / "portrait.svg")
    with pytest.raises(dcurves.ArgumentError):
        doc.render(width=128, tile=(2, 0, 2, 2))
    with pytest.raises(dcurves.ArgumentError):
        doc.render(width=128, tile=(0, -1, 2, 2))
    with pytest.raises(dcurves.ArgumentError):
        dcurves.tile_rect((0, 0, 200, 1), 128, 128)  # more tiles than pixels
    with pytest.raises(dcurves.ArgumentError):
        dd.render_tiles(doc, 16, tiles=(32, 1))
    assert dcurves.tile_rect((1, 1, 3, 2), 256, 101) == (85, 50, 170, 101)
    with pytest.raises(dcurves.ArgumentError):
        doc.render(width=128, tile=(0, 0, 2, 2), viewport=(0, 0, 10, 10))


def test_plan_checked_and_picklable():
    doc = dcurves.load(SAMPLES / "portrait.svg")
    other = dcurves.load(SAMPLES / "two-sides.svg")
    plan = doc.make_plan(width=128)
    assert (plan.width, plan.height) == doc.output_size(width=128)
    again = pickle.loads(pickle.dumps(plan))
    assert again.key == plan.key and again.to_bytes() == plan.to_bytes()
    tile = doc.render(width=128, tile=(1, 0, 2, 2), plan=again)
    assert np.array_equal(tile, doc.render(width=128, tile=(1, 0, 2, 2), plan=plan))
    with pytest.raises(dcurves.ArgumentError, match="plan"):
        other.render(width=128, tile=(0, 0, 2, 2), plan=plan)  # another document
    with pytest.raises(dcurves.ArgumentError, match="plan"):
        doc.render(width=130, tile=(0, 0, 2, 2), plan=plan)   # another size
    with pytest.raises(dcurves.ArgumentError, match="plan"):
        doc.render(width=128, tile=(0, 0, 2, 2), plan=plan, blur=False)  # other options
    with pytest.raises(dcurves.ArgumentError):
        doc.render(width=128, plan=plan)  # a plan without a tile
    with pytest.raises(dcurves.ParseError):
        dcurves.Plan.from_bytes(b"not a plan")
    with pytest.raises(dcurves.ParseError):
        dcurves.Plan.from_bytes(plan.to_bytes()[:-1])


# A tile task that kills its own worker process the first time it runs (the
# marker file says it has); pickled by reference: the workers import this
# module (their sys.path is the test process's).
def killing_tile_task(doc_bytes, plan_bytes, tile, options):
    marker = pathlib.Path(options.pop("_marker"))
    if tile[:2] == (1, 0) and not marker.exists():
        marker.write_text(str(os.getpid()))
        os._exit(1)
    return dd._tile_task(doc_bytes, plan_bytes, tile, options)


def test_worker_killed_mid_tile(client, tmp_path):
    path = SAMPLES / "portrait.svg"
    marker = tmp_path / "killed"
    reference = dd.render_tiles(path, 256, tiles=(2, 2))

    # A closure: cloudpickle sends it by value; it calls killing_tile_task by reference.
    def task(doc_bytes, plan_bytes, tile, options):
        return killing_tile_task(doc_bytes, plan_bytes, tile, dict(options, _marker=str(marker)))

    img = dd.render_tiles(path, 256, tiles=(2, 2), client=client, _task=task)
    assert marker.exists() and int(marker.read_text()) != os.getpid()  # a worker died
    assert np.array_equal(img, reference)
    client.wait_for_workers(2, timeout=60)  # its nanny started a new one


# ---------------------------------------------------------------- photos

def make_photos(folder):
    y, x = np.mgrid[0:48, 0:64]
    paths = []
    for k in range(3):
        img = np.zeros((48, 64, 3), np.float32)
        img[...] = (0.2 + 0.2 * k, 0.5, 0.8 - 0.2 * k)
        disc = (x - 20 - 8 * k) ** 2 + (y - 24) ** 2 < (10 + 2 * k) ** 2
        img[disc] = (0.9, 0.3 * k, 0.1)
        img[y > 40] = (0.1, 0.6, 0.2)
        p = folder / f"photo{k}.png"
        dcurves.write_image(img, p)
        paths.append(p)
    return paths


def test_vectorize_many(client, tmp_path):
    photos = make_photos(tmp_path)
    bad = tmp_path / "missing.png"
    items = photos[:2] + [bad] + photos[2:]
    for mode in ("local", "cluster"):
        out = tmp_path / mode
        out.mkdir()
        done = []
        results = dd.vectorize_many(items, out, client=None if mode == "local" else client,
                                    progress=lambda k, n: done.append(k), threads=1)
        assert [r.item for r in results] == [str(p) for p in items]
        assert [r.ok for r in results] == [True, True, False, True]
        assert "missing.png" in results[2].error and results[2].error.startswith("IoError")
        assert sorted(done) == [1, 2, 3, 4]
        for p, r in zip(photos, [results[0], results[1], results[3]]):
            expected = dcurves.vectorize(dcurves.read_image(p), threads=1).to_svg()
            assert r.outputs == [str(out / (p.stem + ".svg"))]
            assert pathlib.Path(r.outputs[0]).read_text() == expected
        assert sorted(f.name for f in out.iterdir()) == ["photo0.svg", "photo1.svg", "photo2.svg"]


def test_vectorize_many_checks(tmp_path):
    with pytest.raises(dcurves.IoError):
        dd.vectorize_many([tmp_path / "a.png"], tmp_path / "nowhere")
    with pytest.raises(dcurves.ArgumentError, match="both"):
        dd.vectorize_many([tmp_path / "a.png", tmp_path / "x" / "a.jpg"], tmp_path)


# ---------------------------------------------------------------- frames

def read_frames(pattern, n):
    return [dcurves.read_image(pattern % k) for k in range(n)]


def test_animate(client, tmp_path):
    anim = dcurves.load_animation(ANIMATION)
    fps, W = 4, 96
    n = anim.frame_count(fps)
    assert n == int(anim.duration * fps) + 1 and n >= 8
    # Serial: one Renderer, every frame warm-started from the previous (the CLI's frames).
    renderer = dcurves.Renderer()
    serial = [renderer.render(anim.frame_at(anim.frame_time(k, fps)), width=W) for k in range(n)]
    for sub in ("one", "local", "cluster"):
        (tmp_path / sub).mkdir()
    one = dd.animate(ANIMATION, str(tmp_path / "one" / "%03d.png"), fps, width=W)
    assert [r.item for r in one] == [f"frames 0-{n - 1}"] and one[0].ok
    local = dd.animate(ANIMATION, str(tmp_path / "local" / "%03d.png"), fps, width=W, chunks=3)
    remote = dd.animate(ANIMATION, str(tmp_path / "cluster" / "%03d.png"), fps, width=W, chunks=3,
                        client=client)
    assert [r.item for r in remote] == [r.item for r in local] == \
        [f"frames {a}-{b}" for a, b in dd.chunk_ranges(n, 3)]
    assert all(r.ok for r in remote) and sum(len(r.outputs) for r in remote) == n
    for k, (a, b, c, s) in enumerate(zip(read_frames(str(tmp_path / "one" / "%03d.png"), n),
                                         read_frames(str(tmp_path / "local" / "%03d.png"), n),
                                         read_frames(str(tmp_path / "cluster" / "%03d.png"), n),
                                         serial)):
        assert np.array_equal(b, c), k  # the same chunks: the same files
        assert np.abs(a - np.clip(s, 0, 1)).max() <= 0.5 / 255 + 1e-6, k  # one chunk: the serial frames
        # A chunk's first frame starts cold: each within the tolerance of the exact solution.
        assert np.abs(c - a).max() <= 2 * TOL + 1 / 255 + 1e-6, k


def test_animate_frame_errors(tmp_path):
    anim = dcurves.load_animation(ANIMATION)
    with pytest.raises(dcurves.ArgumentError):
        anim.frame_time(anim.frame_count(4), 4)
    with pytest.raises(dcurves.ArgumentError):
        anim.frame_count(0)
    with pytest.raises(dcurves.IoError):
        dd.animate(ANIMATION, str(tmp_path / "nowhere" / "%03d.png"), 4)
    with pytest.raises(dcurves.ArgumentError):
        dd.animate(ANIMATION, str(tmp_path / "frame.png"), 4)
    assert dd.chunk_ranges(10, 3) == [(0, 2), (3, 5), (6, 9)]
    assert dd.chunk_ranges(2, 5) == [(0, 0), (1, 1)]
