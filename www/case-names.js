// What tells the runs on screen apart, in words for legends, lane labels and exported files:
// each run is named by the settings in which it differs from the others ("K_SE = 500 N/m",
// "K_SE = 500 N/m, τ = 0.05 s" for a pin made before τ changed), and by its tendon when
// nothing differs. Values come from the runs' complete scenarios and the core's stiffness.

import { fmt } from './format.js';
import { labelOf } from './labels.js';

const DEG = 180 / Math.PI;
const num = (x, unit) => `${fmt(x)}${unit ? ` ${unit}` : ''}`;

/** The tendon in words: K_SE for the course model, ε0 (strain at F0max) for Millard. */
export function tendonText(run) {
  const m = run.scenario.model;
  if (m.rigid_tendon) return 'rigid tendon';
  if (m.k_se != null) return `K_SE = ${num(m.k_se, 'N/m')}`;
  if (m.tendon_strain_at_one_norm_force != null) return `ε0 = ${fmt(m.tendon_strain_at_one_norm_force, 3)}`;
  return Number.isFinite(run.stiffness) ? `K ≈ ${num(run.stiffness, 'N/m')}` : 'rigid tendon';
}

const METHOD = { euler: 'Euler', rk4: 'RK4', dopri45: 'adaptive' };

// the settings a run is named by, in this order
const SETTINGS = [
  { id: 'model', text: (r) => labelOf('model', r.scenario.model.type) },
  { id: 'system', text: (r) => labelOf('system', r.scenario.system.type) },
  { id: 'tendon', text: tendonText },
  { id: 'insertion', text: (r) => (r.scenario.system.insertion ? `insertion ${num(r.scenario.system.insertion[0] * 100, 'cm')}` : null) },
  { id: 'tau', text: (r) => (r.scenario.model.tau != null ? `τ = ${num(r.scenario.model.tau, 's')}` : r.scenario.model.tau_act != null ? `τ_act = ${num(r.scenario.model.tau_act, 's')}` : null) },
  { id: 'mass', text: (r) => (r.scenario.system.mass != null ? `m = ${num(r.scenario.system.mass, 'kg')}` : r.scenario.system.load_mass != null ? `load ${num(r.scenario.system.load_mass, 'kg')}` : null) },
  { id: 'f0', text: (r) => `F0max = ${num(r.scenario.model.max_isometric_force, 'N')}` },
  { id: 'pennation', text: (r) => (r.scenario.model.pennation_angle_at_optimal != null ? `φ0 = ${fmt(r.scenario.model.pennation_angle_at_optimal * DEG)}°` : null) },
  { id: 'integrator', text: (r) => { const i = r.scenario.integrator; return `${METHOD[i.method] ?? i.method}${i.dt != null ? ` Δt = ${num(i.dt, 's')}` : ''}`; } },
];

/**
 * Name each run by what differs between `runs` (cases and pins together): sets run.name
 * ("K_SE = 500 N/m") and run.caseLabel ("A: K_SE = 500 N/m", "A pinned: K_SE = 500 N/m, τ = 0.05 s").
 */
export function nameRuns(runs) {
  const texts = runs.map((r) => SETTINGS.map((st) => st.text(r)));
  const differs = SETTINGS.map((st, j) => new Set(texts.map((t) => t[j])).size > 1);
  const tendon = SETTINGS.findIndex((st) => st.id === 'tendon');
  runs.forEach((r, i) => {
    const parts = texts[i].filter((t, j) => differs[j] && t != null);
    r.name = parts.length ? parts.join(', ') : texts[i][tendon];
    r.caseLabel = `${r.letter}${r.ghost ? ' pinned' : ''}: ${r.name}`;
  });
  return runs;
}
