// What the page shows of the runs: the animation with its playback, the results table, the
// time charts, the answer, the force–length and force–velocity curves with the operating
// points, the stiffness sweep and the algorithm panel. show() pushes new runs to all of them.

import { h, section, uniqueId } from './dom.js';
import { fmt } from './format.js';
import { Chart, alignRuns, DASH, fade, INK } from './charts.js';
import { TIME_CHARTS, ASSIGNMENT_CHARTS } from './chart-specs.js';
import { MassView } from './mass-view.js';
import { HingeView } from './hinge-view.js';
import { Playback } from './playback.js';
import { Timeline } from './timeline.js';
import { drawOperatingPoints, drawStiffnessMarkers } from './overlays.js';
import { renderResults } from './results.js';
import { composeAnswer } from './answer.js';
import { renderAlgorithm } from './algorithm.js';
import { download } from './export.js';
import { Sweep } from './sweep.js';
import { isHinge } from './state.js';
import { forceLength, forceVelocity, fvColumn, fvNote, hasCurves } from './curves.js';
import { ExperimentsView } from './experiments.js';

// the question the answer answers: the assignment's, or for a joint the moment arm's
const QUESTION = {
  default: 'How does the series elasticity help the muscle generate power?',
  hinge: 'What do the moment arm and the tendon do to the joint?',
};

const SWEEP_SERIES = [
  { label: 'peak muscle power [W]', stroke: INK, dash: DASH.solid },
  { label: 'peak mass power [W]', stroke: '#E69F00', dash: DASH.dash, mass: true },
  { label: 'muscle work [J]', stroke: '#56B4E9', dash: DASH.dot, scale: 'y2' },
];

export class Views {
  constructor(app, main) {
    this.app = app;
    this.core = app.core;
    const timeline = new Timeline();
    this.timeline = timeline;
    const pointer = { onCursor: (u) => timeline.onChartCursor(u), onPointer: (inside) => timeline.onChartPointer(inside) };

    const stage = section(main, 'Animation', 'hs-stage');
    this.canvas = h('canvas', { class: 'hs-anim', attrs: { role: 'img', 'aria-label': 'Animation of the musculotendon and its load, drawn to scale' } });
    this.readout = h('p', { class: 'hs-readout' });
    this.playback = new Playback(() => timeline.drawFrame(), app.state.ui.speed);
    this.playback.onSpeed = (speed) => { app.state.ui.speed = speed; app.share.scheduleHash(); };
    this.playback.onScrub = () => timeline.clearHover();
    stage.append(this.canvas, this.playback.el, this.readout);
    this.massView = new MassView(this.canvas, this.readout);
    this.hingeView = new HingeView(this.canvas, this.readout);
    this.hingeView.active = false;
    this.anim = this.massView; // the one drawing: the joint's view for a joint, the mass view for any other load

    this.resultsBox = h('div', { class: 'hs-results-table' });
    section(main, 'Results', 'hs-results').append(this.resultsBox);

    const grid = h('div', { class: 'hs-grid' });
    section(main, 'Time histories', 'hs-charts').append(grid);
    const ids = app.compact ? ASSIGNMENT_CHARTS : TIME_CHARTS.map((c) => c.id);
    const syncKey = uniqueId('hs-sync');
    this.timeCharts = TIME_CHARTS.filter((c) => ids.includes(c.id)).map((spec) => {
      const chart = new Chart(grid, { ...spec, xLabel: 'time [s]', xShort: 't [s]', syncKey, ...pointer });
      chart.quantities = spec.quantities;
      return chart;
    });

    this.answerBox = h('div', { class: 'hs-answer' });
    section(main, QUESTION.default, 'hs-question').append(
      h('p', { class: 'hs-note', text: 'Written from the runs on screen; it changes as you move the sliders.' }), this.answerBox);
    this.questionTitle = main.querySelector('.hs-question .hs-h2');

    this.curveCharts = [];
    if (!app.compact) this.buildFullPage(main);
    // the cross-bridge distribution follows the animation's time too
    const draw = (t) => { this.anim.draw(t); this.drawBridges(t); };
    timeline.attach({ playback: this.playback, massView: { draw }, timeCharts: this.timeCharts, curveCharts: this.curveCharts });
    for (const chart of this.charts()) {
      chart.pngButton.addEventListener('click', () => chart.toPNG().then((blob) => download(blob, `hillsim-${chart.spec.id}.png`)));
    }
  }

  /** The curves, the sweep and the algorithm (not in compact embeds). */
  buildFullPage(main) {
    const app = this.app;
    const points = (xName, yNameOf) => (u) => drawOperatingPoints(u, app.runs, this.timeline.currentTime(), xName, yNameOf);
    const curveGrid = h('div', { class: 'hs-grid' });
    section(main, 'Force–length and force–velocity', 'hs-curves').append(curveGrid);
    this.flChart = new Chart(curveGrid, {
      id: 'force_length', title: 'Force–length: curve and operating point', xLabel: 'muscle length [Lo]', xShort: 'L/Lo', yLabel: 'force [F0max]',
      note: 'Dots: each case\'s (L_M/Lo, F_M/F0max) at the animation time, with its path so far.',
      drawHook: points('norm_muscle_length', () => 'norm_muscle_force'),
    });
    this.fvChart = new Chart(curveGrid, {
      id: 'force_velocity', title: 'Force–velocity: curve and operating point', xLabel: 'shortening velocity [Lo/s]', xShort: 'v [Lo/s]', yLabel: 'force [F0max]',
      drawHook: points('norm_muscle_velocity', (run) => (hasCurves(run.scenario) ? fvColumn(run.scenario) : null)),
    });
    this.curveCharts.push(this.flChart, this.fvChart);

    // Huxley's model: the distribution n(x) in step with the playback, the rates beneath
    const bridgeGrid = h('div', { class: 'hs-grid' });
    const bridgeBody = section(main, 'Cross-bridges (Huxley 1957)', 'hs-bridges');
    this.bridgeSection = bridgeBody.parentElement;
    this.bridgeSection.hidden = true;
    bridgeBody.append(h('p', { class: 'hs-note', text: 'Case A\'s bridges, from the core (huxleyDistribution): the fraction attached at each displacement x, at the animation time. Shortening carries them to negative x, where they detach fast; the force is the moment C·∫x·n dx.' }), bridgeGrid);
    this.nChart = new Chart(bridgeGrid, {
      id: 'huxley_distribution', title: 'Bridges attached n(x) at the animation time', xLabel: 'bridge displacement x [h]', xShort: 'x/h', yLabel: 'fraction attached n [–]', height: 240, yRange: [0, 1],
    });
    this.rateChart = new Chart(bridgeGrid, {
      id: 'huxley_rates', title: 'Attachment f(x) (α = 1) and detachment g(x)', xLabel: 'bridge displacement x [h]', xShort: 'x/h', yLabel: 'rate [1/s]', height: 240,
    });
    this.bridges = null;

    this.experiments = new ExperimentsView(app, main);

    const sweepBox = h('div', { class: 'hs-grid hs-grid-wide' });
    section(main, 'Stiffness sweep', 'hs-sweep').append(sweepBox);
    this.sweepChart = new Chart(sweepBox, {
      id: 'sweep', title: 'Peak power and work against tendon stiffness', xLabel: 'tendon stiffness K_SE [N/m]', xShort: 'K [N/m]',
      yLabel: 'peak power [W]', y2Label: 'muscle work [J]', xLog: true, height: 260,
      drawHook: (u) => drawStiffnessMarkers(u, app.runs),
    });
    this.sweep = new Sweep(this.core, (data, done, info) => this.showSweep(data, done, info));

    this.algorithmBox = h('div', { class: 'hs-algorithm' });
    section(main, 'Algorithm', 'hs-algo').append(
      h('p', { class: 'hs-note', text: 'What the core computes at every time step (the assignment\'s method), with the values of case A:' }),
      this.algorithmBox);
  }

  charts() {
    return [...this.timeCharts, ...this.curveCharts, this.nChart, this.rateChart, this.sweepChart].filter(Boolean);
  }

  /** Case A's distribution (Huxley's model only), asked of the core; the rates drawn once. */
  updateBridges(s0) {
    if (!this.bridgeSection) return;
    const huxley = s0.model.type === 'huxley';
    this.bridgeSection.hidden = !huxley;
    this.bridges = null;
    if (!huxley) return;
    let d;
    try {
      d = this.core.huxleyDistribution(s0);
    } catch (e) {
      this.nChart.setNote(e.message);
      return;
    }
    const h = d.h;
    this.bridges = { ...d, x: new Float64Array(d.bins), row: -1 };
    const rx = d.rate_x.map((x) => x / h);
    this.rateChart.update([
      { label: 'f(x): attachment', stroke: INK, width: 2, dash: DASH.solid },
      { label: 'g(x): detachment', stroke: '#E69F00', width: 2, dash: DASH.dash },
    ], [rx, d.rate_f, d.rate_g], 'huxley|rates');
    this.drawBridges(this.timeline.currentTime());
  }

  /** n(x) of the row at time t. */
  drawBridges(t) {
    const b = this.bridges;
    if (!b || !b.time.length) return;
    // the last row at or before t
    let lo = 0, hi = b.time.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (b.time[mid] <= t) lo = mid; else hi = mid - 1; }
    if (lo === b.row) return;
    b.row = lo;
    for (let i = 0; i < b.bins; i++) b.x[i] = (b.x_start[lo] + i * b.dx) / b.h;
    const n = b.n.subarray(lo * b.bins, (lo + 1) * b.bins);
    this.nChart.update([{ label: 'n(x), case A', stroke: this.app.runs[0]?.color ?? INK, width: 2, dash: DASH.solid }],
      [Float64Array.from(b.x), Float64Array.from(n)], 'huxley|n');
    this.nChart.card.dataset.time = String(b.time[lo]);
    this.nChart.setNote(`t = ${fmt(b.time[lo])} s; ${b.bins} bins of ${fmt(b.dx / b.h)} h, x in units of h = ${fmt(b.h)} m.`);
  }

  setSpeed(speed) {
    this.playback.setSpeed(speed);
  }

  /** Show `runs` (and the pinned `pins`); `sweep`: sweep again (a shared setting changed). */
  show(runs, pins, { sweep }) {
    const s0 = runs[0].scenario;
    this.updateTimeCharts([...runs, ...pins]);
    this.updateCurves(s0);
    this.updateBridges(s0);
    this.experiments?.setScenario(s0);
    renderResults(this.resultsBox, [...runs, ...pins]);
    this.answerBox.replaceChildren(...composeAnswer(runs).map((p) => h('p', { text: p })));
    if (this.algorithmBox) renderAlgorithm(this.algorithmBox, s0, runs[0].stiffness);
    this.showAnimation(runs);
    this.questionTitle.textContent = QUESTION[s0.system.type] ?? QUESTION.default;
    this.playback.setDuration(Math.max(...runs.map((r) => r.summary.stop_time)));
    // uPlot applies new data and scales before the next frame: place the cursor then
    this.timeline.requestDraw();
    if (this.sweep) {
      if (sweep) this.sweep.start(s0, this.app.params.caseParam(s0));
      else this.sweepChart.redraw();
    }
  }

  /** The joint's view for a joint, the mass view for any other load; the canvas is sized for the one in use. */
  showAnimation(runs) {
    const joint = isHinge(runs[0].scenario);
    const next = joint ? this.hingeView : this.massView;
    const switched = next !== this.anim;
    if (switched) {
      this.anim.setActive(false);
      this.anim = next;
    }
    next.setRuns(runs);
    this.canvas.classList.toggle('hs-anim-tall', !joint && this.massView.vertical);
    this.canvas.classList.toggle('hs-anim-joint', joint);
    this.canvas.classList.toggle('hs-anim-flight', joint && this.hingeView.hasFlight);
    this.canvas.setAttribute('aria-label', joint
      ? 'Animation of the joint, drawn to scale: the segment, the muscle from its origin to its insertion, and the load'
      : 'Animation of the musculotendon and its load, drawn to scale');
    // after the class change, so the view measures the canvas's new height (a resize of the
    // view in use is the ResizeObserver's)
    if (switched) next.setActive(true);
  }

  updateTimeCharts(all) {
    const align = alignRuns(all);
    for (const chart of this.timeCharts) {
      const series = [];
      const data = [align.x];
      all.forEach((run, ri) => {
        for (const q of chart.quantities) {
          const values = q.get(run);
          if (!values) continue;
          series.push({
            label: `${run.label} · ${q.label}`,
            stroke: run.ghost ? fade(run.color, 0.4) : run.color,
            width: run.ghost ? 1.25 : 2,
            dash: q.dash,
            scale: q.scale,
          });
          data.push(align.column(ri, values));
        }
      });
      // a chart of quantities these runs do not have (the joint's, for a mass) is left out
      chart.card.hidden = !series.length;
      if (series.length) chart.update(series, data, series.map((s) => s.label).join('|'));
    }
  }

  updateCurves(s0) {
    if (!this.flChart) return;
    const known = hasCurves(s0);
    for (const chart of this.curveCharts) chart.setEmpty(!known);
    if (!known) {
      this.fvChart.setNote(`The page does not know the curves of the ${s0.model.type} model.`);
      return;
    }
    const fl = forceLength(this.core, s0);
    const curveSeries = (d, dashes) => d.series.map((sr, i) => ({ label: sr.label, stroke: INK, width: 1.5, dash: dashes[i] }));
    this.flChart.update(curveSeries(fl, [DASH.solid, DASH.dash]), [fl.x, ...fl.series.map((sr) => sr.values)], `${s0.model.type}|fl`);
    const fv = forceVelocity(this.core, s0);
    this.fvChart.spec.yLabel = fv.yLabel;
    this.fvChart.update(curveSeries(fv, [DASH.solid, DASH.dash]), [fv.x, ...fv.series.map((sr) => sr.values)], `${s0.model.type}|fv`);
    this.fvChart.setNote(fvNote(s0));
  }

  showSweep(data, done, info) {
    const chart = this.sweepChart;
    const empty = info.total === 0;
    chart.setEmpty(empty);
    if (empty) {
      chart.setNote(Number.isFinite(this.app.runs[0].stiffness)
        ? 'No stiffness could be swept with these settings.'
        : 'A rigid tendon has no stiffness to sweep. Untick “Rigid tendon” (Muscle) to see peak power and work against tendon stiffness.');
      chart.card.dataset.done = 'true';
      return;
    }
    const withMass = this.app.runs[0].hasMass;
    const keep = SWEEP_SERIES.map((sr, i) => i).filter((i) => withMass || !SWEEP_SERIES[i].mass);
    chart.update(keep.map((i) => SWEEP_SERIES[i]), [data[0], ...keep.map((i) => data[i + 1])], `sweep|${withMass}`);
    const x = data[0];
    chart.setNote(done
      ? `${info.total} runs of the core, log-spaced from ${fmt(x[0])} to ${fmt(x[x.length - 1])} N/m, every other setting as case A. Vertical lines: the cases on screen.${
        info.flagged.length ? ` ${info.flagged.length} runs (the first at K = ${fmt(info.flagged[0])} N/m) were flagged by the core as numerically unstable and are left out: try a smaller Δt or the adaptive integrator.` : ''}`
      : `Computing… ${info.done} of ${info.total} runs`);
    chart.card.dataset.done = done ? 'true' : 'false';
  }

  destroy() {
    this.sweep?.stop();
    this.experiments?.destroy();
    this.timeline.destroy();
    this.playback.destroy();
    for (const c of this.charts()) c.destroy();
    this.massView.destroy();
    this.hingeView.destroy();
  }
}
