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
const WHAT_IT_MEANS = {
  unstable: 'Such numbers are an artefact of the integrator, not physics; a smaller Δt or the adaptive integrator (Numerics) gives a valid run.',
  cannot_lift: 'A mass the muscle cannot lift is moved by gravity (or hangs on passive tissue), not launched by the muscle, so its power says nothing about the tendon; a lighter mass (Load) or a larger F0max (Muscle) gives a valid run.',
};

/** One paragraph per problem: the cases it rules out, the core's words, and what to change. */
function exclusionNotes(flagged) {
  const groups = new Map(); // cases with the same warning share a paragraph
  for (const { run, problem } of flagged) {
    const key = `${problem.kind}|${problem.warning}`;
    if (!groups.has(key)) groups.set(key, { problem, runs: [] });
    groups.get(key).runs.push(run);
  }
  return [...groups.values()].map(({ problem, runs }) => {
    const one = runs.length === 1;
    const who = one ? `Case ${runs[0].letter} (${K(runs[0])}) is` : `Cases ${runs.map((r) => r.letter).join(' and ')} are`;
    return `${who} left out of this answer because ${LEFT_OUT[problem.kind](one)}: "${problem.warning}". ${WHAT_IT_MEANS[problem.kind]}`;
  });
}

/** Paragraphs (strings) answering the question for the current (non-pinned) runs. */
export function composeAnswer(runs) {
  if (!runs.length) return [];
  const checked = runs.map((run) => ({ run, problem: runProblem(run.summary) }));
  const valid = checked.filter((c) => !c.problem).map((c) => c.run);
  const notes = exclusionNotes(checked.filter((c) => c.problem));
  if (!valid.length) {
    return [...notes, 'No conclusion can be drawn from the runs on screen: none of them is a valid case. Change the settings named above.'];
  }
  return [...notes, ...answerFrom(valid, notes.length > 0)];
}

/** The answer from valid runs only; `someLeftOut` changes the advice when one run remains. */
function answerFrom(runs, someLeftOut) {
  const sorted = [...runs].sort((a, b) => a.stiffness - b.stiffness);
  const soft = sorted[0];
  const stiff = sorted[sorted.length - 1];
  const two = sorted.length > 1 && stiff.stiffness > soft.stiffness;
  const out = [];
  const s = soft.summary;

  if (s.peak_mass_power == null) {
    // isometric: nothing to amplify, but the tendon decides how much the muscle can shorten
    out.push(`With both ends fixed the muscle can only shorten by stretching the tendon, so its work ends up in the tendon: in case ${soft.letter} (${K(soft)}) the muscle does ${J(s.muscle_work)} of work and the tendon holds ${J(soft.derived.finalTendonEnergy)} at the end.`);
    if (two) {
      const t = stiff.summary;
      out.push(`The compliant tendon lets the muscle shorten by ${fmt(soft.derived.shortening)} m with a peak power of ${W(s.peak_muscle_power)}; with ${K(stiff)} (case ${stiff.letter}) it shortens by ${fmt(stiff.derived.shortening)} m with a peak power of ${W(t.peak_muscle_power)}.`);
      if (s.time_to_90_percent_force != null && t.time_to_90_percent_force != null) {
        const faster = t.time_to_90_percent_force < s.time_to_90_percent_force;
        out.push(`${faster ? 'The stiffer tendon transmits force sooner' : 'The force rise time'}: t90 = ${S(t.time_to_90_percent_force)} with ${K(stiff)} against ${S(s.time_to_90_percent_force)} with ${K(soft)}.`);
      }
    }
    out.push('There is no load here to receive the power: choose the horizontal or the suspended mass to see whether the tendon amplifies it.');
    return out;
  }

  const ampSoft = amplification(s);
  out.push(`In case ${soft.letter} (${K(soft)}) the muscle's peak power is ${W(s.peak_muscle_power)}, and the mass receives up to ${W(s.peak_mass_power)}${
    ampSoft == null ? '.' : `: ${X(ampSoft)} the muscle's peak.`}`);
  if (ampSoft == null) {
    out.push('With no muscle power there is no ratio to give, and nothing for the tendon to amplify.');
  } else if (ampSoft > 1) {
    out.push(`The mass can only get more power than the muscle makes at any instant because the tendon adds power of its own: while force builds, the muscle stretches the tendon and stores up to ${J(soft.derived.peakTendonEnergy)} in it; later the tendon recoils and returns that energy at up to ${W(soft.derived.peakTendonPower)} while the muscle keeps pulling. The tendon works like a catapult: it takes the muscle's work slowly and releases it quickly.`);
  } else {
    out.push(`Here the mass gets no more than the muscle's own peak power, so in this case the tendon does not amplify power (it stores at most ${J(soft.derived.peakTendonEnergy)}).`);
  }
  if (two) {
    const t = stiff.summary;
    const ampStiff = amplification(t);
    out.push(`With the stiffer tendon (case ${stiff.letter}, ${K(stiff)}) the tendon stores at most ${J(stiff.derived.peakTendonEnergy)}, and the mass receives up to ${W(t.peak_mass_power)}${
      ampStiff == null ? ', with no muscle power to compare it with.' : `, ${X(ampStiff)} the muscle's peak of ${W(t.peak_muscle_power)}.`}`);
    const both = ampSoft != null && ampStiff != null;
    if (both && ampSoft > ampStiff && soft.derived.peakTendonEnergy > stiff.derived.peakTendonEnergy) {
      out.push(`So in these runs more series elasticity means more stored energy and more power amplification (${X(ampSoft)} against ${X(ampStiff)}).`);
    } else if (both && ampSoft < ampStiff) {
      out.push(`In these runs the stiffer tendon amplifies more (${X(ampStiff)} against ${X(ampSoft)}): with these settings extra compliance does not help. Try a lighter or heavier mass, or another τ.`);
    }
    if (s.peak_mass_power > t.peak_mass_power) {
      out.push(`The mass also gets more peak power with the compliant tendon (${W(s.peak_mass_power)} against ${W(t.peak_mass_power)}).`);
    } else {
      out.push(`In absolute terms the mass gets more peak power with the stiffer tendon (${W(t.peak_mass_power)} against ${W(s.peak_mass_power)}).`);
    }
    if (s.time_to_90_percent_force != null && t.time_to_90_percent_force != null && s.time_to_90_percent_force > t.time_to_90_percent_force) {
      out.push(`The price of compliance is a slower force rise: t90 = ${S(s.time_to_90_percent_force)} against ${S(t.time_to_90_percent_force)}.`);
    }
  } else {
    out.push(someLeftOut
      ? 'No other valid case is on screen to compare with.'
      : 'Add a second case with another stiffness to compare.');
  }
  return out;
}
