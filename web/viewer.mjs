// SPDX-License-Identifier: GPL-3.0-or-later
// The viewer page (viewer.html). The view maps canvas px to device px:
// screen = origin + zoom · canvas. Every change of the view redraws the last
// frame at once, scaled and moved to where it now belongs, and asks the
// worker for a render of exactly the visible part at device-pixel
// resolution (a viewport render, thesis §2.2.4, or the whole canvas when it
// is all in sight); the newest request wins, and the exact frame replaces
// the scaled one when it arrives.
//
// window.dcViewer is the page's programmatic face (scripts and tests):
// open(bytes, name), openUrl(url), fit(), zoomAt(x, y, factor),
// panBy(dx, dy) (device px), setBlur(on), idle() (a promise: the frame on
// screen is the exact render of the current view), and the state: info,
// error, variant, lastRender {viewport, width, height, x, y, ms, stats}.

const canvas = document.getElementById('view');
const ctx = canvas.getContext('2d', {alpha: false});
const statusEl = document.getElementById('status');
const nameEl = document.getElementById('name');
const errorEl = document.getElementById('error');
const blurEl = document.getElementById('blur');

const worker = new Worker(new URL('./viewer-worker.mjs', import.meta.url), {type: 'module'});
let nextId = 1;
const waiting = new Map();  // id -> {resolve, reject}
worker.onmessage = (ev) => {
  const m = ev.data;
  const w = waiting.get(m.id);
  if (!w) return;
  waiting.delete(m.id);
  if (m.type === 'error') w.reject(m.error);
  else w.resolve(m);
};
worker.onerror = (ev) => showError({message: `renderer failed: ${ev.message || 'worker error'}`});
function ask(msg, transfer = []) {
  const id = nextId++;
  return new Promise((resolve, reject) => {
    waiting.set(id, {resolve, reject});
    worker.postMessage({...msg, id}, transfer);
  });
}

const state = {
  info: null,         // {width, height, curves, ...} of the open document
  name: '',
  zoom: 1,            // device px per canvas px
  ox: 0, oy: 0,       // device px of the canvas origin
  blur: true,
  error: null,
  lastRender: null,   // the frame on screen: {viewport, x, y, width, height, ms, stats}
  generation: 0,      // bumps on every view change
  variant: null,      // the module the worker got: 'mt' (threads) or 'st'
  threads: 1,
};
let frame = null;       // an offscreen canvas with the last frame's pixels
let frameRect = null;   // its rectangle in canvas px {x, y, w, h}
let inFlight = false, pending = false;
let idleWaiters = [];

function dpr() { return window.devicePixelRatio || 1; }

function resize() {
  const W = Math.max(1, Math.round(canvas.clientWidth * dpr()));
  const H = Math.max(1, Math.round(canvas.clientHeight * dpr()));
  if (canvas.width === W && canvas.height === H) return false;
  const cx = (canvas.width / 2 - state.ox) / state.zoom, cy = (canvas.height / 2 - state.oy) / state.zoom;
  canvas.width = W;
  canvas.height = H;
  if (state.info) {
    state.ox = W / 2 - cx * state.zoom;
    state.oy = H / 2 - cy * state.zoom;
  }
  return true;
}

// The device-pixel rectangle to render and its options: the whole canvas
// when it is all in sight (at a whole-pixel origin), else the visible part
// as a viewport whose pixels are exactly the screen's.
function plan() {
  const {info, zoom} = state;
  const W = canvas.width, H = canvas.height;
  const cw = info.width * zoom, ch = info.height * zoom;
  if (state.ox >= 0 && state.oy >= 0 && state.ox + cw <= W + 0.5 && state.oy + ch <= H + 0.5) {
    const width = Math.max(1, Math.round(cw));
    return {x: Math.round(state.ox), y: Math.round(state.oy), options: {width, blur: state.blur},
      viewport: {x: 0, y: 0, width: info.width, height: info.height}};
  }
  const x0 = Math.max(0, Math.floor(state.ox)), y0 = Math.max(0, Math.floor(state.oy));
  const x1 = Math.min(W, Math.ceil(state.ox + cw)), y1 = Math.min(H, Math.ceil(state.oy + ch));
  if (x1 <= x0 || y1 <= y0) return null;
  const viewport = {x: (x0 - state.ox) / zoom, y: (y0 - state.oy) / zoom, width: (x1 - x0) / zoom, height: (y1 - y0) / zoom};
  return {x: x0, y: y0, viewport, options: {width: x1 - x0, viewport, blur: state.blur}};
}

function draw() {
  ctx.fillStyle = '#2b2b2b';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  if (!frame || !state.info) return;
  const {zoom, ox, oy} = state;
  ctx.imageSmoothingEnabled = true;
  ctx.drawImage(frame, ox + frameRect.x * zoom, oy + frameRect.y * zoom, frameRect.w * zoom, frameRect.h * zoom);
}

function settle() {
  if (inFlight || pending) return;
  const waiters = idleWaiters;
  idleWaiters = [];
  for (const w of waiters) w();
}

async function render() {
  if (!state.info) return settle();
  if (inFlight) {
    pending = true;
    return;
  }
  const p = plan();
  if (!p) return settle();
  inFlight = true;
  pending = false;
  const generation = state.generation;
  const zoom = state.zoom;  // for the status line
  try {
    const r = await ask({type: 'render', options: p.options});
    const img = new ImageData(new Uint8ClampedArray(r.buffer), r.width, r.height);
    if (!frame || frame.width !== r.width || frame.height !== r.height) {
      frame = document.createElement('canvas');
      frame.width = r.width;
      frame.height = r.height;
    }
    frame.getContext('2d').putImageData(img, 0, 0);
    // The frame's rectangle in canvas px, from the device pixels it covers.
    frameRect = {x: p.viewport.x, y: p.viewport.y, w: p.viewport.width, h: p.viewport.height};
    if (state.generation === generation) {
      draw();
      ctx.putImageData(img, p.x, p.y);  // exact: the screen's own pixels
      state.lastRender = {viewport: p.options.viewport || null, x: p.x, y: p.y, width: r.width, height: r.height,
        blur: p.options.blur, ms: r.ms, stats: r.stats};
      statusEl.textContent = `${r.width}×${r.height} px · zoom ${(100 * zoom / dpr()).toFixed(0)}% · ` +
        `${r.ms.toFixed(0)} ms, ${state.threads} thread${state.threads > 1 ? 's' : ''}`;
    } else {
      draw();
    }
  } catch (e) {
    showError(e);
  } finally {
    inFlight = false;
  }
  if (pending || state.generation !== generation) {
    pending = false;
    render();
  } else {
    settle();
  }
}

function changed() {
  state.generation++;
  draw();
  render();
}

function showError(e) {
  state.error = e && e.message ? e.message : String(e);
  errorEl.textContent = state.error;
  errorEl.hidden = false;
}
function clearError() {
  state.error = null;
  errorEl.hidden = true;
  errorEl.textContent = '';
}

function fit() {
  if (!state.info) return;
  const W = canvas.width, H = canvas.height;
  const bar = 32 * dpr();
  const width = Math.max(1, Math.floor(Math.min(W / state.info.width, (H - bar) / state.info.height) * state.info.width));
  state.zoom = width / state.info.width;
  state.ox = Math.floor((W - width) / 2);
  state.oy = Math.floor(bar + (H - bar - state.info.height * state.zoom) / 2);
  changed();
}

function zoomAt(x, y, f) {
  if (!state.info) return;
  const base = Math.min(canvas.width / state.info.width, canvas.height / state.info.height);
  const z = Math.min(Math.max(state.zoom * f, base / 64), base * 4096);
  f = z / state.zoom;
  state.ox = x - (x - state.ox) * f;
  state.oy = y - (y - state.oy) * f;
  state.zoom = z;
  changed();
}

function panBy(dx, dy) {
  state.ox += dx;
  state.oy += dy;
  changed();
}

async function open(bytes, name) {
  try {
    const r = await ask({type: 'open', bytes, name}, [bytes]);
    clearError();
    state.info = r.info;
    state.name = name;
    state.variant = r.variant;
    state.threads = r.threads;
    frame = null;
    frameRect = null;
    state.lastRender = null;
    nameEl.textContent = `${name} — ${r.info.width}×${r.info.height}, ${r.info.curves} curves`;
    document.title = `${name} — dcurves viewer`;
    fit();
  } catch (e) {
    showError(e);
    settle();
  }
}

async function openUrl(url) {
  try {
    const res = await fetch(url);
    if (!res.ok) throw new Error(`${url}: HTTP ${res.status}`);
    await open(await res.arrayBuffer(), decodeURIComponent(new URL(url, location.href).pathname.split('/').pop()));
  } catch (e) {
    showError(e);
    settle();
  }
}

function idle() {
  return new Promise((resolve) => {
    idleWaiters.push(resolve);
    settle();
  });
}

// ---- Input ---------------------------------------------------------------
document.getElementById('file').addEventListener('change', async (ev) => {
  const f = ev.target.files[0];
  if (f) await open(await f.arrayBuffer(), f.name);
  ev.target.value = '';
});
document.getElementById('fit').addEventListener('click', fit);
blurEl.addEventListener('change', () => { state.blur = blurEl.checked; changed(); });
window.addEventListener('dragover', (ev) => { ev.preventDefault(); document.body.classList.add('drop'); });
window.addEventListener('dragleave', () => document.body.classList.remove('drop'));
window.addEventListener('drop', async (ev) => {
  ev.preventDefault();
  document.body.classList.remove('drop');
  const f = ev.dataTransfer.files[0];
  if (f) await open(await f.arrayBuffer(), f.name);
});
canvas.addEventListener('wheel', (ev) => {
  ev.preventDefault();
  const k = ev.deltaMode === 1 ? 40 : ev.deltaMode === 2 ? 800 : 1;
  zoomAt(ev.offsetX * dpr(), ev.offsetY * dpr(), Math.exp(-ev.deltaY * k * 0.0015));
}, {passive: false});
let drag = null;
canvas.addEventListener('pointerdown', (ev) => {
  drag = {x: ev.clientX, y: ev.clientY};
  canvas.setPointerCapture(ev.pointerId);
  canvas.classList.add('dragging');
});
canvas.addEventListener('pointermove', (ev) => {
  if (!drag) return;
  const dx = (ev.clientX - drag.x) * dpr(), dy = (ev.clientY - drag.y) * dpr();
  drag = {x: ev.clientX, y: ev.clientY};
  panBy(dx, dy);
});
const endDrag = () => { drag = null; canvas.classList.remove('dragging'); };
canvas.addEventListener('pointerup', endDrag);
canvas.addEventListener('pointercancel', endDrag);
window.addEventListener('keydown', (ev) => {
  const cx = canvas.width / 2, cy = canvas.height / 2;
  if (ev.key === '0') fit();
  else if (ev.key === '+' || ev.key === '=') zoomAt(cx, cy, 1.25);
  else if (ev.key === '-') zoomAt(cx, cy, 0.8);
});
window.addEventListener('resize', () => { if (resize()) changed(); });
resize();
draw();

window.dcViewer = {
  open, openUrl, fit, zoomAt, panBy, idle,
  setBlur(on) { state.blur = !!on; blurEl.checked = state.blur; changed(); },
  get info() { return state.info; },
  get error() { return state.error; },
  get lastRender() { return state.lastRender; },
  get view() { return {zoom: state.zoom, ox: state.ox, oy: state.oy}; },
  get variant() { return state.variant; },  // 'mt' or 'st' (dcurves.mjs)
  canvas,
};

const src = new URLSearchParams(location.search).get('src');
if (src) openUrl(src);
