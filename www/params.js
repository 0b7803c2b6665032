// What each control edits. A definition reads and writes one scenario field; `scope`
// says whether it applies to every case ('shared') or to one case ('case').
// `toUi`/`fromUi` convert only for display (e.g. radians shown as degrees); `coreUnit` names
// the unit the core's error messages use when it differs from the control's.

import { isCourse, isMillard, hasMass } from './state.js';

const DEG = 180 / Math.PI;
const fixedStep = (s) => s.integrator.method !== 'dopri45';
const exc = (s) => s.model.excitation;

export const PARAMS = [
  // activation
  { id: 'tau', group: 'Activation', label: 'Activation time constant', sym: 'τ', unit: 's', min: 0.001, max: 0.5, log: true,
    when: isCourse, field: 'model.tau', get: (s) => s.model.tau, set: (s, v) => { s.model.tau = v; } },
  { id: 'tau_act', group: 'Activation', label: 'Activation time constant', sym: 'τ_act', unit: 's', min: 0.001, max: 0.5, log: true,
    when: isMillard, field: 'model.tau_act', get: (s) => s.model.tau_act, set: (s, v) => { s.model.tau_act = v; } },
  { id: 'tau_deact', group: 'Activation', label: 'Deactivation time constant', sym: 'τ_deact', unit: 's', min: 0.001, max: 0.5, log: true,
    when: isMillard, field: 'model.tau_deact', get: (s) => s.model.tau_deact, set: (s, v) => { s.model.tau_deact = v; } },
  // excitation pattern (Millard); the type is a <select>, these are its numbers
  { id: 'exc_onset', group: 'Activation', label: 'Excitation onset', sym: 't_on', unit: 's', min: 0, max: 0.4,
    when: isMillard, field: 'model.excitation',
    get: (s) => (exc(s).type === 'step' ? exc(s).t_on : exc(s).t_start),
    set: (s, v) => {
      const e = exc(s);
      if (e.type === 'step') e.t_on = v;
      else if (e.type === 'ramp') { const d = e.t_stop - e.t_start; e.t_start = v; e.t_stop = v + d; } else e.t_start = v;
    } },
  { id: 'exc_level', group: 'Activation', label: 'Excitation level', sym: 'u', unit: '', min: 0, max: 1,
    when: isMillard, field: 'model.excitation',
    get: (s) => ({ step: exc(s).value, ramp: exc(s).to, pulse_train: exc(s).high })[exc(s).type],
    set: (s, v) => { const e = exc(s); if (e.type === 'step') e.value = v; else if (e.type === 'ramp') e.to = v; else e.high = v; } },
  // derived: the value is t_stop − t_start, so the core's range for t_stop is not its range
  { id: 'exc_ramp', group: 'Activation', label: 'Ramp duration', sym: 'Δt_ramp', unit: 's', min: 0.005, max: 0.5, log: true, derived: true,
    when: (s) => isMillard(s) && exc(s).type === 'ramp', field: 'model.excitation.t_stop',
    get: (s) => exc(s).t_stop - exc(s).t_start, set: (s, v) => { exc(s).t_stop = exc(s).t_start + v; } },
  { id: 'exc_period', group: 'Activation', label: 'Pulse period', sym: 'T', unit: 's', min: 0.01, max: 0.5, log: true,
    when: (s) => isMillard(s) && exc(s).type === 'pulse_train', field: 'model.excitation.period',
    get: (s) => exc(s).period, set: (s, v) => { exc(s).period = v; } },
  { id: 'exc_width', group: 'Activation', label: 'Pulse width', sym: 'w', unit: 's', min: 0.002, max: 0.5, log: true,
    when: (s) => isMillard(s) && exc(s).type === 'pulse_train', field: 'model.excitation.width',
    get: (s) => exc(s).width, set: (s, v) => { exc(s).width = v; } },

  // load
  { id: 'mass', group: 'Load', label: 'Mass', sym: 'm', unit: 'kg', min: 0.1, max: 100, log: true,
    when: hasMass, field: 'system.mass', get: (s) => s.system.mass, set: (s, v) => { s.system.mass = v; } },
  { id: 'gravity', group: 'Load', label: 'Gravity', sym: 'g', unit: 'm/s²', min: 0, max: 25, toggle: 'gravity_on',
    when: (s) => s.system.type === 'suspended', field: 'system.gravity', get: (s) => s.system.gravity, set: (s, v) => { s.system.gravity = v; } },

  // muscle
  { id: 'f0', group: 'Muscle', label: 'Max isometric force', sym: 'F0max', unit: 'N', min: 1, max: 5000, log: true,
    field: 'model.max_isometric_force', get: (s) => s.model.max_isometric_force, set: (s, v) => { s.model.max_isometric_force = v; } },
  { id: 'lo', group: 'Muscle', label: 'Optimal length', sym: 'Lo', unit: 'm', min: 0.01, max: 1, log: true,
    field: 'model.optimal_length',
    get: (s) => (isCourse(s) ? s.model.optimal_length : s.model.optimal_fiber_length),
    set: (s, v) => { if (isCourse(s)) s.model.optimal_length = v; else s.model.optimal_fiber_length = v; } },
  { id: 'slack', group: 'Muscle', label: 'Tendon slack length', sym: 'L_ts', unit: 'm', min: 0.01, max: 1, log: true,
    field: 'model.tendon_slack_length', get: (s) => s.model.tendon_slack_length, set: (s, v) => { s.model.tendon_slack_length = v; } },
  { id: 'hill_a', group: 'Muscle', label: 'Hill constant a', sym: 'a', unit: 'F0max', min: 0.05, max: 1, log: true,
    when: isCourse, field: 'model.hill_a', get: (s) => s.model.hill_a, set: (s, v) => { s.model.hill_a = v; } },
  { id: 'hill_b', group: 'Muscle', label: 'Hill constant b', sym: 'b', unit: 'Lo/s', min: 0.2, max: 10, log: true,
    when: isCourse, field: 'model.hill_b', get: (s) => s.model.hill_b, set: (s, v) => { s.model.hill_b = v; } },
  { id: 'damping', group: 'Muscle', label: 'Fiber damping', sym: 'β', unit: '', min: 0, max: 1,
    when: isMillard, field: 'model.fiber_damping', get: (s) => s.model.fiber_damping, set: (s, v) => { s.model.fiber_damping = v; } },
  { id: 'pennation', group: 'Muscle', label: 'Pennation at Lo', sym: 'φ0', unit: '°', min: 0, max: 60,
    toUi: (rad) => rad * DEG, fromUi: (deg) => deg / DEG, coreUnit: 'rad', // the core's messages are in radians
    when: isMillard, field: 'model.pennation_angle_at_optimal', get: (s) => s.model.pennation_angle_at_optimal, set: (s, v) => { s.model.pennation_angle_at_optimal = v; } },

  // numerics
  { id: 't_end', group: 'Numerics', label: 'Duration', sym: 't_end', unit: 's', min: 0.05, max: 5, log: true,
    field: 't_end', get: (s) => s.t_end, set: (s, v) => { s.t_end = v; } },
  { id: 'dt', group: 'Numerics', label: 'Time step', sym: 'Δt', unit: 's', min: 1e-5, max: 0.01, log: true,
    when: fixedStep, field: 'integrator.dt', get: (s) => s.integrator.dt, set: (s, v) => { s.integrator.dt = v; } },
].map((p) => ({ scope: 'shared', when: () => true, toUi: (x) => x, fromUi: (x) => x, ...p }));

/** Per-case stiffness: K_SE for the course model, ε0 (tendon strain at F0) for Millard. */
export const CASE_PARAMS = [
  { id: 'k_se', label: 'Tendon stiffness', sym: 'K_SE', unit: 'N/m', min: 100, max: 100000, log: true,
    when: isCourse, field: 'model.k_se', get: (s) => s.model.k_se, set: (s, v) => { s.model.k_se = v; } },
  { id: 'strain', label: 'Tendon strain at F0', sym: 'ε0', unit: '', min: 0.003, max: 1, log: true, showsStiffness: true,
    when: (s) => isMillard(s) && !s.model.rigid_tendon, field: 'model.tendon_strain_at_one_norm_force',
    get: (s) => s.model.tendon_strain_at_one_norm_force, set: (s, v) => { s.model.tendon_strain_at_one_norm_force = v; } },
].map((p) => ({ scope: 'case', toUi: (x) => x, fromUi: (x) => x, ...p }));

/** Switch the excitation to another pattern, keeping its onset and level. */
export function setExcitationType(s, type) {
  const e = s.model.excitation;
  const onset = e.type === 'step' ? e.t_on : e.t_start;
  const level = { step: e.value, ramp: e.to, pulse_train: e.high }[e.type];
  if (type === 'step') s.model.excitation = { type, t_on: onset, before: 0, value: level };
  else if (type === 'ramp') s.model.excitation = { type, t_start: onset, t_stop: onset + 0.1, from: 0, to: level };
  else s.model.excitation = { type: 'pulse_train', t_start: onset, period: 0.1, width: 0.05, low: 0, high: level };
}
