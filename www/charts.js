// uPlot charts: one wrapper per card. Lifecycle: create → setData (every update) →
// setSize (on resize) → destroy (unmount, or when the set of series changes, e.g. a case
// is added or a run pinned). Slider moves only ever call setData.

import uPlot from './vendor/uPlot.esm.js';
import { h, uniqueId } from './dom.js';
import { fmt } from './format.js';

// Okabe–Ito's hues, darkened where needed so that each meets WCAG AA as text on white (≥ 4.5:1:
// 5.2, 7.4, 5.5 and 6.1) and stays apart under the common colour-vision deficiencies. Cases also
// differ by marker (CASE_MARKERS) on every chart, and quantities by dash, so a grayscale print
// keeps them apart.
export const CASE_COLORS = ['#0072B2', '#993300', '#00785A', '#AA3377'];
/** Case A: a plain line; B: filled circles; C: open circles; D: filled squares. */
export const CASE_MARKERS = [null, 'disc', 'ring', 'square'];
const MARKS_PER_LINE = 9;
/** A chart's base width for exports [css px]: a PNG `width` px wide is this, scaled. */
const EXPORT_BASE_WIDTH = 800;
export const EXPORT_WIDTH = 1600;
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
  if (series.caseMarker) svg.append(markerSvg(series.caseMarker, width / 2, height / 2, series.stroke));
  return svg;
}

function markerSvg(kind, cx, cy, color) {
  if (kind === 'square') return svgElement('rect', { x: cx - 3, y: cy - 3, width: 6, height: 6, fill: color });
  return svgElement('circle', { cx, cy, r: 3, fill: kind === 'ring' ? '#ffffff' : color, stroke: color, 'stroke-width': 1.5 });
}

/** A case marker on a canvas at (x, y), `r` px in radius. */
function drawMarker(ctx, kind, x, y, r, color, lineWidth) {
  ctx.beginPath();
  if (kind === 'square') ctx.rect(x - r, y - r, 2 * r, 2 * r);
  else ctx.arc(x, y, r, 0, 2 * Math.PI);
  ctx.fillStyle = kind === 'ring' ? '#ffffff' : color;
  ctx.fill();
  ctx.strokeStyle = color;
  ctx.lineWidth = lineWidth;
  ctx.stroke();
}

/** Draw each visible series' case markers (every n-th sample, offset per case so that cases do not hide each other's). */
function drawCaseMarkers(u, series, scale) {
  const ctx = u.ctx;
  const xs = u.data[0];
  if (!xs) return;
  ctx.save();
  ctx.beginPath();
  ctx.rect(u.bbox.left, u.bbox.top, u.bbox.width, u.bbox.height);
  ctx.clip();
  const r = 3.5 * scale * uPlot.pxRatio;
  series.forEach((sr, j) => {
    const s = u.series[j + 1];
    if (!sr.caseMarker || !s?.show) return;
    const ys = u.data[j + 1];
    const n = Math.max(1, Math.ceil(xs.length / MARKS_PER_LINE));
    for (let i = Math.round((n * (sr.caseIndex ?? 0)) / 4) + Math.floor(n / 2); i < xs.length; i += n) {
      if (ys[i] == null || !Number.isFinite(ys[i])) continue;
      drawMarker(ctx, sr.caseMarker, u.valToPos(xs[i], 'x', true), u.valToPos(ys[i], s.scale, true), r, sr.stroke, 1.5 * scale * uPlot.pxRatio);
    }
  });
  ctx.restore();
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
    this.axesText = axes;
    const summaryId = uniqueId('hs-chart-summary');
    this.summary = h('p', { class: 'hs-sr', id: summaryId });
    this.tableBody = h('div', { class: 'hs-table-wrap', attrs: { tabindex: '0', role: 'region', 'aria-label': `${spec.title}: data table` } });
    this.tableBox = h('details', { class: 'hs-data' }, h('summary', { text: 'Data table' }), this.tableBody);
    this.tableBox.addEventListener('toggle', () => { if (this.tableBox.open && this.tableRows) this.fillTable(this.tableRows); });
    this.card = h('figure', { class: 'hs-card', dataset: { chart: spec.id, axes }, attrs: { 'aria-label': `${spec.title}: ${axes}`, 'aria-describedby': summaryId } },
      h('figcaption', { class: 'hs-card-head' }, h('span', { class: 'hs-card-title', text: spec.title }), this.pngButton),
      this.plot, this.summary, this.note, this.tableBox);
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
    this.series = series;
    this.data = data;
    if (this.u && layoutKey === this.layoutKey) {
      this.u.setData(data);
    } else {
      this.layoutKey = layoutKey;
      if (this.u) this.u.destroy();
      this.u = new uPlot(this.options(series), data, this.plot);
      this.drawSwatches(series);
      this.legendToggles();
    }
    this.showTitle();
    // the text alternative is not needed every frame of a slider's drag: once, then after a pause
    clearTimeout(this.describeTimer);
    if (!this.summary.textContent) this.describe();
    else this.describeTimer = setTimeout(() => this.describe(), 150);
  }

  /** The title for the series shown: a chart of several quantities names only those visible. */
  titleNow() {
    const spec = this.spec;
    if (!spec.quantities || !spec.what || !this.u || !this.series) return spec.title;
    const present = new Set(this.series.map((sr) => sr.quantity));
    const shown = new Set(this.series.filter((sr, i) => this.u.series[i + 1]?.show).map((sr) => sr.quantity));
    const qs = spec.quantities.filter((q) => shown.has(q.id));
    const all = spec.quantities.every((q) => present.has(q.id)) && shown.size === present.size;
    return all || !qs.length ? spec.title : `${spec.what}: ${qs.map((q) => q.label).join(', ')}`;
  }

  showTitle() {
    const title = this.titleNow();
    if (title === this.shownTitle) return;
    this.shownTitle = title;
    this.card.querySelector('.hs-card-title').textContent = title;
    this.pngButton.setAttribute('aria-label', `Download ${title} as PNG`);
  }

  /**
   * The chart's text alternative: its title, axes and each visible series' peak (largest value
   * and where), kept in a visually hidden summary the figure is described by, and a table shown by
   * a "Data table" toggle.
   */
  describe() {
    if (!this.u || !this.series) return;
    const rows = this.series.map((sr, i) => {
      const show = this.u.series[i + 1]?.show;
      const [xs, ys] = this.spec.xy ? (this.data[i + 1] ?? [[], []]) : [this.data[0], this.data[i + 1]];
      let k = -1;
      let lo = Infinity;
      for (let j = 0; j < (ys?.length ?? 0); j += 1) {
        const y = ys[j];
        if (y == null || !Number.isFinite(y)) continue;
        if (k < 0 || y > ys[k]) k = j;
        if (y < lo) lo = y;
      }
      return { label: sr.label, show, peak: k >= 0 ? ys[k] : null, at: k >= 0 ? xs[k] : null, min: Number.isFinite(lo) ? lo : null };
    });
    const xName = this.spec.xShort || this.spec.xLabel;
    const text = rows.filter((r) => r.show && r.peak != null).map((r) => `${r.label}: peak ${fmt(r.peak)} at ${xName} = ${fmt(r.at)}`).join('; ');
    this.summary.textContent = `${this.titleNow()}. ${this.axesText}. ${text || 'No data.'}`;
    if (!this.tableBox.open) { this.tableRows = rows; return; }
    this.fillTable(rows);
  }

  fillTable(rows) {
    const xName = this.spec.xShort || this.spec.xLabel;
    const th = (text) => h('th', { attrs: { scope: 'col' }, text });
    this.tableBody.replaceChildren(h('table', { class: 'hs-table hs-data-table' },
      h('caption', { class: 'hs-sr', text: `${this.titleNow()}: each series' largest and smallest value` }),
      h('thead', {}, h('tr', {}, th('series'), th('peak'), th(`at ${xName}`), th('smallest'))),
      h('tbody', {}, rows.map((r) => h('tr', { class: r.show ? '' : 'hs-ghost' },
        h('th', { attrs: { scope: 'row' }, text: `${r.label}${r.show ? '' : ' (hidden)'}` }),
        h('td', { text: fmt(r.peak) }), h('td', { text: fmt(r.at) }), h('td', { text: fmt(r.min) }))))));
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

  /** Legend entries toggle their line (uPlot's click); say so, and let the keyboard do it too. */
  legendToggles() {
    this.syncLegend = [];
    const rows = [...this.plot.querySelectorAll('.u-legend .u-series')];
    const first = rows.length - this.series.length;
    rows.slice(first).forEach((row, i) => {
      const si = i + 1;
      const label = this.series[i].label;
      row.tabIndex = 0;
      row.setAttribute('role', 'button');
      const sync = () => {
        const show = this.u.series[si].show;
        // the name stays the row's visible text (label and value); pressed = the line is shown
        row.setAttribute('aria-pressed', String(show));
        row.title = `${label}: click to ${show ? 'hide' : 'show'} this line`;
      };
      sync();
      row.addEventListener('keydown', (e) => {
        if (e.key !== 'Enter' && e.key !== ' ') return;
        e.preventDefault();
        this.u.setSeries(si, { show: !this.u.series[si].show });
      });
      this.syncLegend.push(sync);
    });
  }

  /** Hide the plot when there is nothing to draw (the note says why). */
  setEmpty(empty) {
    this.plot.hidden = empty;
    this.pngButton.disabled = empty;
    this.card.classList.toggle('hs-card-empty', empty);
  }

  /**
   * uPlot options for `series`; `scale` enlarges every size (fonts, lines, markers, axis room)
   * for an export drawn larger than the screen's chart.
   */
  options(series, scale = 1) {
    const s = this.spec;
    const px = (n) => n * scale;
    const font = `${px(12)}px system-ui, sans-serif`;
    const axis = (label, extra = {}) => ({
      label, stroke: INK, grid: { stroke: GRID, width: px(1) }, ticks: { stroke: GRID, width: px(1), size: px(10) },
      font, labelFont: font, labelSize: px(30), gap: px(5), space: px(40), ...extra,
    });
    const scales = { x: { time: false, ...(s.xLog ? { distr: 3, log: 10 } : {}) } };
    if (s.yRange) scales.y = { range: s.yRange };
    const axes = [axis(s.xLabel, { size: px(50) }), axis(s.yLabel, { size: px(62), space: px(30), values: (u, vals) => vals.map((v) => fmt(v, 3)) })];
    if (s.y2Label) {
      scales.y2 = { auto: true };
      axes.push(axis(s.y2Label, { scale: 'y2', side: 1, size: px(62), space: px(30), grid: { show: false }, values: (u, vals) => vals.map((v) => fmt(v, 3)) }));
    }
    const hooks = { draw: [], setCursor: [], setSeries: [] };
    if (s.drawHook) hooks.draw.push((u) => s.drawHook(u));
    if (series.some((sr) => sr.caseMarker)) hooks.draw.push((u) => drawCaseMarkers(u, series, scale));
    if (scale === 1) {
      if (s.onCursor) hooks.setCursor.push((u) => s.onCursor(u));
      hooks.setSeries.push(() => { for (const f of this.syncLegend ?? []) f(); this.showTitle(); this.describe(); });
    }
    const xy = s.xy;
    return {
      mode: xy ? 2 : 1,
      // room on the right for the last tick's label
      padding: [px(10), px(14), null, null],
      width: this.width || this.plot.clientWidth || 400,
      height: this.height(),
      scales,
      axes,
      series: [
        xy ? {} : { label: s.xShort || s.xLabel, value: valueText },
        ...series.map((sr) => ({
          label: sr.label,
          stroke: sr.stroke,
          width: px(sr.width ?? 2),
          dash: (sr.dash ?? []).map(px),
          scale: sr.scale ?? 'y',
          spanGaps: true,
          points: { show: false },
          value: valueText,
          ...(xy ? { facets: [{ scale: 'x', auto: true }, { scale: sr.scale ?? 'y', auto: true }] } : {}),
          ...(sr.marker ? { fill: sr.marker, paths: markerPaths(sr.join) } : {}),
        })),
      ],
      cursor: xy ? { show: false } : {
        sync: s.syncKey && scale === 1 ? { key: s.syncKey, setSeries: false } : undefined,
        drag: { x: false, y: false, setScale: false },
        y: false, // time charts: a vertical line only
        points: { size: 6 },
        focus: { prox: -1 },
      },
      legend: {
        show: scale === 1,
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

  /**
   * A PNG of the chart `width` px wide (print resolution: 1600 px by default) with its title and
   * legend of the visible series: drawn again off screen with every size scaled, so the text,
   * lines and markers keep their proportions.
   */
  async toPNG({ width = EXPORT_WIDTH } = {}) {
    const dpr = uPlot.pxRatio || 1;
    const scale = width / (EXPORT_BASE_WIDTH * dpr);
    const cssW = Math.round(EXPORT_BASE_WIDTH * scale);
    const cssH = Math.round(EXPORT_BASE_WIDTH * 0.45 * scale);
    const shown = this.series.map((sr, i) => this.u.series[i + 1]?.show !== false);
    const host = h('div', { class: 'hs-export-host', attrs: { 'aria-hidden': 'true' } });
    document.body.append(host);
    const opts = this.options(this.series, scale);
    opts.width = cssW;
    opts.height = cssH;
    opts.series.forEach((sr, i) => { if (i > 0) sr.show = shown[i - 1]; });
    const u = new uPlot(opts, this.data, host);
    try {
      // uPlot sizes and draws its canvas in a microtask after construction
      await new Promise((resolve) => requestAnimationFrame(() => resolve()));
      const src = u.ctx.canvas;
      const ratio = src.width / cssW * scale; // output px per screen css px
      const items = this.series.filter((sr, i) => shown[i]);
      const pad = 12 * ratio;
      const lineH = 20 * ratio;
      const out = document.createElement('canvas');
      const ctx = out.getContext('2d');
      const legendFont = `${12 * ratio}px system-ui, sans-serif`;
      ctx.font = legendFont;
      // lay the legend out in rows that fit the width
      const rows = [[]];
      let x = pad;
      for (const it of items) {
        const w = 34 * ratio + ctx.measureText(it.label).width + 18 * ratio;
        if (x + w > src.width - pad && rows[rows.length - 1].length) { rows.push([]); x = pad; }
        rows[rows.length - 1].push({ it, x });
        x += w;
      }
      const titleH = 30 * ratio;
      out.width = src.width;
      out.height = Math.round(titleH + src.height + rows.length * lineH + pad);
      ctx.fillStyle = '#ffffff';
      ctx.fillRect(0, 0, out.width, out.height);
      ctx.fillStyle = INK;
      ctx.font = `bold ${14 * ratio}px system-ui, sans-serif`;
      ctx.textBaseline = 'alphabetic';
      ctx.fillText(this.titleNow(), pad, 20 * ratio);
      ctx.drawImage(src, 0, titleH);
      ctx.font = legendFont;
      rows.forEach((row, r) => {
        const y = titleH + src.height + r * lineH + lineH / 2;
        for (const { it, x: lx } of row) {
          ctx.strokeStyle = it.stroke;
          ctx.lineWidth = Math.max(1, (it.width ?? 2)) * ratio;
          ctx.setLineDash((it.dash || []).map((d) => d * ratio));
          ctx.beginPath(); ctx.moveTo(lx, y); ctx.lineTo(lx + 28 * ratio, y); ctx.stroke();
          ctx.setLineDash([]);
          if (it.caseMarker) drawMarker(ctx, it.caseMarker, lx + 14 * ratio, y, 3.5 * ratio, it.stroke, 1.5 * ratio);
          if (it.marker) drawMarker(ctx, 'ring', lx + 14 * ratio, y, 3.5 * ratio, it.stroke, 1.5 * ratio);
          ctx.fillStyle = INK;
          ctx.textBaseline = 'middle';
          ctx.fillText(it.label, lx + 34 * ratio, y);
        }
      });
      return await new Promise((resolve) => out.toBlob(resolve, 'image/png'));
    } finally {
      u.destroy();
      host.remove();
    }
  }

  destroy() {
    clearTimeout(this.describeTimer);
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
