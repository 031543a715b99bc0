#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The Python module's overhead on a render (docs/PERFORMANCE.md, "Python
module"): dcurves.Renderer.render() and Document.render() of fish.xml at
1024 px wide against the C++ call timed by bench_raster (render_fish: one
reused Renderer, cold solves, the first render untimed), in the same session,
rounds alternating between the two. Target: Python <= C++ x 1.02 + 1 ms.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py \
      [--bench build/bench/bench_raster] [--rounds 3] [--iterations 10] [--threads N]

--threads N sets $DCURVES_THREADS for both (default: all cores). The order
of the two alternates from round to round.

Prints the median and minimum of each (ms) and the check on the two
like-for-like pairs: bench_raster's Renderer pattern (a fresh Renderer, one
untimed render, the timed one) through dcurves.Renderer, and the one-shot
C++ render() (render_fish_oneshot) against Document.render(); exit status 1
when a median misses the target. Also shown: one Renderer reused for every
render.
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

import dcurves

ROOT = pathlib.Path(__file__).resolve().parents[1]


def cpp_times(bench, case, iterations):
    """Per-iteration wall times (ms) of bench_raster's `case`."""
    out = subprocess.run(
        [bench, f"--benchmark_filter=^{case}$", f"--benchmark_repetitions={iterations}",
         "--benchmark_min_time=0", "--benchmark_format=json"],
        capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    return [b["real_time"] for b in runs]  # ms (the benchmark's unit)


def python_times(call, iterations):
    call()  # untimed, as bench_raster's first render
    times = []
    for _ in range(iterations):
        t0 = time.perf_counter()
        img = call()
        times.append((time.perf_counter() - t0) * 1e3)
        del img
    return times


def python_as_bench(render, iterations):
    """bench_raster's exact pattern: per sample a fresh Renderer, one
    untimed render, then the timed one (its repetitions are 1 iteration)."""
    times = []
    for _ in range(iterations):
        r = dcurves.Renderer(warm_start=False)
        render(r)
        t0 = time.perf_counter()
        img = render(r)
        times.append((time.perf_counter() - t0) * 1e3)
        del img, r
    return times


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bench", default=str(ROOT / "build" / "bench" / "bench_raster"))
    ap.add_argument("--file", default=os.environ.get(
        "DCURVES_PEER_SAMPLES", str(ROOT.parent / "shared" / "peer-samples" / "orzan2008")) + "/fish.xml")
    ap.add_argument("--width", type=int, default=1024)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--iterations", type=int, default=10)
    ap.add_argument("--threads", type=int, default=0)
    args = ap.parse_args()
    if args.threads:
        os.environ["DCURVES_THREADS"] = str(args.threads)  # read by both at their first render

    doc = dcurves.load(args.file)
    print(f"load average: {os.getloadavg()[0]:.2f}; {args.file}: {len(doc.curves)} curves, "
          f"width {args.width}; threads {args.threads or 'all'}; "
          f"{args.rounds} rounds x {args.iterations} renders each")
    failed = False
    for blur in (True, False):
        case = f"render_fish/{'blur' if blur else 'noblur'}/{args.width}/real_time"
        renderer = dcurves.Renderer(warm_start=False)
        oneshot = case.replace("render_fish/", "render_fish_oneshot/")
        times = {"C++ Renderer (bench_raster)": [], "Python Renderer, as bench_raster": [],
                 "Python Renderer.render": [], "C++ render() (one-shot)": [], "Python doc.render": []}
        runs = [("C++ Renderer (bench_raster)", lambda: cpp_times(args.bench, case, args.iterations)),
                ("C++ render() (one-shot)", lambda: cpp_times(args.bench, oneshot, args.iterations)),
                ("Python Renderer, as bench_raster", lambda: python_as_bench(
                    lambda r: r.render(doc, width=args.width, blur=blur), args.iterations)),
                ("Python Renderer.render", lambda: python_times(
                    lambda: renderer.render(doc, width=args.width, blur=blur), args.iterations)),
                ("Python doc.render", lambda: python_times(
                    lambda: doc.render(width=args.width, blur=blur), args.iterations))]
        for k in range(args.rounds):
            for name, run in runs if k % 2 == 0 else runs[::-1]:
                times[name] += run()
        print(f"\n{case}")
        for name, t in times.items():
            print(f"  {name:34s} median {statistics.median(t):8.2f} ms   min {min(t):8.2f} ms   (n={len(t)})")
        for what, c_name, p_name in (("Renderer", "C++ Renderer (bench_raster)", "Python Renderer, as bench_raster"),
                                     ("one-shot", "C++ render() (one-shot)", "Python doc.render")):
            cpp = statistics.median(times[c_name])
            py = statistics.median(times[p_name])
            limit = cpp * 1.02 + 1.0
            ok = py <= limit
            failed |= not ok
            print(f"  like with like ({what}): Python {py:.2f} ms vs C++ {cpp:.2f} ms: "
                  f"{(py / cpp - 1) * 100:+.2f}% ({py - cpp:+.2f} ms); target <= {limit:.2f} ms: "
                  f"{'ok' if ok else 'MISSED'}")
    # The wrapper's fixed cost, load-independent: a whole 16 px render through
    # Python (call, options, snapshot, GIL release, array) against the
    # renderer's own phase times for it.
    tiny = dcurves.load(str(ROOT / "samples" / "two-sides.svg"))
    renderer = dcurves.Renderer(warm_start=False)
    per_call = statistics.median(
        python_times(lambda: [renderer.render(tiny, width=16, blur=False, fast=True, threads=1)
                              for _ in range(200)], 9)) / 200
    s = renderer.stats
    phases = (s["seconds_raster"] + s["seconds_solve"] + s["seconds_blur"]) * 1e3
    print(f"\nfixed cost: a 16 px render of samples/two-sides.svg takes {per_call * 1e3:.1f} us per "
          f"Renderer.render call, {phases * 1e3:.1f} us of it in the renderer's phases")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
