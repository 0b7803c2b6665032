// The compared cases: one row per case with its colour, its own stiffness control (the one
// the case's model has, see params.js) and, on a joint, its insertion distance (the moment
// arm); Add case, Remove, Pin and Clear pins.

import { h, clear } from './dom.js';
import { fmt } from './format.js';
import { clone } from './scenario.js';
import { MAX_CASES, CASE_LETTERS, ARM_FACTORS, withStiffness, withInsertion, isHinge, STRAIN_FIELD, EXTRA_STRAIN, PHYSIOLOGICAL_STRAIN } from './state.js';
import { createSlider } from './controls.js';
import { CASE_COLORS } from './charts.js';

// stiffness of added cases C and D [N/m]: between the assignment's two, where forward Euler at the
// course's 1 ms step is stable (above ~20000 N/m it is not, and the case would run adaptively)
const EXTRA_STIFFNESS = [2000, 1000];

/** The note of a case that runs with the adaptive integrator because its fixed step was unstable, or ''. */
export function fallbackText(run) {
  const f = run.fallback;
  if (!f) return '';
  const method = f.from.method === 'euler' ? 'Forward Euler' : 'Runge–Kutta 4';
  return `${method} with Δt = ${fmt(f.from.dt)} s is unstable at this stiffness (the core flags it), so this case runs with the adaptive Dormand–Prince integrator instead; a softer tendon or a smaller Δt brings back ${method === 'Forward Euler' ? 'forward Euler' : method}.`;
}

/** A Millard tendon's strain in words: its stiffness, and where it lies against a physiological tendon. */
function strainText(e, k) {
  const [lo, hi] = PHYSIOLOGICAL_STRAIN;
  const where = e < lo ? `stiffer than a physiological tendon (ε0 ≈ ${lo}–${hi})`
    : e > hi ? `more compliant than a physiological tendon (ε0 ≈ ${lo}–${hi})` : `within the physiological ${lo}–${hi}`;
  return `The tendon stretches ${fmt(100 * e, 3)} % at F0max (≈ ${fmt(k)} N/m there); ${where}.`;
}

export class CaseRows {
  constructor(app, sidebar, parent) {
    this.app = app;
    this.sidebar = sidebar;
    this.box = h('div', { class: 'hs-cases' });
    this.rows = [];
    this.layout = '';
    this.addButton = h('button', { type: 'button', class: 'hs-btn', text: 'Add case', on: { click: () => this.addCase() } });
    this.pinButton = h('button', { type: 'button', class: 'hs-btn', text: 'Pin', attrs: { title: 'Keep the current runs as faint traces, labelled with their settings' }, on: { click: () => app.pin() } });
    this.unpinButton = h('button', { type: 'button', class: 'hs-btn', text: 'Clear pins', on: { click: () => app.unpin() } });
    this.strainNote = h('p', { class: 'hs-note', text: `ε0: the tendon's strain at F0max, as Millard's model and OpenSim give its stiffness (physiological tendons: about ${PHYSIOLOGICAL_STRAIN[0] * 100}–${PHYSIOLOGICAL_STRAIN[1] * 100} %). Case A starts at OpenSim's default, ε0 = 0.049: the tendon hillsim's Millard model is checked against OpenSim 4.6 with, and matches to 2·10⁻⁸ N.` });
    this.strainNote.hidden = true;
    this.pinNote = h('p', { class: 'hs-note', attrs: { role: 'status' } });
    this.pinNote.hidden = true;
    parent.append(this.box, h('div', { class: 'hs-btn-row' }, this.addButton, this.pinButton, this.unpinButton), this.pinNote, this.strainNote);
  }

  /** Rebuild the rows when the cases, their controls or a tendon's rigidity change. */
  rebuild() {
    const { app } = this;
    const cases = app.state.cases;
    const defs = cases.map((s, i) => {
      const def = app.params.caseParam(s);
      return def && Number.isFinite(app.runs[i].stiffness) ? def : null; // a rigid tendon has no stiffness to set
    });
    const extras = cases.map((s) => app.params.caseExtrasOf(s));
    const key = defs.map((d, i) => [d?.id ?? 'rigid', ...extras[i].map((e) => e.id)].join('+')).join('|');
    if (key === this.layout) return;
    this.layout = key;
    for (const row of this.rows) for (const { ctl } of row.controls) app.errorControls.delete(ctl);
    clear(this.box);
    this.rows = cases.map((s, i) => {
      const letter = CASE_LETTERS[i];
      const remove = cases.length > 1 && !this.fixed()
        ? h('button', { type: 'button', class: 'hs-btn hs-btn-small', text: 'Remove', attrs: { 'aria-label': `Remove case ${letter}` }, on: { click: () => this.removeCase(i) } })
        : null;
      const head = h('div', { class: 'hs-case-head' },
        h('span', { class: 'hs-swatch', style: { background: CASE_COLORS[i] } }), h('strong', { text: `Case ${letter}` }), remove);
      const control = (base) => {
        const def = { ...base, context: `case ${letter}` };
        const ctl = createSlider(def, (v) => app.request({ control: ctl, caseIndex: i, apply: (all) => { def.set(all[i], v); return all; } }),
          this.sidebar.textHandlers(() => ctl, def, i));
        return { ctl, def };
      };
      const controls = [defs[i], ...extras[i]].filter(Boolean).map(control);
      for (const c of controls) if (app.classroom.locks.def(c.def)) c.ctl.setLocked(true);
      const rigid = defs[i] ? null : h('p', { class: 'hs-note', text: 'Rigid tendon: no stiffness to set.' });
      const fallback = h('p', { class: 'hs-note hs-fallback', attrs: { role: 'status' } });
      fallback.hidden = true;
      this.box.append(h('div', { class: 'hs-case', dataset: { case: letter }, style: { borderLeftColor: CASE_COLORS[i] } },
        head, rigid, controls.map((c) => c.ctl.el), fallback));
      return { controls, fallback };
    });
    this.addButton.disabled = cases.length >= MAX_CASES || this.fixed();
    app.share.setCaseCount(cases.length);
  }

  setPinNote(text) {
    this.pinNote.textContent = text || '';
    this.pinNote.hidden = !text;
  }

  /** The cases are fixed: the instructor locked them, or the stiffness a new case would change. */
  fixed() {
    const { locks } = this.app.classroom;
    return locks.choice('cases') || this.app.params.perCase.some((d) => locks.def(d) && d.applies(this.app.state.cases[0]));
  }

  sync({ keepNumber }) {
    const { app } = this;
    this.rebuild();
    app.state.cases.forEach((s, i) => {
      for (const { ctl, def } of this.rows[i].controls) {
        if (app.errorControls.has(ctl)) continue;
        ctl.set(def.get(s), { keepNumber });
        if (def.showsStiffness) ctl.setExtra(strainText(def.get(s), app.runs[i].stiffness));
        else if (def.id === 'insertion') ctl.setExtra(`moment arm ${fmt(app.runs[i].derived.initialMomentArm * 100)} cm at the start, up to ${fmt(app.runs[i].derived.peakMomentArm * 100)} cm`);
      }
      const note = this.rows[i].fallback;
      note.textContent = fallbackText(app.runs[i]);
      note.hidden = !note.textContent;
    });
    this.strainNote.hidden = !app.schema.has(app.state.cases[0], STRAIN_FIELD) || Boolean(app.state.cases[0].model.rigid_tendon);
    this.pinButton.disabled = false;
    if (app.pinRuns.length) this.setPinNote(null);
    this.unpinButton.disabled = !app.pinRuns.length;
  }

  addCase() {
    const { app } = this;
    if (app.state.cases.length >= MAX_CASES) return;
    app.request({
      control: app.bannerTarget,
      caseIndex: app.state.cases.length,
      apply: (cases) => {
        const s = clone(cases[cases.length - 1]);
        s.name = s.name.replace(/case [A-D]$/, `case ${CASE_LETTERS[cases.length]}`);
        // a joint's added case takes another moment arm, any other load another stiffness
        let next;
        if (isHinge(s)) next = withInsertion(app.core, s, cases[0].system.insertion[0] * ARM_FACTORS[cases.length]);
        else if (app.schema.has(s, STRAIN_FIELD)) {
          s.model.tendon_strain_at_one_norm_force = EXTRA_STRAIN[cases.length - 2] ?? EXTRA_STRAIN[0];
          next = app.core.validateScenario(s);
        } else next = withStiffness(app.core, app.schema, s, EXTRA_STIFFNESS[cases.length - 2] ?? EXTRA_STIFFNESS[0]);
        return [...cases, next];
      },
    });
  }

  removeCase(i) {
    this.app.request({ control: this.app.bannerTarget, caseIndex: i, apply: (cases) => cases.filter((_, j) => j !== i) });
  }
}
