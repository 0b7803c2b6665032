// The parameter map (data-panel="map"): one summary figure of case A's scenario over a grid
// of two of its numbers, computed by the core's map() in a pool of workers (map-pool.js),
// coarse (10 × 10) first, then refined (40 × 40); a new setting cancels and restarts it.
// Drawn on one canvas (cells, axes with units, colour bar, the contour where the power
// amplification is 1, cases A and B), so the PNG is that canvas. Hover reads a cell out;
// a click sets case A to it. The CSV has `hillsim map`'s layout and numbers.

import { h, section } from './dom.js';
import { fmt } from './format.js';
import { clone, getPath, setPath } from './scenario.js';
import { createSelect } from './controls.js';
import { CASE_COLORS, INK } from './charts.js';
import { download, textBlob } from './export.js';
import { MapPool } from './map-pool.js';

export const COARSE = 10;
export const REFINED = 40;

// the figures offered (the core's summary names), with the page's words and units
const FIGURES = [
  { name: 'power_amplification', label: 'power amplification', unit: '×' },
  { name: 'peak_mass_power', label: 'peak mass power', unit: 'W' },
  { name: 'peak_muscle_power', label: 'peak muscle power', unit: 'W' },
  { name: 'muscle_work', label: 'muscle work', unit: 'J' },
  { name: 'time_to_90_percent_force', label: 't90 (90 % of the force rise)', unit: 's' },
  { name: 'peak_joint_power', label: 'peak joint power', unit: 'W', joint: true },
  { name: 'time_to_90_degrees', label: 'time to 90° of flexion', unit: 's', joint: true },
];

// viridis (matplotlib's perceptually uniform map), 17 stops, interpolated in sRGB
const VIRIDIS = ['440154', '481a6c', '472f7d', '414487', '39568c', '31688e', '2a788e', '23888e', '1f988b',
  '22a884', '35b779', '54c568', '7ad151', 'a5db36', 'd2e21b', 'eae51a', 'fde725'].map((c) => [0, 2, 4].map((i) => parseInt(c.slice(i, i + 2), 16)));
export function viridis(t) {
  const x = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
  const k = Math.min(VIRIDIS.length - 2, Math.floor(x));
  const f = x - k;
  return `rgb(${VIRIDIS[k].map((c, i) => Math.round(c + (VIRIDIS[k + 1][i] - c) * f)).join(',')})`;
}

/**
 * The axes the map offers for scenario `s`: the sliders that apply to it (their range is the
 * page's span, inside the core's), by the field they set; for Millard the tendon stiffness in
 * N/m (the core sets the strain from it); the joint's insertion distance by its element.
 */
function axesFor(app, s) {
  const out = [];
  const { params, core } = app;
  for (const def of [...params.shared, ...params.perCase, ...params.caseExtras]) {
    if (!def.applies(s) || def.derived || def.converts) continue;
    const field = def.field(s);
    if (def.id === 'strain') {
      // a decade either side of case A's stiffness, within the strain slider's span (k ∝ 1/ε0)
      const k0 = core.tendonStiffness(s), e0 = def.get(s);
      const [lo, hi] = [Math.max(k0 / 5, (k0 * e0) / def.max), Math.min(k0 * 5, (k0 * e0) / def.min)];
      if (Number.isFinite(k0) && hi > lo) out.push({ id: 'stiffness', key: 'tendon_stiffness', label: 'tendon stiffness', unit: 'N/m', min: lo, max: hi, log: true, get: (x) => core.tendonStiffness(x) });
      continue;
    }
    const key = def.id === 'insertion' ? `${field}.0` : field;
    if (typeof getPath(s, key) !== 'number') continue;
    out.push({ id: def.id, key, label: def.label.replace(/ \(.*\)$/, '').toLowerCase(), sym: def.sym, unit: def.unit, min: def.min, max: def.max, log: Boolean(def.log), get: (x) => getPath(x, key) });
  }
  return out;
}

/** The default axes: K_SE × mass (course), stiffness × mass (Millard), insertion × load (joint). */
function defaultAxes(axes, s) {
  const pick = (...ids) => ids.map((id) => axes.find((a) => a.id === id)).find(Boolean);
  const joint = s.system.type === 'hinge';
  const x = joint ? pick('insertion') : pick('k_se', 'stiffness');
  const y = joint ? pick('load_mass') : pick('mass');
  return [x ?? axes[0], y ?? axes.find((a) => a !== (x ?? axes[0]))];
}

const axisTitle = (a) => `${a.label}${a.sym ? ` ${a.sym}` : ''}${a.unit ? ` [${a.unit}]` : ''}${a.log ? ' (log)' : ''}`;

/** Tick values for [lo, hi]: decades (with 2 and 5 when few) on a log axis, 1-2-5 steps otherwise. */
function ticks(lo, hi, log) {
  if (log) {
    const out = [];
    const few = Math.log10(hi / lo) < 2.5;
    for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); e += 1) {
      for (const m of few ? [1, 2, 5] : [1]) {
        const v = m * 10 ** e;
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) out.push(v);
      }
    }
    return out;
  }
  const raw = (hi - lo) / 5;
  const p = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw) ?? raw;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push(Math.abs(v) < 1e-12 * step ? 0 : v);
  return out;
}

export class MapView {
  constructor(app, main) {
    this.app = app;
    this.core = app.core;
    const body = section(main, 'Parameter map', 'hs-map');
    this.panel = body.parentElement;
    this.panel.dataset.panel = 'map';
    this.panel.dataset.state = 'idle';
    const workers = new URLSearchParams(globalThis.location?.search ?? '').get('mapWorkers');
    this.pool = new MapPool(this.core, app.wasm, workers != null ? Number(workers) : undefined);
    this.panel.dataset.workers = String(this.pool.size);

    const select = (label, onChange) => createSelect(label, [], onChange, { className: 'hs-map-select' });
    this.xSelect = select('x axis', (id) => this.chooseAxis(0, id));
    this.ySelect = select('y axis', (id) => this.chooseAxis(1, id));
    this.figureSelect = select('figure', (name) => { this.figure = name; this.draw(); });
    // focusable: the arrow keys move the cell read out, Enter sets case A there
    this.canvas = h('canvas', { class: 'hs-map-canvas', attrs: { role: 'img', tabindex: 0, 'aria-label': 'Parameter map' } });
    this.readout = h('p', { class: 'hs-readout hs-map-readout', attrs: { 'aria-live': 'polite' }, text: 'Hover a cell to read it; click to set case A there.' });
    this.status = h('p', { class: 'hs-note hs-map-status' });
    const button = (text, fn) => h('button', { type: 'button', class: 'hs-btn', text, on: { click: fn } });
    this.csvButton = button('Grid CSV', () => download(textBlob(this.toCSV(), 'text/csv'), 'hillsim-map.csv'));
    this.pngButton = button('PNG', () => this.canvas.toBlob((blob) => blob && download(blob, 'hillsim-map.png')));
    body.append(
      h('p', { class: 'hs-note', text: 'One figure of case A over two of its numbers, each point a full run of the core. The white line is where the power amplification (peak mass power / peak muscle power) is 1; grey cells did not run or went unstable. Hover or use the arrow keys to read a cell; click or Enter sets case A there.' }),
      h('div', { class: 'hs-map-controls' }, this.xSelect.el, this.ySelect.el, this.figureSelect.el),
      this.canvas, this.readout, h('div', { class: 'hs-map-actions' }, this.csvButton, this.pngButton), this.status);

    this.canvas.addEventListener('mousemove', (e) => this.hover(e));
    this.canvas.addEventListener('mouseleave', () => { this.hot = null; this.draw(); });
    this.canvas.addEventListener('click', (e) => this.pick(this.cellAt(e)));
    this.canvas.addEventListener('keydown', (e) => this.key(e));
    // the panel's width as the observer gives it: reading clientWidth in draw() would force a
    // layout of the whole page on every slider step
    this.resize = new ResizeObserver((entries) => {
      this.panelWidth = entries[0].contentRect.width;
      this.draw();
    });
    this.resize.observe(this.panel);
    this.axes = [];
    this.chosen = [null, null];
    this.figure = 'power_amplification';
    this.grid = null;
    this.maps = 0;
  }

  /** New runs on screen: recompute when case A's scenario (beyond the two axes) changed. */
  update(runs) {
    this.runs = runs;
    const s0 = runs[0].scenario;
    const kind = `${s0.model.type}|${s0.system.type}`;
    if (kind !== this.kind) {
      this.kind = kind;
      this.axes = axesFor(this.app, s0);
      this.chosen = defaultAxes(this.axes, s0);
      const joint = s0.system.type === 'hinge';
      // a joint's own figures first; no mass power there
      const figures = joint ? [...FIGURES.filter((f) => f.joint), ...FIGURES.filter((f) => !f.joint && !['power_amplification', 'peak_mass_power'].includes(f.name))] : FIGURES.filter((f) => !f.joint);
      this.figure = figures[0].name;
      this.hot = null;
      this.readout.textContent = 'Hover a cell to read it; click to set case A there.';
      this.figures = figures;
      if (!figures.some((f) => f.name === this.figure)) this.figure = figures[0].name;
      this.fillSelects();
    }
    this.request(s0);
  }

  fillSelects() {
    const fill = (sel, options, value) => {
      sel.select.replaceChildren(...options.map((o) => h('option', { value: o.value, text: o.label })));
      sel.set(value);
    };
    const axisOptions = this.axes.map((a) => ({ value: a.id, label: axisTitle(a) }));
    fill(this.xSelect, axisOptions, this.chosen[0]?.id);
    fill(this.ySelect, axisOptions, this.chosen[1]?.id);
    fill(this.figureSelect, this.figures.map((f) => ({ value: f.name, label: `${f.label}${f.unit ? ` [${f.unit}]` : ''}` })), this.figure);
  }

  chooseAxis(i, id) {
    const axis = this.axes.find((a) => a.id === id);
    if (!axis) return;
    // the same field on both axes: swap them
    if (this.chosen[1 - i]?.id === id) this.chosen[1 - i] = this.chosen[i];
    this.chosen[i] = axis;
    this.fillSelects();
    this.signature = null;
    if (this.runs) this.request(this.runs[0].scenario);
  }

  /** The axis `{ key, values }` of n points (the core's values, as `hillsim map` takes them). */
  axisValues(axis, n) {
    return { key: axis.key, values: this.core.mapAxis(axis.min, axis.max, n, axis.log) };
  }

  /** Recompute when case A changed beyond the two axes' own fields (those move only the markers). */
  request(s0) {
    const [ax, ay] = this.chosen;
    if (!ax || !ay) return;
    const b = clone(s0);
    for (const a of [ax, ay]) {
      if (a.key !== 'tendon_stiffness') setPath(b, a.key, 0);
      else if (b.model.type === 'millard') b.model.tendon_strain_at_one_norm_force = 0;
      else b.model.k_se = 0;
    }
    const signature = JSON.stringify([b, ax.id, ay.id]);
    if (signature === this.signature) {
      this.draw();
      return;
    }
    this.signature = signature;
    this.start(clone(s0), ax, ay);
  }

  start(base, ax, ay) {
    const t0 = performance.now();
    const generation = ++this.maps;
    this.panel.dataset.state = 'busy';
    this.panel.setAttribute('aria-busy', 'true');
    const pass = (n, next) => {
      const x = this.axisValues(ax, n);
      const y = this.axisValues(ay, n);
      const grid = { nx: n, ny: n, x, y, ax, ay, names: null, figures: {}, stop: new Array(n * n).fill(null), error: new Array(n * n).fill(null), filled: 0, base };
      this.pool.run(base, x, y, (j0, rows, result) => {
        if (generation !== this.maps) return;
        const t1 = performance.now();
        grid.names ??= result.names;
        for (const [name, values] of Object.entries(result.figures)) {
          (grid.figures[name] ??= new Float64Array(n * n).fill(NaN)).set(values, j0 * n);
        }
        for (let k = 0; k < rows * n; k += 1) {
          grid.stop[j0 * n + k] = result.stop_reason[k];
          grid.error[j0 * n + k] = result.error[k];
        }
        grid.filled += rows;
        // the coarse map is drawn when complete; the refined one replaces it when complete
        if (grid.filled === n) {
          // (a cell of the old grid is no cell of this one)
          if (this.grid?.nx !== grid.nx) this.hot = null;
          this.grid = grid;
          this.draw();
          const what = n === COARSE ? 'coarse' : 'refined';
          performance.measure(`hillsim:map-${what}`, { start: t0, end: performance.now() });
          this.panel.dataset.state = n === COARSE ? 'coarse' : 'done';
          this.panel.dataset.shown = String(Number(this.panel.dataset.shown || 0) + (n === COARSE ? 0 : 1));
          this.status.textContent = `${n} × ${n} map in ${Math.round(performance.now() - t0)} ms (${this.pool.size ? `${this.pool.size} workers` : 'main thread'}).`;
          if (next) next();
          else this.panel.removeAttribute('aria-busy');
        }
        // what the map costs the main thread (a block of rows taken in, and the drawing)
        performance.measure('hillsim:map-main', { start: t1, end: performance.now() });
      }, null, (error) => {
        if (generation !== this.maps) return;
        this.panel.dataset.state = 'error';
        this.panel.removeAttribute('aria-busy');
        this.status.textContent = `The map cannot be computed: ${error.message}`;
      });
    };
    pass(COARSE, () => pass(REFINED, null));
  }

  // ---- drawing -----------------------------------------------------------------------------

  layout() {
    const width = Math.max(300, Math.min(760, (this.panelWidth ?? this.panel.clientWidth) - 2 || 600));
    const narrow = width < 480;
    const m = { left: narrow ? 56 : 72, right: narrow ? 70 : 96, top: 14, bottom: 48 };
    const height = Math.round(Math.min(520, Math.max(260, (width - m.left - m.right) * 0.8 + m.top + m.bottom)));
    return { width, height, m, plotW: width - m.left - m.right, plotH: height - m.top - m.bottom, narrow };
  }

  /** Axis-space coordinate u of value v (log10 on a log axis), and the cells' span in u. */
  static u(axis, v) {
    return axis.log ? Math.log10(v) : v;
  }

  span(values, axis) {
    const n = values.length;
    const u0 = MapView.u(axis, values[0]), u1 = MapView.u(axis, values[n - 1]);
    const du = n > 1 ? (u1 - u0) / (n - 1) : 1;
    return { lo: u0 - du / 2, hi: u1 + du / 2, du };
  }

  /**
   * The map with cases A and B and the cell under the pointer. The map itself (cells, contour,
   * axes, colour bar) is painted once per grid, figure and size into a canvas of its own: a
   * slider moving a case along an axis only moves the markers, and copies that picture.
   */
  draw() {
    const grid = this.grid;
    const L = this.layout();
    const dpr = globalThis.devicePixelRatio || 1;
    const c = this.canvas;
    if (c.width !== Math.round(L.width * dpr) || c.height !== Math.round(L.height * dpr)) {
      c.width = Math.round(L.width * dpr);
      c.height = Math.round(L.height * dpr);
      c.style.width = `${L.width}px`;
      c.style.height = `${L.height}px`;
    }
    const g = c.getContext('2d');
    this.L = L;
    const pic = this.picture;
    if (!pic || pic.grid !== grid || pic.figure !== this.figure || pic.canvas.width !== c.width || pic.canvas.height !== c.height) {
      const canvas = pic?.canvas ?? document.createElement('canvas');
      canvas.width = c.width;
      canvas.height = c.height;
      const pg = canvas.getContext('2d');
      pg.setTransform(dpr, 0, 0, dpr, 0, 0);
      this.picture = { grid, figure: this.figure, canvas, geometry: this.paint(pg, L) };
    }
    g.setTransform(1, 0, 0, 1, 0, 0);
    g.drawImage(this.picture.canvas, 0, 0);
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    const geometry = this.picture.geometry;
    if (!geometry) return;
    const { ax, ay, X, Y, cw, ch, f, lo, hi } = geometry;
    // cases A and B
    (this.runs ?? []).forEach((run, i) => {
      const vx = ax.get(run.scenario), vy = ay.get(run.scenario);
      if (!Number.isFinite(vx) || !Number.isFinite(vy)) return;
      const px = X(MapView.u(ax, vx)), py = Y(MapView.u(ay, vy));
      if (px < L.m.left || px > L.m.left + L.plotW || py < L.m.top || py > L.m.top + L.plotH) return;
      g.beginPath();
      g.arc(px, py, 8, 0, 2 * Math.PI);
      g.fillStyle = '#fff';
      g.fill();
      g.lineWidth = 2.5;
      g.strokeStyle = CASE_COLORS[i % CASE_COLORS.length];
      g.stroke();
      g.fillStyle = INK;
      g.textAlign = 'center';
      g.textBaseline = 'middle';
      g.font = `bold 11px system-ui, sans-serif`;
      g.fillText(run.label ?? 'AB'[i], px, py + 0.5);
    });
    // the cell under the pointer
    if (this.hot) {
      g.strokeStyle = '#000';
      g.lineWidth = 2;
      g.strokeRect(L.m.left + this.hot.i * cw, L.m.top + L.plotH - (this.hot.j + 1) * ch, cw, ch);
    }
    this.canvas.setAttribute('aria-label', `Parameter map: ${f?.label ?? this.figure} over ${axisTitle(ax)} and ${axisTitle(ay)}, from ${fmt(lo)} to ${fmt(hi)}${f?.unit ? ` ${f.unit}` : ''}`);
  }

  /** The map of `this.grid` on `g` (white without one); the geometry the markers are drawn in. */
  paint(g, L) {
    const grid = this.grid;
    g.fillStyle = '#fff';
    g.fillRect(0, 0, L.width, L.height);
    if (!grid) return null;
    const { nx, ny, ax, ay } = grid;
    const sx = this.span(grid.x.values, ax), sy = this.span(grid.y.values, ay);
    const X = (u) => L.m.left + ((u - sx.lo) / (sx.hi - sx.lo)) * L.plotW;
    const Y = (u) => L.m.top + L.plotH - ((u - sy.lo) / (sy.hi - sy.lo)) * L.plotH;
    this.toCell = (px, py) => {
      const i = Math.floor(((px - L.m.left) / L.plotW) * nx), j = Math.floor(((L.m.top + L.plotH - py) / L.plotH) * ny);
      return i >= 0 && i < nx && j >= 0 && j < ny ? { i, j } : null;
    };
    const values = grid.figures[this.figure] ?? new Float64Array(nx * ny).fill(NaN);
    const ok = (k) => Number.isFinite(values[k]) && grid.stop[k] && grid.stop[k] !== 'unstable';
    let lo = Infinity, hi = -Infinity;
    for (let k = 0; k < nx * ny; k += 1) if (ok(k)) { lo = Math.min(lo, values[k]); hi = Math.max(hi, values[k]); }
    if (!(hi > lo)) { hi = lo + 1; }
    this.range = [lo, hi];
    // cells
    const cw = L.plotW / nx, ch = L.plotH / ny;
    for (let j = 0; j < ny; j += 1) {
      for (let i = 0; i < nx; i += 1) {
        const k = j * nx + i;
        g.fillStyle = ok(k) ? viridis((values[k] - lo) / (hi - lo)) : '#c8c8c8';
        g.fillRect(L.m.left + i * cw, L.m.top + L.plotH - (j + 1) * ch, Math.ceil(cw) + 0.5, Math.ceil(ch) + 0.5);
      }
    }
    // the contour power amplification = 1 (marching squares through the cell centres)
    const amp = grid.figures.power_amplification;
    if (amp) {
      const cx = (i) => L.m.left + (i + 0.5) * cw, cy = (j) => L.m.top + L.plotH - (j + 0.5) * ch;
      const segs = [];
      for (let j = 0; j + 1 < ny; j += 1) {
        for (let i = 0; i + 1 < nx; i += 1) {
          const corner = [[i, j], [i + 1, j], [i + 1, j + 1], [i, j + 1]];
          // (only through runs that are physics: not across an unstable or failed one)
          if (corner.some(([a, b]) => !ok(b * nx + a) && !(Number.isFinite(amp[b * nx + a]) && grid.stop[b * nx + a] && grid.stop[b * nx + a] !== 'unstable'))) continue;
          const v = corner.map(([a, b]) => amp[b * nx + a] - 1);
          if (!v.every(Number.isFinite)) continue;
          const pts = [];
          for (let e = 0; e < 4; e += 1) {
            const [a, b] = [v[e], v[(e + 1) % 4]];
            if ((a < 0) !== (b < 0)) {
              const f = a / (a - b);
              const [p, q] = [corner[e], corner[(e + 1) % 4]];
              pts.push([cx(p[0] + f * (q[0] - p[0])), cy(p[1] + f * (q[1] - p[1]))]);
            }
          }
          if (pts.length >= 2) segs.push([pts[0], pts[1]]);
          if (pts.length === 4) segs.push([pts[2], pts[3]]);
        }
      }
      for (const [color, width] of [['rgba(0,0,0,0.55)', 4], ['#fff', 2]]) {
        g.strokeStyle = color;
        g.lineWidth = width;
        g.beginPath();
        for (const [[x0, y0], [x1, y1]] of segs) { g.moveTo(x0, y0); g.lineTo(x1, y1); }
        g.stroke();
      }
      this.contourSegments = segs.length;
    }
    // axes, ticks and titles
    g.strokeStyle = INK;
    g.lineWidth = 1;
    g.strokeRect(L.m.left, L.m.top, L.plotW, L.plotH);
    g.fillStyle = INK;
    g.font = `${L.narrow ? 11 : 12}px system-ui, sans-serif`;
    const tickLabel = (v) => fmt(v, 3);
    g.textAlign = 'center';
    g.textBaseline = 'top';
    let lastRight = -Infinity;
    for (const v of ticks(grid.x.values[0], grid.x.values[nx - 1], ax.log)) {
      const px = X(MapView.u(ax, v));
      g.beginPath(); g.moveTo(px, L.m.top + L.plotH); g.lineTo(px, L.m.top + L.plotH + 4); g.stroke();
      const text = tickLabel(v), w = g.measureText(text).width;
      if (px - w / 2 > lastRight + 4) { g.fillText(text, px, L.m.top + L.plotH + 6); lastRight = px + w / 2; }
    }
    g.fillText(axisTitle(ax), L.m.left + L.plotW / 2, L.height - 18);
    g.textAlign = 'right';
    g.textBaseline = 'middle';
    for (const v of ticks(grid.y.values[0], grid.y.values[ny - 1], ay.log)) {
      const py = Y(MapView.u(ay, v));
      g.beginPath(); g.moveTo(L.m.left - 4, py); g.lineTo(L.m.left, py); g.stroke();
      g.fillText(tickLabel(v), L.m.left - 6, py);
    }
    g.save();
    g.translate(14, L.m.top + L.plotH / 2);
    g.rotate(-Math.PI / 2);
    g.textAlign = 'center';
    g.fillText(axisTitle(ay), 0, 0);
    g.restore();
    // the colour bar with its figure and unit
    const f = FIGURES.find((x) => x.name === this.figure);
    const bx = L.width - L.m.right + 14, bw = 14;
    for (let p = 0; p < L.plotH; p += 1) {
      g.fillStyle = viridis(1 - p / L.plotH);
      g.fillRect(bx, L.m.top + p, bw, 1.5);
    }
    g.strokeRect(bx, L.m.top, bw, L.plotH);
    g.fillStyle = INK;
    g.textAlign = 'left';
    g.textBaseline = 'middle';
    for (const v of ticks(lo, hi, false)) {
      const py = L.m.top + L.plotH - ((v - lo) / (hi - lo)) * L.plotH;
      g.fillText(tickLabel(v), bx + bw + 4, py);
    }
    g.save();
    g.translate(L.width - 8, L.m.top + L.plotH / 2);
    g.rotate(-Math.PI / 2);
    g.textAlign = 'center';
    g.fillText(`${f?.label ?? this.figure}${f?.unit ? ` [${f.unit}]` : ''}`, 0, 0);
    g.restore();
    return { ax, ay, X, Y, cw, ch, f, lo, hi };
  }

  cellAt(e) {
    if (!this.grid || !this.toCell) return null;
    const r = this.canvas.getBoundingClientRect();
    return this.toCell(e.clientX - r.left, e.clientY - r.top);
  }

  hover(e) {
    this.show(this.cellAt(e));
  }

  key(e) {
    if (!this.grid) return;
    const move = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] }[e.key];
    if (move) {
      const at = this.hot ?? { i: Math.floor(this.grid.nx / 2), j: Math.floor(this.grid.ny / 2) };
      this.show({ i: Math.min(this.grid.nx - 1, Math.max(0, at.i + move[0])), j: Math.min(this.grid.ny - 1, Math.max(0, at.j + move[1])) });
    } else if ((e.key === 'Enter' || e.key === ' ') && this.hot) {
      this.pick(this.hot);
    } else {
      return;
    }
    e.preventDefault();
  }

  /** Read out `cell` ({ i, j }) and outline it. */
  show(cell) {
    if (!cell || !this.grid) return;
    this.hot = cell;
    const { grid } = this;
    const k = cell.j * grid.nx + cell.i;
    const f = FIGURES.find((x) => x.name === this.figure);
    const v = grid.figures[this.figure]?.[k];
    const at = `${grid.ax.label} ${fmt(grid.x.values[cell.i])}${grid.ax.unit ? ` ${grid.ax.unit}` : ''}, ${grid.ay.label} ${fmt(grid.y.values[cell.j])}${grid.ay.unit ? ` ${grid.ay.unit}` : ''}`;
    const what = grid.error[k] ? `did not run (${grid.error[k]})` : grid.stop[k] === 'unstable' ? 'unstable run (not physics)' : `${f?.label ?? this.figure} ${fmt(v)}${f?.unit ? ` ${f.unit}` : ''}`;
    this.readout.textContent = `${at}: ${what}. Click (or Enter) to set case A here.`;
    this.draw();
  }

  /** Set case A to the two values of `cell` ({ i, j }). */
  pick(cell) {
    if (!cell || !this.runs || !this.grid) return;
    const { grid } = this;
    let s = clone(this.app.state.cases[0]);
    for (const [axis, v] of [[grid.ax, grid.x.values[cell.i]], [grid.ay, grid.y.values[cell.j]]]) {
      if (axis.key === 'tendon_stiffness') s = this.core.withTendonStiffness(s, v);
      else setPath(s, axis.key, v);
    }
    this.panel.dataset.picked = `${cell.i},${cell.j}`;
    this.app.setScenario(0, s).catch(() => {});
  }

  /** The grid as `hillsim map --format csv` writes it (all figures, x fastest). */
  toCSV() {
    const grid = this.grid;
    if (!grid) return '';
    const names = grid.names ?? Object.keys(grid.figures);
    // shortest round-trip numbers, −0 kept (as the CLI writes it)
    const num = (v) => (Object.is(v, -0) ? '-0' : String(v));
    const lines = [[grid.x.key, grid.y.key, ...names, 'stop_reason'].join(',')];
    for (let k = 0; k < grid.nx * grid.ny; k += 1) {
      const cells = [num(grid.x.values[k % grid.nx]), num(grid.y.values[Math.floor(k / grid.nx)])];
      for (const name of names) cells.push(num(grid.figures[name][k]));
      cells.push(grid.stop[k] ?? '');
      lines.push(cells.join(','));
    }
    return lines.join('\n') + '\n';
  }

  destroy() {
    this.pool.destroy();
    this.resize.disconnect();
  }
}
