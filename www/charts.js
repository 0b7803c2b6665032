// uPlot charts: one wrapper per card. Lifecycle: create → setData (every update) →
// setSize (on resize) → destroy (unmount, or when the set of series changes, e.g. a case
// is added or a run pinned). Slider moves only ever call setData.

import uPlot from './vendor/uPlot.esm.js';
import { h } from './dom.js';
import { fmt } from './format.js';

// Okabe–Ito: distinguishable with the common colour-vision deficiencies; cases also
// differ by dash in the legend-free animation, and quantities by dash on every chart.
export const CASE_COLORS = ['#0072B2', '#D55E00', '#009E73', '#CC79A7'];
export const INK = '#222222';
export const GRID = 'rgba(0,0,0,0.09)';
export const DASH = { solid: [], dash: [7, 4], dot: [2, 3], dashdot: [8, 3, 2, 3], long: [14, 5] };

/** A CSS colour with alpha, for ghost (pinned) traces. */
export function fade(hex, alpha) {
  const n = parseInt(hex.slice(1), 16);
  return `rgba(${(n >> 16) & 255},${(n >> 8) & 255},${n & 255},${alpha})`;
}

const SVG = 'http://www.w3.org/2000/svg';
const SWATCH = { width: 28, height: 8 }; // legend line sample [css px]

/**
 * A legend swatch: a short line drawn with the series' own colour, width and dash pattern,
 * so every line style on the chart (dash, long dash, dash-dot, …) is told apart in the legend.
 * SVG attributes, not inline styles: allowed by the page's CSP.
 */
function lineSwatch(series) {
  const { width, height } = SWATCH;
  const svg = svgElement('svg', { width, height, viewBox: `0 0 ${width} ${height}`, 'aria-hidden': 'true', class: 'hs-swatch-line' });
  if (!series.marker || series.join) {
    svg.append(svgElement('line', {
      x1: 0, y1: height / 2, x2: width, y2: height / 2,
      stroke: series.stroke, 'stroke-width': Math.max(series.marker ? 1 : 2, series.width ?? 2),
      'stroke-dasharray': series.dash?.length ? series.dash.join(' ') : null,
    }));
  }
  if (series.marker) svg.append(svgElement('circle', { cx: width / 2, cy: height / 2, r: 3.5, fill: series.marker, stroke: series.stroke, 'stroke-width': 1.5 }));
  return svg;
}

function svgElement(tag, attrs) {
  const el = document.createElementNS(SVG, tag);
  for (const [name, value] of Object.entries(attrs)) if (value != null) el.setAttribute(name, String(value));
  return el;
}

/**
 * uPlot paths for measured points (mode 2): a filled circle at each point, joined by a line
 * when `join`. uPlot's own point markers are not drawn in mode 2.
 */
const markerPaths = (join) => (u, si) => {
  const [xs, ys] = u.data[si];
  const { facets } = u.series[si];
  const r = 4.5 * uPlot.pxRatio;
  const dots = new Path2D();
  const line = new Path2D();
  for (let i = 0; i < xs.length; i += 1) {
    const x = u.valToPos(xs[i], facets[0].scale, true);
    const y = u.valToPos(ys[i], facets[1].scale, true);
    if (join) line[i ? 'lineTo' : 'moveTo'](x, y);
    dots.moveTo(x + r, y);
    dots.arc(x, y, r, 0, 2 * Math.PI);
  }
  if (join) line.addPath(dots);
  return { stroke: join ? line : dots, fill: dots };
};

// differences of nearly equal lengths leave ~1e-17 m of rounding: show that as 0
const valueText = (u, v) => (v == null ? '—' : fmt(Math.abs(v) < 1e-12 ? 0 : v));

export class Chart {
  /**
   * @param {HTMLElement} parent  where the card is appended
   * @param {object} spec  {id, title, xLabel, yLabel, height, xLog, yRange, syncKey, note, drawHook, onCursor, y2Label,
   *   xy: each series has its own x (uPlot mode 2, data [null, [x, y], …]: loops, scattered points)}
   */
  constructor(parent, spec) {
    this.spec = spec;
    this.u = null;
    this.layoutKey = null;
    this.plot = h('div', { class: 'hs-plot' });
    this.pngButton = h('button', { type: 'button', class: 'hs-btn hs-btn-small', text: 'PNG', attrs: { 'aria-label': `Download ${spec.title} as PNG` } });
    this.note = h('p', { class: 'hs-note', text: spec.note || '' });
    this.note.hidden = !spec.note;
    // axis titles are drawn on the canvas; repeat them for assistive technology (and tests)
    const axes = `${spec.yLabel}${spec.y2Label ? ` and ${spec.y2Label}` : ''} against ${spec.xLabel}`;
    this.card = h('figure', { class: 'hs-card', dataset: { chart: spec.id, axes }, attrs: { 'aria-label': `${spec.title}: ${axes}` } },
      h('figcaption', { class: 'hs-card-head' }, h('span', { class: 'hs-card-title', text: spec.title }), this.pngButton),
      this.plot, this.note);
    parent.append(this.card);
    this.width = 0;
    // uPlot needs pixel sizes: follow the card's width
    this.observer = new ResizeObserver((entries) => {
      const w = Math.floor(entries[0].contentRect.width);
      if (w > 0 && w !== this.width) {
        this.width = w;
        if (this.u) this.u.setSize({ width: w, height: this.height() });
      }
    });
    this.observer.observe(this.plot);
    if (spec.onPointer) {
      // the app needs to know a cursor move is the user's, not one it set itself
      this.plot.addEventListener('pointerenter', () => spec.onPointer(true));
      this.plot.addEventListener('pointerleave', () => spec.onPointer(false));
    }
  }

  height() {
    return this.spec.height ?? 220;
  }

  setNote(text) {
    this.note.textContent = text || '';
    this.note.hidden = !text;
  }

  /**
   * Show `series` ([{label, stroke, width, dash, scale, marker: fill colour of measured points, join}])
   * with `data` ([x, y1, y2, …], or for an `xy` chart [null, [x1, y1], [x2, y2], …]).
   * Same layout as last time → setData only; new layout → rebuild the uPlot instance.
   */
  update(series, data, layoutKey) {
    if (this.u && layoutKey === this.layoutKey) {
      this.u.setData(data);
      return;
    }
    this.layoutKey = layoutKey;
    if (this.u) this.u.destroy();
    this.u = new uPlot(this.options(series), data, this.plot);
    this.drawSwatches(series);
  }

  /** Replace uPlot's legend markers (CSS boxes, which cannot show a long dash) by line samples. */
  drawSwatches(series) {
    const markers = this.plot.querySelectorAll('.u-legend .u-series .u-marker');
    // a live legend's first row is the x value, which has no line
    const first = markers.length - series.length;
    series.forEach((sr, i) => {
      const marker = markers[i + first];
      if (marker) marker.replaceChildren(lineSwatch(sr));
    });
  }

  /** Hide the plot when there is nothing to draw (the note says why). */
  setEmpty(empty) {
    this.plot.hidden = empty;
    this.pngButton.disabled = empty;
    this.card.classList.toggle('hs-card-empty', empty);
  }

  options(series) {
    const s = this.spec;
    const axis = (label, extra = {}) => ({
      label, stroke: INK, grid: { stroke: GRID, width: 1 }, ticks: { stroke: GRID, width: 1 },
      font: '12px system-ui, sans-serif', labelFont: '12px system-ui, sans-serif', ...extra,
    });
    const scales = { x: { time: false, ...(s.xLog ? { distr: 3, log: 10 } : {}) } };
    if (s.yRange) scales.y = { range: s.yRange };
    const axes = [axis(s.xLabel), axis(s.yLabel, { size: 62, values: (u, vals) => vals.map((v) => fmt(v, 3)) })];
    if (s.y2Label) {
      scales.y2 = { auto: true };
      axes.push(axis(s.y2Label, { scale: 'y2', side: 1, size: 62, grid: { show: false }, values: (u, vals) => vals.map((v) => fmt(v, 3)) }));
    }
    const hooks = { draw: [], setCursor: [] };
    if (s.drawHook) hooks.draw.push((u) => s.drawHook(u));
    if (s.onCursor) hooks.setCursor.push((u) => s.onCursor(u));
    const xy = s.xy;
    return {
      mode: xy ? 2 : 1,
      width: this.width || this.plot.clientWidth || 400,
      height: this.height(),
      scales,
      axes,
      series: [
        xy ? {} : { label: s.xShort || s.xLabel, value: valueText },
        ...series.map((sr) => ({
          label: sr.label,
          stroke: sr.stroke,
          width: sr.width ?? 2,
          dash: sr.dash ?? [],
          scale: sr.scale ?? 'y',
          spanGaps: true,
          points: { show: false },
          value: valueText,
          ...(xy ? { facets: [{ scale: 'x', auto: true }, { scale: sr.scale ?? 'y', auto: true }] } : {}),
          ...(sr.marker ? { fill: sr.marker, paths: markerPaths(sr.join) } : {}),
        })),
      ],
      cursor: xy ? { show: false } : {
        sync: s.syncKey ? { key: s.syncKey, setSeries: false } : undefined,
        drag: { x: false, y: false, setScale: false },
        y: false, // time charts: a vertical line only
        points: { size: 6 },
        focus: { prox: -1 },
      },
      legend: {
        live: !xy,
        // no CSS border: drawSwatches puts a sample of each line in its marker, so series never differ by colour alone
        markers: { width: 0, fill: 'transparent' },
      },
      hooks,
    };
  }

  /** Redraw with cached paths (moving markers drawn by the draw hook). */
  redraw() {
    if (this.u) this.u.redraw(false, false);
  }

  /** A PNG of the chart with its title and legend (the legend is HTML, so it is redrawn here). */
  toPNG() {
    const u = this.u;
    const src = u.ctx.canvas;
    const ratio = src.width / Math.max(1, u.width);
    const items = u.series.slice(1).filter((sr) => sr.show);
    const pad = 12 * ratio;
    const lineH = 18 * ratio;
    const out = document.createElement('canvas');
    const ctx = out.getContext('2d');
    ctx.font = `${12 * ratio}px system-ui, sans-serif`;
    // lay the legend out in rows that fit the width
    const rows = [[]];
    let x = pad;
    for (const it of items) {
      const w = 26 * ratio + ctx.measureText(it.label).width + 16 * ratio;
      if (x + w > src.width - pad && rows[rows.length - 1].length) { rows.push([]); x = pad; }
      rows[rows.length - 1].push({ it, x });
      x += w;
    }
    const titleH = 28 * ratio;
    out.width = src.width;
    out.height = titleH + src.height + rows.length * lineH + pad;
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, out.width, out.height);
    ctx.fillStyle = INK;
    ctx.font = `bold ${14 * ratio}px system-ui, sans-serif`;
    ctx.fillText(this.spec.title, pad, 19 * ratio);
    ctx.drawImage(src, 0, titleH);
    ctx.font = `${12 * ratio}px system-ui, sans-serif`;
    rows.forEach((row, r) => {
      const y = titleH + src.height + r * lineH + lineH / 2;
      for (const { it, x: lx } of row) {
        ctx.strokeStyle = typeof it.stroke === 'function' ? it.stroke(u, 1) : it.stroke;
        ctx.lineWidth = 2 * ratio;
        ctx.setLineDash((it.dash || []).map((d) => d * ratio));
        ctx.beginPath(); ctx.moveTo(lx, y); ctx.lineTo(lx + 20 * ratio, y); ctx.stroke();
        ctx.setLineDash([]);
        ctx.fillStyle = INK;
        ctx.textBaseline = 'middle';
        ctx.fillText(it.label, lx + 26 * ratio, y);
      }
    });
    return new Promise((resolve) => out.toBlob(resolve, 'image/png'));
  }

  destroy() {
    this.observer.disconnect();
    if (this.u) this.u.destroy();
    this.u = null;
    this.card.remove();
  }
}

/**
 * Put several runs on one time axis. Runs sampled on the same grid (the usual case) share
 * the longest run's time column and shorter ones are padded with null; otherwise the
 * times are merged and each run fills only its own samples (lines span the gaps).
 */
export function alignRuns(runs) {
  const times = runs.map((r) => r.columns.time);
  const longest = times.reduce((a, b) => (b.length > a.length ? b : a), times[0]);
  const sameGrid = times.every((t) => {
    for (let i = 0; i < t.length; i += 1) if (Math.abs(t[i] - longest[i]) > 1e-12) return false;
    return true;
  });
  if (sameGrid) {
    const n = longest.length;
    return {
      x: longest,
      column(runIndex, values) {
        if (values.length === n) return values;
        const out = new Array(n).fill(null);
        for (let i = 0; i < values.length; i += 1) out[i] = values[i];
        return out;
      },
    };
  }
  const all = Float64Array.from(times.flatMap((t) => Array.from(t))).sort();
  const x = [];
  for (const t of all) if (!x.length || t - x[x.length - 1] > 1e-12) x.push(t);
  const positions = times.map((t) => {
    const pos = new Int32Array(t.length);
    let j = 0;
    for (let i = 0; i < t.length; i += 1) {
      while (x[j] < t[i] - 1e-12) j += 1;
      pos[i] = j;
    }
    return pos;
  });
  return {
    x: Float64Array.from(x),
    column(runIndex, values) {
      const out = new Array(x.length).fill(null);
      const pos = positions[runIndex];
      for (let i = 0; i < values.length; i += 1) out[pos[i]] = values[i];
      return out;
    },
  };
}
