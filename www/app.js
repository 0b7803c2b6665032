// The teaching page: owns the state, turns control changes into runs of the wasm core
// (coalesced to one re-simulation per animation frame) and pushes the results to the
// charts, the animation, the results table, the answer and the algorithm panel.

import { h, clear, uniqueId } from './dom.js';
import { fmt } from './format.js';
import {
  PRESETS, DEFAULT_PRESET, MAX_CASES, CASE_LETTERS, clone, defaultState, presetCases, withModel, withSystem,
  stiffnessOf, setStiffness, isCourse, isMillard, hasMass, encodeHash, decodeHash, loadPreset, presetLabel, unknownPresetMessage,
} from './state.js';
import { allowedRange, badTextMessage, messageForControl } from './messages.js';
import { PARAMS, CASE_PARAMS, setExcitationType } from './params.js';
import { createSlider, createSelect, createCheckbox } from './controls.js';
import { Chart, alignRuns, CASE_COLORS, DASH, fade, INK } from './charts.js';
import { TIME_CHARTS, ASSIGNMENT_CHARTS } from './chart-specs.js';
import { MassView, locate } from './mass-view.js';
import { Playback } from './playback.js';
import { renderResults } from './results.js';
import { composeAnswer } from './answer.js';
import { renderAlgorithm } from './algorithm.js';
import { toCSV, scenarioJSON, resultsJSON, download, textBlob } from './export.js';
import { Sweep } from './sweep.js';
import { forceLength, forceVelocity } from './curves.js';

const EXTRA_STIFFNESS = [2000, 50000]; // stiffness of added cases C and D [N/m]
const MAX_MEASURES = 200;

function columnMax(c) {
  let m = -Infinity;
  for (let i = 0; i < c.length; i += 1) if (c[i] > m) m = c[i];
  return m;
}

export class App {
  constructor(root, core, options = {}) {
    this.root = root;
    this.core = core;
    this.options = options;
    this.compact = Boolean(options.compact);
    this.syncUrl = Boolean(options.syncUrl);
    this.syncKey = uniqueId('hs-sync');
    this.pending = [];
    this.frame = 0;
    this.viewFrame = 0;
    this.hoverTime = null;
    this.settingCursor = false;
    this.pointerInChart = false;
    this.errorControls = new Set();
    this.lastGravity = 9.81;
    this.massBySystem = {}; // the last mass used with each load, so switching back restores it
    this.hashTimer = 0;
    this.lastHash = '';

    let banner = '';
    let state = null;
    if (options.hash) {
      const decoded = decodeHash(core, options.hash);
      if (decoded.error) banner = decoded.error;
      state = decoded.state;
    }
    const known = PRESETS.some((p) => p.name === options.preset);
    const preset = known ? options.preset : DEFAULT_PRESET;
    if (options.preset && !known) {
      // a mistyped ?preset= must not pass for the default one
      banner = [unknownPresetMessage(options.preset, state ? '' : preset), banner].filter(Boolean).join(' ');
    }
    this.state = state ?? defaultState(core, preset);

    this.buildDom();
    this.installState(this.state, banner, preset);
    this.render({ sweep: true });
    this.onHashChange = () => this.loadHash(location.hash);
    if (this.syncUrl) window.addEventListener('hashchange', this.onHashChange);
    performance.mark('hillsim:ready');
  }

  /** Simulate a state's cases and pins; fall back to the defaults if the core refuses them. */
  installState(state, banner = '', preset = DEFAULT_PRESET) {
    try {
      this.runs = this.simulateCases(state.cases);
      this.state = state;
    } catch (e) {
      banner = `${banner ? banner + ' ' : ''}The saved state could not be run: ${e.message}. Showing the defaults.`;
      this.state = defaultState(this.core, preset);
      this.runs = this.simulateCases(this.state.cases);
    }
    this.state.cases = this.runs.map((r) => r.scenario);
    this.clearControlErrors();
    this.massBySystem = {};
    try {
      this.pinRuns = this.state.pins.map((s, i) => this.makeRun(this.core.simulate(s), i, true));
    } catch {
      this.state.pins = [];
      this.pinRuns = [];
    }
    this.playback.setSpeed(this.state.ui.speed ?? 0.25);
    this.showBanner(banner);
  }

  loadHash(hash) {
    if (hash === this.lastHash) return; // our own replaceState
    const decoded = decodeHash(this.core, hash);
    if (decoded.error || !decoded.state) {
      this.showBanner(decoded.error || '');
      return;
    }
    this.installState(decoded.state);
    this.render({ sweep: true, resetControls: true });
  }

  // ---- runs ------------------------------------------------------------------------------

  simulateCases(cases) {
    return cases.map((s, i) => {
      try {
        return this.makeRun(this.core.simulate(s), i, false);
      } catch (e) {
        e.caseIndex = i;
        throw e;
      }
    });
  }

  makeRun(result, i, ghost) {
    const s = result.scenario;
    const c = result.columns;
    const letter = CASE_LETTERS[i];
    const stiffness = stiffnessOf(this.core, s);
    const kText = Number.isFinite(stiffness) ? `${fmt(stiffness)} N/m` : 'rigid';
    return {
      key: ghost ? `${letter}-pin` : letter,
      letter,
      label: ghost ? `${letter} pinned` : letter,
      color: CASE_COLORS[i],
      ghost,
      result,
      scenario: s,
      columns: c,
      summary: result.summary,
      stiffness,
      stiffnessText: isCourse(s) ? `K_SE ${kText}` : `ε0 ${fmt(s.model.tendon_strain_at_one_norm_force)} (${kText})`,
      derived: {
        peakTendonEnergy: columnMax(c.tendon_energy),
        finalTendonEnergy: c.tendon_energy[c.tendon_energy.length - 1],
        peakTendonPower: columnMax(c.tendon_power),
        shortening: c.muscle_length[0] - result.summary.min_muscle_length,
      },
    };
  }

  /** Queue a change; all changes of one frame are applied together and simulated once. */
  request(change) {
    this.pending.push(change);
    if (!this.frame) this.frame = requestAnimationFrame(() => this.flush());
  }

  flush() {
    this.frame = 0;
    const changes = this.pending;
    this.pending = [];
    if (!changes.length) return;
    performance.mark('hillsim:update-start');
    let cases = clone(this.state.cases);
    let runs = null;
    let error = null;
    try {
      for (const c of changes) cases = c.apply(cases) ?? cases;
      runs = this.simulateCases(cases);
    } catch (e) {
      error = e;
    }
    const source = changes[changes.length - 1];
    const target = source.control ?? this.bannerTarget;
    if (error) {
      // keep the last valid run on screen; say what is wrong next to the control, in its units
      const prefix = cases.length > 1 && error.caseIndex > 0 && source.caseIndex == null ? `Case ${CASE_LETTERS[error.caseIndex]}: ` : '';
      const message = source.control?.def ? messageForControl(source.control.def, error.message) : error.message;
      target.setError(prefix + message);
      if (source.control) this.errorControls.add(source.control);
    } else {
      const resetControls = changes.some((c) => c.resetsControls);
      if (resetControls) this.clearControlErrors();
      for (const c of changes) {
        if (c.control) { c.control.setError(null); this.errorControls.delete(c.control); }
        c.after?.();
      }
      this.bannerTarget.setError(null);
      this.runs = runs;
      this.state.cases = runs.map((r) => r.scenario);
      this.render({ sweep: changes.some((c) => c.caseIndex == null), resetControls });
    }
    performance.mark('hillsim:update-end');
    performance.measure('hillsim:update', 'hillsim:update-start', 'hillsim:update-end');
    if (performance.getEntriesByName('hillsim:update').length > MAX_MEASURES) {
      performance.clearMeasures('hillsim:update');
    }
  }

  // ---- DOM -------------------------------------------------------------------------------

  buildDom() {
    const root = this.root;
    root.classList.add('hs-root');
    root.classList.toggle('hs-compact', this.compact);
    clear(root);
    this.banner = h('div', { class: 'hs-banner', attrs: { role: 'alert' } });
    this.banner.hidden = true;
    this.bannerTarget = { setError: (m) => this.showBanner(m) };

    const header = this.compact ? null : h('header', { class: 'hs-header' },
      h('h1', { class: 'hs-title' }, 'hillsim ', h('span', { class: 'hs-subtitle', text: 'Hill-type muscle simulator' })),
      h('p', { class: 'hs-lede', text: 'How does a springy tendon change the power a muscle can deliver? Every number and curve on this page is computed by the hillsim core (Rust compiled to WebAssembly) in your browser.' }),
      h('p', { class: 'hs-version', text: `core version ${this.core.version()}` }));

    const side = h('aside', { class: 'hs-side', attrs: { 'aria-label': 'Controls' } });
    const main = h('div', { class: 'hs-main' });
    root.append(...[header, this.banner, h('div', { class: 'hs-layout' }, side, main)].filter(Boolean));
    this.buildControls(side);
    this.buildMain(main);
  }

  /** A preset, model or system switch replaces the values: no message about old text may stay. */
  clearControlErrors() {
    for (const ctl of this.errorControls) ctl.setError(null);
    this.errorControls.clear();
    for (const { ctl } of this.sliders ?? []) ctl.setHint(null);
  }

  /** What a slider does with typed text that is not a number, and with a revert (Escape, empty box). */
  textHandlers(getControl, def, caseIndex = 0) {
    return {
      onBadText: (problem, text) => {
        const scenario = clone(this.state.cases[caseIndex] ?? this.state.cases[0]);
        const ctl = getControl();
        ctl.setError(badTextMessage(def, text, problem, allowedRange(this.core, def, scenario)));
        this.errorControls.add(ctl);
      },
      onRevert: () => this.errorControls.delete(getControl()),
    };
  }

  showBanner(message) {
    this.banner.textContent = message || '';
    this.banner.hidden = !message;
  }

  section(parent, title, className = '') {
    const body = h('div', { class: 'hs-section-body' });
    const el = h('section', { class: `hs-section ${className}` }, h('h2', { class: 'hs-h2', text: title }), body);
    parent.append(el);
    return body;
  }

  /** A control group that folds (<details>); `open` false folds it at first. */
  group(parent, title, className, open = true) {
    const body = h('div', { class: 'hs-section-body' });
    const el = h('details', { class: `hs-section hs-fold ${className}`, open },
      h('summary', { class: 'hs-summary' }, h('h2', { class: 'hs-h2', text: title })), body);
    parent.append(el);
    return body;
  }

  buildControls(side) {
    // scenario choice
    // on a phone the controls come first: fold the less used groups so the page stays short
    const narrow = typeof matchMedia === 'function' && matchMedia('(max-width: 900px)').matches;
    const scen = this.group(side, 'Scenario', 'hs-scenario');
    this.presetSelect = createSelect('Preset', [...PRESETS.map((p) => ({ value: p.name, label: p.label })), { value: '', label: 'Custom' }], (name) => {
      if (!name) return;
      this.request({
        control: this.presetSelect, structural: true, resetsControls: true, apply: () => presetCases(this.core, name),
        after: () => { this.state.preset = name; this.massBySystem = {}; },
      });
    });
    this.modelSelect = createSelect('Model', [{ value: 'course', label: 'Course Hill model' }, { value: 'millard', label: 'Millard 2013 (OpenSim)' }], (type) => {
      this.request({ control: this.modelSelect, structural: true, resetsControls: true, apply: (cases) => cases.map((s) => withModel(this.core, s, type)), after: () => { this.state.preset = ''; } });
    });
    this.systemSelect = createSelect('System', [
      { value: 'isometric', label: 'Isometric (both ends fixed)' },
      { value: 'mass', label: 'Horizontal mass' },
      { value: 'suspended', label: 'Suspended mass' },
    ], (type) => this.switchSystem(type));
    scen.append(this.presetSelect.el, this.modelSelect.el, this.systemSelect.el);

    // compared cases
    const cmp = this.group(side, 'Compare', 'hs-compare');
    this.caseBox = h('div', { class: 'hs-cases' });
    this.caseRows = [];
    this.caseLayout = '';
    this.addCaseButton = h('button', { type: 'button', class: 'hs-btn', text: 'Add case', on: { click: () => this.addCase() } });
    this.pinButton = h('button', { type: 'button', class: 'hs-btn', text: 'Pin', attrs: { title: 'Keep the current runs as faint ghost traces' }, on: { click: () => this.pin() } });
    this.unpinButton = h('button', { type: 'button', class: 'hs-btn', text: 'Clear pins', on: { click: () => this.unpin() } });
    cmp.append(this.caseBox, h('div', { class: 'hs-btn-row' }, this.addCaseButton, this.pinButton, this.unpinButton));

    // parameters by group
    this.sliders = [];
    const groups = {};
    for (const name of ['Activation', 'Load', 'Muscle', 'Numerics']) {
      if (this.compact && (name === 'Muscle' || name === 'Numerics')) continue;
      groups[name] = this.group(side, name, `hs-group-${name.toLowerCase()}`, !(narrow && (name === 'Muscle' || name === 'Numerics')));
    }
    this.excSelect = createSelect('Excitation pattern', [
      { value: 'step', label: 'Step' }, { value: 'ramp', label: 'Ramp' }, { value: 'pulse_train', label: 'Pulse train' },
    ], (type) => this.request({ control: this.excSelect, apply: (cases) => { cases.forEach((s) => setExcitationType(s, type)); return cases; } }));
    this.courseActivationNote = h('p', { class: 'hs-note', text: 'The course model is fully excited at t = 0: α(t) = 1 − exp(−t/τ).' });
    groups.Activation.append(this.courseActivationNote, this.excSelect.el);
    this.gravityCheck = createCheckbox('Gravity on', (on) => this.request({
      control: this.gravityCheck.errorTarget,
      apply: (cases) => { cases.forEach((s) => { s.system.gravity = on ? this.lastGravity : 0; }); return cases; },
    }));
    this.gravityCheck.errorTarget = { setError: (m) => this.showBanner(m) };
    this.isometricNote = h('p', { class: 'hs-note', text: 'Isometric: both ends of the musculotendon are fixed, so there is no load to move.' });
    groups.Load.append(this.isometricNote, this.gravityCheck.el);
    for (const def of PARAMS) {
      if (!groups[def.group]) continue;
      const ctl = createSlider(def, (v) => this.request({ control: ctl, apply: (cases) => { cases.forEach((s) => def.set(s, v)); return cases; } }),
        this.textHandlers(() => ctl, def));
      this.sliders.push({ def, ctl });
      groups[def.group].append(ctl.el);
    }
    if (groups.Muscle) {
      this.rigidCheck = createCheckbox('Rigid tendon', (on) => this.request({ control: this.bannerTarget, structural: true, apply: (cases) => { cases.forEach((s) => { s.model.rigid_tendon = on; }); return cases; } }));
      groups.Muscle.append(this.rigidCheck.el);
    }
    if (groups.Numerics) {
      this.integratorSelect = createSelect('Integrator', [
        { value: 'euler', label: 'Forward Euler (the course)' }, { value: 'rk4', label: 'Runge–Kutta 4' }, { value: 'dopri45', label: 'Dormand–Prince 5(4), adaptive' },
      ], (method) => this.request({
        control: this.integratorSelect,
        apply: (cases) => {
          cases.forEach((s) => {
            const dt = s.integrator.dt ?? 0.001;
            s.integrator = method === 'dopri45' ? { method, tolerance: 1e-7, max_step: null } : { method, dt };
            // a fixed step writes a row every step (the core takes only whole multiples of dt,
            // and the Millard presets' 0.5 ms grid is not one of 1 ms); dopri45 reads null as 0.5 ms
            s.output_dt = null;
          });
          return cases;
        },
      }));
      groups.Numerics.prepend(this.integratorSelect.el);
    }

    // share and export
    const share = this.group(side, 'Share and export', 'hs-share', !narrow);
    this.exportStatus = h('p', { class: 'hs-status', attrs: { role: 'status' } });
    this.linkBox = h('input', { type: 'text', class: 'hs-linkbox', readOnly: true, attrs: { 'aria-label': 'Link to this state' } });
    this.linkBox.hidden = true;
    this.scenarioButtons = h('div', { class: 'hs-btn-row' });
    share.append(
      h('div', { class: 'hs-btn-row' },
        h('button', { type: 'button', class: 'hs-btn', text: 'Copy link', on: { click: () => this.copyLink() } }),
        h('button', { type: 'button', class: 'hs-btn', text: 'CSV (all cases)', on: { click: () => this.exportCSV() } }),
        h('button', { type: 'button', class: 'hs-btn', text: 'Results JSON', on: { click: () => this.exportResults() } })),
      this.scenarioButtons, this.linkBox, this.exportStatus);
  }

  buildMain(main) {
    // animation
    const stage = this.section(main, 'Animation', 'hs-stage');
    this.canvas = h('canvas', { class: 'hs-anim', attrs: { role: 'img', 'aria-label': 'Animation of the musculotendon and its load, drawn to scale' } });
    this.readout = h('p', { class: 'hs-readout' });
    this.playback = new Playback(() => this.drawFrame(), this.state.ui.speed ?? 0.25);
    this.playback.onSpeed = (speed) => { this.state.ui.speed = speed; this.scheduleHash(); };
    this.playback.onScrub = () => { this.hoverTime = null; }; // the scrubbed time wins over a hover
    stage.append(this.canvas, this.playback.el, this.readout);
    this.massView = new MassView(this.canvas, this.readout);

    // results and the answer
    this.resultsBox = h('div', { class: 'hs-results-table' });
    this.section(main, 'Results', 'hs-results').append(this.resultsBox);

    // time histories
    const grid = h('div', { class: 'hs-grid' });
    this.section(main, 'Time histories', 'hs-charts').append(grid);
    const ids = this.compact ? ASSIGNMENT_CHARTS : TIME_CHARTS.map((c) => c.id);
    this.timeCharts = TIME_CHARTS.filter((c) => ids.includes(c.id)).map((spec) => {
      const chart = new Chart(grid, {
        ...spec, xLabel: 'time [s]', xShort: 't [s]', syncKey: this.syncKey,
        onCursor: (u) => this.onChartCursor(u),
        onPointer: (inside) => this.onChartPointer(inside),
      });
      chart.quantities = spec.quantities;
      return chart;
    });

    this.answerBox = h('div', { class: 'hs-answer' });
    this.section(main, 'How does the series elasticity help the muscle generate power?', 'hs-question').append(
      h('p', { class: 'hs-note', text: 'Written from the runs on screen; it changes as you move the sliders.' }), this.answerBox);

    this.curveCharts = [];
    if (!this.compact) {
      const curveGrid = h('div', { class: 'hs-grid' });
      this.section(main, 'Force–length and force–velocity', 'hs-curves').append(curveGrid);
      this.flChart = new Chart(curveGrid, {
        id: 'force_length', title: 'Force–length: curve and operating point', xLabel: 'muscle length [Lo]', xShort: 'L/Lo', yLabel: 'force [F0max]',
        note: 'Dots: each case\'s (L_M/Lo, F_M/F0max) at the animation time, with its path so far.',
        drawHook: (u) => this.drawOperatingPoints(u, 'norm_muscle_length', () => 'norm_muscle_force'),
      });
      this.fvChart = new Chart(curveGrid, {
        id: 'force_velocity', title: 'Force–velocity: curve and operating point', xLabel: 'shortening velocity [Lo/s]', xShort: 'v [Lo/s]', yLabel: 'force [F0max]',
        drawHook: (u) => this.drawOperatingPoints(u, 'norm_muscle_velocity', (run) => (isCourse(run.scenario) ? 'norm_muscle_force' : 'force_velocity_multiplier')),
      });
      this.curveCharts = [this.flChart, this.fvChart];

      const sweepBox = h('div', { class: 'hs-grid hs-grid-wide' });
      this.section(main, 'Stiffness sweep', 'hs-sweep').append(sweepBox);
      this.sweepChart = new Chart(sweepBox, {
        id: 'sweep', title: 'Peak power and work against tendon stiffness', xLabel: 'tendon stiffness K_SE [N/m]', xShort: 'K [N/m]',
        yLabel: 'peak power [W]', y2Label: 'muscle work [J]', xLog: true, height: 260,
        drawHook: (u) => this.drawStiffnessMarkers(u),
      });
      this.sweep = new Sweep(this.core, (data, done, info) => this.showSweep(data, done, info));

      this.algorithmBox = h('div', { class: 'hs-algorithm' });
      this.section(main, 'Algorithm', 'hs-algo').append(
        h('p', { class: 'hs-note', text: 'What the core computes at every time step (the assignment\'s method), with the values of case A:' }),
        this.algorithmBox);
    }
    for (const chart of [...this.timeCharts, ...this.curveCharts, this.sweepChart].filter(Boolean)) {
      chart.pngButton.addEventListener('click', () => chart.toPNG().then((blob) => download(blob, `hillsim-${chart.spec.id}.png`)));
    }
  }

  /**
   * Switch every case to another load. Each load keeps its own mass: one never used yet starts
   * with its preset's mass, which the muscle can lift (the horizontal track's 5 kg is too heavy
   * to hang from the course muscle), and a note under the mass says so.
   */
  switchSystem(type) {
    const s0 = this.state.cases[0];
    if (hasMass(s0)) this.massBySystem[s0.system.type] = s0.system.mass;
    const remembered = this.massBySystem[type];
    const preset = loadPreset(type, s0.model.type);
    const mass = remembered ?? (preset ? this.core.presetScenario(preset).system.mass : undefined);
    const left = hasMass(s0) ? ` The ${s0.system.type === 'mass' ? 'horizontal' : 'suspended'} mass keeps its ${fmt(s0.system.mass)} kg.` : '';
    this.request({
      control: this.systemSelect, structural: true, resetsControls: true,
      apply: (cases) => cases.map((s) => withSystem(s, type, mass)),
      after: () => {
        this.state.preset = '';
        if (remembered == null && mass != null) {
          this.sliders.find((x) => x.def.id === 'mass')?.ctl.setHint(`${fmt(mass)} kg, as in the preset “${presetLabel(preset)}”.${left}`);
        }
      },
    });
  }

  // ---- cases -----------------------------------------------------------------------------

  rebuildCaseRows() {
    const cases = this.state.cases;
    const key = `${cases.length}|${cases[0].model.type}|${cases[0].model.rigid_tendon}`;
    if (key === this.caseLayout) return;
    this.caseLayout = key;
    for (const row of this.caseRows) this.errorControls.delete(row.ctl);
    clear(this.caseBox);
    clear(this.scenarioButtons);
    this.caseRows = cases.map((s, i) => {
      const letter = CASE_LETTERS[i];
      const base = CASE_PARAMS.find((d) => d.when(s));
      const remove = cases.length > 1
        ? h('button', { type: 'button', class: 'hs-btn hs-btn-small', text: 'Remove', attrs: { 'aria-label': `Remove case ${letter}` }, on: { click: () => this.removeCase(i) } })
        : null;
      const head = h('div', { class: 'hs-case-head' },
        h('span', { class: 'hs-swatch', style: { background: CASE_COLORS[i] } }), h('strong', { text: `Case ${letter}` }), remove);
      let ctl = null;
      if (base) {
        const def = { ...base, context: `case ${letter}` };
        ctl = createSlider(def, (v) => this.request({ control: ctl, caseIndex: i, apply: (all) => { def.set(all[i], v); return all; } }),
          this.textHandlers(() => ctl, def, i));
      }
      const row = h('div', { class: 'hs-case', dataset: { case: letter }, style: { borderLeftColor: CASE_COLORS[i] } }, head, ctl ? ctl.el : h('p', { class: 'hs-note', text: 'Rigid tendon: no stiffness to set.' }));
      this.caseBox.append(row);
      this.scenarioButtons.append(h('button', { type: 'button', class: 'hs-btn', text: `Scenario ${letter} JSON`, on: { click: () => this.exportScenario(i) } }));
      return { ctl, def: base };
    });
    this.addCaseButton.disabled = cases.length >= MAX_CASES;
  }

  addCase() {
    if (this.state.cases.length >= MAX_CASES) return;
    this.request({
      control: this.bannerTarget,
      structural: true,
      caseIndex: this.state.cases.length,
      apply: (cases) => {
        const s = clone(cases[cases.length - 1]);
        s.name = s.name.replace(/case [A-D]$/, `case ${CASE_LETTERS[cases.length]}`);
        setStiffness(s, EXTRA_STIFFNESS[cases.length - 2] ?? 2000);
        return [...cases, s];
      },
    });
  }

  removeCase(i) {
    this.request({ control: this.bannerTarget, structural: true, caseIndex: i, apply: (cases) => cases.filter((_, j) => j !== i) });
  }

  pin() {
    this.state.pins = clone(this.state.cases);
    this.pinRuns = this.runs.map((r, i) => this.makeRun(r.result, i, true));
    this.render({ sweep: false });
  }

  unpin() {
    this.state.pins = [];
    this.pinRuns = [];
    this.render({ sweep: false });
  }

  // ---- rendering ---------------------------------------------------------------------------

  /** Show the runs. `resetControls`: every box shows the value in use, even the one being typed in. */
  render({ sweep, resetControls = false }) {
    this.syncControls({ keepNumber: !resetControls });
    this.updateTimeCharts();
    this.updateCurves();
    renderResults(this.resultsBox, [...this.runs, ...this.pinRuns]);
    clear(this.answerBox);
    for (const p of composeAnswer(this.runs)) this.answerBox.append(h('p', { text: p }));
    if (this.algorithmBox) renderAlgorithm(this.algorithmBox, this.state.cases[0], this.runs[0].stiffness);
    this.canvas.classList.toggle('hs-anim-tall', this.state.cases[0].system.type === 'suspended');
    this.massView.setRuns(this.runs);
    this.playback.setDuration(Math.max(...this.runs.map((r) => r.summary.stop_time)));
    // uPlot applies new data and scales before the next frame: place the cursor then
    this.requestDraw();
    if (this.sweep) {
      if (sweep) this.sweep.start(this.state.cases[0]);
      else this.sweepChart.redraw();
    }
    this.pinButton.disabled = false;
    this.unpinButton.disabled = !this.pinRuns.length;
    this.scheduleHash();
  }

  syncControls({ keepNumber }) {
    const s0 = this.state.cases[0];
    this.rebuildCaseRows();
    this.presetSelect.set(this.state.preset || '');
    this.modelSelect.set(s0.model.type);
    this.systemSelect.set(s0.system.type);
    this.integratorSelect?.set(s0.integrator.method);
    for (const { def, ctl } of this.sliders) {
      const visible = def.when(s0);
      ctl.setVisible(visible);
      if (visible && !this.errorControls.has(ctl)) ctl.set(def.get(s0), { keepNumber });
    }
    const suspended = s0.system.type === 'suspended';
    this.gravityCheck.setVisible(suspended);
    if (suspended) {
      const g = s0.system.gravity;
      if (g > 0) this.lastGravity = g;
      this.gravityCheck.set(g > 0);
      this.sliders.find((x) => x.def.id === 'gravity').ctl.setDisabled(!(g > 0));
    }
    this.isometricNote.hidden = s0.system.type !== 'isometric';
    this.courseActivationNote.hidden = !isCourse(s0);
    this.excSelect.setVisible(isMillard(s0));
    if (isMillard(s0)) this.excSelect.set(s0.model.excitation.type);
    if (this.rigidCheck) {
      this.rigidCheck.setVisible(isMillard(s0));
      if (isMillard(s0)) this.rigidCheck.set(s0.model.rigid_tendon);
    }
    this.state.cases.forEach((s, i) => {
      const row = this.caseRows[i];
      if (!row.ctl || this.errorControls.has(row.ctl)) return;
      row.ctl.set(row.def.get(s), { keepNumber });
      const k = this.runs[i].stiffness;
      row.ctl.setExtra(isMillard(s) ? `≈ ${fmt(k)} N/m at F0max (slope of the core's tendon curve)` : '');
    });
  }

  updateTimeCharts() {
    const all = [...this.runs, ...this.pinRuns];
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
          });
          data.push(align.column(ri, values));
        }
      });
      chart.update(series, data, series.map((s) => s.label).join('|'));
    }
  }

  updateCurves() {
    if (!this.flChart) return;
    const s0 = this.state.cases[0];
    const fl = forceLength(this.core, s0);
    const curveSeries = (d, dashes) => d.series.map((sr, i) => ({ label: sr.label, stroke: INK, width: 1.5, dash: dashes[i] }));
    this.flChart.update(curveSeries(fl, [DASH.solid, DASH.dash]), [fl.x, ...fl.series.map((sr) => sr.values)], `${s0.model.type}|fl`);
    const fv = forceVelocity(this.core, s0);
    this.fvChart.spec.yLabel = fv.yLabel;
    this.fvChart.update(curveSeries(fv, [DASH.solid]), [fv.x, ...fv.series.map((sr) => sr.values)], `${s0.model.type}|fv`);
    this.fvChart.setNote(isCourse(s0)
      ? 'Dots: (v/Lo, F_M/F0max). The curve is Hill\'s for full activation at optimal length; the dots lie on the curve scaled to α·fL ≤ 1.'
      : 'Dots: (v/Lo, fV) of each case. OpenSim\'s fV uses lengthening-positive velocity; it is flipped here so shortening is positive, as in the other charts.');
  }

  showSweep(data, done, info) {
    const empty = info.total === 0;
    this.sweepChart.setEmpty(empty);
    if (empty) {
      this.sweepChart.setNote(Number.isFinite(this.runs[0].stiffness)
        ? 'No stiffness could be swept with these settings.'
        : 'A rigid tendon has no stiffness to sweep. Untick “Rigid tendon” (Muscle) to see peak power and work against tendon stiffness.');
      this.sweepChart.card.dataset.done = 'true';
      return;
    }
    const withMass = this.state.cases[0].system.type !== 'isometric';
    const series = [
      { label: 'peak muscle power [W]', stroke: INK, dash: DASH.solid },
      { label: 'peak mass power [W]', stroke: '#E69F00', dash: DASH.dash },
      { label: 'muscle work [J]', stroke: '#56B4E9', dash: DASH.dot, scale: 'y2' },
    ];
    const keep = withMass ? [0, 1, 2] : [0, 2];
    this.sweepChart.update(keep.map((i) => series[i]), [data[0], ...keep.map((i) => data[i + 1])], `sweep|${withMass}`);
    this.sweepChart.setNote(done
      ? `${info.total} runs of the core, log-spaced from ${fmt(data[0][0])} to ${fmt(data[0][data[0].length - 1])} N/m, every other setting as case A. Vertical lines: the cases on screen.${
        info.flagged.length ? ` ${info.flagged.length} runs (the first at K = ${fmt(info.flagged[0])} N/m) were flagged by the core as numerically unstable and are left out: try a smaller Δt or the adaptive integrator.` : ''}`
      : `Computing… ${info.done} of ${info.total} runs`);
    this.sweepChart.card.dataset.done = done ? 'true' : 'false';
  }

  drawStiffnessMarkers(u) {
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    const ratio = window.devicePixelRatio || 1;
    ctx.save();
    ctx.font = `${11 * ratio}px system-ui, sans-serif`;
    for (const run of this.runs) {
      if (!Number.isFinite(run.stiffness)) continue;
      const x = u.valToPos(run.stiffness, 'x', true);
      if (x < left || x > left + width) continue;
      ctx.strokeStyle = run.color;
      ctx.fillStyle = run.color;
      ctx.lineWidth = 1.5 * ratio;
      ctx.setLineDash([4 * ratio, 3 * ratio]);
      ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + height); ctx.stroke();
      ctx.fillText(run.letter, x + 3 * ratio, top + 12 * ratio);
    }
    ctx.restore();
  }

  /** FL/FV overlays: each case's path up to the animation time and its current point. */
  drawOperatingPoints(u, xName, yNameOf) {
    const ctx = u.ctx;
    const { left, top, width, height } = u.bbox;
    const ratio = window.devicePixelRatio || 1;
    const t = this.currentTime();
    ctx.save();
    ctx.beginPath();
    ctx.rect(left, top, width, height);
    ctx.clip();
    for (const run of this.runs) {
      const xs = run.columns[xName];
      const ys = run.columns[yNameOf(run)];
      if (!xs || !ys) continue;
      const [i] = locate(run.columns.time, t);
      ctx.strokeStyle = fade(run.color, 0.5);
      ctx.lineWidth = 1.5 * ratio;
      ctx.beginPath();
      for (let j = 0; j <= i; j += 1) {
        const px = u.valToPos(xs[j], 'x', true);
        const py = u.valToPos(ys[j], 'y', true);
        if (j === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
      }
      ctx.stroke();
      ctx.fillStyle = run.color;
      ctx.strokeStyle = '#ffffff';
      ctx.lineWidth = 2 * ratio;
      ctx.beginPath();
      ctx.arc(u.valToPos(xs[i], 'x', true), u.valToPos(ys[i], 'y', true), 5 * ratio, 0, 2 * Math.PI);
      ctx.fill();
      ctx.stroke();
    }
    ctx.restore();
  }

  // ---- time, cursor and animation ----------------------------------------------------------

  currentTime() {
    return !this.playback.playing && this.hoverTime != null ? this.hoverTime : this.playback.t;
  }

  onChartPointer(inside) {
    this.pointerInChart = inside;
    if (!inside && this.hoverTime != null) {
      this.hoverTime = null;
      this.requestDraw();
    }
  }

  requestDraw() {
    if (!this.viewFrame) this.viewFrame = requestAnimationFrame(() => { this.viewFrame = 0; this.drawFrame(); });
  }

  onChartCursor(u) {
    // uPlot also reports cursor updates after setData and our own setCursor: only a pointer
    // over a chart means the user is hovering
    if (this.settingCursor || !this.pointerInChart) return;
    const idx = u.cursor.idx;
    const t = idx == null ? null : u.data[0][idx];
    if (t === this.hoverTime) return;
    this.hoverTime = t;
    this.requestDraw();
  }

  drawFrame() {
    const t = this.currentTime();
    this.massView.draw(t);
    for (const c of this.curveCharts) c.redraw();
    if (this.hoverTime == null || this.playback.playing) this.setChartsCursor(t);
  }

  setChartsCursor(t) {
    const u = this.timeCharts[0]?.u;
    if (!u || !u.bbox.width) return;
    const ratio = window.devicePixelRatio || 1;
    const left = u.valToPos(t, 'x');
    if (!Number.isFinite(left)) { this.requestDraw(); return; } // scales not ready yet
    this.settingCursor = true;
    try {
      // one chart publishes to the others through uPlot's cursor sync
      u.setCursor({ left: Math.max(0, left), top: u.bbox.height / ratio / 2 }, true, true);
    } finally {
      this.settingCursor = false;
    }
  }

  // ---- URL state, share, export ----------------------------------------------------------

  scheduleHash() {
    if (!this.syncUrl) return;
    clearTimeout(this.hashTimer);
    this.hashTimer = setTimeout(() => {
      const hash = encodeHash(this.state);
      if (hash === location.hash) return;
      this.lastHash = hash;
      history.replaceState(null, '', `${location.pathname}${location.search}${hash}`);
    }, 150);
  }

  shareUrl() {
    const base = location.protocol === 'file:' ? location.href.split('#')[0] : `${location.origin}${location.pathname}${location.search}`;
    return base + encodeHash(this.state);
  }

  async copyLink() {
    const url = this.shareUrl();
    try {
      await navigator.clipboard.writeText(url);
      this.exportStatus.textContent = 'Link copied to the clipboard.';
      this.linkBox.hidden = true;
    } catch {
      // no clipboard (e.g. file://): show the link to copy by hand
      this.linkBox.value = url;
      this.linkBox.hidden = false;
      this.linkBox.select();
      this.exportStatus.textContent = 'Copy the selected link.';
    }
  }

  exportCSV() {
    download(textBlob(toCSV(this.runs), 'text/csv'), 'hillsim-cases.csv');
    this.exportStatus.textContent = 'Saved hillsim-cases.csv.';
  }

  exportResults() {
    download(textBlob(resultsJSON(this.runs, this.core.version()), 'application/json'), 'hillsim-results.json');
    this.exportStatus.textContent = 'Saved hillsim-results.json.';
  }

  exportScenario(i) {
    const letter = CASE_LETTERS[i];
    download(textBlob(scenarioJSON(this.state.cases[i]), 'application/json'), `hillsim-case-${letter}.json`);
    this.exportStatus.textContent = `Saved hillsim-case-${letter}.json (run it with: hillsim run hillsim-case-${letter}.json).`;
  }

  destroy() {
    cancelAnimationFrame(this.frame);
    cancelAnimationFrame(this.viewFrame);
    clearTimeout(this.hashTimer);
    window.removeEventListener('hashchange', this.onHashChange);
    this.sweep?.stop();
    this.playback.destroy();
    for (const c of [...this.timeCharts, ...this.curveCharts, this.sweepChart].filter(Boolean)) c.destroy();
    this.massView.destroy();
    clear(this.root);
    this.root.classList.remove('hs-root', 'hs-compact');
  }
}
