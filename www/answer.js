// "How does the series elasticity help the muscle generate power?" — a plain-language
// answer written from the numbers of the runs on screen. Each claim is only made when the
// numbers support it, so the text stays true whatever the sliders say. Runs the core flags
// as unstable or unable to lift their mass are named and left out: no conclusion rests on them.

import { fmt } from './format.js';
import { runProblem, amplification } from './validity.js';

const W = (x) => `${fmt(x)} W`;
const J = (x) => `${fmt(x)} J`;
const S = (x) => `${fmt(x)} s`;
const K = (r) => r.stiffnessName; // "K_SE = 500 N/m", "tendon stiffness ≈ 500 N/m", "a rigid tendon"

const X = (ratio) => `${fmt(ratio)} ×`;

// why a flagged case is left out, for one case or several
const LEFT_OUT = {
  unstable: (one) => `the core flags ${one ? 'it' : 'them'} as numerically unstable`,
  cannot_lift: () => 'the core warns', // its warning says the muscle cannot lift the mass
};
/** What to change, naming only the control groups this page shows. */
const WHAT_IT_MEANS = {
  unstable: (shows) => `Such numbers are an artefact of the integrator, not physics; ${shows('numerics')
    ? 'a smaller Δt or the adaptive integrator (Numerics) gives a valid run.'
    : shows('compare') ? 'a softer tendon (Compare) gives a valid run.' : 'they are not results.'}`,
  cannot_lift: (shows) => `A mass the muscle cannot lift is moved by gravity (or hangs on passive tissue), not launched by the muscle, so its power says nothing about the tendon; ${
    [shows('load') ? 'a lighter mass (Load)' : null, shows('muscle') ? 'a larger F0max (Muscle)' : null].filter(Boolean).join(' or ') || 'other settings'} give a valid run.`,
};

/** One paragraph per problem: the cases it rules out, the core's words, and what to change. */
function exclusionNotes(flagged, shows) {
  const groups = new Map(); // cases with the same warning share a paragraph
  for (const { run, problem } of flagged) {
    const key = `${problem.kind}|${problem.warning}`;
    if (!groups.has(key)) groups.set(key, { problem, runs: [] });
    groups.get(key).runs.push(run);
  }
  return [...groups.values()].map(({ problem, runs }) => {
    const one = runs.length === 1;
    const who = one ? `Case ${runs[0].letter} (${K(runs[0])}) is` : `Cases ${runs.map((r) => r.letter).join(' and ')} are`;
    return `${who} left out of this answer because ${LEFT_OUT[problem.kind](one)}: "${problem.warning}". ${WHAT_IT_MEANS[problem.kind](shows)}`;
  });
}

/**
 * Paragraphs (strings) answering the question for the current (non-pinned) runs. `context`:
 * { shows(panel) → whether the page shows that panel (advice names only those), sweep: the
 * stiffness sweep's figures once it is done (see Views.sweepFigures), or null }.
 */
export function composeAnswer(runs, context = {}) {
  if (!runs.length) return [];
  const ctx = { shows: () => true, sweep: null, ...context };
  const checked = runs.map((run) => ({ run, problem: runProblem(run.summary) }));
  const valid = checked.filter((c) => !c.problem).map((c) => c.run);
  const notes = exclusionNotes(checked.filter((c) => c.problem), ctx.shows);
  if (!valid.length) {
    return [...notes, 'No conclusion can be drawn from the runs on screen: none of them is a valid case. Change the settings named above.'];
  }
  if (valid[0].isJoint) return [...notes, ...jointAnswer(valid, notes.length > 0)];
  const huxley = valid[0].scenario.model.type === 'huxley' ? [huxleyNote(valid)] : [];
  return [...notes, ...answerFrom(valid, notes.length > 0, ctx), ...huxley];
}

/** With Huxley's cross-bridges for Hill's element: where the force and the power come from. */
function huxleyNote(runs) {
  const r = runs[0];
  const s = r.summary;
  const energy = r.columns.atp_energy_rate;
  const peakEnergy = energy ? Math.max(...energy) : NaN;
  const spent = Number.isFinite(peakEnergy) ? ` Its bridges turn ATP over at up to ${W(peakEnergy)} while the fiber delivers at most ${W(s.peak_muscle_power)} of mechanical power; the rest is heat. How the energy rate grows with the speed of shortening (the Fenn effect) is in the Force–velocity experiment below.` : '';
  return `Here the contractile element is Huxley's (1957) cross-bridges, not Hill's equation: the force of case ${r.letter} is the pull of the bridges attached at each displacement x, and the fiber slides at the speed that keeps that force equal to the tendon's. The velocity is not looked up from a curve; it follows from the bridges' stiffness against the tendon's. Hill's hyperbola reappears as the steady state of the kinetics (Force–velocity below), so the tendon helps in the same way: it lets the bridges work near their best speed while it stores energy and gives it back to the load.${spent}`;
}

// ---- the joint -------------------------------------------------------------------------------

const DEG = 180 / Math.PI;
const A = (rad) => `${fmt(rad * DEG, 3)}°`;
const CM = (m) => `${fmt(m * 100, 3)} cm`;
const NM = (x) => `${fmt(x)} N·m`;
const RADS = (x) => `${fmt(x)} rad/s`;
/** The insertion distance: the setting the cases compare moment arms by. */
const arm = (r) => r.scenario.system.insertion[0];
/** "case A (insertion 4 cm from the joint, moment arm up to 3.97 cm)" */
const caseArm = (r) => `case ${r.letter} (insertion ${CM(arm(r))} from the joint, moment arm up to ${CM(r.derived.peakMomentArm)})`;
/** Two numbers differ by more than rounding. */
const differ = (a, b) => Math.abs(a - b) > 1e-6 * Math.max(Math.abs(a), Math.abs(b), 1e-12);

/** What one case's joint did: its torque, how far and how fast it turned, and how it stopped. */
function jointMotion(r, withTendon) {
  const s = r.summary;
  const sys = r.scenario.system;
  const start = sys.initial_angle;
  const stop = s.stop_reason === 'time_limit' ? `by t = ${S(s.stop_time)}` : `when it stopped at t = ${S(s.stop_time)} (${s.stop_reason_text})`;
  const who = `case ${r.letter} (moment arm ${CM(r.derived.initialMomentArm)} at the start, up to ${CM(r.derived.peakMomentArm)}${withTendon ? `; ${K(r)}` : ''})`;
  let text = `In ${who} the muscle's torque peaks at ${NM(r.derived.peakMuscleTorque)}`;
  if (s.final_joint_angle < start - 1 / DEG) {
    return `${text}, yet it cannot hold the segment and its load (${fmt(sys.load_mass)} kg at ${fmt(sys.load_distance)} m) up: the joint falls from ${A(start)} to ${A(s.final_joint_angle)} ${stop}.`;
  }
  text += `; the joint turns from ${A(start)} to ${A(s.final_joint_angle)} ${stop}, at up to ${RADS(s.peak_joint_angular_velocity)}`;
  return text + (s.time_to_90_degrees != null ? `, and takes ${S(s.time_to_90_degrees)} for its first 90°.` : ', and does not turn through 90°.');
}

/** Power at the joint against the muscle's own, for every case: a ratio above 1 is the tendon's recoil. */
function jointPowers(runs) {
  const rated = runs.filter((r) => r.summary.peak_muscle_power > 0).map((r) => ({ r, ratio: r.summary.peak_joint_power / r.summary.peak_muscle_power }));
  if (!rated.length) return [];
  const each = (x) => `${rated.length > 1 ? `in case ${x.r.letter} ` : ''}up to ${W(x.r.summary.peak_joint_power)}, ${X(x.ratio)} the muscle's peak of ${W(x.r.summary.peak_muscle_power)}`;
  const stored = rated.map((x) => `${J(x.r.derived.peakTendonEnergy)}${rated.length > 1 ? ` in ${x.r.letter}` : ''}`).join(', ');
  const out = [];
  const more = rated.filter((x) => x.ratio > 1);
  const less = rated.filter((x) => x.ratio <= 1);
  if (more.length) {
    out.push(`The joint (muscle torque × ω) receives more power than the muscle makes at any instant: ${more.map(each).join('; ')}. The tendon, stretched while the force built up (it stores up to ${stored}), recoils while the joint speeds up and adds its power to the muscle's.`);
  }
  if (less.length) {
    out.push(`${more.length ? 'But in' : 'In'} ${less.map((x) => `case ${x.r.letter}`).join(' and ')} the joint receives no more than the muscle's peak power (${less.map(each).join('; ')}): there the tendon does not amplify power.`);
  }
  return out;
}

/** Small against large moment arm: more torque, and whether the joint is faster or slower for it. */
function compareArms(small, big) {
  const a = small.summary;
  const b = big.summary;
  const out = [];
  const more = big.derived.peakMuscleTorque > small.derived.peakMuscleTorque;
  // the farther insertion is the larger moment arm only if its moment arm does peak higher
  const larger = big.derived.peakMomentArm > small.derived.peakMomentArm;
  const which = larger
    ? `The larger moment arm, ${caseArm(big)} against ${caseArm(small)},`
    : `The insertion farther from the joint, ${caseArm(big)} against ${caseArm(small)}, though its moment arm peaks lower,`;
  out.push(more
    ? `${which} turns the muscle's force into more torque: ${NM(big.derived.peakMuscleTorque)} at its peak against ${NM(small.derived.peakMuscleTorque)}.`
    : `${which} does not give more torque here (${NM(big.derived.peakMuscleTorque)} at its peak against ${NM(small.derived.peakMuscleTorque)}): its muscle pulls with less force.`);
  const fibres = b.norm_peak_muscle_velocity > a.norm_peak_muscle_velocity
    ? ` (here its fibres peak at ${fmt(b.norm_peak_muscle_velocity)} Lo/s against ${fmt(a.norm_peak_muscle_velocity)} Lo/s)`
    : '';
  const cost = `Every radian the joint turns takes r metres of muscle shortening (dL_MT/dθ = −r), so with a larger moment arm the same joint speed needs a faster-shortening muscle${fibres}, and the force–velocity curve lets a fast-shortening muscle pull less hard.`;
  if (b.peak_joint_angular_velocity < a.peak_joint_angular_velocity) {
    out.push(`But the joint is slower: it peaks at ${RADS(b.peak_joint_angular_velocity)} against ${RADS(a.peak_joint_angular_velocity)}. ${cost}`);
  } else {
    out.push(`And here the joint is faster too (${RADS(b.peak_joint_angular_velocity)} at its peak against ${RADS(a.peak_joint_angular_velocity)}): with this segment and load the extra torque matters more than the muscle's speed. A larger moment arm still costs speed: ${cost.charAt(0).toLowerCase()}${cost.slice(1)} Change the load mass (Load) to see how the balance shifts.`);
  }
  const turned = `By the end, case ${big.letter} has turned to ${A(b.final_joint_angle)} and case ${small.letter} to ${A(a.final_joint_angle)}`;
  if (a.time_to_90_degrees != null && b.time_to_90_degrees != null) {
    out.push(`${turned}; the first 90° take ${S(b.time_to_90_degrees)} against ${S(a.time_to_90_degrees)}.`);
  } else {
    const reached = [big, small].filter((r) => r.summary.time_to_90_degrees != null);
    out.push(`${turned}${reached.length ? `; only case ${reached[0].letter} turns through 90° (in ${S(reached[0].summary.time_to_90_degrees)})` : ''}.`);
  }
  return out;
}

/** Same moment arm, other tendons: what the compliance does to the joint. */
function compareTendons(soft, stiff) {
  const a = soft.summary;
  const b = stiff.summary;
  return [`With the more compliant tendon (case ${soft.letter}, ${K(soft)}) the tendon stores up to ${J(soft.derived.peakTendonEnergy)} and the joint peaks at ${RADS(a.peak_joint_angular_velocity)} and ${W(a.peak_joint_power)}; with the stiffer one (case ${stiff.letter}, ${K(stiff)}) it stores ${J(stiff.derived.peakTendonEnergy)} and the joint peaks at ${RADS(b.peak_joint_angular_velocity)} and ${W(b.peak_joint_power)}.`];
}

/** A throw: when, how fast and how far the load flew, and what share of the muscle's work it took. */
function throwText(r) {
  const s = r.summary;
  const sys = r.scenario.system;
  if (sys.release_angle == null) return null;
  if (s.release_time == null) return `Case ${r.letter} never reaches its release angle of ${A(sys.release_angle)}, so it does not throw the load.`;
  const share = s.muscle_work_at_release > 0 ? ` (${fmt((100 * s.load_kinetic_energy_at_release) / s.muscle_work_at_release, 3)} % of it)` : '';
  const range = Number.isFinite(s.release_range) ? `; it comes back to the joint's height ${fmt(s.release_range)} m from the joint` : '';
  return `Case ${r.letter} lets the ${fmt(sys.load_mass)} kg load go at t = ${S(s.release_time)} and θ = ${A(s.release_angle)}, at ${fmt(s.release_speed)} m/s, ${A(s.release_velocity_angle)} above the horizontal${range}. The muscle did ${J(s.muscle_work_at_release)} of work until then and the load leaves with ${J(s.load_kinetic_energy_at_release)}${share}.`;
}

/** The answer for a joint, from valid runs only. */
function jointAnswer(runs, someLeftOut) {
  const byArm = [...runs].sort((a, b) => arm(a) - arm(b));
  const tendons = runs.some((r) => differ(r.stiffness, runs[0].stiffness));
  const out = byArm.map((r) => jointMotion(r, tendons));
  const small = byArm[0];
  const big = byArm[byArm.length - 1];
  const arms = byArm.length > 1 && differ(arm(small), arm(big));
  if (arms) out.push(...compareArms(small, big));
  if (!arms && tendons) {
    const byK = [...runs].sort((a, b) => a.stiffness - b.stiffness);
    out.push(...compareTendons(byK[0], byK[byK.length - 1]));
  }
  out.push(...jointPowers(byArm));
  out.push(...byArm.map(throwText).filter(Boolean));
  const thrown = byArm.filter((r) => r.summary.release_time != null && Number.isFinite(r.summary.release_range));
  if (thrown.length > 1) {
    const sorted = [...thrown].sort((a, b) => a.summary.release_range - b.summary.release_range);
    const near = sorted[0];
    const far = sorted[sorted.length - 1];
    if (differ(near.summary.release_range, far.summary.release_range)) {
      const cause = arms && far === big ? ' The insertion farther from the joint throws farther.' : arms && far === small ? ' The insertion nearer the joint throws farther.' : '';
      out.push(`Case ${far.letter} throws farthest: ${fmt(far.summary.release_range)} m against ${fmt(near.summary.release_range)} m for case ${near.letter}, with a release speed of ${fmt(far.summary.release_speed)} m/s against ${fmt(near.summary.release_speed)} m/s.${cause}`);
    }
  }
  if (byArm.length < 2) {
    out.push(someLeftOut ? 'No other valid case is on screen to compare with.' : 'Add a second case with another insertion distance (Compare) to see what the moment arm does.');
  } else if (!arms) {
    out.push('The cases on screen have the same moment arm: give one another insertion distance (Compare) to see what the moment arm does.');
  }
  return out;
}

/** The value of column `name` of `run` at the row where column `by` peaks (null without both). */
function atPeakOf(run, by, name) {
  const b = run.columns[by];
  const c = run.columns[name];
  if (!b || !c) return null;
  let i = 0;
  for (let j = 1; j < b.length; j += 1) if (b[j] > b[i]) i = j;
  return c[i];
}

/** Where the muscle works when the mass gets its peak power: its speed, the load's, and fV and fL there. */
function launchPoint(run) {
  const get = (name) => atPeakOf(run, 'mass_power', name);
  const p = { vM: get('muscle_velocity'), vLoad: get('mass_velocity'), fV: get('force_velocity_multiplier'), fL: get('active_force_length_multiplier') };
  return [p.vM, p.vLoad, p.fV].every(Number.isFinite) && p.vLoad > 0 ? p : null;
}

const MS = (x) => `${fmt(x, 3)} m/s`;
const kText = (k) => `${fmt(k, 3)} N/m`;

/** The energy of a run with both ends fixed: the muscle's work ends up in the tendon, and what a difference between them is. */
function isometricEnergy(run) {
  const s = run.summary;
  const work = s.muscle_work;
  const stored = run.derived.finalTendonEnergy;
  const text = `With both ends fixed the muscle can only shorten by stretching the tendon, so its work ends up in the tendon: in case ${run.letter} (${K(run)}) the muscle does ${J(work)} of work and the tendon holds ${J(stored)} at the end.`;
  const diff = Math.abs(stored - work);
  const relative = diff / Math.max(Math.abs(stored), Math.abs(work), 1e-300);
  const integ = run.scenario.integrator;
  // the course model has no passive or damping element: with fixed ends the two are equal in exact arithmetic
  if (run.scenario.model.type !== 'course' || relative < 1e-4) return text;
  if (integ.method === 'dopri45') return `${text} They differ by ${J(diff)} (${fmt(100 * relative, 2)} %), within the adaptive integrator's tolerance.`;
  const method = integ.method === 'euler' ? 'forward Euler' : 'Runge–Kutta 4';
  return `${text} In exact arithmetic the two are equal; the ${J(diff)} (${fmt(100 * relative, 2)} %) between them is the integrator's error: ${method} with Δt = ${S(integ.dt)} sums the work step by step from each step's starting force. A smaller Δt shrinks it, and the adaptive integrator makes it vanish to its tolerance.`;
}

/** What the stiffness sweep says about an optimum, or null when it has not run (or found none to quote). */
function optimumText(sweep, runs) {
  if (!sweep || sweep.best == null) return null;
  const { best, lowest, highest, total, adaptive, mass } = sweep;
  const at = (p) => `${W(p.massPower)} at ${kText(p.k)}${p.amplification != null ? `, ${X(p.amplification)} the muscle's peak` : ''}`;
  const runsText = `${total} runs${adaptive ? `, ${adaptive} of them with the adaptive integrator` : ''}`;
  const massText = mass != null ? ` for this ${fmt(mass)} kg mass` : '';
  if (best.k > lowest.k && best.k < highest.k) {
    const cases = runs.filter((r) => Number.isFinite(r.stiffness));
    const near = cases.length ? ` The cases on screen are at ${cases.map((r) => `${fmt(r.stiffness)} N/m`).join(' and ')}.` : '';
    return `But more compliance is not always better: there is an optimum stiffness${massText}. The stiffness sweep (${runsText}) gives the mass the most peak power, ${W(best.massPower)}, at K_SE ≈ ${kText(best.k)}; softer tendons give less (${at(lowest)}), and so do stiffer ones (${at(highest)}).${near}`;
  }
  const where = best.k <= lowest.k ? 'softest' : 'stiffest';
  return `The stiffness sweep (${runsText}) gives the mass the most peak power with the ${where} tendon it tried, ${at(best)}: within ${kText(lowest.k)} to ${kText(highest.k)} it finds no optimum in between.`;
}

/** The answer from valid runs only; `someLeftOut` changes the advice when one run remains. */
function answerFrom(runs, someLeftOut, ctx) {
  const sorted = [...runs].sort((a, b) => a.stiffness - b.stiffness);
  const soft = sorted[0];
  const stiff = sorted[sorted.length - 1];
  const two = sorted.length > 1 && stiff.stiffness > soft.stiffness;
  const out = [];
  const s = soft.summary;
  const compare = ctx.shows('compare') ? ' (Compare)' : '';

  if (s.peak_mass_power == null) {
    // isometric: nothing to amplify, but the tendon decides how much the muscle can shorten
    out.push(isometricEnergy(soft));
    if (two) {
      const t = stiff.summary;
      out.push(`The compliant tendon lets the muscle shorten by ${fmt(soft.derived.shortening)} m with a peak power of ${W(s.peak_muscle_power)}; with ${K(stiff)} (case ${stiff.letter}) it shortens by ${fmt(stiff.derived.shortening)} m with a peak power of ${W(t.peak_muscle_power)}.`);
      if (s.time_to_90_percent_force != null && t.time_to_90_percent_force != null) {
        const faster = t.time_to_90_percent_force < s.time_to_90_percent_force;
        out.push(`${faster ? 'The stiffer tendon transmits force sooner' : 'The force rise time'}: t90 = ${S(t.time_to_90_percent_force)} with ${K(stiff)} against ${S(s.time_to_90_percent_force)} with ${K(soft)}.`);
      }
    }
    out.push(ctx.shows('scenario')
      ? 'There is no load here to receive the power: Part 2 (a mass; Start here, or Preset) shows whether the tendon amplifies it.'
      : 'There is no load here to receive the power: that is Part 2, with a mass.');
    return out;
  }

  const ampSoft = amplification(s);
  out.push(`In case ${soft.letter} (${K(soft)}) the mass receives up to ${W(s.peak_mass_power)}${
    ampSoft == null ? '.' : `, ${X(ampSoft)} the muscle's own peak power of ${W(s.peak_muscle_power)}.`}`);
  if (ampSoft == null) {
    out.push('With no muscle power there is no ratio to give, and nothing for the tendon to amplify.');
  } else if (ampSoft > 1) {
    out.push(`The mass can get more power than the muscle makes at any instant only because the tendon is a second source of power: while the force builds, the muscle stretches the tendon and stores up to ${J(soft.derived.peakTendonEnergy)} in it; as the mass speeds up the tendon shortens again and returns that energy at up to ${W(soft.derived.peakTendonPower)}, on top of the muscle's own power. It takes the muscle's work slowly and gives it back quickly, like a catapult.`);
  } else {
    out.push(`Here the mass gets no more than the muscle's own peak power, so in this case the tendon does not amplify power (it stores at most ${J(soft.derived.peakTendonEnergy)}).`);
  }
  if (two) {
    const t = stiff.summary;
    const ampStiff = amplification(t);
    out.push(`With the stiffer tendon (case ${stiff.letter}, ${K(stiff)}) the tendon stores at most ${J(stiff.derived.peakTendonEnergy)}, and the mass receives up to ${W(t.peak_mass_power)}${
      ampStiff == null ? ', with no muscle power to compare it with.' : `, ${X(ampStiff)} the muscle's peak of ${W(t.peak_muscle_power)}.`}`);
    // the muscle's own peak, and where it works while the mass is launched
    if (s.peak_muscle_power < t.peak_muscle_power) {
      let why = '';
      const a = launchPoint(soft);
      const b = launchPoint(stiff);
      if (a && b && a.vM / a.vLoad < b.vM / b.vLoad && a.fV > b.fV) {
        const fl = Number.isFinite(a.fL) ? ` and at fL = ${fmt(a.fL, 3)} of its force–length curve` : '';
        why = ` When the mass gets its peak power, case ${soft.letter}'s muscle shortens at only ${MS(a.vM)} while the mass moves at ${MS(a.vLoad)}: the tendon's recoil makes up the difference. So the muscle works at a slow, high-force point of its force–velocity curve (fV = ${fmt(a.fV, 3)}, against ${fmt(b.fV, 3)} in case ${stiff.letter})${fl}, where it pulls hard but, shortening slowly, makes less power (F·v).`;
      }
      out.push(`The muscle's own peak power is lower with the compliant tendon: ${W(s.peak_muscle_power)} against ${W(t.peak_muscle_power)}.${why}`);
    } else if (s.peak_muscle_power > t.peak_muscle_power) {
      out.push(`Here the muscle's own peak power is higher with the compliant tendon too: ${W(s.peak_muscle_power)} against ${W(t.peak_muscle_power)}.`);
    }
    const both = ampSoft != null && ampStiff != null;
    if (both && ampSoft > ampStiff) {
      out.push(`In these two runs the compliant tendon amplifies more (${X(ampSoft)} against ${X(ampStiff)}).`);
    } else if (both && ampSoft < ampStiff) {
      out.push(`In these runs the stiffer tendon amplifies more (${X(ampStiff)} against ${X(ampSoft)}): with these settings the extra compliance does not help.`);
    }
    if (s.peak_mass_power > t.peak_mass_power) {
      out.push(`The mass also gets more peak power with the compliant tendon (${W(s.peak_mass_power)} against ${W(t.peak_mass_power)}).`);
    } else if (s.peak_mass_power < t.peak_mass_power) {
      out.push(`In absolute terms the mass gets more peak power with the stiffer tendon (${W(t.peak_mass_power)} against ${W(s.peak_mass_power)}).`);
    }
  } else {
    out.push(someLeftOut
      ? 'No other valid case is on screen to compare with.'
      : `Add a second case with another stiffness${compare} to compare.`);
  }
  const optimum = optimumText(ctx.sweep, runs);
  if (optimum) out.push(optimum);
  if (two && s.time_to_90_percent_force != null && stiff.summary.time_to_90_percent_force != null
    && s.time_to_90_percent_force > stiff.summary.time_to_90_percent_force) {
    out.push(`The price of compliance is a slower force rise: t90 = ${S(s.time_to_90_percent_force)} with ${K(soft)} against ${S(stiff.summary.time_to_90_percent_force)} with ${K(stiff)}.`);
  }
  return out;
}
