// Stiffness sweep: peak muscle power, peak mass power and muscle work against tendon
// stiffness on a log grid, computed by the core's sweep(scenario, 'tendon_stiffness', values)
// (the map's one-axis case). The grid is in N/m; the core converts each stiffness into the
// model's own parameter. The points are handed to the core a few at
// a time, as many as fit in a few ms, one call per animation frame, so sliders stay smooth;
// a new start() abandons the sweep in progress.

import { UNSTABLE } from './validity.js';

export const SWEEP_POINTS = 48;
export const SWEEP_RANGE = [100, 100000];
const FRAME_BUDGET_MS = 6;

/**
 * The grid's points: { k } [N/m], rising. The core's sweep sets each as the tendon stiffness
 * (key `tendon_stiffness`: K_SE, or Millard's strain at one norm force); a stiffness the model
 * cannot take (a Millard strain above 1) is refused by the core and left a gap.
 */
function sweepPoints() {
  const [lo, hi] = SWEEP_RANGE;
  return Array.from({ length: SWEEP_POINTS }, (_, i) => ({ k: lo * (hi / lo) ** (i / (SWEEP_POINTS - 1)) }));
}

/** The core's sweep of `points`; a chunk the core refuses is run point by point, and a point it refuses is a gap (null). */
function runChunk(core, base, key, points) {
  try {
    const result = core.sweep(base, key, Float64Array.from(points, (p) => p.k));
    const reasons = result.stop_reason;
    return points.map((p, j) => ({
      unstable: reasons[j] === UNSTABLE,
      figures: [result.peak_muscle_power[j], result.peak_mass_power[j], result.muscle_work[j]],
    }));
  } catch (e) {
    // e.g. no static equilibrium for one stiffness
    return points.length > 1 ? points.flatMap((p) => runChunk(core, base, key, [p])) : [null];
  }
}

export class Sweep {
  /** `adaptive(scenario)`: the scenario with the adaptive integrator, for points a fixed step cannot run (or null). */
  constructor(core, onProgress, adaptive = null) {
    this.core = core;
    this.onProgress = onProgress;
    this.adaptive = adaptive;
    this.token = 0;
    this.frame = 0;
  }

  /**
   * Sweep the stiffness of `base` (a scenario) through `def`, the case control it is set with
   * (the field swept); calls onProgress(data, done, info) as it goes, where data is
   * [stiffness, peak muscle power, peak mass power, muscle work] and info { done, total, flagged,
   * adaptive (the stiffnesses run with the adaptive integrator), from (the base's integrator) }.
   */
  start(base, def) {
    this.token += 1;
    const token = this.token;
    // (a rigid tendon has no stiffness to sweep: infinite)
    const key = def?.field(base) && Number.isFinite(this.core.tendonStiffness(base)) ? 'tendon_stiffness' : null;
    const points = key ? sweepPoints() : [];
    const n = points.length;
    const data = [Float64Array.from(points, (p) => p.k), new Array(n).fill(null), new Array(n).fill(null), new Array(n).fill(null)];
    const flagged = [];
    const adaptive = []; // points run again with the adaptive integrator
    const fixedStep = base.integrator.method !== 'dopri45' && this.adaptive;
    let adaptiveBase = null;
    let next = 0;
    let msPerPoint = FRAME_BUDGET_MS; // one point in the first frame, then as many as fit
    const step = () => {
      if (token !== this.token) return;
      const count = Math.min(n - next, Math.max(1, Math.floor(FRAME_BUDGET_MS / msPerPoint)));
      if (count > 0) {
        const t0 = performance.now();
        runChunk(this.core, base, key, points.slice(next, next + count)).forEach((first, j) => {
          let r = first;
          const i = next + j;
          // a run the core flags as a numerical artefact is not plotted as physics: it runs again
          // with the adaptive integrator (and the note says so), or is left out and counted
          if (r?.unstable && fixedStep) {
            adaptiveBase ??= this.adaptive(base);
            r = runChunk(this.core, adaptiveBase, key, [points[i]])[0];
            if (r && !r.unstable) adaptive.push(data[0][i]);
          }
          if (r?.unstable) flagged.push(data[0][i]);
          else if (r) r.figures.forEach((v, m) => { data[m + 1][i] = v; });
        });
        msPerPoint = Math.max(0.05, (performance.now() - t0) / count);
        next += count;
      }
      this.onProgress(data, next >= n, { done: next, total: n, flagged, adaptive, from: base.integrator });
      if (next < n) this.frame = requestAnimationFrame(step);
    };
    cancelAnimationFrame(this.frame);
    this.frame = requestAnimationFrame(step);
  }

  stop() {
    this.token += 1;
    cancelAnimationFrame(this.frame);
  }
}
