// Which runs can be read as physics. The core flags two kinds of run whose numbers must not
// be used to answer "does the tendon amplify power?": a fixed-step solution that went
// numerically unstable (its numbers are an artefact of the integrator), and a load the
// muscle cannot lift (the mass falls, so its power comes from gravity, not the muscle).

import { fmt } from './format.js';

const UNSTABLE = /unstable/i;
const CANNOT_LIFT = /cannot (lift|hold)/i;

/**
 * Why a run's numbers are not physics: { kind: 'unstable' | 'cannot-lift', warning } with the
 * core's own words, or null for a valid run.
 */
export function runProblem(summary) {
  const unstable = summary.warnings.find((w) => UNSTABLE.test(w));
  if (summary.stop_reason === 'unstable' || unstable) {
    return { kind: 'unstable', warning: unstable ?? `${summary.stop_reason_text} at t = ${fmt(summary.stop_time)} s` };
  }
  const heavy = summary.warnings.find((w) => CANNOT_LIFT.test(w));
  return heavy ? { kind: 'cannot-lift', warning: heavy } : null;
}

export const isUnstable = (summary) => runProblem(summary)?.kind === 'unstable';

/** Peak mass power ÷ peak muscle power, or null when that is 0/0 or there is no mass. */
export function amplification(summary) {
  if (summary.power_amplification == null || !(summary.peak_muscle_power > 0)) return null;
  return summary.power_amplification;
}
