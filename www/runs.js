// A run record: one case's result from the core, with what the page derives from it once —
// its tendon stiffness in N/m and how to name it, the muscle's architecture (for normalizing),
// and the tendon energy and power peaks (and for a joint, the torque peak and the moment arm
// at the start) the answer quotes.

import { fmt } from './format.js';
import { CASE_LETTERS } from './state.js';
import { CASE_COLORS } from './charts.js';

function columnMax(c) {
  let m = -Infinity;
  for (let i = 0; i < c.length; i += 1) if (c[i] > m) m = c[i];
  return m;
}

/**
 * The case's tendon in words: `text` for lane labels ("K_SE 500 N/m", "ε0 0.55 (500 N/m)") and
 * `name` for sentences ("K_SE = 500 N/m", "tendon stiffness ≈ 500 N/m", "a rigid tendon").
 * `def` is the case's stiffness control: the stiffness itself, or a parameter it is read from.
 */
function stiffnessWords(def, s, k) {
  const kText = Number.isFinite(k) ? `${fmt(k)} N/m` : 'rigid';
  let text = kText;
  if (def) text = def.showsStiffness ? `${def.sym} ${fmt(def.get(s))} (${kText})` : `${def.sym} ${kText}`;
  let name = 'a rigid tendon';
  if (Number.isFinite(k)) name = def && !def.showsStiffness ? `${def.sym} = ${fmt(k)} N/m` : `tendon stiffness ≈ ${fmt(k)} N/m`;
  return { text, name };
}

/** The record of `result` (core.simulate's) as case `i`; a `ghost` is a pinned copy. */
export function makeRun(core, params, result, i, ghost) {
  const s = result.scenario;
  const c = result.columns;
  const letter = CASE_LETTERS[i];
  const stiffness = core.tendonStiffness(s);
  const words = stiffnessWords(params.caseParam(s), s, stiffness);
  return {
    key: ghost ? `${letter}-pin` : letter,
    letter,
    label: ghost ? `${letter} pinned` : letter,
    color: CASE_COLORS[i],
    ghost,
    result,
    scenario: s,
    columns: c,
    summary: result.summary,
    stiffness,
    stiffnessText: words.text,
    stiffnessName: words.name,
    /** { optimal_length, tendon_slack_length, max_isometric_force } whatever the model */
    architecture: core.architecture(s),
    /** the load has a mass iff the core writes its position */
    hasMass: Boolean(c.mass_position),
    /** a segment on a pin joint (the core writes its angle) */
    isJoint: Boolean(c.joint_angle),
    derived: {
      peakTendonEnergy: columnMax(c.tendon_energy),
      finalTendonEnergy: c.tendon_energy[c.tendon_energy.length - 1],
      peakTendonPower: columnMax(c.tendon_power),
      shortening: c.muscle_length[0] - result.summary.min_muscle_length,
      // a joint's: the muscle's peak torque and the moment arm at the start
      peakMuscleTorque: c.muscle_torque ? columnMax(c.muscle_torque) : null,
      initialMomentArm: c.moment_arm ? c.moment_arm[0] : null,
      peakMomentArm: c.moment_arm ? columnMax(c.moment_arm) : null,
    },
  };
}
