#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Browser tests of the web build (web/, docs/WEB.md) in Debian's headless Chromium.

    browser_test.py CASE --dist build/web/dist --dcurves build/dcurves [--peer DIR]
                    [--chromium /usr/bin/chromium] [--dpr 2] [--keep DIR]

A static server on 127.0.0.1 serves the web build, the peer files, our samples
and a work folder; Chromium opens tests/web/harness.html?case=CASE, which runs
the case and posts back what the page showed (the canvas's pixels, read back)
and a JSON summary. This script then checks it against the native tools: every
image against `dcurves render` at the same size and viewport (PSNR >= 40 dB),
errors against their expected file:line:column form, the wasm writer's SVG
against the native `dcurves convert`. Exit 0: pass; 1: fail; 77: skipped
(no Chromium).

Cases: viewer-samples, viewer-zoom, viewer-error, element, api, threads, size, bench.
"""
import argparse
import gzip
import http.server
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
MIN_PSNR = 40.0

TYPES = {'.mjs': 'text/javascript', '.js': 'text/javascript', '.wasm': 'application/wasm',
         '.html': 'text/html', '.css': 'text/css', '.svg': 'image/svg+xml', '.xml': 'application/xml',
         '.svgz': 'application/octet-stream', '.png': 'image/png'}


class Server(http.server.ThreadingHTTPServer):
    daemon_threads = True

    def __init__(self, roots, isolated):
        super().__init__(('127.0.0.1', 0), Handler)
        self.roots = roots        # url prefix -> folder
        self.isolated = isolated  # send COOP and COEP
        self.images = []          # (label, width, height, bytes, meta)
        self.logs = []
        self.result = None
        self.done = threading.Event()


class Handler(http.server.BaseHTTPRequestHandler):
    def log_message(self, *args):
        pass

    def _send(self, code, body=b'', ctype='text/plain'):
        self.send_response(code)
        self.send_header('Content-Type', ctype)
        self.send_header('Content-Length', str(len(body)))
        self.send_header('Cache-Control', 'no-store')
        if self.server.isolated:  # cross-origin isolation: SharedArrayBuffer, dcurves-mt.wasm
            self.send_header('Cross-Origin-Opener-Policy', 'same-origin')
            self.send_header('Cross-Origin-Embedder-Policy', 'require-corp')
        self.end_headers()
        self.wfile.write(body)

    def do_GET(self):
        path = urllib.parse.unquote(urllib.parse.urlsplit(self.path).path)
        for prefix, folder in self.server.roots.items():
            if path.startswith(prefix):
                f = (Path(folder) / path[len(prefix):]).resolve()
                if Path(folder).resolve() in f.parents and f.is_file():
                    return self._send(200, f.read_bytes(), TYPES.get(f.suffix, 'application/octet-stream'))
        self._send(404, b'not found')

    def do_POST(self):
        u = urllib.parse.urlsplit(self.path)
        body = self.rfile.read(int(self.headers.get('Content-Length', 0)))
        q = urllib.parse.parse_qs(u.query)
        if u.path == '/image':
            self.server.images.append((q['label'][0], int(q['width'][0]), int(q['height'][0]), body,
                                       json.loads(q['meta'][0])))
        elif u.path == '/log':
            self.server.logs.append(body.decode())
        elif u.path == '/done':
            self.server.result = json.loads(body)
            self.server.done.set()
        self._send(200, b'ok')


def run_page(args, case, files, work, extra='', isolated=True):
    roots = {'/dist/': args.dist, '/tests/': str(HERE), '/peer/': args.peer,
             '/samples/': str(ROOT / 'samples'), '/work/': str(work)}
    srv = Server(roots, isolated)
    threading.Thread(target=srv.serve_forever, daemon=True).start()
    q = urllib.parse.urlencode({'case': case, 'files': ','.join(files)}) + extra
    url = f'http://127.0.0.1:{srv.server_address[1]}/tests/harness.html?{q}'
    profile = tempfile.mkdtemp(prefix='chromium-', dir=work)
    cmd = [args.chromium, '--headless=new', '--no-sandbox', '--disable-gpu', '--no-first-run',
           '--no-default-browser-check', '--disable-extensions', '--mute-audio',
           f'--user-data-dir={profile}', '--window-size=1200,900',
           f'--force-device-scale-factor={args.dpr}', url]
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    ok = srv.done.wait(args.timeout)
    proc.terminate()
    try:
        _, err = proc.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
    srv.shutdown()
    if not ok:
        sys.stderr.write(err.decode(errors='replace')[-4000:])
        raise SystemExit(f'FAIL {case}: the page did not finish within {args.timeout} s')
    for line in srv.logs:
        print('page:', line)
    print(f'{case}: page done in {time.monotonic() - t0:.1f} s')
    if not srv.result.get('ok'):
        raise SystemExit(f"FAIL {case}: the page reported: {srv.result.get('error')}")
    return srv.result, srv.images


def read_png_rgb(path):
    import png  # pypng (Debian python3-png): a PNG reader independent of ours
    w, h, rows, info = png.Reader(filename=str(path)).asRGB8()
    return w, h, b''.join(bytes(r) for r in rows)


def rgba_to_rgb(b):
    out = bytearray(len(b) // 4 * 3)
    out[0::3] = b[0::4]
    out[1::3] = b[1::4]
    out[2::3] = b[2::4]
    return bytes(out)


def compare(a, b):
    """PSNR (dB, 8-bit), max abs difference, share of samples off by > 1."""
    assert len(a) == len(b)
    sse, mx, off = 0, 0, 0
    for x, y in zip(a, b):
        d = x - y if x > y else y - x
        sse += d * d
        mx = max(mx, d)
        off += d > 1
    mse = sse / len(a)
    return (math.inf if mse == 0 else 10 * math.log10(255 * 255 / mse)), mx, off / len(a)


def write_png(path, w, h, rgb):
    import png
    with open(path, 'wb') as f:
        png.Writer(w, h, greyscale=False).write_array(f, rgb)


def native(args, file, width, viewport, blur, work, label):
    out = work / (re.sub(r'[^A-Za-z0-9_.-]', '_', label) + '.native.png')
    cmd = [args.dcurves, 'render', '-q', str(file), '-o', str(out), '--width', str(width)]
    if viewport:
        cmd += ['--viewport', ','.join(repr(float(viewport[k])) for k in ('x', 'y', 'width', 'height'))]
    if not blur:
        cmd.append('--no-blur')
    subprocess.run(cmd, check=True)
    return read_png_rgb(out), out


def url_to_path(args, url, work):
    for prefix, folder in (('/peer/', args.peer), ('/samples/', ROOT / 'samples'), ('/work/', work)):
        if url.startswith(prefix):
            return Path(folder) / url[len(prefix):]
    raise ValueError(url)


def check_images(args, images, work, failures):
    for label, w, h, data, meta in images:
        file = url_to_path(args, meta['file'], work)
        (nw, nh, ref), ref_path = native(args, file, meta['width'], meta.get('viewport'), meta.get('blur', True),
                                         work, label)
        if (nw, nh) != (w, h):
            failures.append(f'{label}: browser {w}x{h}, native {nw}x{nh}')
            continue
        got = rgba_to_rgb(data)
        psnr, mx, off = compare(got, ref)
        vp = meta.get('viewport')
        where = f" viewport {','.join(f'{vp[k]:.4g}' for k in ('x', 'y', 'width', 'height'))}" if vp else ''
        print(f'{label}: {w}x{h}{where}: PSNR {psnr:.2f} dB against native, max |diff| {mx}, '
              f'{100 * off:.3f}% of samples off by more than 1')
        base = work / re.sub(r'[^A-Za-z0-9_.-]', '_', label)
        if args.keep:
            write_png(f'{base}.browser.png', w, h, got)
        if psnr < MIN_PSNR:
            write_png(f'{base}.browser.png', w, h, got)
            diff = bytes(min(255, 8 * abs(x - y)) for x, y in zip(got, ref))
            write_png(f'{base}.diff.png', w, h, diff)
            failures.append(f'{label}: PSNR {psnr:.2f} dB < {MIN_PSNR} (browser, native and 8x diff images in {work})')


def expect(cond, what, failures):
    print(('ok: ' if cond else 'FAILED: ') + what)
    if not cond:
        failures.append(what)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('case')
    ap.add_argument('--dist', required=True, help='the web build: dcurves.mjs, dcurves.wasm, viewer.html, ...')
    ap.add_argument('--dcurves', required=True, help='the native dcurves command')
    ap.add_argument('--peer', default=os.environ.get('DCURVES_PEER_SAMPLES', str(ROOT.parent / 'shared/peer-samples/orzan2008')))
    ap.add_argument('--chromium', default=shutil.which('chromium') or '/usr/bin/chromium')
    ap.add_argument('--dpr', type=float, default=2, help='device pixel ratio (default 2)')
    ap.add_argument('--timeout', type=float, default=240)
    ap.add_argument('--keep', help='keep the work files (images) in this folder')
    ap.add_argument('--rounds', type=int, default=7, help='bench: renders per setting')
    ap.add_argument('--json', help='bench: write the result here')
    args = ap.parse_args()

    if args.case == 'size':
        wasm = Path(args.dist) / 'dcurves.wasm'
        raw = wasm.read_bytes()
        gz = len(gzip.compress(raw, 9))
        js = sum(len(gzip.compress((Path(args.dist) / f).read_bytes(), 9)) for f in ('dcurves.mjs', 'dcurves_core.mjs'))
        print(f'dcurves.wasm: {len(raw)} bytes, {gz} gzip -9; the two modules {js} gzip -9')
        mt = Path(args.dist) / 'dcurves-mt.wasm'
        gz_mt = len(gzip.compress(mt.read_bytes(), 9))
        print(f'dcurves-mt.wasm: {mt.stat().st_size} bytes, {gz_mt} gzip -9')
        return 0 if gz <= 1 << 20 and gz_mt <= 1 << 20 else 1
    if not Path(args.chromium).exists():
        print(f'SKIP: no Chromium at {args.chromium} (scripts/setup installs it)')
        return 77
    work = Path(args.keep) if args.keep else Path(tempfile.mkdtemp(prefix='dcurves-web-'))
    work.mkdir(parents=True, exist_ok=True)
    peer = Path(args.peer)
    if not (peer / 'fish.xml').exists():
        print(f'SKIP: no peer files in {peer}')
        return 77
    failures = []
    peer_files = [f'/peer/{n}' for n in ('fish.xml', 'face.xml', 'lady_bug.xml', 'poivron.xml', 'zephyr.xml')]
    if args.case == 'viewer-samples':
        ours = sorted(p.name for p in (ROOT / 'samples').glob('*.svg'))
        res, images = run_page(args, args.case, peer_files + [f'/samples/{n}' for n in ours], work)
        expect(len(images) == len(peer_files) + len(ours), f'{len(images)} files rendered', failures)
        check_images(args, images, work, failures)
    elif args.case == 'viewer-zoom':
        res, images = run_page(args, args.case, ['/peer/fish.xml'], work)
        expect(len(images) == 4, 'zoomed, panned, unblurred and centred frames', failures)
        # 8x the fit's zoom: the viewport is 1/8 of the canvas's fitted width
        # per window width, and its pixels are the screen's.
        for label, w, h, _, meta in images:
            vp = meta['viewport']
            expect(vp is not None and abs(w / vp['width'] - res['zoom']) < 1e-6 * res['zoom'],
                   f'{label}: device px per canvas px = the view zoom ({w / vp["width"]:.4f})', failures)
        check_images(args, images, work, failures)
    elif args.case == 'viewer-error':
        bad = work / 'bad.svg'
        bad.write_text('<svg xmlns="http://www.w3.org/2000/svg" xmlns:dcv="https://dcurves.org/ns/1"\n'
                       '     width="10" height="10">\n  <path d="M 0 0 L 5"\n')
        res, _ = run_page(args, args.case, ['/work/bad.svg', '/peer/fish.xml'], work)
        native_err = subprocess.run([args.dcurves, 'validate', str(bad)], capture_output=True, text=True)
        m = re.search(r':(\d+):(\d+): error', native_err.stdout + native_err.stderr)
        text = res.get('errorText') or ''
        print('page error:', text)
        expect(re.match(r'bad\.svg:\d+:\d+: error: ', text) is not None, 'the error names bad.svg:line:column', failures)
        if m:
            expect(f'bad.svg:{m.group(1)}:{m.group(2)}: error' in text,
                   f'same line and column as the native validate ({m.group(1)}:{m.group(2)})', failures)
        expect(res.get('shown') == text, 'the page shows the error', failures)
        expect(res.get('afterError') is None and res.get('afterWidth', 0) > 0 and res.get('boxHiddenAfter'),
               'the next file renders and the error is cleared', failures)
    elif args.case == 'element':
        bad = work / 'bad.svg'
        bad.write_text('<svg xmlns="http://www.w3.org/2000/svg"><path d="M 0 0 L 5 5" dcv:left="red"/>')
        res, images = run_page(args, args.case, ['/peer/fish.xml', '/work/bad.svg'], work)
        dpr = res['dpr']
        expect(abs(res['cssHeight400'] - 400 * 462 / 695) < 1, f"height from the aspect ratio ({res['cssHeight400']:.2f} CSS px)", failures)
        expect(res['plainWidth'] == round(695 * dpr) and abs(res['plainCssWidth'] - 695) < 0.5,
               f"no width given: the canvas size ({res['plainCssWidth']} CSS px, {res['plainWidth']} device px)", failures)
        print('element error:', res['badMessage'])
        expect(re.match(r'bad\.svg:\d+:\d+: error: ', res['badMessage'] or '') is not None and
               res['badShown'] == res['badMessage'], 'a bad file: the error is shown in the element', failures)
        expect([i[1] for i in images] == [round(400 * dpr), round(250 * dpr)], 'rendered again after the resize', failures)
        check_images(args, images, work, failures)
    elif args.case == 'api':
        svgz = work / 'fish.svgz'
        subprocess.run([args.dcurves, 'convert', str(peer / 'fish.xml'), str(svgz)], check=True)
        res, images = run_page(args, args.case, ['/peer/fish.xml', '/work/fish.svgz'], work)
        version = subprocess.run([args.dcurves, '--version'], capture_output=True, text=True).stdout.split()[1]
        expect(res['version'] == version, f"version {res['version']} (native {version})", failures)
        info = json.loads(subprocess.run([args.dcurves, 'info', '--json', str(peer / 'fish.xml')],
                                         capture_output=True, text=True, check=True).stdout)
        if isinstance(info, list):
            info = info[0]
        print('info:', res['info'])
        expect(res['info']['curves'] == info['curves'] and res['info']['width'] == info['canvas']['width']
               and res['info']['height'] == info['canvas']['height'], 'info() as native info', failures)
        expect(res['imageData'] and res['size'] == [200, 133] and res['outputSize'] == {'width': 200, 'height': 133},
               f"render() gives an ImageData of the outputSize() ({res['size']})", failures)
        expect(res['float'] == {'width': 64, 'height': 43, 'length': 64 * 43 * 3, 'isF32': True}, 'float32: 3 floats a pixel', failures)
        p = res['parse']
        print('parse error:', p)
        expect(p and p['isDCurvesError'] and p['code'] == 'parse' and p['file'] == 'bad.svg' and p['line'] == 2
               and p['column'] > 0 and p['message'].startswith(f"bad.svg:2:{p['column']}: error: "),
               'a parse error is a DCurvesError with file:line:column', failures)
        expect(res['unknown-option'] and res['unknown-option']['type'] == 'TypeError', 'an unknown option is a TypeError', failures)
        for k, code in (('bad-width', 'argument'), ('bad-viewport', 'argument'), ('too-large', 'limit'), ('freed', 'argument')):
            e = res[k]
            print(f'{k}:', e and e['message'])
            expect(e and e['isDCurvesError'] and e['code'] == code, f'{k}: DCurvesError {code}', failures)
        expect(res['afterErrors'] == 32, 'usable after the errors', failures)
        native_svg = work / 'fish.native.svg'
        subprocess.run([args.dcurves, 'convert', str(svgz), str(native_svg)], check=True)
        expect(res['svg'] == native_svg.read_text(), 'toSVG() of the .svgz is byte-identical to the native writer', failures)
        check_images(args, images, work, failures)
    elif args.case == 'threads':
        # A cross-origin-isolated page gets dcurves-mt.wasm and renders on
        # every core, to the same bytes as the single-thread module.
        res, images = run_page(args, args.case, ['/peer/fish.xml'], work)
        print('isolated page:', {k: res[k] for k in ('variant', 'threads', 'hardwareConcurrency', 'same', 'stThreads')})
        expect(res['variant'] == 'mt' and res['threads'] == min(res['hardwareConcurrency'], 8),
               f"isolated: dcurves-mt.wasm with min(cores, 8) = {res['threads']} threads", failures)
        expect(res['stVariant'] == 'st' and res['stThreads'] == 1, 'threads: 1 gives the single-thread module', failures)
        expect(res['same'] is True, 'the threaded render is byte-identical to the single-thread one (blur and no blur, a viewport)', failures)
        expect(res['viewerVariant'] == 'mt', f"the viewer's worker uses threads ({res['viewerVariant']})", failures)
        check_images(args, images, work, failures)
        res, _ = run_page(args, args.case, ['/peer/fish.xml'], work, isolated=False)
        print('plain page:', {k: res[k] for k in ('variant', 'threads', 'mtError')})
        expect(res['variant'] == 'st' and res['threads'] == 1, 'not isolated: the single-thread module', failures)
        expect(res['mtError'] and res['mtError'].get('code') == 'unsupported',
               "not isolated: threads: 'mt' is an 'unsupported' DCurvesError", failures)
        expect(res['viewerVariant'] == 'st', "not isolated: the viewer's worker uses one thread", failures)
    elif args.case == 'bench':
        res, _ = run_page(args, args.case, ['/peer/fish.xml'], work, f'&rounds={args.rounds}')
        for v in ('st', 'mt'):
            for k in ('noblur', 'blur'):
                r = res[v][k]
                print(f"browser ({v}, {res[v]['threads']} threads) fish.xml 1024 px {k}: median {r['median']:.1f} ms, min {r['min']:.1f} ms")
        print(res['userAgent'])
        if args.json:
            Path(args.json).write_text(json.dumps(res, indent=1))
    else:
        raise SystemExit(f'unknown case {args.case}')
    if not args.keep and not failures:
        shutil.rmtree(work, ignore_errors=True)
    if failures:
        print(f'FAIL {args.case}: ' + '; '.join(failures))
        return 1
    print(f'PASS {args.case}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
