// Real muscles from OpenSim model files: six built-in gait2392 muscles (real-muscles.js) and any
// .osim file, opened with the file input or dropped on the page. The core reads the file
// (osimMuscles, osimScenario) and says what it refuses; this panel lists what the core returns,
// puts the chosen muscle into a case, and shows each Millard case's architecture on a card.

import { h, clear, uniqueId } from './dom.js';
import { fmt } from './format.js';
import { clone } from './scenario.js';
import { CASE_LETTERS, replaceCase, loadPreset } from './state.js';
import { REAL_MUSCLES, REAL_MUSCLES_OSIM } from './real-muscles.js';
import { LOCKED_NOTE } from './classroom.js';

const MAX_FILE_BYTES = 32 << 20; // the core's limit too (osim::MAX_FILE_BYTES): refused before reading
const DEG = 180 / Math.PI;
const MILLARD = 'Millard2012EquilibriumMuscle'; // the type hillsim runs

export class OsimPanel {
  constructor(app, parent) {
    this.app = app;
    /** where each case's muscle came from: { label, model (JSON of the model it was given) } */
    this.origins = [];
    this.builtIn = { text: REAL_MUSCLES_OSIM, file: REAL_MUSCLES.file, builtIn: true };
    this.source = null;

    const inputId = uniqueId('hs-osim-file');
    this.fileInput = h('input', { type: 'file', id: inputId, class: 'hs-file', accept: '.osim,.xml', on: { change: () => this.openFile(this.fileInput.files[0]) } });
    const selectId = uniqueId('hs-osim-muscle');
    this.muscleSelect = h('select', { id: selectId, class: 'hs-select', on: { change: () => this.showChoice() } });
    this.listNote = h('p', { class: 'hs-note' });
    this.useButtons = h('div', { class: 'hs-btn-row' });
    this.status = h('p', { class: 'hs-status', attrs: { role: 'status' } });
    this.error = h('p', { class: 'hs-error hs-osim-error', attrs: { role: 'alert' } });
    this.error.hidden = true;
    this.builtInButton = h('button', { type: 'button', class: 'hs-btn hs-btn-small', text: 'Back to the built-in muscles', on: { click: () => this.list(this.builtIn) } });
    this.cards = h('div', { class: 'hs-muscle-cards' });
    parent.classList.add('hs-osim');
    parent.append(
      h('label', { class: 'hs-label', htmlFor: inputId, text: 'Open an OpenSim model (.osim)' }),
      this.fileInput,
      h('p', { class: 'hs-note', text: 'or drop the file on the page. It is read here, in your browser; nothing is uploaded.' }),
      h('label', { class: 'hs-label', htmlFor: selectId, text: 'Muscle' }),
      this.muscleSelect, this.listNote, this.builtInButton, this.useButtons, this.error, this.status, this.cards);

    // a dropped .osim file anywhere on the page is opened here
    this.onDragOver = (e) => {
      if ([...(e.dataTransfer?.types ?? [])].includes('Files')) {
        e.preventDefault();
        e.dataTransfer.dropEffect = 'copy';
      }
    };
    this.onDrop = (e) => {
      const file = e.dataTransfer?.files?.[0];
      if (!file) return;
      e.preventDefault();
      this.openFile(file);
    };
    app.root.addEventListener('dragover', this.onDragOver);
    app.root.addEventListener('drop', this.onDrop);
    this.list(this.builtIn);
  }

  /** Read a file the user gave; the core says what is wrong with it, naming muscle and property. */
  async openFile(file) {
    if (!file) return;
    if (file.size > MAX_FILE_BYTES) {
      this.showError(`${file.name} is ${fmt(file.size / 2 ** 20)} MiB: at most ${MAX_FILE_BYTES >> 20} MiB are read.`);
      return;
    }
    let text;
    try {
      text = await file.text();
    } catch (e) {
      this.showError(`${file.name} could not be read: ${e.message}`);
      return;
    }
    this.list({ text, file: file.name, builtIn: false });
  }

  /** List a source's muscles; a file the core refuses leaves the last list as it was. */
  list(source) {
    let listing;
    try {
      listing = this.app.core.osimMuscles(source.text);
    } catch (e) {
      this.showError(`${source.file}: ${e.message}`);
      return;
    }
    this.source = { ...source, model: listing.model_name };
    this.listing = listing;
    clear(this.muscleSelect);
    const supported = listing.muscles.filter((m) => m.supported);
    for (const m of listing.muscles) {
      const why = m.type === MILLARD ? 'a property is refused' : m.type;
      const text = m.supported ? describe(m.properties, m.name) : `${m.name} (not run: ${why})`;
      this.muscleSelect.append(h('option', { value: m.name, text }));
    }
    const first = supported[0];
    if (first) this.muscleSelect.value = first.name;
    const others = listing.muscles.length - supported.length;
    this.listNote.textContent = source.builtIn
      ? `Built in: six muscles of the ${REAL_MUSCLES.credit}.`
      : `${source.file} (model “${listing.model_name || 'unnamed'}”): ${listing.muscles.length} muscles, ${supported.length} run by hillsim`
        + (others ? `; ${others} of other types are listed but not run (hillsim runs Millard2012EquilibriumMuscle).` : '.');
    this.builtInButton.hidden = source.builtIn;
    this.status.textContent = source.builtIn ? '' : `Opened ${source.file}.`;
    this.showChoice();
  }

  /** The chosen muscle can be used, or the core's reason why not (naming muscle and property). */
  showChoice() {
    const m = this.listing?.muscles.find((x) => x.name === this.muscleSelect.value);
    this.showError(m && !m.supported ? m.error : null);
    this.syncButtons(Boolean(m?.supported));
  }

  /** An instructor's lock on the model (the choice, or any of its fields) locks the real muscles too. */
  locked() {
    const locks = this.app.classroom?.locks;
    return Boolean(locks?.any && (locks.choice('model') || locks.choice('preset') || [...locks.paths].some((p) => p.startsWith('model.'))));
  }

  syncButtons(enabled = true) {
    clear(this.useButtons);
    if (this.locked()) {
      this.useButtons.append(h('p', { class: 'hs-note', text: `The muscle: ${LOCKED_NOTE}` }));
      return;
    }
    this.app.state.cases.forEach((_, i) => {
      const letter = CASE_LETTERS[i];
      this.useButtons.append(h('button', { type: 'button', class: 'hs-btn', text: `Use for case ${letter}`, disabled: !enabled || !this.muscleSelect.value, on: { click: () => this.use(i) } }));
    });
  }

  /**
   * Put the chosen muscle into case `i`. A Millard case keeps its load, integrator and times;
   * a case of another model starts from the Millard preset of its load. An isometric case is
   * held at the muscle's own length, l_opt·cos φ + l_ts.
   */
  use(i) {
    const { app } = this;
    const source = this.source;
    const name = this.muscleSelect.value;
    const letter = CASE_LETTERS[i];
    let own = null;
    app.request({
      control: { setError: (message) => this.showError(message && `Case ${letter} with ${name}: ${message}`) },
      caseIndex: i,
      resetsControls: true,
      apply: (cases) => {
        own = app.core.osimScenario(source.text, name, null);
        const current = cases[i] ?? cases[0];
        const base = current.model.type === 'millard'
          ? clone(current)
          : app.core.osimScenario(source.text, name, loadPreset(app.schema, current.system.type, 'millard')?.name ?? null);
        base.model = own.model;
        base.name = own.name;
        if (base.system.type === 'isometric') base.system.musculotendon_length = own.system.musculotendon_length;
        return replaceCase(app.core, app.schema, cases, i, base);
      },
      after: () => {
        app.state.preset = '';
        this.origins[i] = { label: `${name} of ${source.model || 'the model'} (${source.file})`, model: JSON.stringify(app.state.cases[i].model) };
        this.showError(null);
        this.status.textContent = `Case ${letter}: ${name}.`;
      },
    });
  }

  showError(message) {
    this.error.textContent = message || '';
    this.error.hidden = !message;
  }

  /** The use buttons follow the cases; one card per Millard case. */
  sync() {
    const { app } = this;
    this.origins.length = Math.min(this.origins.length, app.state.cases.length);
    if (this.useButtons.children.length !== app.state.cases.length) this.showChoice();
    clear(this.cards);
    app.state.cases.forEach((s, i) => {
      if (s.model.type !== 'millard') return;
      const origin = this.origins[i];
      const from = !origin ? `From: ${s.name || 'the scenario'}.`
        : origin.model === JSON.stringify(s.model) ? `From: ${origin.label}.` : `Changed since it came from ${origin.label}.`;
      this.cards.append(card(CASE_LETTERS[i], s.model, from));
    });
  }

  destroy() {
    this.app.root.removeEventListener('dragover', this.onDragOver);
    this.app.root.removeEventListener('drop', this.onDrop);
  }
}

/** "soleus_r: F0 3549 N, l_opt 5 cm, l_ts 25 cm, 25°" */
function describe(p, name) {
  return `${name}: F0 ${fmt(p.max_isometric_force)} N, l_opt ${fmt(p.optimal_fiber_length * 100)} cm, l_ts ${fmt(p.tendon_slack_length * 100)} cm, ${fmt(p.pennation_angle_at_optimal * DEG)}°`;
}

/** A muscle's architecture, and where it came from. */
function card(letter, m, from) {
  const row = (term, value) => [h('dt', { text: term }), h('dd', { text: value })];
  const ratio = m.tendon_slack_length / m.optimal_fiber_length;
  return h('div', { class: 'hs-muscle-card', dataset: { case: letter } },
    h('strong', { text: `Case ${letter}` }),
    h('dl', {},
      row('Tendon', m.rigid_tendon ? 'rigid' : `elastic, strain ${fmt(m.tendon_strain_at_one_norm_force * 100)} % at F0`),
      row('Max. isometric force F0', `${fmt(m.max_isometric_force)} N`),
      row('Optimal fiber length l_opt', `${fmt(m.optimal_fiber_length * 100)} cm`),
      row('Tendon slack length l_ts', `${fmt(m.tendon_slack_length * 100)} cm`),
      row('l_ts / l_opt', fmt(ratio)),
      row('Pennation at l_opt', `${fmt(m.pennation_angle_at_optimal * DEG)}°`)),
    h('p', { class: 'hs-note', text: from }));
}
