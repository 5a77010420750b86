// Draws one frame's particles on a canvas, coloured by kind, velocity magnitude or pressure,
// with a colour bar (or a kind legend). Particles are drawn as squares of the particle spacing,
// batched by colour so a frame of tens of thousands of particles draws in one pass per colour.
import {el, setChildren} from './dom.js';
import {KINDS, level, LEVELS, RAMP, UNKNOWN_KIND_COLOUR} from './colour.js';

const BACKGROUND = '#ffffff';
const MARGIN_PX = 8;

export const COLOUR_MODES = {
  kind: {label: 'kind'},
  speed: {label: 'velocity magnitude', unit: 'm/s'},
  pressure: {label: 'pressure', unit: 'Pa'},
};

export class Viewer {
  constructor(canvas, colourBar, legend) {
    this.canvas = canvas;
    this.colourBar = colourBar;
    this.legend = legend;
    this.mode = 'kind';
    this.frame = null;
    this.bounds = null;
    this.dx = null;
  }

  // A new job: forget the bounds of the last one. dx (m) sizes the particles.
  reset(dx) {
    this.frame = null;
    this.bounds = null;
    this.dx = dx > 0 ? dx : null;
    delete this.canvas.dataset.frame;
    this.clear();
    setChildren(this.legend);
  }

  setMode(mode) {
    if (!COLOUR_MODES[mode]) return;
    this.mode = mode;
    if (this.frame) this.draw();
  }

  show(frame) {
    this.frame = frame;
    this.growBounds(frame.position ?? []);
    this.draw();
  }

  clear() {
    const ctx = this.canvas.getContext('2d');
    ctx.fillStyle = BACKGROUND;
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
  }

  // The view keeps every particle seen since the job was opened, so it does not jump as
  // particles enter through the inlet or leave through the outlet.
  growBounds(positions) {
    let b = this.bounds ?? {x0: Infinity, y0: Infinity, x1: -Infinity, y1: -Infinity};
    for (const [x, y] of positions) {
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      if (x < b.x0) b.x0 = x;
      if (x > b.x1) b.x1 = x;
      if (y < b.y0) b.y0 = y;
      if (y > b.y1) b.y1 = y;
    }
    if (b.x1 >= b.x0) this.bounds = b;
  }

  // Canvas size follows the domain's aspect ratio within the width it is given.
  layout() {
    const b = this.bounds;
    const width = Math.max(200, Math.floor(this.canvas.parentElement.clientWidth || 800));
    const pad = this.dx ?? 0;
    const w = b.x1 - b.x0 + 2 * pad || 1;
    const h = b.y1 - b.y0 + 2 * pad || 1;
    const height = Math.min(700, Math.max(120, Math.round((width - 2 * MARGIN_PX) * h / w) +
        2 * MARGIN_PX));
    if (this.canvas.width !== width) this.canvas.width = width;
    if (this.canvas.height !== height) this.canvas.height = height;
    const scale = Math.min((width - 2 * MARGIN_PX) / w, (height - 2 * MARGIN_PX) / h);
    return {
      scale,
      // y points up in the scene and down on the canvas.
      px: (x) => MARGIN_PX + (x - b.x0 + pad) * scale,
      py: (y) => height - MARGIN_PX - (y - b.y0 + pad) * scale,
    };
  }

  values() {
    const f = this.frame;
    if (this.mode === 'speed')
      return (f.velocity ?? []).map(([u, v]) => Math.hypot(u, v));
    if (this.mode === 'pressure') return f.pressure ?? [];
    return null;
  }

  draw() {
    const f = this.frame;
    const positions = f.position ?? [];
    if (!this.bounds) return;
    const {scale, px, py} = this.layout();
    const ctx = this.canvas.getContext('2d');
    this.clear();
    const n = positions.length;
    const dx = this.dx ?? Math.sqrt(((this.bounds.x1 - this.bounds.x0) *
        (this.bounds.y1 - this.bounds.y0)) / Math.max(n, 1));
    const size = Math.max(1.5, dx * scale);
    const values = this.values();
    let lo = Infinity;
    let hi = -Infinity;
    if (values) {
      for (const v of values) {
        if (!Number.isFinite(v)) continue;
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
    }
    // Bucket particles by colour, then fill each bucket as one path.
    const buckets = new Map();
    const kinds = f.kind ?? [];
    for (let i = 0; i < n; ++i) {
      let colour;
      if (values) {
        const v = values[i];
        colour = Number.isFinite(v) ? RAMP[level(v, lo, hi)] : UNKNOWN_KIND_COLOUR;
      } else {
        colour = KINDS[kinds[i]]?.colour ?? UNKNOWN_KIND_COLOUR;
      }
      let list = buckets.get(colour);
      if (!list) buckets.set(colour, list = []);
      list.push(i);
    }
    for (const [colour, list] of buckets) {
      ctx.fillStyle = colour;
      ctx.beginPath();
      for (const i of list) {
        const [x, y] = positions[i];
        ctx.rect(px(x) - size / 2, py(y) - size / 2, size, size);
      }
      ctx.fill();
    }
    this.drawKey(values ? {lo: Number.isFinite(lo) ? lo : 0, hi: Number.isFinite(hi) ? hi : 0}
                        : null, kinds);
    this.canvas.dataset.frame = String(f.frame);
    this.canvas.dataset.particles = String(n);
    this.canvas.dataset.mode = this.mode;
  }

  // A colour bar with its range for a scalar, a legend of the kinds present otherwise.
  drawKey(range, kinds) {
    const bar = this.colourBar;
    const ctx = bar.getContext('2d');
    ctx.clearRect(0, 0, bar.width, bar.height);
    if (!range) {
      bar.hidden = true;
      const present = new Set(kinds);
      setChildren(this.legend, KINDS.filter((k) => present.has(k.code)).map((k) =>
          el('span', {class: 'legend-item'},
              el('span', {class: 'swatch', style: {background: k.colour}}), k.name)));
      delete bar.dataset.lo;
      delete bar.dataset.hi;
      return;
    }
    bar.hidden = false;
    const w = bar.width / LEVELS;
    RAMP.forEach((colour, i) => {
      ctx.fillStyle = colour;
      ctx.fillRect(i * w, 0, w + 1, bar.height);
    });
    const mode = COLOUR_MODES[this.mode];
    bar.dataset.lo = String(range.lo);
    bar.dataset.hi = String(range.hi);
    setChildren(this.legend,
        el('span', {class: 'bar-lo'}, formatNumber(range.lo)),
        el('span', {class: 'bar-label'}, `${mode.label} (${mode.unit})`),
        el('span', {class: 'bar-hi'}, formatNumber(range.hi)));
  }
}

export function formatNumber(x) {
  if (x === 0) return '0';
  const a = Math.abs(x);
  return a >= 1e4 || a < 1e-3 ? x.toExponential(3) : Number(x.toPrecision(4)).toString();
}
