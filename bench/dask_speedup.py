#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""dcurves.dask.render_tiles on one process against a LocalCluster
(docs/SCALE.md, "Measured speed-up"): a peer file at --width px cut into
--tiles, client=None (one process, DCURVES_THREADS=1) and a LocalCluster of
--workers processes x 1 thread, medians of --rounds after one untimed run of
each; beside them the untiled one-thread render, the plan's time and size
and the per-tile cost (tiles rendered in this process with the plan).

  PYTHONPATH=build/python /usr/bin/python3 bench/dask_speedup.py \\
      [--file ../shared/peer-samples/orzan2008/fish.xml] [--width 4096] [--tiles 4x4] \\
      [--workers 2] [--rounds 3]

Prints a table (seconds) and the projection to N machines of one worker
each: plan + tiles * per_tile / N + overhead, the overhead being what the
cluster run took beyond plan + tiles * per_tile / workers (scheduling, moving
the plan and the tiles).
"""

import argparse
import os
import pathlib
import statistics
import time

os.environ["DCURVES_THREADS"] = "1"  # before the library reads it

import dcurves  # noqa: E402
import dcurves.dask as dd  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]


def timed(fn, rounds):
    fn()  # untimed: caches, the workers' imports
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--file", default=str(ROOT.parent / "shared" / "peer-samples" / "orzan2008" / "fish.xml"))
    ap.add_argument("--width", type=int, default=4096)
    ap.add_argument("--tiles", default="4x4")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    cols, rows = (int(v) for v in a.tiles.split("x"))
    doc = dcurves.load(a.file)
    W, H = doc.output_size(width=a.width)
    n = cols * rows

    untiled = timed(lambda: doc.render(width=a.width), a.rounds)
    plan_s = timed(lambda: doc.make_plan(width=a.width), a.rounds)
    plan = doc.make_plan(width=a.width)
    plan_size = len(plan.to_bytes())

    def all_tiles():
        for r in range(rows):
            for c in range(cols):
                doc.render(width=a.width, tile=(c, r, cols, rows), plan=plan)

    per_tile = timed(all_tiles, a.rounds) / n
    local = timed(lambda: dd.render_tiles(doc, a.width, tiles=(cols, rows)), a.rounds)

    import distributed
    with distributed.LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=50,
                                  env={"DCURVES_THREADS": "1"}) as cluster, \
            distributed.Client(cluster) as client:
        remote = timed(lambda: dd.render_tiles(doc, a.width, tiles=(cols, rows), client=client),
                       a.rounds)

    overhead = remote - (plan_s + n * per_tile / a.workers)
    print(f"{pathlib.Path(a.file).name} at {W}x{H}, {cols}x{rows} tiles, medians of {a.rounds} (s)")
    print(f"  untiled render, 1 thread           {untiled:8.3f}")
    print(f"  plan (make_plan)                   {plan_s:8.3f}   {plan_size / 1e6:.2f} MB "
          f"({plan.width}x{plan.height})")
    print(f"  per tile (with the plan)           {n and per_tile:8.3f}   x {n} = {n * per_tile:.3f}")
    print(f"  render_tiles, client=None          {local:8.3f}")
    print(f"  render_tiles, {a.workers} workers x 1 thread  {remote:8.3f}   speed-up {local / remote:.2f}x")
    print(f"  overhead beyond plan + tiles/{a.workers}      {overhead:8.3f}")
    print("projection, N machines of 1 worker: plan + tiles*per_tile/N + overhead")
    for N in (1, 2, 4, 8, 16, 64):
        t = plan_s + n * per_tile / N + max(overhead, 0)
        print(f"  N={N:3d}  {t:8.3f} s   ({local / t:.2f}x client=None)")


if __name__ == "__main__":
    main()
