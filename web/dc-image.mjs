// SPDX-License-Identifier: GPL-3.0-or-later
// <dc-image src="drawing.svg">: a diffusion-curve file rendered from its
// vectors at the element's layout size × devicePixelRatio, again whenever
// that size changes (docs/WEB.md).
//
//   <script type="module" src="dc-image.mjs"></script>
//   <dc-image src="fish.xml" style="width: 400px"></dc-image>
//
// Sizing follows <img>: with no width set, the element takes the canvas's
// size in CSS px; with a width and no height, the canvas's aspect ratio.
// Attributes: src, blur ("false" turns the blur off), alt. Events: "render"
// (detail {width, height, ms}) after each render, "error" (detail: the
// DCurvesError) when the file cannot be fetched, read or rendered; the
// message is then shown in the element. Properties: document (the
// Document of dcurves.mjs), canvas (its shadow canvas).
import DCurves from './dcurves.mjs';

let shared = null;  // one module instance for every element of the page
function instance() {
  if (!shared) shared = DCurves();
  return shared;
}

const style = `
/* <img>-like defaults; the page's own width/height on the element win. */
:host { display: inline-block; position: relative; overflow: hidden; vertical-align: top;
  width: var(--dc-canvas-width, 300px); aspect-ratio: var(--dc-canvas-aspect, auto); }
canvas { display: block; width: 100%; height: 100%; }
.error { position: absolute; inset: 0; padding: 4px; overflow: auto; background: #fee; color: #900;
  font: 12px/1.3 ui-monospace, monospace; white-space: pre-wrap; }
`;

class DCImage extends HTMLElement {
  static get observedAttributes() { return ['src', 'blur']; }

  constructor() {
    super();
    const root = this.attachShadow({mode: 'open'});
    root.innerHTML = `<style>${style}</style><canvas part="canvas" role="img"></canvas>`;
    this.canvas = root.querySelector('canvas');
    this.document = null;
    this._load = 0;       // the current src's load number
    this._timer = 0;
    this._size = null;    // the size rendered last
    this._observer = new ResizeObserver(() => this._schedule());
  }

  connectedCallback() {
    this._observer.observe(this);
    if (this.hasAttribute('src') && !this.document) this._fetch();
  }

  disconnectedCallback() { this._observer.disconnect(); }

  attributeChangedCallback(name, oldValue, value) {
    if (oldValue === value) return;
    if (name === 'src') {
      if (this.isConnected) this._fetch();
    } else {
      this._size = null;
      this._schedule();
    }
  }

  get src() { return this.getAttribute('src') || ''; }
  set src(v) { this.setAttribute('src', v); }

  _showError(e) {
    let box = this.shadowRoot.querySelector('.error');
    if (!box) {
      box = document.createElement('div');
      box.className = 'error';
      box.setAttribute('role', 'alert');
      this.shadowRoot.append(box);
    }
    box.textContent = e && e.message ? e.message : String(e);
    this.dispatchEvent(new CustomEvent('error', {detail: e}));
  }

  _clearError() {
    const box = this.shadowRoot.querySelector('.error');
    if (box) box.remove();
  }

  async _fetch() {
    const n = ++this._load;
    const src = this.src;
    try {
      const [dc, res] = await Promise.all([instance(), fetch(new URL(src, document.baseURI))]);
      if (!res.ok) throw new Error(`${src}: HTTP ${res.status}`);
      const bytes = await res.arrayBuffer();
      if (n !== this._load) return;
      const doc = dc.load(bytes, {name: decodeURIComponent(src.split('/').pop() || src)});
      if (this.document) this.document.free();
      this.document = doc;
      this._clearError();
      const info = doc.info();
      // <img>-like sizing: the canvas size, or its aspect ratio (:host).
      this.style.setProperty('--dc-canvas-width', `${info.width}px`);
      this.style.setProperty('--dc-canvas-aspect', `${info.width} / ${info.height}`);
      this.canvas.setAttribute('aria-label', this.getAttribute('alt') || src);
      this._size = null;
      this._render();
    } catch (e) {
      if (n === this._load) this._showError(e);
    }
  }

  // A render 50 ms after the last size change (dragging a window edge
  // renders once at the end).
  _schedule() {
    if (!this.document) return;
    clearTimeout(this._timer);
    this._timer = setTimeout(() => this._render(), 50);
  }

  _render() {
    const doc = this.document;
    if (!doc) return;
    const dpr = window.devicePixelRatio || 1;
    const width = Math.round(this.clientWidth * dpr);
    if (width < 1 || this.clientHeight < 1) return;
    const blur = this.getAttribute('blur') !== 'false';
    const key = `${width}/${blur}`;
    if (this._size === key) return;
    try {
      const t = performance.now();
      const img = doc.render({width, blur});
      const ms = performance.now() - t;
      this.canvas.width = img.width;
      this.canvas.height = img.height;
      this.canvas.getContext('2d').putImageData(img, 0, 0);
      this._size = key;
      this.dispatchEvent(new CustomEvent('render', {detail: {width: img.width, height: img.height, ms}}));
    } catch (e) {
      this._showError(e);
    }
  }
}

if (!customElements.get('dc-image')) customElements.define('dc-image', DCImage);
export {DCImage};
