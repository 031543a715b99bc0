// SPDX-License-Identifier: GPL-3.0-or-later
// Where a browser-build render spends its time, in Node.js (V8, Chromium's
// engine): fish.xml at 1024 px, reused document, no warm start, one untimed
// render, then medians of 5 with the renderer's own stage times (doc.stats()).
// Compare with bench_raster's raster_ms / solve_ms / blur_ms counters.
//
//   node bench/web_stages.mjs build-shared/web/dist ../shared/peer-samples/orzan2008/fish.xml
import fs from 'fs';
import path from 'path';

const dist = path.resolve(process.argv[2] || 'build-shared/web/dist');
const file = process.argv[3] || '../shared/peer-samples/orzan2008/fish.xml';
globalThis.self = {location: {href: `file://${dist}/`}};  // the loader is built for web and worker
const {default: DCurves} = await import(`${dist}/dcurves.mjs`);
const dc = await DCurves({threads: 1, wasmBinary: fs.readFileSync(`${dist}/dcurves.wasm`)});
const doc = dc.load(fs.readFileSync(file), {name: path.basename(file)});
const median = (a) => a.slice().sort((x, y) => x - y)[a.length >> 1];
for (const blur of [false, true]) {
  doc.render({width: 1024, blur, warmStart: false});
  const t = [], raster = [], solve = [], blurT = [];
  for (let i = 0; i < 5; ++i) {
    const t0 = performance.now();
    doc.render({width: 1024, blur, warmStart: false});
    t.push(performance.now() - t0);
    const s = doc.stats();
    raster.push(1e3 * s.secondsRaster);
    solve.push(1e3 * s.secondsSolve);
    blurT.push(1e3 * s.secondsBlur);
  }
  console.log(`${blur ? 'blur  ' : 'noblur'}: total ${median(t).toFixed(1)} ms, raster ${median(raster).toFixed(1)}, ` +
              `solve ${median(solve).toFixed(1)}, blur ${median(blurT).toFixed(1)} (medians of 5)`);
}
