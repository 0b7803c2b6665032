// Instructor controls, the same through mount(el, options) and embed.html's query string:
// `hide` (panels, by their data-panel names), `lock` (settings by their `--set` keys, shown but
// not editable) and `answer` (how the explanation of the runs is offered: shown, collapsed
// behind a button, or hidden). Unknown names are reported, never ignored silently.

/** Every panel of the page by its data-panel name: the views, then the control groups. */
export const PANELS = {
  start: 'the "Start here" strip (Part 1 → Part 2 → the question)',
  animation: 'the animation and playback',
  charts: 'the time histories (activation, force, length, velocity, power, energy)',
  joint: 'the joint\'s charts (angle, torque, moment arm), shown for a joint',
  results: 'the results table',
  answer: 'the explanation of the runs ("How does the series elasticity help…")',
  curves: 'force–length and force–velocity curves with the operating points',
  bridges: 'the cross-bridge distribution n(x) and its rates (Huxley\'s model)',
  experiments: 'the classic experiments',
  sweep: 'the stiffness sweep',
  map: 'the parameter map (a figure over two numbers)',
  algorithm: 'the algorithm, with case A\'s values',
  scenario: 'the preset, model and system choice',
  compare: 'the compared cases (their stiffness), Add case and Pin',
  share: 'links and exports',
  osim: 'real muscles from OpenSim model files (built-in and opened), their cards',
  activation: 'the activation settings',
  load: 'the load settings (mass, gravity)',
  muscle: 'the muscle settings (F0max, Lo, Hill constants, …)',
  numerics: 'the integrator, time step and duration',
};

export const ANSWER_MODES = ['collapsed', 'shown', 'hidden'];

/** Lock names that are not `--set` keys: the scenario choices and the list of cases. */
const CHOICES = { preset: 'the preset', model: 'the model', system: 'the system', cases: 'adding and removing cases' };
// short keys the core's `--set` also reads but does not list as aliases
const EXTRA_KEYS = { tendon_strain: 'model.tendon_strain_at_one_norm_force', lo: 'model.optimal_fiber_length' };

/** "a, b ,c" or ['a', 'b'] → ['a', 'b', 'c']. */
export function listOption(value) {
  if (value == null || value === '') return [];
  const list = Array.isArray(value) ? value : String(value).split(',');
  return list.map((x) => String(x).trim()).filter(Boolean);
}

/** mount()'s options from a query string ("?preset=…&hide=answer,numerics&lock=tau&answer=hidden"). */
export function optionsFromQuery(search) {
  const q = new URLSearchParams(search);
  const out = {};
  for (const key of ['preset', 'hide', 'lock', 'answer']) if (q.has(key)) out[key] = q.get(key);
  return out;
}

/**
 * The instructor's settings, checked: { hidden: Set of panel names, locks (see Locks), answer,
 * problems: sentences about names the page does not know }.
 */
export function readClassroom(options, schema, params) {
  const problems = [];
  const hidden = new Set();
  for (const name of listOption(options.hide)) {
    if (name in PANELS) hidden.add(name);
    else problems.push(`There is no panel "${name}" to hide; the panels are ${Object.keys(PANELS).join(', ')}.`);
  }
  let answer = options.answer == null || options.answer === '' ? 'collapsed' : String(options.answer);
  if (!ANSWER_MODES.includes(answer)) {
    problems.push(`answer=${answer} is not one of ${ANSWER_MODES.join(', ')}; the explanation is collapsed.`);
    answer = 'collapsed';
  }
  if (hidden.has('answer')) answer = 'hidden';
  if (answer === 'hidden') hidden.add('answer');
  const locks = new Locks(schema, params);
  for (const key of listOption(options.lock)) {
    if (!locks.add(key)) problems.push(`There is no setting "${key}" to lock; use a \`hillsim run --set\` key (${locks.known().join(', ')}) or a dotted field path.`);
  }
  return { hidden, answer, locks, problems };
}

/** Which settings are fixed: by `--set` key, dotted field path, or one of the choices. */
export class Locks {
  constructor(schema, params) {
    this.aliases = new Map(schema.info.set_aliases ?? []);
    for (const [k, path] of Object.entries(EXTRA_KEYS)) if (!this.aliases.has(k)) this.aliases.set(k, path);
    this.defs = [...params.shared, ...params.perCase, ...params.caseExtras];
    this.paths = new Set();
    this.choices = new Set();
  }

  known() {
    return [...this.aliases.keys(), ...Object.keys(CHOICES)];
  }

  /** Lock `key`; false when the page knows no such setting. */
  add(key) {
    if (key in CHOICES) { this.choices.add(key); return true; }
    const paths = [this.aliases.get(key), key.includes('.') ? key : null].filter(Boolean);
    if (key === 'lo') paths.push('model.optimal_length');
    const def = this.defs.find((d) => d.id === key);
    if (def) paths.push(...def.fields);
    if (key === 'method') { this.paths.add('integrator.method'); return true; }
    const known = paths.filter((p) => this.defs.some((d) => d.fields.includes(p)) || p === 'model.rigid_tendon');
    for (const p of known) this.paths.add(p);
    return known.length > 0;
  }

  get any() {
    return this.paths.size > 0 || this.choices.size > 0;
  }

  /** Whether a control definition (params.js) edits a locked field. */
  def(def) {
    return def.fields.some((f) => this.paths.has(f));
  }

  path(path) {
    return this.paths.has(path);
  }

  choice(name) {
    return this.choices.has(name);
  }
}

export const LOCKED_NOTE = 'Fixed for this exercise.';
