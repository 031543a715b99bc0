// SPDX-License-Identifier: GPL-3.0-or-later
// dcurves in the browser: the ES module users import (docs/WEB.md).
//
//   import DCurves from './dcurves.mjs';
//   const dc = await DCurves();
//   const doc = dc.load(svgText);           // string, ArrayBuffer or Uint8Array
//   const img = doc.render({width: 800});   // ImageData (RGBA8)
//   ctx.putImageData(img, 0, 0);
//
// It wraps dcurves_core.mjs (emscripten's factory) and the C functions of
// web/dcurves_web.cpp. Errors are thrown as DCurvesError, whose message is
// the native tool's "file:line:column: error: message".


// A failure of the library: code is the error code's name ("Parse",
// "Invalid", "Limit", "Argument", "Memory", ...), file/line/column where the
// input was wrong (0 when unknown).
export class DCurvesError extends Error {
  constructor(detail) {
    super(detail.text || detail.message);
    this.name = 'DCurvesError';
    this.code = detail.codeName || 'internal';
    this.file = detail.file || '';
    this.line = detail.line || 0;
    this.column = detail.column || 0;
    this.reason = detail.message || '';
  }
}

// Render options and their defaults (include/dcurves/raster/render.h
// RenderOptions): width, height or scale picks the size (the first non-zero;
// the other side keeps the aspect ratio; none: the canvas's own size);
// viewport {x, y, width, height} in canvas pixels renders that window.
export const defaultRenderOptions = Object.freeze({
  width: 0,
  height: 0,
  scale: 0,
  viewport: null,
  blur: true,
  tolerance: 0.5 / 255,
  offset: 3,
  background: [0, 0, 0],
  preview: false,
  warmStart: true, // start from the previous render of the same size (pan, zoom, animation)
  threads: 0,      // 0: all the module has (instance.threads); the image does not depend on it
  format: 'rgba8', // or 'float32': RGB floats, sRGB-encoded, 3 per pixel
});

const kOptionCount = 17;

function packOptions(o) {
  const v = new Float64Array(kOptionCount);
  v[0] = o.width;
  v[1] = o.height;
  v[2] = o.scale;
  if (o.viewport) {
    v[3] = 1;
    v[4] = o.viewport.x;
    v[5] = o.viewport.y;
    v[6] = o.viewport.width;
    v[7] = o.viewport.height;
  }
  v[8] = o.blur ? 1 : 0;
  v[9] = o.tolerance;
  v[10] = o.offset;
  const bg = o.background || [0, 0, 0];
  v[11] = bg[0];
  v[12] = bg[1];
  v[13] = bg[2];
  v[14] = o.preview ? 1 : 0;
  v[15] = o.warmStart ? 1 : 0;
  v[16] = o.threads;
  return v;
}

const known = new Set(Object.keys(defaultRenderOptions));

// Views of the module's memory, made afresh: in dcurves-mt.wasm a worker
// thread may grow the memory, which leaves earlier views short.
function buffer(m) { return m.wasmMemory ? m.wasmMemory.buffer : m.HEAPU8.buffer; }
const u8 = (m) => new Uint8Array(buffer(m));
const i32 = (m) => new Int32Array(buffer(m));
const f64 = (m) => new Float64Array(buffer(m));

class Instance {
  constructor(core, variant) {
    this._m = core;
    this._broken = null;
    this.version = core.UTF8ToString(core._dcw_version());
    // 'mt' (dcurves-mt.wasm, WebAssembly threads) or 'st' (one thread).
    this.variant = variant;
    // The threads a render uses by default.
    this.threads = core._dcw_max_threads();
  }

  // Calls f(); a trap of the module (an abort) leaves it unusable.
  _guard(f) {
    if (this._broken) throw this._broken;
    try {
      return f();
    } catch (e) {
      if (e instanceof DCurvesError) throw e;
      this._broken = new DCurvesError({codeName: 'internal', message: `dcurves.wasm stopped: ${e && e.message ? e.message : e}`});
      throw this._broken;
    }
  }

  _error() {
    return new DCurvesError(JSON.parse(this._m.UTF8ToString(this._m._dcw_error())));
  }

  _json(ptr) {
    if (!ptr) throw this._error();
    return JSON.parse(this._m.UTF8ToString(ptr));
  }

  // Parses a document: our SVG (.svg, gzip-compressed .svgz too) or the 2008
  // XML. `name` is the file name errors give.
  load(input, {name = '<memory>'} = {}) {
    let bytes;
    if (typeof input === 'string') bytes = new TextEncoder().encode(input);
    else if (input instanceof Uint8Array) bytes = input;
    else if (input instanceof ArrayBuffer) bytes = new Uint8Array(input);
    else if (ArrayBuffer.isView(input)) bytes = new Uint8Array(input.buffer, input.byteOffset, input.byteLength);
    else throw new TypeError('load() takes a string, an ArrayBuffer or a Uint8Array');
    const m = this._m;
    return this._guard(() => {
      const nameBytes = new TextEncoder().encode(String(name) + '\0');
      const p = m._malloc(Math.max(bytes.length, 1));
      const q = m._malloc(nameBytes.length);
      try {
        const heap = u8(m);
        heap.set(bytes, p);
        heap.set(nameBytes, q);
        const h = m._dcw_load(p, bytes.length, q);
        const warnings = JSON.parse(m.UTF8ToString(m._dcw_warnings()));
        if (!h) throw this._error();
        return new Document(this, h, warnings);
      } finally {
        m._free(p);
        m._free(q);
      }
    });
  }
}

const registry = typeof FinalizationRegistry !== 'undefined'
  ? new FinalizationRegistry(({m, h}) => { try { m._dcw_free(h); } catch (e) { /* module gone */ } })
  : null;

// A parsed document. It keeps a renderer (buffers and the previous
// solution, which warm-starts the next render of the same size).
class Document {
  constructor(inst, handle, warnings) {
    this._inst = inst;
    this._h = handle;
    // The reader's warnings: [{file, line, column, message, text}].
    this.warnings = warnings;
    if (registry) registry.register(this, {m: inst._m, h: handle}, this);
  }

  _handle() {
    if (!this._h) throw new DCurvesError({codeName: 'argument', message: 'document was freed'});
    return this._h;
  }

  // {width, height (canvas px), space, curves, segments, blurred, hasPreview}
  info() {
    return this._inst._guard(() => this._inst._json(this._inst._m._dcw_info(this._handle())));
  }

  // The document as our SVG writer writes it.
  toSVG() {
    return this._inst._guard(() => {
      const p = this._inst._m._dcw_to_svg(this._handle());
      if (!p) throw this._inst._error();
      return this._inst._m.UTF8ToString(p);
    });
  }

  // What the last render did: {cycles, errorEstimate, converged, blurCycles,
  // sources, secondsRaster, secondsSolve, secondsBlur}.
  stats() {
    return this._inst._guard(() => this._inst._json(this._inst._m._dcw_stats(this._handle())));
  }

  _options(opts) {
    for (const k of Object.keys(opts || {}))
      if (!known.has(k)) throw new TypeError(`render(): unknown option '${k}'`);
    const o = {...defaultRenderOptions, ...(opts || {})};
    if (o.format !== 'rgba8' && o.format !== 'float32') throw new TypeError("render(): format is 'rgba8' or 'float32'");
    return o;
  }

  _call(o, f) {
    const m = this._inst._m;
    const v = packOptions(o);
    const p = m._malloc(8 * kOptionCount + 8);
    try {
      f64(m).set(v, p >> 3);
      return f(m, p, p + 8 * kOptionCount);
    } finally {
      m._free(p);
    }
  }

  // {width, height} that render(opts) gives.
  outputSize(opts = {}) {
    const o = this._options(opts);
    return this._inst._guard(() => this._call(o, (m, p, out) => {
      if (!m._dcw_output_size(this._handle(), p, kOptionCount, out, out + 4)) throw this._inst._error();
      const h32 = i32(m);
      return {width: h32[out >> 2], height: h32[(out >> 2) + 1]};
    }));
  }

  // Renders. RGBA8: an ImageData where the global exists (else {width,
  // height, data: Uint8ClampedArray}); float32: {width, height, data:
  // Float32Array} of 3 floats a pixel. The pixels are a copy.
  render(opts = {}) {
    const o = this._options(opts);
    return this._inst._guard(() => this._call(o, (m, p, out) => {
      const fmt = o.format === 'float32' ? 1 : 0;
      const px = m._dcw_render(this._handle(), p, kOptionCount, fmt, out, out + 4);
      if (!px) throw this._inst._error();
      const h32 = i32(m);
      const width = h32[out >> 2], height = h32[(out >> 2) + 1];
      if (fmt === 1) {
        const data = new Float32Array(buffer(m), px, 3 * width * height).slice();
        return {width, height, data};
      }
      const data = new Uint8ClampedArray(buffer(m), px, 4 * width * height).slice();
      return typeof ImageData !== 'undefined' ? new ImageData(data, width, height) : {width, height, data};
    }));
  }

  // Frees the document now (otherwise when it is garbage-collected).
  free() {
    if (!this._h) return;
    if (registry) registry.unregister(this);
    try { this._inst._m._dcw_free(this._h); } catch (e) { /* module gone */ }
    this._h = 0;
  }
}

// Whether this page may use WebAssembly threads: SharedArrayBuffer exists
// only in cross-origin-isolated pages (COOP: same-origin, COEP:
// require-corp) and their workers.
export function threadsAvailable() {
  return typeof SharedArrayBuffer !== 'undefined' && globalThis.crossOriginIsolated === true;
}

// Loads the module next to this file and resolves to an instance with
// load(), version, variant and threads. options.threads: 'auto' (the
// default: dcurves-mt.wasm where threadsAvailable(), else dcurves.wasm),
// 1 (always the single-thread module) or 'mt' (threads, or an error).
// options.wasmUrl / wasmBinary: the .wasm from elsewhere.
export default async function DCurves(options = {}) {
  const want = options.threads === undefined ? 'auto' : options.threads;
  if (want !== 'auto' && want !== 1 && want !== 'mt')
    throw new TypeError("DCurves(): threads is 'auto', 1 or 'mt'");
  if (want === 'mt' && !threadsAvailable())
    throw new DCurvesError({codeName: 'unsupported', message: 'WebAssembly threads need a cross-origin-isolated page (COOP and COEP headers)'});
  const mt = want === 'mt' || (want === 'auto' && threadsAvailable());
  const wasmName = mt ? 'dcurves-mt.wasm' : 'dcurves.wasm';
  const wasmUrl = options.wasmUrl ? String(options.wasmUrl) : new URL(wasmName, import.meta.url).href;
  const init = {locateFile: (path, prefix) => (path.endsWith('.wasm') ? wasmUrl : prefix + path)};
  if (options.wasmBinary) init.wasmBinary = options.wasmBinary;
  const factory = mt ? (await import('./dcurves_core_mt.mjs')).default : (await import('./dcurves_core.mjs')).default;
  const core = await factory(init);
  return new Instance(core, mt ? 'mt' : 'st');
}

export {DCurves};
