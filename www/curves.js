// Force–length and force–velocity curves sampled from the core (curveSamples) for the chart
// backgrounds, and which column of a run is its operating point on each. The one place where
// the page knows which of the core's curves belong to which model: the course model's are
// functions of L/Lo and of force (Hill's equation solved for v), Millard's are OpenSim's.

const grid = (a, b, n) => Float64Array.from({ length: n }, (_, i) => a + ((b - a) * i) / (n - 1));

const CURVES = {
  course: {
    forceLength(core, s) {
      const x = grid(0.4, 1.6, 241);
      return { x, series: [{ label: 'active fL', values: core.curveSamples(s, 'course_force_length', x).value }] };
    },
    // forces from high to low give velocities from low (lengthening) to high
    forceVelocity(core, s) {
      const forces = grid(1.6, 0, 321);
      const c = core.curveSamples(s, 'course_force_velocity', forces);
      return { x: c.value, series: [{ label: 'Hill curve, α·fL = 1', values: forces }], yLabel: 'force [F0max]' };
    },
    fvColumn: 'norm_muscle_force',
    fvNote: 'Dots: (v/Lo, F_M/F0max). The curve is Hill\'s for full activation at optimal length; the dots lie on the curve scaled to α·fL ≤ 1.',
  },
  millard: {
    forceLength(core, s) {
      const x = grid(0.3, 1.9, 321);
      return {
        x,
        series: [
          { label: 'active fL', values: core.curveSamples(s, 'active_force_length', x).value },
          { label: 'passive fPE', values: core.curveSamples(s, 'fiber_force_length', x).value },
        ],
      };
    },
    // fV against v/(l_opt·v_max), converted from OpenSim's lengthening-positive sign
    forceVelocity(core, s) {
      const vmax = s.model.max_contraction_velocity;
      const xs = grid(1, -1, 321);
      const c = core.curveSamples(s, 'force_velocity', xs);
      return { x: xs.map((v) => -v * vmax), series: [{ label: 'fV', values: c.value }], yLabel: 'fV multiplier [–]' };
    },
    fvColumn: 'force_velocity_multiplier',
    fvNote: 'Dots: (v/Lo, fV) of each case. OpenSim\'s fV uses lengthening-positive velocity; it is flipped here so shortening is positive, as in the other charts.',
  },
  // Huxley 1957 has no filament overlap, so no force–length relation; its force–velocity
  // curve is the steady state of the cross-bridge kinetics (the core's closed form)
  huxley: {
    forceLength(core, s) {
      const x = grid(0.4, 1.6, 2);
      return { x, series: [{ label: 'no force–length relation (Huxley 1957)', values: Float64Array.from(x, () => 1) }] };
    },
    forceVelocity(core, s) {
      const forces = grid(1, 0, 201);
      const c = core.curveSamples(s, 'huxley_force_velocity', forces);
      const hill = core.curveSamples(s, 'huxley_hill_force', c.value).value;
      return { x: c.value, series: [{ label: 'Huxley steady state, α = 1', values: forces }, { label: 'Hill, a = 0.25 F0, same v_max', values: hill }], yLabel: 'force [F0max]' };
    },
    fvColumn: 'norm_muscle_force',
    fvNote: 'Dots: (v/Lo, F_M/F0max). The curve is the steady state of Huxley\'s kinetics at full activation; away from it the force depends on the bridges\' history, not on the velocity.',
  },
};

/** Whether the page knows the curves of the model of `s`. */
export const hasCurves = (s) => Object.hasOwn(CURVES, s.model.type);

/** {x, series: [{label, values}]} with x = L/Lo. */
export const forceLength = (core, s) => CURVES[s.model.type].forceLength(core, s);

/** {x, series, yLabel} with x = shortening velocity [Lo/s], ascending. */
export const forceVelocity = (core, s) => CURVES[s.model.type].forceVelocity(core, s);

/** The column a run's force–velocity operating point is read from (x is norm_muscle_velocity). */
export const fvColumn = (s) => CURVES[s.model.type].fvColumn;

/** What the dots on the force–velocity chart are, for the model of `s`. */
export const fvNote = (s) => CURVES[s.model.type].fvNote;
