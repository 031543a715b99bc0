#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""fish.xml at 1024 px wide: the browser build in headless Chromium against the
native renderer on one thread, in the same run (docs/PERFORMANCE.md, "Browser").

    bench/web_vs_native.py --build build-shared --dist build-shared/web/dist [--passes 2] [--rounds 7]

Both sides render with a reused renderer and no warm start, after one
untimed render (bench_raster's render_fish); the native side runs with
DCURVES_THREADS=1. The browser renders with dcurves.wasm (one thread) and
dcurves-mt.wasm (WebAssembly threads; the page is cross-origin isolated).
Each pass runs native then browser; the figures are the medians over all
passes. Also prints the wasm sizes (gzip -9).
"""
import argparse
import gzip
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def native(build, reps):
    env = dict(os.environ, DCURVES_THREADS='1')
    out = subprocess.run([str(Path(build) / 'bench' / 'bench_raster'),
                          '--benchmark_filter=^render_fish/(noblur|blur)/1024/',
                          f'--benchmark_repetitions={reps}', '--benchmark_format=json'],
                         env=env, capture_output=True, text=True, check=True).stdout
    res = {'noblur': [], 'blur': []}
    for b in json.loads(out)['benchmarks']:
        if b.get('run_type') == 'iteration':
            key = 'noblur' if '/noblur/' in b['name'] else 'blur'
            res[key].append(b['real_time'] / (1e6 if b['time_unit'] == 'ns' else 1e3 if b['time_unit'] == 'us' else 1))
    return res


def browser(build, dist, rounds):
    with tempfile.NamedTemporaryFile(suffix='.json') as f:
        subprocess.run(['/usr/bin/python3', str(ROOT / 'tests/web/browser_test.py'), 'bench', '--dist', dist,
                        '--dcurves', str(Path(build) / 'dcurves'), '--rounds', str(rounds), '--json', f.name],
                       check=True, stdout=subprocess.DEVNULL)
        r = json.load(open(f.name))
    return {v: {k: r[v][k]['all'] for k in ('noblur', 'blur')} for v in ('st', 'mt')}, r['mt']['threads'], r['userAgent']


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--build', default='build-shared')
    ap.add_argument('--dist', default=None)
    ap.add_argument('--passes', type=int, default=2)
    ap.add_argument('--rounds', type=int, default=7)
    a = ap.parse_args()
    dist = a.dist or str(Path(a.build) / 'web' / 'dist')
    print('load:', os.getloadavg())
    nat = {'noblur': [], 'blur': []}
    web = {v: {'noblur': [], 'blur': []} for v in ('st', 'mt')}
    agent, mt_threads = '', 0
    for p in range(a.passes):
        n = native(a.build, a.rounds)
        w, mt_threads, agent = browser(a.build, dist, a.rounds)
        for k in nat:
            nat[k] += n[k]
            for v in web:
                web[v][k] += w[v][k]
    print('load:', os.getloadavg())
    print(agent)
    for k in ('noblur', 'blur'):
        mn, ms, mm = (statistics.median(x) for x in (nat[k], web['st'][k], web['mt'][k]))
        print(f'fish.xml 1024 px {k:6}: native 1 thread {mn:7.1f} ms; browser 1 thread {ms:7.1f} ms '
              f'({ms / mn:.2f}x), {mt_threads} threads {mm:7.1f} ms ({mm / mn:.2f}x); medians of {len(nat[k])}')
    for name in ('dcurves.wasm', 'dcurves-mt.wasm'):
        raw = (Path(dist) / name).read_bytes()
        print(f'{name}: {len(raw)} bytes, {len(gzip.compress(raw, 9))} gzip -9')


if __name__ == '__main__':
    sys.exit(main())
