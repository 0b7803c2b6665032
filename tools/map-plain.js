// The bare plain-JS baseline of a map point (issue 17): the course model's forward-Euler run
// (the same steps, operation for operation, as tools/course-plain.js and the Rust driver),
// keeping only the summary figures a map shows: peak tendon force, peak muscle power, peak
// mass power, power amplification, muscle work and stop time. No columns, no stability watch,
// no energy balance, no validation: the floor a map point could reach in JS.
// tools/bench-map.mjs checks its figures against wasm map() (~1e-12) before timing it.

const KNOT_X = [0.5, 0.7, 0.8, 1.0, 1.5];
const KNOT_Y = [0.0, 0.8, 1.0, 1.0, 0.0];
const MIN_POSITIVE = 2.2250738585072014e-308;

function activeForceLength(x) {
  if (!(x > 0.5 && x < 1.5)) return 0.0;
  for (let i = 0; i < 4; i++) {
    const x1 = KNOT_X[i + 1];
    if (x <= x1) {
      const x0 = KNOT_X[i], y0 = KNOT_Y[i], y1 = KNOT_Y[i + 1];
      return y0 + ((y1 - y0) * (x - x0)) / (x1 - x0);
    }
  }
  return 0.0;
}

/** Summary figures of one course Part 2 run with `kse` [N/m] and `mass` [kg] set. */
export function summaryCourse(scenario, kse, mass) {
  const m = scenario.model, sys = scenario.system;
  const f0 = m.max_isometric_force, lo = m.optimal_length, slack = m.tendon_slack_length;
  const a = m.hill_a, b = m.hill_b, tau = m.tau;
  const lmt0 = sys.initial_musculotendon_length ?? lo + slack;
  const dt = scenario.integrator.dt, tEnd = scenario.t_end;
  const stopLength = scenario.stop_norm_muscle_length == null ? -Infinity : scenario.stop_norm_muscle_length * lo;
  const total = Math.max(Math.ceil(tEnd / dt - 1e-9), 1);
  let L = lo, lmt = lmt0, vmt = 0.0, work = 0.0, t = 0.0;
  let peakForce = 0, peakPower = -Infinity, peakMassPower = -Infinity, Fm = 0, vel = 0;
  for (let n = 0; n <= total; n++) {
    if (n > 0) {
      const h = n === total ? tEnd - dt * (n - 1) : dt;
      const dv = -Fm / mass;
      lmt += h * vmt;
      vmt += h * dv;
      L -= h * vel;
      work += h * (Fm * vel);
      t = n === total ? tEnd : dt * n;
    }
    const alpha = t <= 0 ? 0.0 : 1.0 - Math.exp(-t / tau);
    const stretch = (lmt - (lo + slack)) - (L - lo);
    Fm = kse * Math.max(stretch, 0.0);
    const fl = activeForceLength(L / lo);
    vel = (b * (alpha * fl - Fm / f0)) / Math.max(Fm / f0 + a, MIN_POSITIVE) * lo;
    if (Fm > peakForce) peakForce = Fm;
    const p = Fm * vel;
    if (p > peakPower) peakPower = p;
    const pm = Fm * -vmt;
    if (pm > peakMassPower) peakMassPower = pm;
    if (L <= stopLength) break;
  }
  return { peak_tendon_force: peakForce, peak_muscle_power: peakPower, peak_mass_power: peakMassPower, power_amplification: peakPower > 0 ? peakMassPower / peakPower : 0, muscle_work: work, stop_time: t };
}
