// The Experiments view (data-panel="experiments"): the core's classic experiments on case A's
// muscle — experimentNames() and experiment(name, scenario). Shows the measured points over
// the model's curve (for the work loop, net work against stimulus phase and the loops), the
// family of traces, the table of numbers and what the points show (exp-explain.js). Runs off
// the main thread (exp-runner.js), again whenever case A changes; the newest request wins.

import { h, section } from './dom.js';
import { fmt } from './format.js';
import { Chart, INK, DASH, CASE_COLORS } from './charts.js';
import { createSelect } from './controls.js';
import { labelOf } from './labels.js';
import { download } from './export.js';
import { ExperimentRunner } from './exp-runner.js';
import { explainExperiment } from './exp-explain.js';

// sequential colours for a family of runs: dark blue → green → ochre, all legible on white
const RAMP = [[68, 1, 84], [49, 104, 142], [33, 145, 140], [53, 183, 121], [180, 160, 20]];
function ramp(i, n, alpha = 1) {
  const x = (n > 1 ? i / (n - 1) : 0) * (RAMP.length - 1);
  const k = Math.min(RAMP.length - 2, Math.floor(x));
  return `rgba(${RAMP[k].map((c, j) => Math.round(c + (RAMP[k + 1][j] - c) * (x - k)))},${alpha})`;
}

/** The finite (x, y) pairs of two columns (every `stride`th sample, and the last), as a mode-2 series. */
function pairs(xs, ys, keep = () => true, stride = 1) {
  const out = [[], []];
  for (let i = 0; i < xs.length; i += 1) {
    if ((i % stride && i < xs.length - 1) || !Number.isFinite(xs[i]) || !Number.isFinite(ys[i]) || !keep(i)) continue;
    out[0].push(xs[i]);
    out[1].push(ys[i]);
  }
  return out;
}
// a trace is drawn from at most ~500 of its samples: plenty for a chart card, and cheap to draw
const strideOf = (c) => Math.ceil(c.time.length / 500);

const words = (name) => name.replace(/_/g, ' ');
const withUnit = (text, unit) => (unit && unit !== '-' ? `${text} [${unit}]` : text);
// the trace columns drawn, with their units (the traces do not carry units)
const TRACE = { tendon_force: ['tendon force', 'N'], musculotendon_length: ['musculotendon length', 'm'], path_power: ['path power', 'W', 'power delivered to the apparatus'] };
/** Per experiment: the family charts, and what replaces or joins the derived plot. */
const VIEW = {
  'force-velocity': { family: ['tendon_force', 'musculotendon_length'] },
  'force-length': { yLabel: 'force along the fibre' },
  'quick-release': { family: ['tendon_force', 'musculotendon_length'] },
  'work-loop': { join: true, loops: true },
  'stretch-shortening': { derived: false, family: ['path_power', 'tendon_force'] },
};

/** The charts of one result: [{ id, title, xLabel, yLabel, note, series, data }]. */
function chartsOf(r) {
  const view = VIEW[r.name] ?? {};
  const out = [];
  const n = r.traces.length;
  if (view.derived !== false && r.plots.length) {
    const [xc, yc] = r.plots[0];
    const series = [];
    const data = [null];
    r.plots.forEach(([x, y], i) => {
      const c = r.curves[i];
      if (c) {
        series.push({ label: `model: ${c.name}`, stroke: INK, width: 1.5, dash: i ? DASH.dash : DASH.solid });
        data.push(pairs(c.x, c.y));
      }
      series.push({ label: `measured: ${words(y)}`, stroke: CASE_COLORS[i], marker: i ? '#ffffff' : CASE_COLORS[i], width: 1.5, join: view.join });
      data.push(pairs(r.table[x], r.table[y]));
    });
    out.push({
      id: 'exp-derived', title: r.curves.length ? 'Measured points on the model\'s curve' : `${words(yc)} against ${words(xc)}`,
      xLabel: withUnit(words(xc), r.units[xc]), yLabel: withUnit(view.yLabel ?? words(yc), r.units[yc]), series, data, height: 300,
    });
  }
  if (view.loops) {
    // the loops of the most positive and the most negative work stand out; the others are fainter
    const work = r.table.net_work;
    const ends = [work.indexOf(Math.max(...work)), work.indexOf(Math.min(...work))];
    const tEnd = Math.max(...r.traces.map((tr) => tr.columns.time[tr.columns.time.length - 1]));
    const from = (tEnd * 2) / 3 - 1e-9; // the protocol's last of three cycles
    out.push({
      id: 'exp-loops', title: `Work loops: the last cycle (t ≥ ${fmt(from)} s)`, xLabel: 'musculotendon length [m]', yLabel: 'tendon force [N]', height: 300,
      note: 'One loop per stimulus phase; bold: the most positive and the most negative net work. A loop run counter-clockwise encloses positive net work (W = −∮F_T dl_MT), a clockwise one negative.',
      series: r.traces.map((tr, i) => (ends.includes(i)
        ? { label: `${tr.label} (${i === ends[0] ? 'most work' : 'most negative'})`, stroke: ramp(i, n), width: 3 }
        : { label: tr.label, stroke: ramp(i, n, 0.5), width: 1.25 })),
      data: [null, ...r.traces.map(({ columns: c }) => pairs(c.musculotendon_length, c.tendon_force, (i) => c.time[i] >= from, Math.ceil(strideOf(c) / 3)))],
    });
  }
  for (const col of view.family ?? ['tendon_force']) {
    const [label, unit, long = label] = TRACE[col];
    out.push({
      id: `exp-${col}`, title: `The runs: ${long} against time`, xLabel: 'time [s]', yLabel: withUnit(label, unit),
      series: r.traces.map((tr, i) => ({ label: tr.label, stroke: n > 4 ? ramp(i, n) : CASE_COLORS[i], width: 1.5 })),
      data: [null, ...r.traces.map(({ columns: c }) => pairs(c.time, c[col] ?? [], undefined, strideOf(c)))],
    });
  }
  return out;
}

export class ExperimentsView {
  constructor(app, main) {
    this.names = app.core.experimentNames();
    this.name = this.names[0].name;
    this.key = null;
    this.shown = 0;
    this.charts = [];
    const body = section(main, 'Experiments', 'hs-experiments');
    this.panel = body.parentElement;
    this.panel.dataset.panel = 'experiments';
    this.select = createSelect('Experiment', this.names.map((e) => ({ value: e.name, label: labelOf('experiment', e.name) })), (name) => {
      this.name = name;
      this.run();
    });
    this.names.forEach((e, i) => { this.select.select.options[i].title = e.description; });
    this.status = h('p', { class: 'hs-status', attrs: { role: 'status' } });
    this.about = h('p', { class: 'hs-note' });
    this.definition = h('p', { class: 'hs-note' });
    this.answer = h('div', { class: 'hs-answer' });
    this.grid = h('div', { class: 'hs-grid' });
    this.table = h('div', { class: 'hs-table-wrap' });
    this.results = h('div', {}, this.answer, this.grid,
      h('details', { class: 'hs-exp-more' }, h('summary', { text: 'How the core measures it' }), this.definition), this.table);
    body.append(
      h('p', { class: 'hs-note', text: 'Classic experiments on case A\'s muscle (its model, parameters and integrator); each sets its own load and excitation. They run again when case A changes.' }),
      h('div', { class: 'hs-exp-head' }, this.select.el, this.status), this.about, this.results);
    this.runner = new ExperimentRunner(app.core, app.wasm, (out) => this.show(out));
  }

  /** Run the chosen experiment on case A's scenario, unless it is the one shown. */
  setScenario(s) {
    const key = JSON.stringify(s);
    if (key === this.key) return;
    this.key = key;
    this.scenario = s;
    this.run();
  }

  run() {
    this.about.textContent = this.names.find((e) => e.name === this.name).description;
    this.panel.dataset.state = 'busy';
    this.panel.setAttribute('aria-busy', 'true');
    this.status.textContent = 'Computing…';
    this.runner.request(this.name, this.scenario);
  }

  show({ name, result: r, error, ms, where, at }) {
    const t0 = performance.now();
    const busy = this.runner.waiting || this.runner.running;
    this.panel.dataset.state = error ? 'error' : busy ? 'busy' : 'done';
    if (!busy) this.panel.removeAttribute('aria-busy');
    this.status.classList.toggle('hs-error', Boolean(error));
    if (error) {
      this.results.hidden = true;
      this.status.textContent = `The core could not run this experiment: ${error.message}`;
      return;
    }
    this.results.hidden = false;
    this.status.textContent = `${r.summaries.length} runs in ${fmt(ms, 2)} ms (${where})${busy ? '; computing the newest settings…' : ''}`;
    this.definition.textContent = r.definition;
    this.answer.replaceChildren(...explainExperiment(r).map((p) => h('p', { text: p })));
    this.drawCharts(name, chartsOf(r));
    this.drawTable(r);
    this.panel.dataset.experiment = name;
    this.shown += 1;
    this.panel.dataset.shown = String(this.shown);
    performance.measure('hillsim:experiment', { start: at, end: performance.now() });
    performance.measure('hillsim:experiment-draw', { start: t0, end: performance.now() });
  }

  drawCharts(name, specs) {
    const layout = specs.map((c) => [c.title, c.xLabel, c.yLabel]).join('|');
    if (layout !== this.layout) {
      this.layout = layout;
      for (const c of this.charts) c.destroy();
      this.charts = specs.map((spec) => {
        const chart = new Chart(this.grid, { ...spec, xy: true });
        chart.pngButton.addEventListener('click', () => chart.toPNG().then((blob) => download(blob, `hillsim-${name}-${spec.id.slice(4)}.png`)));
        return chart;
      });
    }
    specs.forEach((spec, i) => {
      this.charts[i].update(spec.series, spec.data, spec.series.map((sr) => sr.label).join('|'));
    });
  }

  /** The core's table: a row per run, a column per quantity (data-value: the unrounded number). */
  drawTable(r) {
    const label = r.traces.length === r.table[r.order[0]].length;
    const head = h('tr', {}, label ? h('th', { attrs: { scope: 'col' }, text: 'run' }) : null,
      r.order.map((c) => h('th', { attrs: { scope: 'col' } }, words(c), r.units[c] && r.units[c] !== '-' ? h('span', { class: 'hs-unit', text: ` [${r.units[c]}]` }) : null)));
    const rows = [...r.table[r.order[0]].keys()].map((i) => h('tr', {}, label ? h('th', { attrs: { scope: 'row' }, text: r.traces[i].label }) : null,
      r.order.map((c) => h('td', { dataset: { col: c, row: String(i), value: String(r.table[c][i]) }, text: fmt(r.table[c][i]) }))));
    this.table.replaceChildren(h('table', { class: 'hs-table hs-exp-table' }, h('thead', {}, head), h('tbody', {}, rows)));
  }

  destroy() {
    this.runner.destroy();
    for (const c of this.charts) c.destroy();
  }
}
