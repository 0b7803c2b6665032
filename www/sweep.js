// Stiffness sweep: peak muscle power, peak mass power and muscle work against K_SE on a
// log grid. Runs are spread over animation frames (a few ms each) so sliders stay smooth;
// a new start() abandons the sweep in progress.

import { clone, isCourse, setStiffness, stiffnessOf } from './state.js';
import { isUnstable } from './validity.js';

export const SWEEP_POINTS = 48;
export const SWEEP_RANGE = [100, 100000];
const FRAME_BUDGET_MS = 6;

export class Sweep {
  constructor(core, onProgress) {
    this.core = core;
    this.onProgress = onProgress;
    this.token = 0;
    this.frame = 0;
  }

  /** Sweep the stiffness of `base` (a scenario); calls onProgress(data, done) as it goes. */
  start(base) {
    this.token += 1;
    const token = this.token;
    const [lo, hi] = SWEEP_RANGE;
    const scenarios = [];
    for (let i = 0; i < SWEEP_POINTS; i += 1) {
      const s = clone(base);
      s.name = 'sweep';
      setStiffness(s, lo * (hi / lo) ** (i / (SWEEP_POINTS - 1)));
      scenarios.push(s);
    }
    // x is the stiffness the core reports for each scenario (exact for Millard strains too)
    const pairs = scenarios.map((s) => ({ s, k: stiffnessOf(this.core, s) }))
      .filter((p, i, all) => Number.isFinite(p.k) && (i === 0 || Math.abs(p.k - all[i - 1].k) > 1e-9 * p.k))
      .sort((a, b) => a.k - b.k);
    const n = pairs.length;
    const data = [Float64Array.from(pairs.map((p) => p.k)), new Array(n).fill(null), new Array(n).fill(null), new Array(n).fill(null)];
    let next = 0;
    const flagged = [];
    const step = () => {
      if (token !== this.token) return;
      const t0 = performance.now();
      while (next < n && performance.now() - t0 < FRAME_BUDGET_MS) {
        try {
          // summary only: no columns cross the wasm boundary
          const sum = this.core.summarize(pairs[next].s);
          if (isUnstable(sum)) {
            // the core says this run is a numerical artefact: do not plot it as physics
            flagged.push(data[0][next]);
          } else {
            data[1][next] = sum.peak_muscle_power;
            data[2][next] = sum.peak_mass_power;
            data[3][next] = sum.muscle_work;
          }
        } catch {
          // a point the core rejects (e.g. no equilibrium) stays a gap
        }
        next += 1;
      }
      this.onProgress(data, next >= n, { done: next, total: n, course: isCourse(base), flagged });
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
