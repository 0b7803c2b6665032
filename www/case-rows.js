// The compared cases: one row per case with its colour and its own stiffness control (the
// one the case's model has, see params.js), Add case, Remove, Pin and Clear pins.

import { h, clear } from './dom.js';
import { fmt } from './format.js';
import { clone } from './scenario.js';
import { MAX_CASES, CASE_LETTERS, withStiffness } from './state.js';
import { createSlider } from './controls.js';
import { CASE_COLORS } from './charts.js';

const EXTRA_STIFFNESS = [2000, 50000]; // stiffness of added cases C and D [N/m]

export class CaseRows {
  constructor(app, sidebar, parent) {
    this.app = app;
    this.sidebar = sidebar;
    this.box = h('div', { class: 'hs-cases' });
    this.rows = [];
    this.layout = '';
    this.addButton = h('button', { type: 'button', class: 'hs-btn', text: 'Add case', on: { click: () => this.addCase() } });
    this.pinButton = h('button', { type: 'button', class: 'hs-btn', text: 'Pin', attrs: { title: 'Keep the current runs as faint ghost traces' }, on: { click: () => app.pin() } });
    this.unpinButton = h('button', { type: 'button', class: 'hs-btn', text: 'Clear pins', on: { click: () => app.unpin() } });
    parent.append(this.box, h('div', { class: 'hs-btn-row' }, this.addButton, this.pinButton, this.unpinButton));
  }

  /** Rebuild the rows when the cases, their stiffness controls or a tendon's rigidity change. */
  rebuild() {
    const { app } = this;
    const cases = app.state.cases;
    const defs = cases.map((s, i) => {
      const def = app.params.caseParam(s);
      return def && Number.isFinite(app.runs[i].stiffness) ? def : null; // a rigid tendon has no stiffness to set
    });
    const key = defs.map((d) => d?.id ?? 'rigid').join('|');
    if (key === this.layout) return;
    this.layout = key;
    for (const row of this.rows) app.errorControls.delete(row.ctl);
    clear(this.box);
    this.rows = cases.map((s, i) => {
      const letter = CASE_LETTERS[i];
      const remove = cases.length > 1
        ? h('button', { type: 'button', class: 'hs-btn hs-btn-small', text: 'Remove', attrs: { 'aria-label': `Remove case ${letter}` }, on: { click: () => this.removeCase(i) } })
        : null;
      const head = h('div', { class: 'hs-case-head' },
        h('span', { class: 'hs-swatch', style: { background: CASE_COLORS[i] } }), h('strong', { text: `Case ${letter}` }), remove);
      let ctl = null;
      if (defs[i]) {
        const def = { ...defs[i], context: `case ${letter}` };
        ctl = createSlider(def, (v) => app.request({ control: ctl, caseIndex: i, apply: (all) => { def.set(all[i], v); return all; } }),
          this.sidebar.textHandlers(() => ctl, def, i));
      }
      this.box.append(h('div', { class: 'hs-case', dataset: { case: letter }, style: { borderLeftColor: CASE_COLORS[i] } },
        head, ctl ? ctl.el : h('p', { class: 'hs-note', text: 'Rigid tendon: no stiffness to set.' })));
      return { ctl, def: defs[i] };
    });
    this.addButton.disabled = cases.length >= MAX_CASES;
    app.share.setCaseCount(cases.length);
  }

  sync({ keepNumber }) {
    const { app } = this;
    this.rebuild();
    app.state.cases.forEach((s, i) => {
      const { ctl, def } = this.rows[i];
      if (!ctl || app.errorControls.has(ctl)) return;
      ctl.set(def.get(s), { keepNumber });
      ctl.setExtra(def.showsStiffness ? `≈ ${fmt(app.runs[i].stiffness)} N/m at F0max (slope of the core's tendon curve)` : '');
    });
    this.pinButton.disabled = false;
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
        return [...cases, withStiffness(app.core, app.schema, s, EXTRA_STIFFNESS[cases.length - 2] ?? EXTRA_STIFFNESS[0])];
      },
    });
  }

  removeCase(i) {
    this.app.request({ control: this.app.bannerTarget, caseIndex: i, apply: (cases) => cases.filter((_, j) => j !== i) });
  }
}
