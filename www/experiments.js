// The Experiments view (data-panel="experiments"): the core's experiments on case A's muscle,
// run again when case A changes (in a worker: exp-runner.js). The measured points over the
// model's curve (the work loop: net work against phase, and the loops), the family of traces,
// the core's table and what the points show (exp-explain.js).

import { h, section } from './dom.js';
import { fmt } from './format.js';
import { Chart, INK, DASH, CASE_COLORS } from './charts.js';
import { createSelect } from './controls.js';
import { labelOf } from './labels.js';
import { download } from './export.js';
import { ExperimentRunner } from './exp-runner.js';
import { explainExperiment } from './exp-explain.js';

// a family's colours: dark blue → green → ochre, legible on white
const RAMP = [[68, 1, 84], [49, 104, 142], [33, 145, 140], [53, 183, 121], [180, 160, 20]];
function ramp(i, n, alpha = 1) {
  const x = (n > 1 ? i / (n - 1) : 0) * 4;
  const k = Math.min(3, Math.floor(x));
  return `rgba(${RAMP[k].map((c, j) => Math.round(c + (RAMP[k + 1][j] - c) * (x - k)))},${alpha})`;
}

/** The finite (x, y) pairs of two columns, every `stride`th and the last: a mode-2 series. */
function pairs(xs, ys, keep = () => true, stride = 1) {
  const out = [[], []];
  for (let i = 0; i < xs.length; i += 1) {
    if ((i % stride && i < xs.length - 1) || !Number.isFinite(xs[i] + ys[i]) || !keep(i)) continue;
    out[0].push(xs[i]);
    out[1].push(ys[i]);
  }
  return out;
}
const strideOf = (c) => Math.ceil(c.time.length / 500); // ~500 samples a trace: plenty for a card

const words = (name) => name.replace(/_/g, ' ');
const withUnit = (text, unit) => (unit && unit !== '-' ? `${text} [${unit}]` : text);
// trace columns: axis words, unit, title words
const TRACE = { tendon_force: ['tendon force', 'N'], musculotendon_length: ['musculotendon length', 'm'], path_power: ['path power', 'W', 'power delivered to the apparatus'] };
const VIEW = {
  'force-velocity': { family: ['tendon_force', 'musculotendon_length'] },
  'force-length': { yLabel: 'force along the fibre' },
  'quick-release': { family: ['tendon_force', 'musculotendon_length'] },
  'work-loop': { join: true, loops: true },
  'stretch-shortening': { derived: false, family: ['path_power', 'tendon_force'] },
};

/** The charts of a result: [{ id, title, xLabel, yLabel, note, series, data }]. */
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
      series.push({ label: `measured: ${words(y)}`, stroke: CASE_COLORS[i], marker: i ? '#fff' : CASE_COLORS[i], width: 1.5, join: view.join });
      data.push(pairs(r.table[x], r.table[y]));
    });
    // curves beyond the plots (Hill's equation beside Huxley's steady state)
    r.curves.slice(r.plots.length).forEach((c) => {
      series.push({ label: `for comparison: ${c.name}`, stroke: '#E69F00', width: 1.5, dash: DASH.dash });
      data.push(pairs(c.x, c.y));
    });
    out.push({
      id: 'exp-derived', title: r.curves.length ? 'Measured points on the model\'s curve' : `${words(yc)} against ${words(xc)}`,
      xLabel: withUnit(words(xc), r.units[xc]), yLabel: withUnit(view.yLabel ?? words(yc), r.units[yc]), series, data, height: 300,
    });
  }
  if (r.table.atp_energy_rate) {
    // Huxley's model: the energy spent and the work done at each measured speed (Fenn)
    const v = r.table.norm_fiber_velocity;
    out.push({
      id: 'exp-energy', title: 'Energy rate and mechanical power against speed', xLabel: withUnit('fibre velocity', r.units.norm_fiber_velocity), yLabel: 'rate [W]', height: 300,
      note: 'At each measurement: the ATP energy rate (the bridges\' cycling, k·h²/2 per cycle) and the mechanical power F_M·v. Shortening faster turns over more ATP than holding (the Fenn effect); the gap is heat.',
      series: [
        { label: 'ATP energy rate [W]', stroke: CASE_COLORS[0], marker: CASE_COLORS[0], width: 1.5, join: true },
        { label: 'mechanical power [W]', stroke: CASE_COLORS[1], marker: '#fff', width: 1.5, join: true },
      ],
      data: [null, pairs(v, r.table.atp_energy_rate), pairs(v, r.table.muscle_power)],
    });
  }
  if (view.loops) {
    // bold: the most positive and the most negative work
    const w = r.table.net_work;
    const ends = [w.indexOf(Math.max(...w)), w.indexOf(Math.min(...w))];
    const last = (c) => c.time[c.time.length - 1];
    const from = (Math.max(...r.traces.map((tr) => last(tr.columns))) * 2) / 3 - 1e-9; // the last of 3 cycles
    out.push({
      id: 'exp-loops', title: `Work loops: the last cycle (t ≥ ${fmt(from)} s)`, xLabel: 'musculotendon length [m]', yLabel: 'tendon force [N]', height: 300,
      note: 'One loop per stimulus phase; bold: the most and the least net work. A loop run counter-clockwise encloses positive net work (W = −∮F_T dl_MT), a clockwise one negative.',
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
    this.app = app;
    this.names = app.core.experimentNames();
    this.name = this.names[0].name;
    this.shown = 0;
    this.charts = [];
    const body = section(main, 'Experiments', 'hs-experiments');
    this.panel = body.parentElement;
    this.panel.dataset.panel = 'experiments';
    const select = createSelect('Experiment', this.names.map((e) => ({ value: e.name, label: labelOf('experiment', e.name) })), (name) => {
      this.name = name;
      this.run();
    });
    this.names.forEach((e, i) => { select.select.options[i].title = e.description; });
    this.status = h('p', { class: 'hs-status', attrs: { role: 'status' } });
    this.about = h('p', { class: 'hs-note' });
    this.definition = h('p', { class: 'hs-note' });
    this.answer = h('div', { class: 'hs-answer' });
    this.grid = h('div', { class: 'hs-grid' });
    this.table = h('div', { class: 'hs-table-wrap', attrs: { tabindex: '0', role: 'region', 'aria-label': 'Experiment table' } });
    this.results = h('div', {}, this.answer, this.grid,
      h('details', { class: 'hs-exp-more' }, h('summary', { text: 'How the core measures it' }), this.definition), this.table);
    body.append(
      h('p', { class: 'hs-note', text: 'Classic experiments on case A\'s muscle (its model, parameters and integrator); each sets its own load and excitation, and runs again when case A changes.' }),
      h('div', { class: 'hs-exp-head' }, select.el, this.status), this.about, this.results);
    this.runner = new ExperimentRunner(app.core, app.wasm, (out) => this.show(out));
  }

  /** Run the chosen experiment on case A's scenario, unless it has run on it. */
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
    // now: the worker computes while the page finishes its own update (the map's workers hold
    // their next rows meanwhile, so on two cores the experiment has one to itself)
    this.runner.request(this.name, this.scenario, performance.now());
  }

  /** A re-run asked for and not yet shown. */
  get busy() {
    return this.runner.busy;
  }

  show({ name, result: r, error, ms, where, at }) {
    const t0 = performance.now();
    const { busy } = this.runner;
    this.panel.dataset.state = error ? 'error' : busy ? 'busy' : 'done';
    if (!busy) this.panel.removeAttribute('aria-busy');
    this.status.classList.toggle('hs-error', Boolean(error));
    this.results.hidden = Boolean(error);
    if (error) {
      this.status.textContent = `The core could not run this experiment: ${error.message}`;
      return;
    }
    this.status.textContent = `${r.summaries.length} runs in ${fmt(ms, 2)} ms (${where})${busy ? '; computing the newest settings…' : ''}`;
    this.definition.textContent = r.definition;
    this.answer.replaceChildren(...explainExperiment(r).map((p) => h('p', { text: p })));
    this.drawCharts(name, chartsOf(r));
    this.drawTable(r);
    this.panel.dataset.experiment = name;
    this.panel.dataset.shown = String(++this.shown);
    const end = performance.now();
    performance.measure('hillsim:experiment', { start: at, end });
    performance.measure('hillsim:experiment-draw', { start: t0, end });
    performance.measure('hillsim:experiment-compute', { start: at, duration: ms });
  }

  drawCharts(name, specs) {
    const layout = specs.map((c) => [c.title, c.xLabel, c.yLabel]).join('|');
    if (layout !== this.layout) {
      this.layout = layout;
      for (const c of this.charts) c.destroy();
      this.charts = specs.map((spec) => {
        const chart = new Chart(this.grid, { ...spec, xy: true });
        chart.pngButton.addEventListener('click', () => chart.toPNG({ width: this.app.share.figureWidth() }).then((blob) => download(blob, `hillsim-${name}-${spec.id.slice(4)}.png`)));
        return chart;
      });
    }
    specs.forEach((spec, i) => this.charts[i].update(spec.series, spec.data, spec.series.map((sr) => sr.label).join('|')));
  }

  /** The core's table, a row per run (data-value: the unrounded number). */
  drawTable(r) {
    const col0 = r.table[r.order[0]];
    const label = r.traces.length === col0.length;
    const th = (text, scope, unit) => h('th', { attrs: { scope } }, text, unit && unit !== '-' ? h('span', { class: 'hs-unit', text: ` [${unit}]` }) : null);
    const head = h('tr', {}, label ? th('run', 'col') : null, r.order.map((c) => th(words(c), 'col', r.units[c])));
    const rows = [...col0.keys()].map((i) => h('tr', {}, label ? th(r.traces[i].label, 'row') : null,
      r.order.map((c) => h('td', { dataset: { col: c, row: i, value: r.table[c][i] }, text: fmt(r.table[c][i]) }))));
    this.table.replaceChildren(h('table', { class: 'hs-table hs-exp-table' }, h('thead', {}, head), h('tbody', {}, rows)));
  }

  destroy() {
    this.runner.destroy();
    for (const c of this.charts) c.destroy();
  }
}
