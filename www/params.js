// What each control edits. A definition names the scenario field it edits by the core's
// dotted path; where models name the same quantity differently it lists each name, and the
// one the core's schema lists for a scenario is the one edited there. A control applies to a
// scenario iff the schema lists one of its fields for it: the core, not the page, says which
// fields a model, system, integrator or excitation pattern has. `get`/`set` read and write
// that field unless a definition says otherwise; `scope` says whether a control applies to
// every case ('shared') or to one case ('case'). `toUi`/`fromUi` convert only for display
// (radians shown as degrees). Slider ranges (min, max) are the page's choice of a useful
// span, inside the range the core accepts (tests/e2e checks this against the schema).

import { getPath, setPath } from './scenario.js';

const DEG = 180 / Math.PI;
const exc = (s) => s.model.excitation;
const identity = (x) => x;

const SHARED = [
  // activation
  { id: 'tau', group: 'Activation', label: 'Activation time constant', sym: 'τ', unit: 's', min: 0.001, max: 0.5, log: true, fields: ['model.tau'] },
  { id: 'tau_act', group: 'Activation', label: 'Activation time constant', sym: 'τ_act', unit: 's', min: 0.001, max: 0.5, log: true, fields: ['model.tau_act'] },
  { id: 'tau_deact', group: 'Activation', label: 'Deactivation time constant', sym: 'τ_deact', unit: 's', min: 0.001, max: 0.5, log: true, fields: ['model.tau_deact'] },
  // the excitation pattern's numbers (its type is a <select>)
  { id: 'exc_onset', group: 'Activation', label: 'Excitation onset', sym: 't_on', unit: 's', min: 0, max: 0.4,
    fields: ['model.excitation.t_on', 'model.excitation.t_start'],
    // a pattern with an end (a ramp) keeps its duration when its start moves
    set: (s, v, path) => { const e = exc(s); if (e.t_stop != null) e.t_stop = v + (e.t_stop - e.t_start); setPath(s, path, v); } },
  { id: 'exc_level', group: 'Activation', label: 'Excitation level', sym: 'u', unit: '', min: 0, max: 1,
    fields: ['model.excitation.value', 'model.excitation.to', 'model.excitation.high'] },
  // derived: the value is t_stop − t_start, so the core's range for t_stop is not its range
  { id: 'exc_ramp', group: 'Activation', label: 'Ramp duration', sym: 'Δt_ramp', unit: 's', min: 0.005, max: 0.5, log: true, derived: true,
    fields: ['model.excitation.t_stop'], get: (s) => exc(s).t_stop - exc(s).t_start, set: (s, v) => { exc(s).t_stop = exc(s).t_start + v; } },
  { id: 'exc_period', group: 'Activation', label: 'Pulse period', sym: 'T', unit: 's', min: 0.01, max: 0.5, log: true, fields: ['model.excitation.period'] },
  { id: 'exc_width', group: 'Activation', label: 'Pulse width', sym: 'w', unit: 's', min: 0.002, max: 0.5, log: true, fields: ['model.excitation.width'] },

  // load
  { id: 'mass', group: 'Load', label: 'Mass', sym: 'm', unit: 'kg', min: 0.1, max: 100, log: true, fields: ['system.mass'] },
  { id: 'load_mass', group: 'Load', label: 'Load mass (on the segment)', sym: 'm_L', unit: 'kg', min: 0, max: 5, fields: ['system.load_mass'] },
  { id: 'gravity', group: 'Load', label: 'Gravity', sym: 'g', unit: 'm/s²', min: 0, max: 25, fields: ['system.gravity'] },

  // muscle
  { id: 'f0', group: 'Muscle', label: 'Max isometric force', sym: 'F0max', unit: 'N', min: 1, max: 5000, log: true, fields: ['model.max_isometric_force'] },
  { id: 'lo', group: 'Muscle', label: 'Optimal length', sym: 'Lo', unit: 'm', min: 0.01, max: 1, log: true, fields: ['model.optimal_length', 'model.optimal_fiber_length'] },
  { id: 'slack', group: 'Muscle', label: 'Tendon slack length', sym: 'L_ts', unit: 'm', min: 0.01, max: 1, log: true, fields: ['model.tendon_slack_length'] },
  { id: 'hill_a', group: 'Muscle', label: 'Hill constant', sym: 'a', unit: 'F0max', min: 0.05, max: 1, log: true, fields: ['model.hill_a'] },
  { id: 'hill_b', group: 'Muscle', label: 'Hill constant', sym: 'b', unit: 'Lo/s', min: 0.2, max: 10, log: true, fields: ['model.hill_b'] },
  { id: 'damping', group: 'Muscle', label: 'Fiber damping', sym: 'β', unit: '', min: 0, max: 1, fields: ['model.fiber_damping'] },
  { id: 'pennation', group: 'Muscle', label: 'Pennation at Lo', sym: 'φ0', unit: '°', min: 0, max: 60,
    toUi: (rad) => rad * DEG, fromUi: (deg) => deg / DEG, fields: ['model.pennation_angle_at_optimal'] },

  // numerics
  { id: 't_end', group: 'Numerics', label: 'Duration', sym: 't_end', unit: 's', min: 0.05, max: 5, log: true, fields: ['t_end'] },
  { id: 'dt', group: 'Numerics', label: 'Time step', sym: 'Δt', unit: 's', min: 1e-5, max: 0.01, log: true, fields: ['integrator.dt'] },
];

/**
 * Per-case stiffness: K_SE for the course model, ε0 (tendon strain at F0) for Millard, which
 * `showsStiffness` the core reads from it in N/m beside the slider.
 */
const PER_CASE = [
  { id: 'k_se', label: 'Tendon stiffness', sym: 'K_SE', unit: 'N/m', min: 100, max: 100000, log: true, fields: ['model.k_se'] },
  { id: 'strain', label: 'Tendon strain at F0max', sym: 'ε0', unit: '', min: 0.01, max: 0.2, log: true, showsStiffness: true,
    fields: ['model.tendon_strain_at_one_norm_force'] },
];

/**
 * Per-case settings besides the stiffness, shown in each case's row so the cases can compare
 * them: the joint's insertion distance — the insertion's x in the segment frame
 * (system.insertion[0], a "pair" field), which sets the moment arm.
 */
const CASE_EXTRAS = [
  { id: 'insertion', label: 'Insertion distance (moment arm)', sym: 'P_x', unit: 'm', min: 0.01, max: 0.1, fields: ['system.insertion'],
    get: (s) => s.system.insertion[0], set: (s, v) => { s.system.insertion = [v, s.system.insertion[1]]; } },
];

/**
 * The definitions bound to the core's schema. Each gets field(s) (the dotted path it edits in
 * scenario `s`, or null), applies(s), get(s) and set(s, v) (SI units).
 */
export function bindParams(schema) {
  const bind = (p, scope) => {
    const def = { scope, converts: Boolean(p.toUi), toUi: identity, fromUi: identity, ...p };
    def.field = (s) => p.fields.find((path) => schema.has(s, path)) ?? null;
    def.applies = (s) => def.field(s) != null;
    def.get = (s) => (p.get ? p.get(s) : getPath(s, def.field(s)));
    def.set = (s, v) => {
      const path = def.field(s);
      if (!path) return;
      if (p.set) p.set(s, v, path); else setPath(s, path, v);
    };
    return def;
  };
  const shared = SHARED.map((p) => bind(p, 'shared'));
  const perCase = PER_CASE.map((p) => bind(p, 'case'));
  const caseExtras = CASE_EXTRAS.map((p) => bind(p, 'case'));
  const byId = Object.fromEntries([...shared, ...perCase, ...caseExtras].map((d) => [d.id, d]));
  return {
    shared,
    perCase,
    caseExtras,
    byId,
    /** The per-case (stiffness) control of scenario `s`, or undefined. */
    caseParam: (s) => perCase.find((d) => d.applies(s)),
    /** The other per-case controls of scenario `s` (the joint's insertion distance). */
    caseExtrasOf: (s) => caseExtras.filter((d) => d.applies(s)),
    /** Switch the excitation to another pattern (the core's defaults), keeping its onset and level. */
    setExcitationType(s, type) {
      const onset = byId.exc_onset.get(s);
      const level = byId.exc_level.get(s);
      s.model.excitation = schema.variant('excitation', type);
      byId.exc_onset.set(s, onset);
      byId.exc_level.set(s, level);
    },
  };
}
