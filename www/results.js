// The results table: one column per run, every number straight from the wasm summary
// (or, for the stiffness, from the core's tendon curve). Cells carry data-value with the
// unrounded number so tests can compare against the CLI. A figure that means nothing (a run
// that went numerically unstable, a ratio 0/0) is shown as "—", not as a number.

import { h, clear } from './dom.js';
import { fmt } from './format.js';
import { amplification, isUnstable } from './validity.js';

const NOT_SHOWN = 'Not shown: the core flagged this run as numerically unstable (see the stop reason), so its figures are not results.';

const METRICS = [
  { key: 'stiffness', label: 'Tendon stiffness', unit: 'N/m', input: true, get: (r) => r.stiffness },
  { key: 'peak_muscle_force', label: 'Peak muscle force', unit: 'N' },
  { key: 'time_to_90_percent_force', label: 'Time to 90 % of the force rise, t90', unit: 's' },
  { key: 'peak_muscle_power', label: 'Peak muscle power', unit: 'W' },
  { key: 'muscle_work', label: 'Muscle work', unit: 'J' },
  { key: 'peak_mass_power', label: 'Peak mass power', unit: 'W', mass: true },
  { key: 'power_amplification', label: 'Power amplification (peak mass ÷ peak muscle power)', unit: '×', mass: true, get: (r) => amplification(r.summary) },
  { key: 'peak_mass_velocity', label: 'Peak mass velocity', unit: 'm/s', mass: true },
  { key: 'peak_tendon_energy', label: 'Peak tendon elastic energy', unit: 'J', get: (r) => r.derived.peakTendonEnergy },
  // a joint's (joint: true), and a throw's (release: true)
  { key: 'initial_moment_arm', label: 'Moment arm at the start, r₀', unit: 'm', joint: true, get: (r) => r.derived.initialMomentArm },
  { key: 'peak_moment_arm', label: 'Largest moment arm', unit: 'm', joint: true, get: (r) => r.derived.peakMomentArm },
  { key: 'peak_muscle_torque', label: 'Peak muscle torque', unit: 'N·m', joint: true, get: (r) => r.derived.peakMuscleTorque },
  { key: 'final_joint_angle', label: 'Final joint angle', unit: 'rad', joint: true, degrees: true },
  { key: 'time_to_90_degrees', label: 'Time to 90° of flexion', unit: 's', joint: true, none: 'not reached' },
  { key: 'peak_joint_angular_velocity', label: 'Peak joint angular velocity', unit: 'rad/s', joint: true },
  { key: 'peak_joint_power', label: 'Peak joint power (muscle torque × ω)', unit: 'W', joint: true },
  { key: 'release_time', label: 'Release time', unit: 's', release: true, none: 'not released' },
  { key: 'release_angle', label: 'Release angle θ', unit: 'rad', release: true, degrees: true },
  { key: 'release_speed', label: 'Release speed', unit: 'm/s', release: true },
  { key: 'release_velocity_angle', label: 'Release velocity above horizontal', unit: 'rad', release: true, degrees: true },
  { key: 'release_range', label: 'Range (back to the joint\'s height)', unit: 'm', release: true },
  { key: 'muscle_work_at_release', label: 'Muscle work until release', unit: 'J', release: true },
  { key: 'load_kinetic_energy_at_release', label: 'Load kinetic energy at release', unit: 'J', release: true },
];

const DEG = 180 / Math.PI;

const METHOD = {
  euler: (i) => `forward Euler, Δt = ${fmt(i.dt)} s`,
  rk4: (i) => `Runge–Kutta 4, Δt = ${fmt(i.dt)} s`,
  dopri45: (i) => `adaptive, tolerance ${fmt(i.tolerance)}`,
};

/**
 * Why and when a run stopped. An unstable run keeps only its trusted rows, so its stop time is the
 * last of those, not the time the core's warning names (where the instability was seen): say which.
 */
function stopText(s) {
  if (s.stop_reason === 'unstable') return `${s.stop_reason_text}; rows kept up to t = ${fmt(s.stop_time)} s (the warning says when it was detected)`;
  return `${s.stop_reason_text} at t = ${fmt(s.stop_time)} s`;
}

/** The figure of `metric` for `run`, or null when it is not meaningful. */
function figure(run, metric) {
  if (!metric.input && isUnstable(run.summary)) return null;
  return metric.get ? metric.get(run) : run.summary[metric.key];
}

export function renderResults(container, runs) {
  clear(container);
  if (!runs.length) return;
  const anyMass = runs.some((r) => r.summary.peak_mass_power != null);
  const anyJoint = runs.some((r) => r.isJoint);
  const anyRelease = runs.some((r) => r.scenario.system.release_angle != null);
  const shownMetric = (m) => (!m.mass || anyMass) && (!m.joint || anyJoint) && (!m.release || anyRelease);
  const head = h('tr', {}, h('th', { attrs: { scope: 'col' }, text: 'Quantity' }),
    runs.map((r) => h('th', { attrs: { scope: 'col' }, class: r.ghost ? 'hs-ghost' : '' },
      h('span', { class: 'hs-swatch', style: { background: r.color, opacity: r.ghost ? '0.45' : '1' } }), r.caseLabel ?? r.label)));
  const rows = METRICS.filter(shownMetric).map((m) => h('tr', {},
    h('th', { attrs: { scope: 'row' } }, m.label, m.unit ? h('span', { class: 'hs-unit', text: ` [${m.unit}]` }) : null),
    runs.map((r) => {
      const v = figure(r, m);
      const unstable = !m.input && isUnstable(r.summary);
      const title = unstable ? NOT_SHOWN : null;
      // an angle also in degrees; a figure the run has none of says why (a joint short of 90°, a load not let go)
      const text = v == null && m.none && !unstable ? m.none : fmt(v);
      return h('td', { dataset: { metric: m.key, case: r.key, value: v == null ? '' : String(v) }, attrs: { title } },
        text, m.degrees && v != null ? h('span', { class: 'hs-deg', text: ` (${fmt(v * DEG)}°)` }) : null);
    })));
  const stop = h('tr', {}, h('th', { attrs: { scope: 'row' }, text: 'Stop reason' }),
    runs.map((r) => h('td', { class: 'hs-stop', dataset: { metric: 'stop_reason', case: r.key, value: r.summary.stop_reason },
      text: stopText(r.summary) })));
  const integrators = h('tr', {}, h('th', { attrs: { scope: 'row' }, text: 'Integrator' }),
    runs.map((r) => h('td', { class: 'hs-stop', dataset: { metric: 'integrator', case: r.key, value: r.scenario.integrator.method },
      text: `${METHOD[r.scenario.integrator.method]?.(r.scenario.integrator) ?? r.scenario.integrator.method}${r.fallback ? ' (too stiff for the fixed step)' : ''}` })));
  const table = h('table', { class: 'hs-table' }, h('thead', {}, head), h('tbody', {}, rows, stop, integrators));
  container.append(h('div', { class: 'hs-table-wrap', attrs: { tabindex: '0', role: 'region', 'aria-label': 'Results table' } }, table));
  const warnings = runs.flatMap((r) => r.summary.warnings.map((w) => `${r.label}: ${w.message}`));
  if (warnings.length) {
    container.append(h('ul', { class: 'hs-warnings', attrs: { 'aria-label': 'Warnings' } }, warnings.map((w) => h('li', { text: w }))));
  }
}
