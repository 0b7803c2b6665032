// A straightforward plain-JavaScript implementation of hillsim's course model (the BME 355
// assignment), for benchmarking the wasm build against. It follows src/systems/muscle.rs
// (course_sample), src/systems/mod.rs (the forward-Euler driver and the recorder) and
// src/curves/course.rs operation for operation, so it produces the same columns as
// `simulate()` to rounding (tools/bench-wasm.mjs checks ~1e-12 before timing). Like the Rust
// driver, it evaluates the muscle once per step and takes the Euler slope from that sample.
// What it leaves out (the Rust run has them): the stability watch, the per-row force residual
// and clamp flags, the energy-balance check and most of the summary.
//
// Scope: model.type "course" with the length state (force_state false), systems "isometric"
// and "mass" (horizontal, no gravity), integrator "euler". Anything else throws.
//
//   import { simulateCourse } from './course-plain.js';
//   const run = simulateCourse(presetScenarioObject);  // {names, columns, data, rows, summary}

// active force-length knots (L/Lo, F/F0max); linear between them, zero outside
const KNOT_X = [0.5, 0.7, 0.8, 1.0, 1.5];
const KNOT_Y = [0.0, 0.8, 1.0, 1.0, 0.0];
const MIN_POSITIVE = 2.2250738585072014e-308; // f64::MIN_POSITIVE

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

function hillShorteningVelocity(isometricForce, force, a, b) {
  const denominator = Math.max(force + a, MIN_POSITIVE);
  return (b * (isometricForce - force)) / denominator;
}

const ISOMETRIC_COLUMNS = [
  'time', 'activation', 'muscle_force', 'tendon_force', 'muscle_length', 'tendon_length',
  'musculotendon_length', 'muscle_velocity', 'muscle_power', 'tendon_power', 'muscle_work',
  'ce_work', 'tendon_energy', 'norm_muscle_length', 'norm_muscle_force', 'norm_muscle_velocity',
  'norm_muscle_power', 'active_force_length_multiplier', 'force_velocity_multiplier',
];
const MASS_COLUMNS = ['mass_position', 'mass_velocity', 'mass_acceleration', 'mass_power', 'kinetic_energy', 'potential_energy'];

/** Run a complete course scenario (as `presetScenario()` returns it). */
export function simulateCourse(scenario) {
  const m = scenario.model;
  const sys = scenario.system;
  const integ = scenario.integrator;
  if (m.type !== 'course' || m.force_state) throw new Error('course-plain: only the course model with the length state');
  if (integ.method !== 'euler') throw new Error('course-plain: only the euler integrator');
  if (sys.type !== 'isometric' && sys.type !== 'mass') throw new Error('course-plain: only isometric and mass systems');
  if (scenario.output_dt != null) throw new Error('course-plain: output_dt must be null (every step)');

  const f0 = m.max_isometric_force, lo = m.optimal_length, slack = m.tendon_slack_length;
  const kse = m.k_se, a = m.hill_a, b = m.hill_b, tau = m.tau;
  const hasMass = sys.type === 'mass';
  const mass = hasMass ? sys.mass : 0.0;
  const gravity = 0.0; // the horizontal track
  const lmt0 = hasMass
    ? (sys.initial_musculotendon_length ?? lo + slack)
    : (sys.musculotendon_length ?? lo + slack);
  const dt = integ.dt, tEnd = scenario.t_end;
  const stopLength = scenario.stop_norm_muscle_length == null ? null : scenario.stop_norm_muscle_length * lo;

  const names = hasMass ? ISOMETRIC_COLUMNS.concat(MASS_COLUMNS) : ISOMETRIC_COLUMNS;
  const ncols = names.length;
  const total = Math.max(Math.ceil(tEnd / dt - 1e-9), 1);
  // one buffer, column-major with a stride of `cap` rows; compacted to `rows` at the end
  const cap = total + 1;
  const buf = new Float64Array(ncols * cap);

  // state: muscle length, [l_mt, v_mt,] muscle work, CE work
  let L = lo, lmt = lmt0, vmt = 0.0, work = 0.0, ceWork = 0.0;
  let t = 0.0, rows = 0, stop = 'time_limit';
  for (let n = 0; n <= total; n++) {
    if (n > 0) {
      // forward Euler with the derivatives at (t, y) from the sample below (the one taken
      // after the previous step: the same inputs, so the same values)
      const h = n === total ? tEnd - dt * (n - 1) : dt;
      const dv = gravity - Fm / mass;
      const dL = -vel;
      const dWork = Fm * vel; // active force = muscle force in the course model
      if (hasMass) {
        lmt += h * vmt;
        vmt += h * dv;
      }
      L += h * dL;
      work += h * dWork;
      ceWork += h * dWork;
      t = n === total ? tEnd : dt * n;
      if (!(Number.isFinite(L) && Number.isFinite(lmt) && Number.isFinite(vmt) && Number.isFinite(work) && Number.isFinite(ceWork))) {
        stop = 'unstable';
        break;
      }
    }
    // the muscle at (t, y): tendon force from the stretch, then Hill's equation
    var alpha = t <= 0 ? 0.0 : 1.0 - Math.exp(-t / tau);
    const stretch = (lmt - (lo + slack)) - (L - lo);
    var Fm = kse * Math.max(stretch, 0.0);
    const fl = activeForceLength(L / lo);
    const normForce = Fm / f0;
    var vel = hillShorteningVelocity(alpha * fl, normForce, a, b) * lo;

    // the output row
    const i = rows++;
    buf[i] = t;
    buf[cap + i] = alpha;
    buf[2 * cap + i] = Fm;
    buf[3 * cap + i] = Fm;
    buf[4 * cap + i] = L;
    buf[5 * cap + i] = lmt - L;
    buf[6 * cap + i] = lmt;
    buf[7 * cap + i] = vel;
    buf[8 * cap + i] = Fm * vel;
    buf[9 * cap + i] = -Fm * (vmt + vel);
    buf[10 * cap + i] = work;
    buf[11 * cap + i] = ceWork;
    buf[12 * cap + i] = (Fm * Fm) / (2.0 * kse);
    buf[13 * cap + i] = L / lo;
    buf[14 * cap + i] = Fm / f0;
    buf[15 * cap + i] = vel / lo;
    buf[16 * cap + i] = (Fm * vel) / (f0 * lo);
    buf[17 * cap + i] = fl;
    buf[18 * cap + i] = alpha * fl > 0 ? normForce / (alpha * fl) : 0.0;
    if (hasMass) {
      const mv = -vmt;
      buf[19 * cap + i] = lmt0 - lmt;
      buf[20 * cap + i] = mv;
      buf[21 * cap + i] = Fm / Math.max(mass, MIN_POSITIVE) - gravity;
      buf[22 * cap + i] = Fm * mv;
      buf[23 * cap + i] = 0.5 * mass * mv * mv;
      buf[24 * cap + i] = mass * gravity * (lmt0 - lmt);
    }
    if (stopLength !== null && L <= stopLength) {
      stop = 'min_muscle_length';
      break;
    }
  }

  // compact to `rows` per column (a no-op when the run went to t_end) and name the columns
  if (rows < cap) for (let c = 1; c < ncols; c++) buf.copyWithin(c * rows, c * cap, c * cap + rows);
  const data = rows < cap ? buf.subarray(0, ncols * rows) : buf;
  const columns = {};
  for (let c = 0; c < ncols; c++) columns[names[c]] = data.subarray(c * rows, (c + 1) * rows);
  let peakForce = 0, peakPower = -Infinity;
  for (let i = 0; i < rows; i++) {
    if (columns.tendon_force[i] > peakForce) peakForce = columns.tendon_force[i];
    if (columns.muscle_power[i] > peakPower) peakPower = columns.muscle_power[i];
  }
  return {
    names,
    columns,
    data,
    rows,
    summary: {
      stop_reason: stop,
      stop_time: columns.time[rows - 1],
      rows,
      peak_tendon_force: peakForce,
      peak_muscle_power: peakPower,
      final_muscle_length: columns.muscle_length[rows - 1],
      final_tendon_force: columns.tendon_force[rows - 1],
    },
  };
}

// ---- a naive variant, for reference -----------------------------------------------------------
// The same model written the way a first JS version often is: a closure per sample, one
// Float64Array per column, the knots as [x, y] pairs destructured in the hot loop and a copy
// into one buffer at the end. Same numbers; tools/bench-wasm.mjs times it to show how much
// the JS baseline itself varies (it is not the baseline of the ≥ 3× target).
const KNOT_PAIRS = [[0.5, 0.0], [0.7, 0.8], [0.8, 1.0], [1.0, 1.0], [1.5, 0.0]];

export function simulateCourseNaive(scenario) {
  const m = scenario.model, sys = scenario.system;
  if (m.type !== 'course' || m.force_state || scenario.integrator.method !== 'euler' || scenario.output_dt != null ||
      (sys.type !== 'isometric' && sys.type !== 'mass')) throw new Error('course-plain: unsupported scenario');
  const f0 = m.max_isometric_force, lo = m.optimal_length, slack = m.tendon_slack_length;
  const hasMass = sys.type === 'mass', mass = hasMass ? sys.mass : 0.0, gravity = 0.0;
  const lmt0 = (hasMass ? sys.initial_musculotendon_length : sys.musculotendon_length) ?? lo + slack;
  const dt = scenario.integrator.dt, tEnd = scenario.t_end;
  const stopLength = scenario.stop_norm_muscle_length == null ? null : scenario.stop_norm_muscle_length * lo;
  const names = hasMass ? ISOMETRIC_COLUMNS.concat(MASS_COLUMNS) : ISOMETRIC_COLUMNS;
  const total = Math.max(Math.ceil(tEnd / dt - 1e-9), 1);
  const cols = names.map(() => new Float64Array(total + 1));
  const fL = (x) => {
    if (!(x > 0.5 && x < 1.5)) return 0.0;
    for (let i = 0; i < 4; i++) {
      const [x0, y0] = KNOT_PAIRS[i];
      const [x1, y1] = KNOT_PAIRS[i + 1];
      if (x <= x1) return y0 + ((y1 - y0) * (x - x0)) / (x1 - x0);
    }
    return 0.0;
  };
  let L = lo, lmt = lmt0, vmt = 0.0, work = 0.0, ce = 0.0, rows = 0;
  let alpha, F, fl, nf, vel;
  const sample = (t) => {
    alpha = t <= 0 ? 0.0 : 1.0 - Math.exp(-t / m.tau);
    F = m.k_se * Math.max((lmt - (lo + slack)) - (L - lo), 0.0);
    fl = fL(L / lo);
    nf = F / f0;
    vel = hillShorteningVelocity(alpha * fl, nf, m.hill_a, m.hill_b) * lo;
  };
  const push = (t) => {
    const mv = -vmt;
    const row = [t, alpha, F, F, L, lmt - L, lmt, vel, F * vel, -F * (vmt + vel), work, ce, (F * F) / (2.0 * m.k_se),
      L / lo, F / f0, vel / lo, (F * vel) / (f0 * lo), fl, alpha * fl > 0 ? nf / (alpha * fl) : 0.0];
    if (hasMass) row.push(lmt0 - lmt, mv, F / Math.max(mass, MIN_POSITIVE) - gravity, F * mv, 0.5 * mass * mv * mv, mass * gravity * (lmt0 - lmt));
    row.forEach((v, c) => { cols[c][rows] = v; });
    rows++;
  };
  let t = 0.0;
  sample(t);
  push(t);
  for (let n = 1; n <= total && !(stopLength !== null && L <= stopLength); n++) {
    const h = n === total ? tEnd - dt * (n - 1) : dt;
    const dv = gravity - F / mass, dL = -vel, dW = F * vel;
    if (hasMass) { lmt += h * vmt; vmt += h * dv; }
    L += h * dL; work += h * dW; ce += h * dW;
    t = n === total ? tEnd : dt * n;
    sample(t);
    push(t);
  }
  const data = new Float64Array(rows * names.length);
  const columns = {};
  names.forEach((name, c) => { data.set(cols[c].subarray(0, rows), c * rows); columns[name] = data.subarray(c * rows, (c + 1) * rows); });
  return { names, columns, data, rows };
}
