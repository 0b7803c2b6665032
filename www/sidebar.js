// The controls: scenario choice (preset, model, system), the compared cases (case-rows.js),
// the parameter groups and the share group (share.js). Each control turns a user's change
// into a request to the controller (app.js); sync() shows the state in use. Which controls
// show follows the core's schema: a control is shown iff its field exists for case A.

import { h, foldGroup } from './dom.js';
import { fmt } from './format.js';
import { withModel, withSystem, withIntegrator, loadPreset, presetLabel, jointStart, isHinge } from './state.js';
import { allowedRange, badTextMessage } from './messages.js';
import { optionsOf, labelOf } from './labels.js';
import { createSlider, createSelect, createCheckbox } from './controls.js';
import { CaseRows } from './case-rows.js';
import { OsimPanel } from './osim-panel.js';

const GROUPS = ['Activation', 'Load', 'Muscle', 'Numerics'];
const FULL_PAGE_ONLY = ['Muscle', 'Numerics']; // compact embeds leave these out; a phone folds them

export class Sidebar {
  constructor(app, side) {
    this.app = app;
    const { schema, params } = app;
    this.massBySystem = {}; // the last mass used with each load, so switching back restores it
    this.lastGravity = null;
    // on a phone the controls come first: fold the less used groups so the page stays short
    const narrow = typeof matchMedia === 'function' && matchMedia('(max-width: 900px)').matches;

    const scen = foldGroup(side, 'Scenario', 'hs-scenario', true, 'scenario');
    this.presetSelect = createSelect('Preset', [...optionsOf('preset', schema.presetNames), { value: '', label: 'Custom (edited)' }], (name) => {
      if (name) app.loadPreset(name);
    });
    this.modelSelect = createSelect('Model', optionsOf('model', schema.names('model')), (type) => app.request({
      control: this.modelSelect, resetsControls: true,
      apply: (cases) => cases.map((s) => withModel(app.core, schema, params, s, type)),
      after: () => { app.state.preset = ''; },
    }));
    this.systemSelect = createSelect('System', optionsOf('system', schema.names('system')), (type) => this.switchSystem(type));
    scen.append(this.presetSelect.el, this.modelSelect.el, this.systemSelect.el);

    this.cases = new CaseRows(app, this, foldGroup(side, 'Compare', 'hs-compare', true, 'compare'));
    // exports and the link right under the cases: in view without scrolling the controls
    app.share.build(foldGroup(side, 'Share and export', 'hs-share', !narrow, 'share'));
    // (full page only: a course embed keeps to its cases)
    this.osim = app.compact ? null : new OsimPanel(app, foldGroup(side, 'Real muscles (OpenSim)', 'hs-osim-group', !narrow, 'osim'));

    const groups = {};
    for (const name of GROUPS) {
      if (app.compact && FULL_PAGE_ONLY.includes(name)) continue;
      const panel = name.toLowerCase();
      groups[name] = foldGroup(side, name, `hs-group-${panel}`, !(narrow && FULL_PAGE_ONLY.includes(name)), panel);
    }
    const shared = (control, edit) => app.request({ control, apply: (cases) => { cases.forEach(edit); return cases; } });
    this.excSelect = createSelect('Excitation pattern', optionsOf('excitation', schema.names('excitation')),
      (type) => shared(this.excSelect, (s) => params.setExcitationType(s, type)));
    this.courseActivationNote = h('p', { class: 'hs-note', text: 'The course model is fully excited at t = 0: α(t) = 1 − exp(−t/τ).' });
    groups.Activation.append(this.courseActivationNote, this.excSelect.el);
    this.gravityCheck = createCheckbox('Gravity on', (on) => shared(app.bannerTarget, (s) => {
      s.system.gravity = on ? this.lastGravity ?? schema.field(s, 'system.gravity').default : 0;
    }));
    this.isometricNote = h('p', { class: 'hs-note', text: 'Isometric: both ends of the musculotendon are fixed, so there is no load to move.' });
    groups.Load.append(this.isometricNote, this.gravityCheck.el);
    this.sliders = [];
    for (const def of params.shared) {
      if (!groups[def.group]) continue;
      const ctl = createSlider(def, (v) => shared(ctl, (s) => def.set(s, v)), this.textHandlers(() => ctl, def));
      this.sliders.push({ def, ctl });
      groups[def.group].append(ctl.el);
    }
    if (groups.Muscle) {
      this.rigidCheck = createCheckbox('Rigid tendon', (on) => shared(app.bannerTarget, (s) => { s.model.rigid_tendon = on; }));
      groups.Muscle.append(this.rigidCheck.el);
    }
    if (groups.Numerics) {
      this.integratorSelect = createSelect('Integrator', optionsOf('integrator', schema.names('integrator')), (method) => app.request({
        control: this.integratorSelect, apply: (cases) => cases.map((s) => withIntegrator(schema, s, method)),
      }));
      groups.Numerics.prepend(this.integratorSelect.el);
    }
    this.applyLocks();
  }

  /** The instructor's locks: the controls stay visible, showing their value, but cannot be changed. */
  applyLocks() {
    const { locks } = this.app.classroom;
    if (!locks.any) return;
    for (const { def, ctl } of this.sliders) if (locks.def(def)) ctl.setLocked(true);
    for (const [name, ctl] of [['preset', this.presetSelect], ['model', this.modelSelect], ['system', this.systemSelect]]) {
      if (locks.choice(name)) ctl.setLocked(true);
    }
    if (this.integratorSelect && locks.path('integrator.method')) this.integratorSelect.setLocked(true);
    if (this.rigidCheck && locks.path('model.rigid_tendon')) this.rigidCheck.setLocked(true);
    if (locks.path('system.gravity')) this.gravityCheck.setLocked(true);
  }

  /** What a slider does with typed text that is not a number, and with a revert (Escape, empty box). */
  textHandlers(getControl, def, caseIndex = 0) {
    const { app } = this;
    return {
      onBadText: (problem, text) => {
        const s = app.state.cases[caseIndex] ?? app.state.cases[0];
        const ctl = getControl();
        ctl.setError(badTextMessage(def, text, problem, allowedRange(def, app.schema.field(s, def.field(s)))));
        app.errorControls.add(ctl);
      },
      onRevert: () => app.errorControls.delete(getControl()),
    };
  }

  clearHints() {
    for (const { ctl } of this.sliders) ctl.setHint(null);
  }

  /** A new state (a preset, a link): every load starts again from its preset's mass. */
  forgetMasses() {
    this.massBySystem = {};
  }

  /**
   * Switch every case to another load. Each load keeps its own mass: one never used yet starts
   * with its preset's mass, which the muscle can lift (the horizontal track's 5 kg is too heavy
   * to hang from the course muscle), and a note under the mass says so.
   */
  switchSystem(type) {
    const { app } = this;
    const s0 = app.state.cases[0];
    if (type === 'hinge' && !isHinge(s0)) {
      // the joint's geometry is made for its muscle: start from the model's joint preset
      let start = null;
      app.request({
        control: this.systemSelect, resetsControls: true,
        apply: () => { start = jointStart(app.core, app.schema, s0.model.type); return start.cases; },
        after: () => { app.state.preset = start.name; this.forgetMasses(); },
      });
      return;
    }
    if (s0.system.mass != null) this.massBySystem[s0.system.type] = s0.system.mass;
    const remembered = this.massBySystem[type];
    const preset = loadPreset(app.schema, type, s0.model.type);
    const mass = remembered ?? preset?.scenario.system.mass;
    const left = s0.system.mass != null ? ` The ${labelOf('system', s0.system.type).toLowerCase()} keeps its ${fmt(s0.system.mass)} kg.` : '';
    app.request({
      control: this.systemSelect, resetsControls: true,
      apply: (cases) => cases.map((s) => withSystem(app.schema, s, type, mass)),
      after: () => {
        app.state.preset = '';
        if (remembered == null && mass != null) {
          this.sliders.find((x) => x.def.id === 'mass')?.ctl.setHint(`${fmt(mass)} kg, as in the preset “${presetLabel(preset.name)}”.${left}`);
        }
      },
    });
  }

  /** Show case A's settings; `keepNumber`: a box being typed in keeps its text. */
  sync({ keepNumber }) {
    const { app } = this;
    const { schema, params } = app;
    const s0 = app.state.cases[0];
    this.presetSelect.set(app.state.preset || '');
    this.modelSelect.set(s0.model.type);
    this.systemSelect.set(s0.system.type);
    this.integratorSelect?.set(s0.integrator.method);
    for (const { def, ctl } of this.sliders) {
      const visible = def.applies(s0);
      ctl.setVisible(visible);
      if (visible && !app.errorControls.has(ctl)) ctl.set(def.get(s0), { keepNumber });
    }
    const gravity = params.byId.gravity.applies(s0);
    this.gravityCheck.setVisible(gravity);
    if (gravity) {
      const g = s0.system.gravity;
      if (g > 0) this.lastGravity = g;
      this.gravityCheck.set(g > 0);
      this.sliders.find((x) => x.def.id === 'gravity')?.ctl.setDisabled(!(g > 0)); // (a lock keeps it disabled)
    }
    this.isometricNote.hidden = ['mass', 'load_mass'].some((id) => params.byId[id].applies(s0));
    const excitation = schema.has(s0, 'model.excitation.type');
    this.courseActivationNote.hidden = excitation;
    this.excSelect.setVisible(excitation);
    if (excitation) this.excSelect.set(s0.model.excitation.type);
    if (this.rigidCheck) {
      const rigid = schema.has(s0, 'model.rigid_tendon');
      this.rigidCheck.setVisible(rigid);
      if (rigid) this.rigidCheck.set(s0.model.rigid_tendon);
    }
    this.cases.sync({ keepNumber });
    this.osim?.sync();
  }

  destroy() {
    this.osim?.destroy();
  }
}
