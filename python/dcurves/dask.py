# SPDX-License-Identifier: GPL-3.0-or-later
"""dcurves on Dask (docs/SCALE.md): one render cut into tiles, a folder of
photos, the frames of an animation, each spread over the workers of a
distributed.Client.

    from distributed import Client, LocalCluster
    import dcurves.dask
    client = Client(LocalCluster(n_workers=2, threads_per_worker=1))
    img = dcurves.dask.render_tiles("drawing.svg", 8192, tiles=(4, 4), client=client)
    results = dcurves.dask.vectorize_many(photos, "out/", client=client)
    results = dcurves.dask.animate("anim.svg", "frames/%04d.png", fps=24, client=client)

client=None runs the same tasks in this process, one after another: the
same results (the single-process reference).

Faults: a task whose worker dies (killed, out of memory) is rescheduled by
Dask on another worker (up to distributed.scheduler.allowed-failures deaths,
default 3); one that raises is retried `retries` times. render_tiles raises
the error of a tile that still fails; vectorize_many and animate report it
in that item's ItemResult, named, and finish the other items.

Progress: progress=callable is called on the client as progress(done,
total) each time an item is done; progress=True shows Dask's own progress
bar (distributed.progress); the dashboard (client.dashboard_link) shows the
tasks too.
"""

import dataclasses
import os
import pathlib
import time
from typing import Callable, List, Optional, Sequence, Tuple, Union

import numpy as np

import dcurves

__all__ = ["ItemResult", "animate", "chunk_ranges", "render_tiles", "vectorize_many"]

@dataclasses.dataclass
class ItemResult:
    """What one item of a batch did. item: the photo's path, or 'frames A-B'
    of an animation chunk; outputs: the files written; error: None, or
    'ErrorClass: message' naming the item (a frame of a chunk: 'frame K: ...');
    seconds: the item's time on its worker."""
    item: str
    outputs: List[str] = dataclasses.field(default_factory=list)
    error: Optional[str] = None
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        return self.error is None


def _describe(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


# ---------------------------------------------------------------- running

def _run(client, tasks, progress, retries):
    """Runs tasks [(key, fn, args)], returns {key: result or the exception}.
    With a client: one submit per task (retries= for errors raised; a lost
    worker's tasks are rescheduled by the scheduler), results taken as they
    complete. Without: in order, in this process."""
    total = len(tasks)
    out = {}
    if client is None:
        for done, (key, fn, args) in enumerate(tasks, 1):
            try:
                out[key] = fn(*args)
            except Exception as e:  # noqa: BLE001 - reported to the caller
                out[key] = e
            if callable(progress):
                progress(done, total)
        return out
    import distributed
    futures = {}
    for key, fn, args in tasks:
        f = client.submit(fn, *args, retries=retries, pure=False, key=f"{fn.__name__}-{key}-{_token()}")
        futures[f] = key
    if progress is True:
        distributed.progress(list(futures), notebook=False)
    for done, f in enumerate(distributed.as_completed(list(futures)), 1):
        key = futures[f]
        try:
            out[key] = f.result()
        except Exception as e:  # noqa: BLE001 - reported to the caller
            out[key] = e
        if callable(progress):
            progress(done, total)
    return out


def _token():
    return os.urandom(6).hex()


def _document_bytes(doc_or_path) -> bytes:
    """The document as SVG bytes (exact: load() of them gives the same curves)."""
    if isinstance(doc_or_path, dcurves.Document):
        doc = doc_or_path
    else:
        doc = dcurves.load(doc_or_path)
    return doc.to_svg().encode()


def _identity(data):
    return data


def _ship(client, data):
    """data as it goes into tasks: in-process itself; with a client the
    future of a task that returns it, sent once. Not client.scatter(): a
    scattered value lost with its worker is not recomputed, a task's is."""
    return data if client is None else client.submit(_identity, data, pure=False,
                                                     key=f"_input-{_token()}")


# ---------------------------------------------------------------- tiles

def _plan_task(doc_bytes, options):
    return dcurves.load(doc_bytes).make_plan(**options).to_bytes()


def _tile_task(doc_bytes, plan_bytes, tile, options):
    doc = dcurves.load(doc_bytes)
    plan = dcurves.Plan.from_bytes(plan_bytes) if plan_bytes is not None else None
    return doc.render(tile=tile, plan=plan, **options)


def render_tiles(doc_or_path, width: Optional[int] = None, tiles: Tuple[int, int] = (2, 2), *,
                 height: Optional[int] = None, scale: Optional[float] = None, blur: bool = True,
                 tolerance: float = 0.5 / 255, offset: float = 3.0, fast: bool = False,
                 background=(0.0, 0.0, 0.0), threads: int = 0, client=None,
                 out: Union[None, str, "os.PathLike[str]"] = None, bits: int = 8,
                 plan: bool = True, retries: int = 2,
                 progress: Union[None, bool, Callable[[int, int], None]] = None,
                 _task: Optional[Callable] = None):  # _task: the tile task (tests: fault injection)
    """Renders a document cut into tiles=(cols, rows), one task per tile,
    and stitches them: the (H, W, 3) float32 image of doc.render(width=...,
    ...) with every pixel within the tolerance of it, blur included; with
    out=PATH, that image written there (dcurves.write_image, bits) and PATH
    returned.

    doc_or_path: a Document, a path or the file's bytes (sent to the workers
    as SVG, exact). width/height/scale and the other options are
    Document.render()'s. plan=True: the coarse solve the tiles share
    (Document.make_plan) is made once, as a task, and its bytes go to the
    tiles; False: each tile makes it itself (same image, more work). A tile
    that fails after its retries raises its error (a dcurves.Error)."""
    cols, rows = tiles
    options = dict(width=width, height=height, scale=scale, blur=blur, tolerance=tolerance,
                   offset=offset, fast=fast, background=tuple(background), threads=threads)
    doc_bytes = _document_bytes(doc_or_path)
    doc = dcurves.load(doc_bytes)
    # The full size and every tile's rectangle, checked here (ArgumentError
    # for a bad size or more tiles than pixels) before any task runs.
    full_w, full_h = doc.output_size(width=width, height=height, scale=scale)
    rects = {(c, r): dcurves.tile_rect((c, r, cols, rows), full_w, full_h)
             for r in range(rows) for c in range(cols)}
    task = _task or _tile_task
    shipped = _ship(client, doc_bytes)
    if not plan:
        plan_bytes = None
    elif client is None:
        plan_bytes = _plan_task(doc_bytes, options)
    else:
        plan_bytes = client.submit(_plan_task, shipped, options, retries=retries, pure=False,
                                   key=f"_plan_task-{_token()}")
    results = _run(client, [((c, r), task, (shipped, plan_bytes, (c, r, cols, rows), options))
                            for (c, r) in rects], progress, retries)
    image = np.empty((full_h, full_w, 3), np.float32)
    for (c, r), (x0, y0, x1, y1) in rects.items():
        part = results[(c, r)]
        if isinstance(part, BaseException):
            raise part
        if part.shape != (y1 - y0, x1 - x0, 3):
            raise dcurves.InternalError(f"tile ({c}, {r}) of {cols}x{rows}: {part.shape[1]}x{part.shape[0]} px, "
                                        f"expected {x1 - x0}x{y1 - y0}")
        image[y0:y1, x0:x1] = part
    if out is None:
        return image
    dcurves.write_image(image, out, bits=bits)
    return os.fspath(out)


# ---------------------------------------------------------------- photos

def _vectorize_task(path, out_path, options, preview):
    start = time.perf_counter()
    try:
        doc = dcurves.vectorize(dcurves.read_image(path), **options)
        doc.save(out_path, preview=preview)  # atomic: a temporary file, then rename
        return ItemResult(path, [out_path], None, time.perf_counter() - start)
    except Exception as e:  # noqa: BLE001 - reported in the item's result
        return ItemResult(path, [], _describe(e), time.perf_counter() - start)


def vectorize_many(paths: Sequence[Union[str, "os.PathLike[str]"]], out_dir, *, client=None,
                   preview: bool = False, retries: int = 1,
                   progress: Union[None, bool, Callable[[int, int], None]] = None,
                   **options) -> List[ItemResult]:
    """Vectorizes photos, one task each: out_dir/NAME.svg for photo NAME.EXT
    (what dcurves.vectorize(dcurves.read_image(path), **options).save(...)
    writes, atomically). options: dcurves.vectorize()'s keywords. Returns one
    ItemResult per photo, in the order given; a photo that fails (unreadable,
    a lost worker beyond the scheduler's allowed failures) has its error
    there and the others are still done. The workers must see the paths and
    out_dir (a shared file system)."""
    out_dir = pathlib.Path(out_dir)
    if not out_dir.is_dir():
        raise dcurves.IoError(f"the output folder {out_dir} does not exist")
    items = [os.fspath(p) for p in paths]
    outs = [os.fspath(out_dir / (pathlib.Path(p).stem + ".svg")) for p in items]
    seen = {}
    for p, o in zip(items, outs):
        if o in seen:
            raise dcurves.ArgumentError(f"{p} and {seen[o]} would both be written to {o}")
        seen[o] = p
    # Absolute: a worker's working directory need not be ours.
    results = _run(client, [(k, _vectorize_task, (os.path.abspath(p), os.path.abspath(o), options, preview))
                            for k, (p, o) in enumerate(zip(items, outs))], progress, retries)
    for k, r in results.items():
        if isinstance(r, ItemResult):  # named as given
            r.item, r.outputs = items[k], [outs[k]] if r.outputs else []
    return [r if isinstance(r, ItemResult) else ItemResult(items[k], [], _describe(r))
            for k, r in sorted(results.items())]


# ---------------------------------------------------------------- frames

def _animate_task(anim_bytes, out_pattern, first, last, fps, options, cold):
    """Frames first..last (inclusive) with one Renderer: each frame
    warm-started from the previous one, as `dcurves animate`."""
    start = time.perf_counter()
    name = f"frames {first}-{last}"
    written, errors = [], []
    try:
        anim = dcurves.load_animation(anim_bytes)
    except Exception as e:  # noqa: BLE001 - reported in the item's result
        return ItemResult(name, [], _describe(e), time.perf_counter() - start)
    renderer = dcurves.Renderer(warm_start=not cold)
    for k in range(first, last + 1):
        try:
            img = renderer.render(anim.frame_at(anim.frame_time(k, fps)), **options)
            path = out_pattern % k
            dcurves.write_image(img, path)
            written.append(path)
        except Exception as e:  # noqa: BLE001 - reported; the chunk goes on, cold
            errors.append(f"frame {k}: {_describe(e)}")
            renderer.reset()
    return ItemResult(name, written, "; ".join(errors) or None, time.perf_counter() - start)


def chunk_ranges(frames: int, chunks: int) -> List[Tuple[int, int]]:
    """frames split into `chunks` contiguous ranges (first, last), sizes
    differing by at most one."""
    chunks = max(1, min(chunks, frames))
    edges = [k * frames // chunks for k in range(chunks + 1)]
    return [(edges[k], edges[k + 1] - 1) for k in range(chunks)]


def animate(anim_path, out_pattern: str, fps: float = 24, *, width: Optional[int] = None,
            height: Optional[int] = None, client=None, chunks: Optional[int] = None,
            cold: bool = False, threads: int = 0, retries: int = 1,
            progress: Union[None, bool, Callable[[int, int], None]] = None) -> List[ItemResult]:
    """Renders the frames of an animation file as `dcurves animate FILE -o
    out_pattern --fps fps` does (frame k at start + k/fps, written to
    out_pattern % k, e.g. 'frames/%04d.png'), split into `chunks` contiguous
    ranges of frames (default: one per worker thread, 1 in-process), one task
    each: a chunk is rendered by one Renderer, so every frame but its first
    is warm-started from the previous one. A chunk's frames are the same
    however it is scheduled (a retried chunk starts again from its first
    frame); a chunk boundary starts cold, which changes a frame by less than
    the tolerance. Returns one ItemResult per chunk, in frame order."""
    with open(anim_path, "rb") as f:
        anim_bytes = f.read()
    anim = dcurves.load_animation(anim_bytes)
    frames = anim.frame_count(fps)
    try:
        out_pattern % 0
    except (TypeError, ValueError) as e:
        raise dcurves.ArgumentError(f"out_pattern {out_pattern!r}: expected one %d conversion such as "
                                    f"frames/%04d.png ({e})") from None
    folder = pathlib.Path(out_pattern % 0).parent
    if not folder.is_dir():
        raise dcurves.IoError(f"the output folder {folder} does not exist")
    if chunks is None:
        chunks = 1 if client is None else max(1, sum(
            w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()))
    options = dict(width=width, height=height, threads=threads)
    out_pattern = os.path.abspath(out_pattern)  # a worker's working directory need not be ours
    shipped = _ship(client, anim_bytes)
    ranges = chunk_ranges(frames, chunks)
    results = _run(client, [(k, _animate_task, (shipped, out_pattern, a, b, fps, options, cold))
                            for k, (a, b) in enumerate(ranges)], progress, retries)
    return [r if isinstance(r, ItemResult) else ItemResult(f"frames {ranges[k][0]}-{ranges[k][1]}", [],
                                                             _describe(r))
            for k, r in sorted(results.items())]
