// The time charts: which columns each one shows. Every quantity is a wasm column, or a
// column divided/offset by a constant of the muscle's architecture as the core reports it
// (normalizing by F0max·Lo, stretch from the slack length).

import { DASH } from './charts.js';

const col = (name) => (run) => run.columns[name] ?? null;
const perUnitPower = (name) => (run) => {
  const c = run.columns[name];
  if (!c) return null;
  const scale = run.architecture.max_isometric_force * run.architecture.optimal_length;
  return c.map((v) => v / scale);
};

export const TIME_CHARTS = [
  {
    id: 'activation', title: 'Activation', yLabel: 'activation [–]', yRange: [0, 1.05],
    quantities: [
      { id: 'activation', label: 'activation α', dash: DASH.solid, get: col('activation') },
      { id: 'excitation', label: 'excitation u', dash: DASH.dot, get: col('excitation') },
    ],
  },
  {
    id: 'force', title: 'Muscle and tendon force', yLabel: 'force [N]',
    quantities: [
      { id: 'muscle_force', label: 'muscle F_M', dash: DASH.solid, get: col('muscle_force') },
      { id: 'tendon_force', label: 'tendon F_T', dash: DASH.dash, get: col('tendon_force') },
    ],
  },
  {
    id: 'length', title: 'Muscle length and tendon stretch', yLabel: 'length [m]',
    quantities: [
      { id: 'muscle_length', label: 'muscle L_M', dash: DASH.solid, get: col('muscle_length') },
      {
        id: 'tendon_stretch', label: 'tendon stretch L_T − L_ts', dash: DASH.dash,
        get: (run) => run.columns.tendon_length.map((v) => v - run.architecture.tendon_slack_length),
      },
    ],
  },
  {
    id: 'velocity', title: 'Normalized muscle velocity (shortening positive)', yLabel: 'velocity [Lo/s]',
    quantities: [{ id: 'norm_muscle_velocity', label: 'v_M / Lo', dash: DASH.solid, get: col('norm_muscle_velocity') }],
  },
  {
    id: 'power', title: 'Normalized power: muscle, tendon, mass', yLabel: 'power [F0max·Lo/s]',
    quantities: [
      { id: 'norm_muscle_power', label: 'muscle', dash: DASH.solid, get: col('norm_muscle_power') },
      { id: 'norm_tendon_power', label: 'tendon (recoil +)', dash: DASH.dash, get: perUnitPower('tendon_power') },
      { id: 'norm_mass_power', label: 'mass', dash: DASH.dot, get: perUnitPower('mass_power') },
    ],
  },
  {
    id: 'energy', title: 'Work and energy', yLabel: 'energy [J]',
    quantities: [
      { id: 'muscle_work', label: 'muscle work', dash: DASH.solid, get: col('muscle_work') },
      { id: 'ce_work', label: 'CE work', dash: DASH.dashdot, get: col('ce_work') },
      { id: 'tendon_energy', label: 'tendon elastic', dash: DASH.dash, get: col('tendon_energy') },
      { id: 'kinetic_energy', label: 'mass kinetic', dash: DASH.dot, get: col('kinetic_energy') },
      // only a load that gravity acts on has a height to gain (the horizontal track's column is 0)
      { id: 'potential_energy', label: 'mass potential', dash: DASH.long, get: (run) => ('gravity' in run.scenario.system ? col('potential_energy')(run) : null) },
    ],
  },
];

/** The first five are the assignment's plots (issue 2); compact embeds show only those. */
export const ASSIGNMENT_CHARTS = ['activation', 'force', 'length', 'velocity', 'power'];
