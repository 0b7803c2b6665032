// Force–length and force–velocity curves sampled from the core (curveSamples) for the
// chart backgrounds. The operating points are drawn on top from each run's columns.

import { isCourse } from './state.js';

const grid = (a, b, n) => Float64Array.from({ length: n }, (_, i) => a + ((b - a) * i) / (n - 1));

/** {x, series: [{label, values}]} with x = L/Lo. */
export function forceLength(core, s) {
  if (isCourse(s)) {
    const x = grid(0.4, 1.6, 241);
    return { x, series: [{ label: 'active fL', values: core.curveSamples(s, 'course_force_length', x).value }] };
  }
  const x = grid(0.3, 1.9, 321);
  return {
    x,
    series: [
      { label: 'active fL', values: core.curveSamples(s, 'active_force_length', x).value },
      { label: 'passive fPE', values: core.curveSamples(s, 'fiber_force_length', x).value },
    ],
  };
}

/**
 * {x, series} with x = shortening velocity [Lo/s], ascending. Course: Hill's curve at
 * α·fL = 1 (the core returns v for a force); Millard: fV against v/(l_opt·v_max),
 * converted from OpenSim's lengthening-positive sign.
 */
export function forceVelocity(core, s) {
  if (isCourse(s)) {
    // forces from high to low give velocities from low (lengthening) to high
    const forces = grid(1.6, 0, 321);
    const c = core.curveSamples(s, 'course_force_velocity', forces);
    return { x: c.value, series: [{ label: 'Hill curve, α·fL = 1', values: forces }], yLabel: 'force [F0max]' };
  }
  const vmax = s.model.max_contraction_velocity;
  const xs = grid(1, -1, 321);
  const c = core.curveSamples(s, 'force_velocity', xs);
  return { x: xs.map((v) => -v * vmax), series: [{ label: 'fV', values: c.value }], yLabel: 'fV multiplier [–]' };
}
