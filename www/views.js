// What the page shows of the runs: the animation with its playback, the results table, the
// time charts, the answer, the force–length and force–velocity curves with the operating
// points, the stiffness sweep and the algorithm panel. show() pushes new runs to all of them.

import { h, section, uniqueId } from './dom.js';
import { fmt } from './format.js';
import { Chart, alignRuns, DASH, fade, INK, CASE_MARKERS, CASE_COLORS } from './charts.js';
import { nameRuns } from './case-names.js';
import { forDrawing } from './decimate.js';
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
import { isHinge, withIntegrator, ADAPTIVE, CASE_LETTERS } from './state.js';
import { forceLength, forceVelocity, fvColumn, fvNote, hasCurves } from './curves.js';
import { ExperimentsView } from './experiments.js';
import { MapView } from './map-view.js';

// the question the answer answers: the assignment's, or for a joint the moment arm's
const QUESTION = {
  default: 'How does the series elasticity help the muscle generate power?',
  hinge: 'What do the moment arm and the tendon do to the joint?',
};

const SWEEP_SERIES = [
  { label: 'peak muscle power [W]', stroke: INK, dash: DASH.solid },
  { label: 'peak mass power [W]', stroke: CASE_COLORS[1], dash: DASH.dash, mass: true, caseMarker: 'disc', caseIndex: 1 },
  { label: 'muscle work [J]', stroke: CASE_COLORS[0], dash: DASH.dot, scale: 'y2', caseMarker: 'ring', caseIndex: 2 },
];

/** The sweep's figures the explanation quotes: its best, softest and stiffest points (peak mass power, amplification). */
function sweepFigures(data, info, mass) {
  const points = [];
  for (let i = 0; i < data[0].length; i += 1) {
    const [k, muscle, massPower] = [data[0][i], data[1][i], data[2][i]];
    if (massPower != null && Number.isFinite(massPower)) points.push({ k, massPower, amplification: muscle > 0 ? massPower / muscle : null });
  }
  if (points.length < 3) return null;
  const best = points.reduce((a, b) => (b.massPower > a.massPower ? b : a));
  return { best, lowest: points[0], highest: points[points.length - 1], total: points.length, adaptive: info.adaptive?.length ?? 0, mass };
}

export class Views {
  constructor(app, main) {
    this.app = app;
    this.core = app.core;
    const timeline = new Timeline();
    this.timeline = timeline;
    const pointer = { onCursor: (u) => timeline.onChartCursor(u), onPointer: (inside) => timeline.onChartPointer(inside) };

    if (!app.compact || !app.classroom.hidden.has('start')) this.buildStart(main);
    const stage = section(main, 'Animation', 'hs-stage', 'animation');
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

    const grid = h('div', { class: 'hs-grid' });
    section(main, 'Time histories', 'hs-charts', 'charts').append(
      h('p', { class: 'hs-note hs-legend-note', text: 'Click a legend entry to hide or show its line; each PNG button saves that figure at print resolution.' }), grid);
    const jointGrid = h('div', { class: 'hs-grid' });
    section(main, 'The joint: angle, torque and moment arm', 'hs-joint', 'joint').append(jointGrid);
    this.jointPanel = jointGrid.parentElement.parentElement;
    const ids = app.compact ? ASSIGNMENT_CHARTS : TIME_CHARTS.map((c) => c.id);
    const syncKey = uniqueId('hs-sync');
    this.timeCharts = TIME_CHARTS.filter((c) => ids.includes(c.id)).map((spec) => {
      const chart = new Chart(spec.joint ? jointGrid : grid, { ...spec, xLabel: 'time [s]', xShort: 't [s]', syncKey, ...pointer });
      chart.quantities = spec.quantities;
      return chart;
    });

    this.resultsBox = h('div', { class: 'hs-results-table' });
    section(main, 'Results', 'hs-results', 'results').append(this.resultsBox);

    this.buildAnswer(main);

    this.curveCharts = [];
    if (!app.compact) this.buildFullPage(main);
    // the cross-bridge distribution follows the animation's time too
    const draw = (t) => { this.anim.draw(t); this.drawBridges(t); };
    timeline.attach({ playback: this.playback, massView: { draw }, timeCharts: this.timeCharts, curveCharts: this.curveCharts });
    for (const chart of this.charts()) {
      chart.pngButton.addEventListener('click', () => chart.toPNG({ width: app.share.figureWidth() }).then((blob) => download(blob, `hillsim-${chart.spec.id}.png`)));
    }
  }

  /** The curves, the sweep and the algorithm (not in compact embeds). */
  buildFullPage(main) {
    const app = this.app;
    const points = (xName, yNameOf) => (u) => drawOperatingPoints(u, app.runs, this.timeline.currentTime(), xName, yNameOf);
    const curveGrid = h('div', { class: 'hs-grid' });
    section(main, 'Force–length and force–velocity', 'hs-curves', 'curves').append(curveGrid);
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
    const bridgeBody = section(main, 'Cross-bridges (Huxley 1957)', 'hs-bridges', 'bridges');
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
    section(main, 'Stiffness sweep', 'hs-sweep', 'sweep').append(sweepBox);
    this.sweepChart = new Chart(sweepBox, {
      id: 'sweep', title: 'Peak power and work against tendon stiffness', xLabel: 'tendon stiffness K_SE [N/m]', xShort: 'K [N/m]',
      yLabel: 'peak power [W]', y2Label: 'muscle work [J]', xLog: true, height: 260,
      drawHook: (u) => drawStiffnessMarkers(u, app.runs),
    });
    this.sweep = new Sweep(this.core, (data, done, info) => this.showSweep(data, done, info), (s) => withIntegrator(app.schema, s, ADAPTIVE));
    this.mapView = new MapView(app, main);
    // an experiment's re-run goes first: while one is asked for and not yet shown, the map's
    // workers take no new rows (not for the first run, which waits for its worker to start)
    this.mapView.pool.hold = () => this.experiments.shown > 0 && this.experiments.busy;
    this.experiments.runner.idle = () => this.mapView.pool.pump();

    this.algorithmBox = h('div', { class: 'hs-algorithm' });
    section(main, 'Algorithm', 'hs-algo', 'algorithm').append(
      h('p', { class: 'hs-note', text: 'What the core computes at every time step (the assignment\'s method), with the values of case A:' }),
      this.algorithmBox);
  }

  /** The time charts' heading, focusable (the skip link's target). */
  chartsHeading() {
    const el = this.app.root.querySelector('[data-panel=charts] .hs-h2');
    if (el) el.tabIndex = -1;
    return el;
  }

  /** "Start here": the assignment's order, each step a button that loads it. */
  buildStart(main) {
    const app = this.app;
    const steps = [
      { preset: 'assignment-part1', title: 'Part 1', text: 'isometric: K_SE 500 and 10000 N/m' },
      { preset: 'assignment-part2', title: 'Part 2', text: 'a 5 kg mass: velocity and power' },
    ].filter((st) => app.schema.hasPreset(st.preset));
    if (!steps.length) return;
    const body = section(main, 'Start here', 'hs-start', 'start');
    const fixed = app.classroom.locks.choice('preset');
    this.startButtons = steps.map((st) => h('button', {
      type: 'button', class: 'hs-btn hs-start-step', dataset: { preset: st.preset }, disabled: fixed,
      attrs: { title: fixed ? 'The preset is fixed for this exercise' : `Load ${st.title} of the assignment` },
      on: { click: () => app.loadPreset(st.preset) },
    }, h('strong', { text: st.title }), h('span', { class: 'hs-start-more', text: ` ${st.text}` })));
    const question = h('a', { href: '#', class: 'hs-start-q', on: { click: (e) => { e.preventDefault(); this.revealAnswer(); } } },
      'The question', h('span', { class: 'hs-start-more', text: ': how does series elasticity help power?' }));
    body.append(h('ol', { class: 'hs-start-list' }, this.startButtons.map((b) => h('li', {}, b)), h('li', {}, question)));
  }

  /** The question, and the explanation: shown, collapsed behind a button (the default) or hidden. */
  buildAnswer(main) {
    const mode = this.app.classroom.answer;
    this.answerMode = mode;
    this.answerBox = h('div', { class: 'hs-answer', id: uniqueId('hs-answer') });
    const body = section(main, QUESTION.default, 'hs-question', 'answer');
    this.answerPanel = body.parentElement;
    this.questionTitle = this.answerPanel.querySelector('.hs-h2');
    if (mode === 'hidden') {
      this.answerPanel.hidden = true;
      return;
    }
    this.answerToggle = h('button', {
      type: 'button', class: 'hs-btn hs-answer-toggle', attrs: { 'aria-controls': this.answerBox.id },
      on: { click: () => this.setAnswerOpen(this.answerBox.hidden) },
    });
    body.append(h('p', { class: 'hs-note', text: 'Answer it yourself first from the charts and the sweep. The explanation is written from the runs on screen and changes as you move the sliders.' }),
      this.answerToggle, this.answerBox);
    this.setAnswerOpen(mode === 'shown');
  }

  setAnswerOpen(open) {
    if (!this.answerToggle) return;
    this.answerBox.hidden = !open;
    this.answerToggle.setAttribute('aria-expanded', String(open));
    this.answerToggle.textContent = open ? 'Hide the explanation' : 'Show an explanation built from these runs';
  }

  /** The Start strip's question link: open the explanation (if the page offers one) and go there. */
  revealAnswer() {
    if (this.answerMode === 'hidden' || this.answerPanel.hidden) {
      this.sweepChart?.card.scrollIntoView({ block: 'start' });
      return;
    }
    this.setAnswerOpen(true);
    this.answerPanel.scrollIntoView({ block: 'start' });
    this.answerToggle?.focus({ preventScroll: true });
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

  /** Every chart a "Download all figures" saves: the charts above and the experiment's. */
  figureCharts() {
    return [...this.charts(), ...(this.experiments?.charts ?? [])];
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
    if (sweep) this.sweepOptimum = null; // until the new sweep is done
    this.renderAnswer(runs);
    for (const b of this.startButtons ?? []) b.setAttribute('aria-current', String(b.dataset.preset === this.app.state.preset));
    if (this.algorithmBox) renderAlgorithm(this.algorithmBox, s0, runs[0].stiffness);
    this.showAnimation(runs);
    this.questionTitle.textContent = QUESTION[s0.system.type] ?? QUESTION.default;
    this.playback.setDuration(Math.max(...runs.map((r) => r.summary.stop_time)));
    // uPlot applies new data and scales before the next frame: place the cursor then
    this.timeline.requestDraw();
    if (this.sweep && this.app.shows('sweep')) {
      // (a heavy case's 48 points would hold the main thread: no sweep for it)
      if (sweep && this.app.heavy.isHeavy(s0)) this.sweep.stop();
      else if (sweep) this.sweep.start(s0, this.app.params.caseParam(s0));
      else this.sweepChart.redraw();
    }
    this.mapView?.update(runs);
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
    // horizontal lanes need room for their labels: the canvas grows with the cases
    this.canvas.style.minHeight = !joint && !this.massView.vertical ? `${24 + 44 * runs.length}px` : '';
    this.canvas.classList.toggle('hs-anim-joint', joint);
    this.canvas.classList.toggle('hs-anim-flight', joint && this.hingeView.hasFlight);
    this.canvas.setAttribute('aria-label', joint
      ? 'Animation of the joint, drawn to scale: the segment, the muscle from its origin to its insertion, and the load'
      : 'Animation of the musculotendon and its load, drawn to scale');
    // after the class change, so the view measures the canvas's new height (a resize of the
    // view in use is the ResizeObserver's)
    if (switched) next.setActive(true);
  }

  updateTimeCharts(runs) {
    nameRuns(runs);
    const all = runs.map(forDrawing);
    const align = alignRuns(all);
    for (const chart of this.timeCharts) {
      const series = [];
      const data = [align.x];
      const one = chart.quantities.length === 1;
      all.forEach((run, ri) => {
        const caseIndex = CASE_LETTERS.indexOf(run.letter);
        for (const q of chart.quantities) {
          const values = q.get(run);
          if (!values) continue;
          series.push({
            label: one ? run.caseLabel : `${run.caseLabel} · ${q.label}`,
            stroke: run.ghost ? fade(run.color, 0.45) : run.color,
            width: run.ghost ? 1.25 : 2,
            dash: q.dash,
            scale: q.scale,
            quantity: q.id,
            caseIndex,
            caseMarker: CASE_MARKERS[caseIndex],
          });
          data.push(align.column(ri, values));
        }
      });
      // a chart of quantities these runs do not have (the joint's, for a mass) is left out
      chart.card.hidden = !series.length;
      if (series.length) chart.update(series, data, series.map((s) => s.label).join('|'));
    }
    this.jointPanel.classList.toggle('hs-empty-panel', this.timeCharts.every((c) => !c.spec.joint || c.card.hidden));
  }

  renderAnswer(runs = this.app.runs) {
    if (this.answerMode === 'hidden') return;
    this.answerBox.replaceChildren(...composeAnswer(runs, this.answerContext()).map((p) => h('p', { text: p })));
  }

  /** What the explanation may point at: the panels and settings this page shows, and the sweep's optimum. */
  answerContext() {
    const app = this.app;
    return {
      shows: (panel) => Boolean(app.root.querySelector(`[data-panel="${panel}"]:not([hidden])`)),
      // the sweep's figures only when its chart is on the page to check them against
      sweep: app.shows('sweep') ? this.sweepOptimum ?? null : null,
    };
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
    const method = info.from?.method === 'rk4' ? 'Runge–Kutta 4' : 'forward Euler';
    chart.setNote(done
      ? `${info.total} runs of the core, log-spaced from ${fmt(x[0])} to ${fmt(x[x.length - 1])} N/m, every other setting as case A. Vertical lines: the cases on screen.${
        info.adaptive.length ? ` ${info.adaptive.length} runs (from K = ${fmt(info.adaptive[0])} N/m) are too stiff for ${method} with Δt = ${fmt(info.from.dt)} s (the core flags them as unstable), so they ran with the adaptive Dormand–Prince integrator.` : ''}${
        info.flagged.length ? ` ${info.flagged.length} runs (the first at K = ${fmt(info.flagged[0])} N/m) were flagged by the core as numerically unstable and are left out: try a smaller Δt.` : ''}`
      : `Computing… ${info.done} of ${info.total} runs`);
    chart.card.dataset.done = done ? 'true' : 'false';
    if (done && withMass) {
      this.sweepOptimum = sweepFigures(data, info, this.app.runs[0].scenario.system.mass);
      this.renderAnswer();
    }
  }

  destroy() {
    this.sweep?.stop();
    this.mapView?.destroy();
    this.experiments?.destroy();
    this.timeline.destroy();
    this.playback.destroy();
    for (const c of this.charts()) c.destroy();
    this.massView.destroy();
    this.hingeView.destroy();
  }
}
