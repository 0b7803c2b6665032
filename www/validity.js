// Which runs can be read as physics. The core flags two kinds of run whose numbers must not
// be used to answer "does the tendon amplify power?": a fixed-step solution that went
// numerically unstable (its numbers are an artefact of the integrator), and a load the
// muscle cannot lift (the mass falls, so its power comes from gravity, not the muscle).
// Both are read from the core's codes (summary.stop_reason, warning.code), never its wording.

import { fmt } from './format.js';

/** A run stopped for this reason is a numerical artefact. */
export const UNSTABLE = 'unstable';
const CANNOT_LIFT = 'cannot_lift';

/**
 * Why a run's numbers are not physics: { kind: 'unstable' | 'cannot_lift', warning } with the
 * core's own words, or null for a valid run.
 */
export function runProblem(summary) {
  const unstable = summary.warnings.find((w) => w.code === UNSTABLE);
  if (summary.stop_reason === UNSTABLE || unstable) {
    return { kind: UNSTABLE, warning: unstable?.message ?? `${summary.stop_reason_text} at t = ${fmt(summary.stop_time)} s` };
  }
  const heavy = summary.warnings.find((w) => w.code === CANNOT_LIFT);
  return heavy ? { kind: CANNOT_LIFT, warning: heavy.message } : null;
}

export const isUnstable = (summary) => runProblem(summary)?.kind === UNSTABLE;

/** Peak mass power ÷ peak muscle power, or null when that is 0/0 or there is no mass. */
export function amplification(summary) {
  if (summary.power_amplification == null || !(summary.peak_muscle_power > 0)) return null;
  return summary.power_amplification;
}
