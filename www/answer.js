// "How does the series elasticity help the muscle generate power?" — a plain-language
// answer written from the numbers of the runs on screen. Each claim is only made when the
// numbers support it, so the text stays true whatever the sliders say.

import { fmt } from './format.js';

const W = (x) => `${fmt(x)} W`;
const J = (x) => `${fmt(x)} J`;
const S = (x) => `${fmt(x)} s`;
const K = (r) => {
  if (!Number.isFinite(r.stiffness)) return 'a rigid tendon';
  return r.scenario.model.type === 'course' ? `K_SE = ${fmt(r.stiffness)} N/m` : `tendon stiffness ≈ ${fmt(r.stiffness)} N/m`;
};

/** Paragraphs (strings) answering the question for the current (non-pinned) runs. */
export function composeAnswer(runs) {
  if (!runs.length) return [];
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

  const amplifies = s.power_amplification > 1;
  out.push(`In case ${soft.letter} (${K(soft)}) the muscle's peak power is ${W(s.peak_muscle_power)}, and the mass receives up to ${W(s.peak_mass_power)}: ${fmt(s.power_amplification)} × the muscle's peak.`);
  if (amplifies) {
    out.push(`The mass can only get more power than the muscle makes at any instant because the tendon adds power of its own: while force builds, the muscle stretches the tendon and stores up to ${J(soft.derived.peakTendonEnergy)} in it; later the tendon recoils and returns that energy at up to ${W(soft.derived.peakTendonPower)} while the muscle keeps pulling. The tendon works like a catapult: it takes the muscle's work slowly and releases it quickly.`);
  } else {
    out.push(`Here the mass gets no more than the muscle's own peak power, so in this case the tendon does not amplify power (it stores at most ${J(soft.derived.peakTendonEnergy)}).`);
  }
  if (two) {
    const t = stiff.summary;
    out.push(`With the stiffer tendon (case ${stiff.letter}, ${K(stiff)}) the tendon stores at most ${J(stiff.derived.peakTendonEnergy)}, and the mass receives up to ${W(t.peak_mass_power)}, ${fmt(t.power_amplification)} × the muscle's peak of ${W(t.peak_muscle_power)}.`);
    if (s.power_amplification > t.power_amplification && soft.derived.peakTendonEnergy > stiff.derived.peakTendonEnergy) {
      out.push(`So in these runs more series elasticity means more stored energy and more power amplification (${fmt(s.power_amplification)} × against ${fmt(t.power_amplification)} ×).`);
    } else if (s.power_amplification < t.power_amplification) {
      out.push(`In these runs the stiffer tendon amplifies more (${fmt(t.power_amplification)} × against ${fmt(s.power_amplification)} ×): with these settings extra compliance does not help. Try a lighter or heavier mass, or another τ.`);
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
    out.push('Add a second case with another stiffness to compare.');
  }
  return out;
}
