// SPDX-License-Identifier: GPL-3.0-or-later
// The viewer's renderer, off the page's thread: one document, renders on
// request; the pixels go back as a transferred buffer. In a cross-origin-
// isolated page it gets dcurves-mt.wasm (every core; dcurves.mjs).
import DCurves, {DCurvesError} from './dcurves.mjs';

const ready = DCurves();
let doc = null;

function errorOf(e) {
  if (e instanceof DCurvesError)
    return {message: e.message, code: e.code, file: e.file, line: e.line, column: e.column};
  return {message: String(e && e.message ? e.message : e), code: 'internal'};
}

self.onmessage = async (ev) => {
  const m = ev.data;
  try {
    const dc = await ready;
    if (m.type === 'open') {
      const next = dc.load(new Uint8Array(m.bytes), {name: m.name});
      if (doc) doc.free();
      doc = next;
      self.postMessage({type: 'opened', id: m.id, info: doc.info(), warnings: doc.warnings, version: dc.version,
        variant: dc.variant, threads: dc.threads});
    } else if (m.type === 'render') {
      if (!doc) throw new DCurvesError({codeName: 'argument', message: 'no document open'});
      const t = performance.now();
      const img = doc.render(m.options);
      const ms = performance.now() - t;
      const buffer = img.data.buffer;
      self.postMessage({type: 'rendered', id: m.id, width: img.width, height: img.height, buffer, ms,
        stats: doc.stats()}, [buffer]);
    }
  } catch (e) {
    self.postMessage({type: 'error', id: m.id, error: errorOf(e)});
  }
};
