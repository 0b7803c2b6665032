// The page state: a list of cases, each a COMPLETE scenario object (exactly what
// `hillsim run` accepts), plus a little UI state. Shared controls write the same value
// into every case; the stiffness control writes into one case only.
// The whole state round-trips through the URL hash as `#s=` + encodeURIComponent(JSON).
// Every default and range comes from the core (its schema, architecture() and the tendon
// stiffness conversion); the page only chooses which preset, stiffnesses and loads to show.

import { clone, setPath } from './scenario.js';
import { intoRange } from './schema.js';
import { labelOf } from './labels.js';
import { SPEEDS, DEFAULT_SPEED } from './playback.js';

export const DEFAULT_PRESET = 'assignment-part1'; // the assignment's order: Part 1 first
/** Stiffness of the compared cases when a preset is chosen [N/m] (the assignment's two). */
export const DEFAULT_STIFFNESS = [500, 10000];
/**
 * A tendon given by its strain at F0max (Millard's ε0) is compared at the preset's own strain
 * (OpenSim's default, 0.049, the one hillsim is checked against OpenSim 4.6 with) and at a
 * compliant one near the top of the physiological range (about 0.02–0.10).
 */
export const STRAIN_FIELD = 'model.tendon_strain_at_one_norm_force';
export const COMPLIANT_STRAIN = 0.1;
/** Strains of added cases C and D. */
export const EXTRA_STRAIN = [0.033, 0.07];
export const PHYSIOLOGICAL_STRAIN = [0.02, 0.1];
export const MAX_CASES = 4;
export const CASE_LETTERS = ['A', 'B', 'C', 'D'];
export const HASH_LIMIT = 8192;
/** The integrator a case (or sweep point) too stiff for its fixed step runs with instead. */
export const ADAPTIVE = 'dopri45';
/**
 * A joint preset's cases compare moment arms: each case's insertion distance as a multiple of
 * the preset's (the page's choice), all with the preset's tendon. Added cases C and D take the
 * last two factors, relative to case A.
 */
export const ARM_FACTORS = [1, 1.5, 0.75, 1.25];

/** Whether `s` is the link segment on a pin joint (the `hinge` system). */
export const isHinge = (s) => s.system.type === 'hinge';

/** `s` with its insertion distance (system.insertion[0]) set to `x` [m], validated by the core. */
export function withInsertion(core, s, x) {
  const next = clone(s);
  next.system.insertion = [x, s.system.insertion[1]];
  return core.validateScenario(next);
}

/**
 * `s` with tendon stiffness `k` [N/m], converted by the core into the model's own parameter
 * (K_SE, or a Millard strain). A stiffness the model cannot take (a strain above 1 for a soft
 * course tendon) gets the nearest value the core allows for that parameter.
 */
export function withStiffness(core, schema, s, k) {
  try {
    return core.withTendonStiffness(s, k);
  } catch (e) {
    const field = e.kind === 'invalid_field' ? schema.field(s, e.field) : null;
    if (!field?.range) throw e;
    const next = clone(s);
    setPath(next, e.field, intoRange(field.range, Number(e.value)));
    return core.validateScenario(next);
  }
}

/**
 * The cases of a preset: the preset scenario with the default stiffnesses; for a joint, with
 * the preset's tendon and two moment arms (ARM_FACTORS).
 */
export function presetCases(core, schema, preset, stiffness = DEFAULT_STIFFNESS) {
  const base = core.presetScenario(preset);
  if (isHinge(base)) return armCases(core, base, `${preset} case`);
  if (schema.has(base, STRAIN_FIELD)) {
    // a tendon given by its strain: the preset's own (OpenSim's default) and a compliant one
    return [base.model.tendon_strain_at_one_norm_force, COMPLIANT_STRAIN].map((e, i) => {
      const s = core.presetScenario(preset);
      s.name = `${preset} case ${CASE_LETTERS[i]}`;
      s.model.tendon_strain_at_one_norm_force = e;
      return core.validateScenario(s);
    });
  }
  return stiffness.map((k, i) => {
    const s = core.presetScenario(preset);
    s.name = `${preset} case ${CASE_LETTERS[i]}`;
    return withStiffness(core, schema, s, k);
  });
}

/** Cases A and B of a joint scenario `base`: its insertion distance × ARM_FACTORS[0] and [1]. */
export function armCases(core, base, name) {
  return ARM_FACTORS.slice(0, DEFAULT_STIFFNESS.length).map((f, i) => {
    const s = withInsertion(core, base, base.system.insertion[0] * f);
    s.name = `${name} ${CASE_LETTERS[i]}`;
    return s;
  });
}

/**
 * The cases a model starts with on a joint: its joint preset's ({ name, cases }), or the core's
 * default joint scenario for the model (name ''). A Hill muscle needs a geometry made for it
 * (the assignment's 20 N muscle cannot hold a forearm), so a switch to the joint starts here.
 */
export function jointStart(core, schema, modelType) {
  const preset = schema.presetsWhere((s) => isHinge(s) && s.model.type === modelType)[0];
  if (preset) return { name: preset.name, cases: presetCases(core, schema, preset.name) };
  return { name: '', cases: armCases(core, core.validateScenario(schema.defaults(modelType, 'hinge')), `${modelType} joint case`) };
}

export function defaultState(core, schema, preset = DEFAULT_PRESET) {
  return { preset, cases: presetCases(core, schema, preset), pins: [], ui: { speed: DEFAULT_SPEED } };
}

// what a new load keeps of the old one
const KEPT_BY_LOAD = ['mass', 'gravity'];

/**
 * A system of `type` with the core's defaults, keeping the mass and gravity of `previous`
 * (all of it when it is of the same type); `mass` overrides the mass.
 */
function systemOf(schema, type, previous, mass) {
  if (previous.type === type && mass == null) return clone(previous);
  const next = schema.variant('system', type);
  for (const key of KEPT_BY_LOAD) if (key in next && previous[key] != null) next[key] = previous[key];
  if (mass != null && 'mass' in next) next.mass = mass;
  return next;
}

/** Switch a case to another system, keeping the model and (unless `mass` is given) the mass. */
export function withSystem(schema, s, type, mass) {
  const next = clone(s);
  if (next.system.type !== type) next.system = systemOf(schema, type, s.system, mass);
  return next;
}

/**
 * Switch a case to another integrator with the core's defaults for it, keeping the step of a
 * fixed-step one. A fixed step writes a row every step (output_dt = null): the core takes only
 * whole multiples of dt, and the Millard presets' 0.5 ms grid is not one of 1 ms.
 */
export function withIntegrator(schema, s, method) {
  const next = clone(s);
  next.integrator = schema.variant('integrator', method);
  for (const key of Object.keys(next.integrator)) if (key !== 'method' && s.integrator[key] != null) next.integrator[key] = s.integrator[key];
  next.output_dt = null;
  return next;
}

/**
 * The preset a load of `systemType` starts from when it is first chosen, { name, scenario }:
 * its mass is one the model's muscle can lift. A preset of the same model if there is one
 * (the horizontal track has no Millard preset; its 5 kg suits both models); null for a
 * system without a mass.
 */
export function loadPreset(schema, systemType, modelType) {
  const loads = schema.presetsWhere((s) => s.system.type === systemType && s.system.mass != null);
  return loads.find((p) => p.scenario.model.type === modelType) ?? loads[0] ?? null;
}

export const presetLabel = (name) => labelOf('preset', name);

/** The banner for a preset name that does not exist, listing the ones that do. */
export function unknownPresetMessage(schema, name, fallback) {
  return `There is no preset "${name}"; the presets are ${schema.presetNames.join(', ')}.${fallback ? ` Showing ${fallback}.` : ''}`;
}

/**
 * Switch a case to another model: the core's default scenario for that model and the case's
 * system, with the case's F0, Lo and slack length (architecture()), load and stiffness [N/m].
 */
export function withModel(core, schema, params, s, type) {
  if (s.model.type === type) return clone(s);
  // a rigid tendon still has a stiffness to carry over (its strain)
  const k = core.tendonStiffness(s.model.rigid_tendon ? { ...s, model: { ...s.model, rigid_tendon: false } } : s);
  const arch = core.architecture(s);
  const base = schema.defaults(type, s.system.type);
  base.name = s.name;
  base.system = systemOf(schema, s.system.type, s.system);
  for (const [id, value] of [['f0', arch.max_isometric_force], ['lo', arch.optimal_length], ['slack', arch.tendon_slack_length]]) {
    const def = params.byId[id];
    def.set(base, intoRange(schema.field(base, def.field(base))?.range, value));
  }
  return Number.isFinite(k) ? withStiffness(core, schema, base, k) : core.validateScenario(base);
}

/**
 * The cases with case `i` replaced by `scenario` (validated by the core; `i` may be the next
 * free index, to add a case). Cases share their model and system: when the new scenario has
 * others, every other case becomes a copy of it with its own stiffness.
 */
export function replaceCase(core, schema, cases, i, scenario) {
  if (!(Number.isInteger(i) && i >= 0 && i <= cases.length && i < MAX_CASES)) {
    throw new RangeError(`There is no case ${i}: the page has ${cases.length} cases (at most ${MAX_CASES}).`);
  }
  const s = core.validateScenario(scenario);
  const out = cases.map((c, j) => {
    if (j === i) return s;
    if (c.model.type === s.model.type && c.system.type === s.system.type) return c;
    const copy = { ...clone(s), name: c.name };
    const k = core.tendonStiffness(c);
    return Number.isFinite(k) ? withStiffness(core, schema, copy, k) : copy;
  });
  if (i === cases.length) out.push(s);
  return out;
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
export function decodeHash(core, schema, hash) {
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
    const speed = SPEEDS.includes(ui.speed) ? ui.speed : DEFAULT_SPEED;
    const preset = schema.hasPreset(payload.preset) ? payload.preset : '';
    return { state: { preset, cases, pins, ui: { speed } } };
  } catch (e) {
    return { error: `${e.message}. Showing the defaults.` };
  }
}
