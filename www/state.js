// The page state: a list of cases, each a COMPLETE scenario object (exactly what
// `hillsim run` accepts), plus a little UI state. Shared controls write the same value
// into every case; the stiffness control writes into one case only.
// The whole state round-trips through the URL hash as `#s=` + encodeURIComponent(JSON).

export const PRESETS = [
  { name: 'assignment-part1', label: 'Assignment Part 1 — isometric' },
  { name: 'assignment-part2', label: 'Assignment Part 2 — horizontal mass' },
  { name: 'course-suspended', label: 'Course model — suspended mass' },
  { name: 'millard-isometric', label: 'Millard 2013 — isometric' },
  { name: 'millard-suspended', label: 'Millard 2013 — suspended mass' },
];

export const DEFAULT_PRESET = 'assignment-part2';
/** Stiffness of the compared cases when a preset is chosen [N/m] (the assignment's two). */
export const DEFAULT_STIFFNESS = [500, 10000];
export const MAX_CASES = 4;
export const CASE_LETTERS = ['A', 'B', 'C', 'D'];
export const HASH_LIMIT = 8192;

// OpenSim's tendon curve has stiffness 1.375/ε0 (in F0 per l_ts) at one normalized force.
// Used only to carry a stiffness in N/m over to a strain when the model changes; the N/m
// shown on the page is always read back from the wasm curve (see stiffnessOf).
const MILLARD_STIFFNESS_FACTOR = 1.375;

export const clone = (x) => (typeof structuredClone === 'function' ? structuredClone(x) : JSON.parse(JSON.stringify(x)));

export const isCourse = (s) => s.model.type === 'course';
export const isMillard = (s) => s.model.type === 'millard';
export const hasMass = (s) => s.system.type !== 'isometric';

export function optimalLength(s) {
  return isCourse(s) ? s.model.optimal_length : s.model.optimal_fiber_length;
}

/** Tendon stiffness at one normalized force [N/m], from the core's own tendon curve. */
export function stiffnessOf(core, s) {
  return core.tendonStiffness(s);
}

/** Millard strain ε0 whose stiffness at one normalized force is `k` N/m (clamped to the schema's range). */
export function strainForStiffness(s, k) {
  const e0 = (MILLARD_STIFFNESS_FACTOR * s.model.max_isometric_force) / (k * s.model.tendon_slack_length);
  return Math.min(1, Math.max(0.001, Number(e0.toPrecision(6))));
}

/** Set a case's stiffness in N/m, whatever its model. */
export function setStiffness(s, k) {
  if (isCourse(s)) s.model.k_se = k;
  else s.model.tendon_strain_at_one_norm_force = strainForStiffness(s, k);
}

/** The cases of a preset: the preset scenario with the default stiffnesses. */
export function presetCases(core, preset, stiffness = DEFAULT_STIFFNESS) {
  return stiffness.map((k, i) => {
    const s = core.presetScenario(preset);
    s.name = `${preset} case ${CASE_LETTERS[i]}`;
    setStiffness(s, k);
    return s;
  });
}

export function defaultState(core, preset = DEFAULT_PRESET) {
  return { preset, cases: presetCases(core, preset), pins: [], ui: { speed: 0.25 } };
}

/** A system object of `type` with `mass` (by default the mass already chosen) and the gravity already chosen. */
function systemOfType(type, previous, mass = previous.mass ?? (type === 'suspended' ? 2 : 5)) {
  if (type === 'isometric') return { type, musculotendon_length: null };
  if (type === 'mass') return { type, mass, initial_musculotendon_length: null };
  return { type, mass, gravity: previous.gravity ?? 9.81 };
}

/** Switch a case to another system, keeping the model and (unless `mass` is given) the mass. */
export function withSystem(s, type, mass) {
  const next = clone(s);
  if (next.system.type !== type) next.system = systemOfType(type, s.system, mass);
  return next;
}

// The preset a load starts from when it is first chosen: its mass is one the model's muscle
// can lift (the horizontal track has no Millard preset; its 5 kg suits both models).
const LOAD_PRESETS = {
  mass: { course: 'assignment-part2', millard: 'assignment-part2' },
  suspended: { course: 'course-suspended', millard: 'millard-suspended' },
};

/** The preset whose mass a load of `systemType` starts with for `modelType`; null for isometric. */
export function loadPreset(systemType, modelType) {
  return LOAD_PRESETS[systemType]?.[modelType] ?? null;
}

export const presetLabel = (name) => PRESETS.find((p) => p.name === name)?.label ?? name;

/** The banner for a preset name that does not exist, listing the ones that do. */
export function unknownPresetMessage(name, fallback) {
  const list = PRESETS.map((p) => p.name).join(', ');
  return `There is no preset "${name}"; the presets are ${list}.${fallback ? ` Showing ${fallback}.` : ''}`;
}

/** Switch a case to another model, keeping F0, Lo, slack length, system and stiffness [N/m]. */
export function withModel(core, s, type) {
  if (s.model.type === type) return clone(s);
  // a rigid Millard tendon still has a strain: carry that stiffness over
  const k = stiffnessOf(core, isMillard(s) ? { ...s, model: { ...s.model, rigid_tendon: false } } : s);
  const base = core.presetScenario(type === 'course' ? 'assignment-part1' : 'millard-isometric');
  base.name = s.name;
  base.model.max_isometric_force = s.model.max_isometric_force;
  base.model.tendon_slack_length = Math.max(1e-4, s.model.tendon_slack_length);
  if (type === 'course') base.model.optimal_length = optimalLength(s);
  else base.model.optimal_fiber_length = optimalLength(s);
  base.system = systemOfType(s.system.type, s.system);
  if (base.system.type === 'mass' && type === 'course') base.t_end = 2;
  setStiffness(base, Number.isFinite(k) ? k : 1e5);
  return base;
}

// ---- URL hash --------------------------------------------------------------------------

export function encodeHash(state) {
  const payload = { v: 1, preset: state.preset, cases: state.cases, ui: state.ui };
  if (state.pins.length) payload.pins = state.pins;
  let hash = '#s=' + encodeURIComponent(JSON.stringify(payload));
  if (hash.length > HASH_LIMIT && payload.pins) {
    // pins are a convenience: drop them before giving up on a shareable link
    delete payload.pins;
    hash = '#s=' + encodeURIComponent(JSON.stringify(payload));
  }
  return hash;
}

/**
 * Parse and validate a hash. Returns { state } or { error } (never throws). Every case
 * goes through the core's validateScenario, so only scenarios the CLI would accept load.
 */
export function decodeHash(core, hash) {
  if (!hash || hash === '#') return { state: null };
  if (hash.length > HASH_LIMIT) return { error: `The link's state is ${hash.length} characters; at most ${HASH_LIMIT} are allowed. Showing the defaults.` };
  const m = /^#s=(.*)$/s.exec(hash);
  if (!m) return { error: 'The link does not contain page state (#s=…). Showing the defaults.' };
  let payload;
  try {
    payload = JSON.parse(decodeURIComponent(m[1]));
  } catch (e) {
    return { error: `The link's state is not valid JSON (${e.message}). Showing the defaults.` };
  }
  if (!payload || typeof payload !== 'object' || !Array.isArray(payload.cases) || payload.cases.length < 1 || payload.cases.length > MAX_CASES) {
    return { error: `The link's state needs 1 to ${MAX_CASES} cases. Showing the defaults.` };
  }
  const validate = (list, what) => list.map((c, i) => {
    try {
      return core.validateScenario(c);
    } catch (e) {
      throw new Error(`${what} ${CASE_LETTERS[i] ?? i + 1} in the link is not valid: ${e.message}`);
    }
  });
  try {
    const cases = validate(payload.cases, 'Case');
    const model = cases[0].model.type;
    const system = cases[0].system.type;
    if (cases.some((c) => c.model.type !== model || c.system.type !== system)) {
      throw new Error('All cases in the link must use the same model and system');
    }
    const pins = Array.isArray(payload.pins) ? validate(payload.pins.slice(0, MAX_CASES), 'Pinned case') : [];
    const ui = payload.ui && typeof payload.ui === 'object' ? payload.ui : {};
    const speed = [0.1, 0.25, 0.5, 1].includes(ui.speed) ? ui.speed : 0.25;
    const preset = PRESETS.some((p) => p.name === payload.preset) ? payload.preset : '';
    return { state: { preset, cases, pins, ui: { speed } } };
  } catch (e) {
    return { error: `${e.message}. Showing the defaults.` };
  }
}
