// The controller: owns the page state (the cases and pins), turns changes into runs of the
// wasm core — coalesced to one re-simulation per animation frame — and hands the runs to the
// parts that show them. The parts, each in its own module: sidebar.js and case-rows.js (the
// controls), views.js (animation, charts, results, answer, algorithm) with timeline.js (time,
// cursor, playback) and overlays.js (what is drawn on the charts), share.js (the URL hash,
// links and downloads). hillsim-app.js's mount() is the public surface over this class.

import { h, clear } from './dom.js';
import { clone } from './scenario.js';
import { schemaOf } from './schema.js';
import { bindParams } from './params.js';
import { runProblem, UNSTABLE } from './validity.js';
import { DEFAULT_PRESET, CASE_LETTERS, defaultState, presetCases, withIntegrator, ADAPTIVE, decodeHash, replaceCase, unknownPresetMessage } from './state.js';
import { messageForControl } from './messages.js';
import { makeRun } from './runs.js';
import { keepDrawn } from './decimate.js';
import { DEFAULT_SPEED } from './playback.js';
import { Sidebar } from './sidebar.js';
import { Views } from './views.js';
import { Share } from './share.js';
import { readClassroom } from './classroom.js';
import { HeavyRuns, INTERACTIVE_MS } from './heavy-runs.js';

const MAX_MEASURES = 200;


export class App {
  constructor(root, core, options = {}) {
    this.root = root;
    this.core = core;
    this.schema = schemaOf(core);
    this.params = bindParams(this.schema);
    this.compact = Boolean(options.compact);
    this.wasm = options.wasm; // what the core was loaded from: the experiments' worker loads it too
    this.pending = [];
    this.frame = 0;
    this.errorControls = new Set(); // controls showing a message about a value not in use
    this.listeners = new Map();
    this.share = new Share(this, Boolean(options.syncUrl));

    // the instructor's hide / lock / answer (unknown names are said in the banner)
    this.classroom = readClassroom(options, this.schema, this.params);
    const { state, banner, preset } = this.initialState(options);
    this.state = state;
    this.buildDom();
    this.heavy = new HeavyRuns(this, this.banner, this.wasm);
    this.applyHidden();
    this.installState(this.state, [banner, ...this.classroom.problems].filter(Boolean).join(' '), preset);
    this.render({ sweep: true });
    this.share.listen();
    performance.mark('hillsim:ready');
  }

  /** The state of a `#s=` hash or a `preset` option, and a banner about either one's problem. */
  initialState(options) {
    let banner = '';
    let state = null;
    if (options.hash) {
      const decoded = decodeHash(this.core, this.schema, options.hash);
      if (decoded.error) banner = decoded.error;
      state = decoded.state;
    }
    const known = this.schema.hasPreset(options.preset);
    const preset = known ? options.preset : DEFAULT_PRESET;
    if (options.preset && !known) {
      // a mistyped ?preset= must not pass for the default one
      banner = [unknownPresetMessage(this.schema, options.preset, state ? '' : preset), banner].filter(Boolean).join(' ');
    }
    return { state: state ?? defaultState(this.core, this.schema, preset), banner, preset };
  }

  buildDom() {
    const root = this.root;
    root.classList.add('hs-root');
    root.classList.toggle('hs-compact', this.compact);
    clear(root);
    this.banner = h('div', { class: 'hs-banner', attrs: { role: 'alert' } });
    this.banner.hidden = true;
    /** where a change that has no control of its own reports its error */
    this.bannerTarget = { setError: (m) => this.showBanner(m) };
    const header = this.compact ? null : h('header', { class: 'hs-header' },
      h('h1', { class: 'hs-title' }, 'hillsim ', h('span', { class: 'hs-subtitle', text: 'Hill-type muscle simulator' })),
      h('p', { class: 'hs-version', text: `core version ${this.core.version()}` }),
      h('p', { class: 'hs-lede', text: 'How does a springy tendon change the power a muscle can deliver? Every number here is computed in your browser by the hillsim core (Rust, as WebAssembly).' }));
    const side = h('aside', { class: 'hs-side', attrs: { 'aria-label': 'Controls' } });
    // the page's own main landmark (and title) when it is the page, not a part of a host's
    const own = root.parentElement === document.body;
    const main = h('div', { class: 'hs-main', attrs: { role: own ? 'main' : 'region', 'aria-label': own ? null : 'hillsim: simulation' } });
    const heading = this.compact && own ? h('h1', { class: 'hs-sr', text: 'hillsim: Hill-type muscle simulator' }) : null;
    // skip links: past the controls to the playback and the charts
    const skip = (text, target) => h('a', { href: '#', class: 'hs-skip', text, on: { click: (e) => { e.preventDefault(); target()?.focus(); } } });
    const skips = h('nav', { class: 'hs-skips', attrs: { 'aria-label': 'Skip links' } },
      skip('Skip to playback', () => this.views.playback.button),
      skip('Skip to the charts', () => this.views.chartsHeading()));
    if (heading) main.append(heading);
    root.append(...[skips, header, this.banner, h('div', { class: 'hs-layout' }, side, main)].filter(Boolean));
    this.sidebar = new Sidebar(this, side);
    this.views = new Views(this, main);
  }

  /** Hide the panels the instructor named (data-panel). */
  applyHidden() {
    for (const el of this.root.querySelectorAll('[data-panel]')) {
      if (this.classroom.hidden.has(el.dataset.panel)) el.hidden = true;
    }
    // no control group left: the charts take the whole width
    const side = this.root.querySelector('.hs-side');
    const none = side && [...side.querySelectorAll('[data-panel]')].every((el) => el.hidden);
    if (none) side.hidden = true;
    this.root.querySelector('.hs-layout')?.classList.toggle('hs-no-side', Boolean(none));
  }

  /** Whether a panel is shown (not hidden by the instructor, and built: compact pages leave some out). */
  shows(panel) {
    return !this.classroom.hidden.has(panel) && Boolean(this.root.querySelector(`[data-panel="${panel}"]`));
  }

  /** Load a preset's cases (the Start strip's steps, the Preset menu). */
  loadPreset(name) {
    this.request({
      control: this.sidebar.presetSelect, resetsControls: true, apply: () => presetCases(this.core, this.schema, name),
      after: () => { this.state.preset = name; this.sidebar.forgetMasses(); },
    });
  }

  /** Simulate a state's cases and pins; fall back to the defaults if the core refuses them. */
  installState(state, banner = '', preset = DEFAULT_PRESET) {
    // a heavy state (a link, a hash) never runs here: the defaults first, then the state as a
    // request (to the worker, or held at the budget message)
    const heavy = (cases) => this.heavy.costs(cases).reduce((a, c) => a + c.ms, 0) > INTERACTIVE_MS;
    if (heavy(state.cases)) {
      // (a preset heavy itself, e.g. Huxley's with its 200 bins, shows the default preset first)
      const first = defaultState(this.core, this.schema, preset);
      this.installState(heavy(first.cases) ? defaultState(this.core, this.schema, DEFAULT_PRESET) : first, banner, DEFAULT_PRESET);
      const pins = state.pins;
      this.request({ control: this.bannerTarget, resetsControls: true, apply: () => state.cases,
        after: () => { this.state.ui = state.ui ?? this.state.ui; this.state.preset = state.preset ?? ''; this.state.pins = []; this.pinRuns = []; if (pins?.length) this.showBanner('The pinned runs of the link were left out: its cases run in the background.'); } });
      return;
    }
    try {
      this.runs = this.simulateCases(state.cases);
      this.state = state;
    } catch (e) {
      banner = `${banner ? banner + ' ' : ''}The saved state could not be run: ${e.message}. Showing the defaults.`;
      this.state = defaultState(this.core, this.schema, preset);
      this.runs = this.simulateCases(this.state.cases);
    }
    this.state.cases = this.runs.map((r) => r.requested ?? r.scenario);
    this.clearControlErrors();
    this.sidebar.forgetMasses();
    try {
      this.pinRuns = this.state.pins.map((s, i) => this.runOf(this.core.simulate(s), i, true));
    } catch {
      this.state.pins = [];
      this.pinRuns = [];
    }
    this.views.setSpeed(this.state.ui.speed ?? DEFAULT_SPEED);
    this.showBanner(banner);
  }

  /** Show the state of a `#s=` hash (the URL's, when it changes). */
  loadHash(hash) {
    const decoded = decodeHash(this.core, this.schema, hash);
    if (decoded.error || !decoded.state) {
      this.showBanner(decoded.error || '');
      return;
    }
    this.installState(decoded.state);
    this.render({ sweep: true, resetControls: true });
    this.emit('run', this.runEvent());
  }

  // ---- runs ------------------------------------------------------------------------------

  runOf(result, i, ghost) {
    return makeRun(this.core, this.params, result, i, ghost);
  }

  simulateCases(cases) {
    return cases.map((s, i) => {
      try {
        return this.simulateStable(s, i);
      } catch (e) {
        e.caseIndex = i;
        throw e;
      }
    });
  }

  /**
   * A case's run. One the core flags as unstable under a fixed-step integrator is run again with
   * the adaptive one, and the run says so (run.fallback; the case rows, results and legends show
   * it); the state keeps the user's integrator (run.requested), so a softer tendon goes back to it.
   */
  simulateStable(s, i) {
    const result = this.core.simulate(s);
    if (s.integrator.method === ADAPTIVE || runProblem(result.summary)?.kind !== UNSTABLE || !this.schema.variants.integrator.has(ADAPTIVE)) {
      return this.runOf(result, i, false);
    }
    const run = this.runOf(this.core.simulate(withIntegrator(this.schema, s, ADAPTIVE)), i, false);
    run.requested = s;
    run.fallback = { from: s.integrator, warning: runProblem(result.summary).warning };
    return run;
  }

  /**
   * Queue a change; all changes of one frame are applied together and simulated once. A change
   * is { apply(cases) → cases, control (where its error is shown), caseIndex (the one case it
   * edits), resetsControls, after() on success (before the runs are shown), failed(error) }.
   */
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
    // a newer request supersedes the heavy one running: built on its cases, keeping its callbacks
    const superseded = this.heavy.supersede();
    let cases = clone(superseded?.cases ?? this.state.cases);
    let runs = null;
    let error = null;
    try {
      for (const c of changes) cases = c.apply(cases) ?? cases;
      if (superseded) changes.unshift(...superseded.changes);
      // heavy cases go to a worker, or wait for the user's choice over budget
      if (this.heavy.take(cases, changes)) return;
      runs = this.simulateCases(cases);
    } catch (e) {
      error = e;
    }
    if (error) this.showError(error, changes, cases);
    else this.accept(changes, runs);
    performance.mark('hillsim:update-end');
    performance.measure('hillsim:update', 'hillsim:update-start', 'hillsim:update-end');
    if (performance.getEntriesByName('hillsim:update').length > MAX_MEASURES) {
      performance.clearMeasures('hillsim:update');
    }
  }

  /** Run `cases` here and now (a heavy request where there are no workers). */
  runNow(cases, changes) {
    let runs;
    try {
      runs = this.simulateCases(cases);
    } catch (e) {
      this.showError(e, changes, cases);
      return;
    }
    this.accept(changes, runs);
  }

  /** The user chose to run an over-budget request (in the background). */
  runAnyway(cases, changes) {
    this.heavy.supersede();
    this.heavy.take(cases, changes, true);
  }

  /** A worker's result as simulateStable's run (`unstable`: the fixed step's summary, run again adaptively). */
  runFromWorker(s, result, unstable, i) {
    const run = this.runOf(result, i, false);
    keepDrawn(run, result.drawn);
    if (unstable) {
      run.requested = s;
      run.fallback = { from: s.integrator, warning: runProblem(unstable).warning };
    }
    return run;
  }

  adaptiveOf(s) {
    return withIntegrator(this.schema, s, ADAPTIVE);
  }

  /** A cancelled or held request: the runs on screen stay, and every box shows the value in use. */
  cancelled(changes) {
    for (const c of changes) c.failed?.(Object.assign(new Error('The run was cancelled.'), { kind: 'cancelled' }));
    this.render({ sweep: false, resetControls: true });
  }

  overBudget(changes, text) {
    const source = changes[changes.length - 1];
    if (source?.control && source.control !== this.bannerTarget) {
      source.control.setError('Not run: over the page\'s budget (see the message above).');
      this.errorControls.add(source.control);
    }
    for (const c of changes) c.failed?.(Object.assign(new Error(text), { kind: 'over_budget' }));
  }

  /** Keep the last valid run on screen; say what is wrong next to the control, in its units. */
  showError(error, changes, cases) {
    const source = changes[changes.length - 1];
    const target = source.control ?? this.bannerTarget;
    const prefix = cases.length > 1 && error.caseIndex > 0 && source.caseIndex == null ? `Case ${CASE_LETTERS[error.caseIndex]}: ` : '';
    const def = source.control?.def;
    const failed = cases[error.caseIndex ?? source.caseIndex ?? 0] ?? cases[0];
    const message = def && failed ? messageForControl(def, error, this.schema.field(failed, def.field(failed))) : error.message;
    target.setError(prefix + message);
    if (source.control) this.errorControls.add(source.control);
    for (const c of changes) c.failed?.(error);
    this.emit('error', error);
  }

  accept(changes, runs) {
    const resetControls = changes.some((c) => c.resetsControls);
    if (resetControls) this.clearControlErrors();
    for (const c of changes) {
      if (c.control) { c.control.setError(null); this.errorControls.delete(c.control); }
    }
    this.bannerTarget.setError(null);
    this.forgetStalePins(runs[0].scenario);
    this.runs = runs;
    this.state.cases = runs.map((r) => r.requested ?? r.scenario);
    // any edit makes the state the user's own: a preset's change names its preset again in after()
    this.state.preset = '';
    for (const c of changes) c.after?.();
    this.render({ sweep: changes.some((c) => c.caseIndex == null), resetControls });
    this.emit('run', this.runEvent());
  }

  /** A preset, model or system switch replaces the values: no message about old text may stay. */
  clearControlErrors() {
    for (const ctl of this.errorControls) ctl.setError(null);
    this.errorControls.clear();
    this.sidebar?.clearHints();
  }

  showBanner(message) {
    this.banner.textContent = message || '';
    this.banner.hidden = !message;
  }

  pin() {
    this.state.pins = this.runs.map((r) => clone(r.scenario)); // what ran (the adaptive fallback's too)
    this.pinRuns = this.runs.map((r, i) => this.runOf(r.result, i, true));
    this.render({ sweep: false });
  }

  /** Pins of another model or system than the cases' would be compared as if alike: clear them, and say so. */
  forgetStalePins(s0) {
    const p = this.state.pins[0];
    if (!p || (p.model.type === s0.model.type && p.system.type === s0.system.type)) return;
    this.state.pins = [];
    this.pinRuns = [];
    this.sidebar.cases.setPinNote('The pinned runs were cleared: they were of another model or system.');
  }

  unpin() {
    this.state.pins = [];
    this.pinRuns = [];
    this.render({ sweep: false });
  }

  /** Show the runs. `resetControls`: every box shows the value in use, even the one being typed in. */
  render({ sweep, resetControls = false }) {
    this.sidebar.sync({ keepNumber: !resetControls });
    this.views.show(this.runs, this.pinRuns, { sweep });
    this.share.scheduleHash();
  }

  // ---- the surface mount() hands out -----------------------------------------------------

  on(event, handler) {
    if (!this.listeners.has(event)) this.listeners.set(event, new Set());
    this.listeners.get(event).add(handler);
    return () => this.listeners.get(event)?.delete(handler);
  }

  emit(event, detail) {
    for (const handler of this.listeners.get(event) ?? []) {
      try {
        handler(detail);
      } catch (e) {
        console.error(e); // a host's handler must not break the page
      }
    }
  }

  runEvent() {
    return { cases: clone(this.state.cases), summaries: this.runs.map((r) => clone(r.summary)) };
  }

  getScenario(caseIndex = 0) {
    const s = this.state.cases[caseIndex];
    if (!s) throw new RangeError(`There is no case ${caseIndex}: the page has ${this.state.cases.length} cases.`);
    return clone(s);
  }

  /** Replace case `caseIndex` by `scenario`, as one change; resolves once it has run, rejects with the core's error. */
  setScenario(caseIndex, scenario) {
    return new Promise((resolve, reject) => this.request({
      control: this.bannerTarget,
      resetsControls: true,
      apply: (cases) => replaceCase(this.core, this.schema, cases, caseIndex, scenario),
      after: () => { this.state.preset = ''; resolve(); },
      failed: reject,
    }));
  }

  destroy() {
    cancelAnimationFrame(this.frame);
    this.heavy.destroy();
    this.share.destroy();
    this.sidebar.destroy();
    this.views.destroy();
    this.listeners.clear();
    clear(this.root);
    this.root.classList.remove('hs-root', 'hs-compact');
  }
}
