// SPDX-License-Identifier: GPL-3.0-or-later
// The browser side of tests/web/browser_test.py: runs one case (?case=NAME)
// in headless Chromium and sends what it saw to the test's server, which
// compares it with the native tools. POST /image?label=… (RGBA8 bytes, the
// meta in the query), POST /log (a line), POST /done (JSON {ok, ...}).
//
// Files: /dist/ (the web build), /peer/ (the 2008 prototype's files),
// /samples/ (ours), /work/ (files the test wrote).
import DCurves, {DCurvesError} from '/dist/dcurves.mjs';

const params = new URLSearchParams(location.search);
const caseName = params.get('case');
const files = (params.get('files') || '').split(',').filter(Boolean);

async function post(path, body, type = 'application/json') {
  const r = await fetch(path, {method: 'POST', body, headers: {'Content-Type': type}});
  if (!r.ok) throw new Error(`POST ${path}: ${r.status}`);
}
const log = (s) => post('/log', String(s), 'text/plain');
async function sendImage(label, width, height, data, meta = {}) {
  const q = new URLSearchParams({label, width, height, meta: JSON.stringify(meta)});
  await post(`/image?${q}`, data, 'application/octet-stream');
}
function check(cond, what) {
  if (!cond) throw new Error(`check failed: ${what}`);
}

// The viewer page in a same-origin iframe of the given CSS size.
async function openViewer(width, height) {
  const f = document.createElement('iframe');
  f.style.cssText = `width:${width}px;height:${height}px;border:0;display:block`;
  f.src = '/dist/viewer.html';
  document.body.append(f);
  await new Promise((r) => f.addEventListener('load', r, {once: true}));
  for (let i = 0; i < 200 && !f.contentWindow.dcViewer; ++i) await new Promise((r) => setTimeout(r, 25));
  check(f.contentWindow.dcViewer, 'the viewer set window.dcViewer');
  return f.contentWindow.dcViewer;
}
function screenPixels(v) {
  const r = v.lastRender;
  return v.canvas.getContext('2d').getImageData(r.x, r.y, r.width, r.height).data;
}

const cases = {
  // Every file renders in the viewer at device-pixel size (whole canvas in
  // sight: no viewport); the screen's pixels go back for the comparison.
  async 'viewer-samples'() {
    const v = await openViewer(900, 640);
    const dpr = window.devicePixelRatio;
    for (const file of files) {
      await v.openUrl(file);
      await v.idle();
      check(!v.error, `${file} opened without error (${v.error})`);
      const r = v.lastRender;
      check(r && r.viewport === null, `${file}: whole-canvas render`);
      const cssW = v.canvas.clientWidth;
      check(v.canvas.width === Math.round(cssW * dpr), `canvas at device pixels (${v.canvas.width} vs ${cssW}×${dpr})`);
      await sendImage(file, r.width, r.height, screenPixels(v), {file, width: r.width, blur: r.blur, dpr});
    }
    return {dpr};
  },

  // Zoom 8× into the drawing's top-left corner, then pan: each time the
  // screen holds a viewport render of exactly the visible part.
  async 'viewer-zoom'() {
    const v = await openViewer(900, 640);
    const file = files[0];
    await v.openUrl(file);
    await v.idle();
    const r0 = v.lastRender;
    // Until the new frame is rendered, the old one is shown scaled: right
    // after the zoom (synchronously) the screen at the corner shows the old
    // frame's corner pixel spread 8x, not the background.
    const corner = v.canvas.getContext('2d').getImageData(r0.x + 1, r0.y + 1, 1, 1).data;
    v.zoomAt(r0.x, r0.y, 8);
    const scaled = v.canvas.getContext('2d').getImageData(r0.x + 12, r0.y + 12, 1, 1).data;
    check(v.lastRender === r0, 'the new frame is not there yet');
    const dmax = Math.max(...[0, 1, 2].map((c) => Math.abs(scaled[c] - corner[c])));
    check(dmax <= 3, `the old frame is shown scaled meanwhile (corner ${corner.slice(0, 3)}, scaled ${scaled.slice(0, 3)})`);
    await v.idle();
    let r = v.lastRender;
    check(r.viewport && Math.abs(r.viewport.x) < 1 && Math.abs(r.viewport.y) < 1, 'zoomed into the top-left corner');
    await sendImage('zoom8', r.width, r.height, screenPixels(v), {file, width: r.width, viewport: r.viewport, blur: r.blur});
    v.panBy(-300, -200);
    await v.idle();
    r = v.lastRender;
    await sendImage('zoom8-panned', r.width, r.height, screenPixels(v), {file, width: r.width, viewport: r.viewport, blur: r.blur});
    v.setBlur(false);
    await v.idle();
    r = v.lastRender;
    await sendImage('zoom8-noblur', r.width, r.height, screenPixels(v), {file, width: r.width, viewport: r.viewport, blur: r.blur});
    const zoom = v.view.zoom;
    // And 8x at the drawing's centre, blurred (the fish itself).
    v.setBlur(true);
    v.fit();
    v.zoomAt(r0.x + r0.width / 2, r0.y + r0.height / 2, 8);
    await v.idle();
    r = v.lastRender;
    await sendImage('zoom8-centre', r.width, r.height, screenPixels(v), {file, width: r.width, viewport: r.viewport, blur: r.blur});
    return {zoom};
  },

  // A malformed file: the page shows the error (file:line:column) and
  // stays usable: the next good file renders.
  async 'viewer-error'() {
    const v = await openViewer(700, 500);
    await v.openUrl(files[0]);
    await v.idle();
    const errorText = v.error;
    const box = v.canvas.ownerDocument.getElementById('error');
    const shown = !box.hidden && box.textContent;
    await v.openUrl(files[1]);
    await v.idle();
    const after = v.lastRender;
    return {errorText, shown, afterError: v.error, afterWidth: after ? after.width : 0,
      boxHiddenAfter: box.hidden};
  },

  // <dc-image>: renders at its layout size, again after a resize; a bad
  // file shows its error in the element.
  async 'element'() {
    await import('/dist/dc-image.mjs');
    const dpr = window.devicePixelRatio;
    const el = document.createElement('dc-image');
    el.style.width = '400px';
    const rendered = () => new Promise((res, rej) => {
      el.addEventListener('render', (e) => res(e.detail), {once: true});
      el.addEventListener('error', (e) => rej(e.detail), {once: true});
    });
    let done = rendered();
    el.setAttribute('src', files[0]);
    document.body.append(el);
    let d = await done;
    check(d.width === Math.round(400 * dpr), `rendered at the layout width × dpr (${d.width})`);
    const cssH1 = el.getBoundingClientRect().height;
    let px = el.canvas.getContext('2d').getImageData(0, 0, d.width, d.height).data;
    await sendImage('element-400', d.width, d.height, px, {file: files[0], width: d.width, blur: true});
    done = rendered();
    el.style.width = '250px';
    d = await done;
    px = el.canvas.getContext('2d').getImageData(0, 0, d.width, d.height).data;
    await sendImage('element-250', d.width, d.height, px, {file: files[0], width: d.width, blur: true});
    // Default size: the canvas's CSS px, like <img>.
    const plain = document.createElement('dc-image');
    const plainDone = new Promise((res) => plain.addEventListener('render', (e) => res(e.detail), {once: true}));
    plain.setAttribute('src', files[0]);
    document.body.append(plain);
    const pd = await plainDone;
    const bad = document.createElement('dc-image');
    const badDone = new Promise((res) => bad.addEventListener('error', (e) => res(e.detail), {once: true}));
    bad.setAttribute('src', files[1]);
    bad.style.width = '200px';
    document.body.append(bad);
    const err = await badDone;
    const box = bad.shadowRoot.querySelector('.error');
    return {cssHeight400: cssH1, plainWidth: pd.width, plainCssWidth: plain.getBoundingClientRect().width,
      badMessage: err.message, badShown: box ? box.textContent : null, dpr};
  },

  // The module's API, as docs/WEB.md states it.
  async 'api'() {
    const dc = await DCurves();
    const out = {version: dc.version};
    const res = await fetch(files[0]);
    const text = await res.text();
    const doc = dc.load(text, {name: 'fish.xml'});
    out.info = doc.info();
    const img = doc.render({width: 200});
    out.imageData = img instanceof ImageData;
    out.size = [img.width, img.height];
    out.outputSize = doc.outputSize({width: 200});
    const f = doc.render({width: 64, format: 'float32', blur: false});
    out.float = {width: f.width, height: f.height, length: f.data.length, isF32: f.data instanceof Float32Array};
    await sendImage('float-as-rgba8', f.width, f.height, (() => {
      const b = new Uint8ClampedArray(4 * f.width * f.height);
      for (let i = 0; i < f.width * f.height; ++i) {
        for (let c = 0; c < 3; ++c) b[4 * i + c] = Math.round(Math.min(1, Math.max(0, f.data[3 * i + c])) * 255);
        b[4 * i + 3] = 255;
      }
      return b;
    })(), {file: files[0], width: 64, blur: false});
    out.stats = doc.stats();
    for (const [label, fn] of [
      ['parse', () => dc.load('<svg xmlns="http://www.w3.org/2000/svg">\n  <path d="M 0 0 L', {name: 'bad.svg'})],
      ['unknown-option', () => doc.render({widht: 10})],
      ['bad-width', () => doc.render({width: -3})],
      ['bad-viewport', () => doc.render({width: 10, viewport: {x: 0, y: 0, width: 0, height: 5}})],
      ['too-large', () => doc.render({width: 60000})],
      ['freed', () => { const d2 = dc.load(text); d2.free(); return d2.info(); }],
    ]) {
      try {
        fn();
        out[label] = null;
      } catch (e) {
        out[label] = {type: e.constructor.name, isDCurvesError: e instanceof DCurvesError, message: e.message,
          code: e.code, file: e.file, line: e.line, column: e.column};
      }
    }
    // Still usable after the errors.
    out.afterErrors = doc.render({width: 32}).width;
    // The gzip-compressed file reads as the plain one.
    const gz = await fetch(files[1]);
    const docz = dc.load(await gz.arrayBuffer(), {name: 'x.svgz'});
    out.svgzInfo = docz.info();
    out.svg = docz.toSVG();
    return out;
  },

  // The module a page gets: dcurves-mt.wasm where it is cross-origin
  // isolated, else dcurves.wasm; the two render the same bytes.
  async 'threads'() {
    const bytes = await (await fetch(files[0])).arrayBuffer();
    const auto = await DCurves();
    const st = await DCurves({threads: 1});
    const out = {variant: auto.variant, threads: auto.threads, stVariant: st.variant, stThreads: st.threads,
      hardwareConcurrency: navigator.hardwareConcurrency};
    try {
      await DCurves({threads: 'mt'});
      out.mtError = null;
    } catch (e) {
      out.mtError = {code: e.code, message: e.message};
    }
    const a = auto.load(bytes), b = st.load(bytes);
    out.same = true;
    for (const o of [{width: 600}, {width: 600, blur: false}, {width: 500, viewport: {x: 200, y: 150, width: 150, height: 100}}]) {
      const x = a.render(o), y = b.render(o);
      out.same &&= x.width === y.width && x.height === y.height && x.data.every((v, i) => v === y.data[i]);
      if (o.viewport) await sendImage('threads-viewport', x.width, x.height, x.data, {file: files[0], width: 500, viewport: o.viewport, blur: true});
    }
    const v = await openViewer(500, 400);
    await v.openUrl(files[0]);
    await v.idle();
    out.viewerVariant = v.variant;
    return out;
  },

  // fish at 1024 px wide, cold (no warm start), as bench_raster measures
  // it; medians over the rounds; both modules.
  async 'bench'() {
    const bytes = await (await fetch(files[0])).arrayBuffer();
    const rounds = Number(params.get('rounds') || 7);
    const out = {userAgent: navigator.userAgent};
    for (const threads of [1, 'mt']) {
      const dc = await DCurves({threads});
      const doc = dc.load(bytes, {name: 'fish.xml'});
      const r = {threads: dc.threads};
      for (const blur of [false, true]) {
        doc.render({width: 1024, blur, warmStart: false});  // memory grown, code compiled
        const ms = [];
        for (let i = 0; i < rounds; ++i) {
          const t = performance.now();
          doc.render({width: 1024, blur, warmStart: false});
          ms.push(performance.now() - t);
        }
        ms.sort((a, b) => a - b);
        r[blur ? 'blur' : 'noblur'] = {median: ms[ms.length >> 1], min: ms[0], all: ms};
      }
      out[dc.variant] = r;
    }
    return out;
  },
};

(async () => {
  let result;
  try {
    if (!cases[caseName]) throw new Error(`no case '${caseName}'`);
    result = {ok: true, ...(await cases[caseName]())};
  } catch (e) {
    result = {ok: false, error: String(e && e.stack ? e.stack : e)};
  }
  await post('/done', JSON.stringify(result));
})();
