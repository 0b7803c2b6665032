// What the core says about its scenarios (schemaInfo()): each field's default, unit and range
// for every model, system, integrator and excitation, the default scenario of every model and
// system, and the presets. The page reads these facts here instead of repeating them: a
// control applies to a scenario iff the schema lists its field there, a new system or
// integrator starts from the core's defaults, and a range shown to the user is the core's.

import { clone } from './scenario.js';

const KINDS = { model: 'models', system: 'systems', integrator: 'integrators', excitation: 'excitations' };
const cache = new WeakMap();

/** The schema of `core` (read once per core). */
export function schemaOf(core) {
  if (!cache.has(core)) cache.set(core, new Schema(core.schemaInfo()));
  return cache.get(core);
}

const lastKey = (path) => path.slice(path.lastIndexOf('.') + 1);

class Schema {
  constructor(info) {
    this.info = info;
    this.variants = {};
    for (const [kind, list] of Object.entries(KINDS)) this.variants[kind] = new Map(info[list].map((v) => [v.name, v]));
    this.fieldSets = new Map();
  }

  /** The names of one kind's variants, in the core's order ('course', 'millard'; 'euler', …). */
  names(kind) {
    return [...this.variants[kind].keys()];
  }

  get presetNames() {
    return this.info.presets.map((p) => p.name);
  }

  hasPreset(name) {
    return this.info.presets.some((p) => p.name === name);
  }

  /** The presets whose scenario passes `test` (a function of the scenario). */
  presetsWhere(test) {
    return this.info.presets.filter((p) => test(p.scenario)).map((p) => ({ name: p.name, scenario: clone(p.scenario) }));
  }

  /** The core's complete default scenario for a model and a system. */
  defaults(model, system) {
    return clone(this.info.defaults.find((d) => d.model === model && d.system === system).scenario);
  }

  /**
   * A new object of one variant with the core's defaults: variant('system', 'suspended') is
   * { type: 'suspended', mass: 2, gravity: 9.81 }; variant('integrator', 'euler') { method: 'euler', dt: … }.
   */
  variant(kind, name) {
    const out = {};
    for (const f of this.variants[kind].get(name).fields) out[lastKey(f.path)] = f.kind === 'tag' ? name : clone(f.default);
    return out;
  }

  /** Every field of scenario `s` (its model, system, integrator and excitation), by dotted path. */
  fields(s) {
    const exc = s.model.excitation?.type ?? '';
    const key = `${s.model.type}|${s.system.type}|${s.integrator.method}|${exc}`;
    let set = this.fieldSets.get(key);
    if (!set) {
      const d = this.info.defaults.find((x) => x.model === s.model.type && x.system === s.system.type);
      const list = [...(d?.fields ?? []), ...(this.variants.integrator.get(s.integrator.method)?.fields ?? [])];
      if (exc) list.push(...(this.variants.excitation.get(exc)?.fields ?? []));
      set = new Map(list.map((f) => [f.path, f]));
      this.fieldSets.set(key, set);
    }
    return set;
  }

  /** The field at `path` of scenario `s` ({ path, kind, default, unit, range, options }), or null. */
  field(s, path) {
    return (path && this.fields(s).get(path)) || null;
  }

  has(s, path) {
    return this.fields(s).has(path);
  }
}

/** Whether `x` lies in a schema range. */
export function inRange(r, x) {
  return Number.isFinite(x) && (r.min_inclusive ? x >= r.min : x > r.min) && (r.max_inclusive ? x <= r.max : x < r.max);
}

/** `x` moved into a schema range's closed ends (an open end is left as it is). */
export function intoRange(r, x) {
  if (!r) return x;
  if (r.min_inclusive && x < r.min) return r.min;
  if (r.max_inclusive && x > r.max) return r.max;
  return x;
}
