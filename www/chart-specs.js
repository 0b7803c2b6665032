// The time charts: which columns each one shows. Every quantity is a wasm column, or a
// column divided/offset by a constant of the muscle's architecture as the core reports it
// (normalizing by F0max·Lo, stretch from the slack length), or an angle shown in degrees.
// A chart none of whose quantities a run has (the joint's charts, for a mass) is left out.

import { DASH } from './charts.js';

const DEG = 180 / Math.PI;
const joint = (run) => run.scenario.system.type === 'hinge';
/** A column of a joint only (the joint's charts are left out for other loads). */
const jointCol = (name) => (run) => (joint(run) ? run.columns[name] ?? null : null);
/** A column of any load but a joint (where the joint names the same column otherwise). */
const massCol = (name) => (run) => (joint(run) ? null : run.columns[name] ?? null);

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
    id: 'force', what: 'Force', title: 'Muscle and tendon force', yLabel: 'force [N]',
    quantities: [
      { id: 'muscle_force', label: 'muscle F_M', dash: DASH.solid, get: col('muscle_force') },
      { id: 'tendon_force', label: 'tendon F_T', dash: DASH.dash, get: col('tendon_force') },
    ],
  },
  {
    id: 'joint_angle', what: 'The joint', joint: true, title: 'Joint angle and angular velocity', yLabel: 'angle θ [°]', y2Label: 'angular velocity ω [rad/s]',
    quantities: [
      { id: 'joint_angle', label: 'angle θ [°]', dash: DASH.solid, get: (run) => jointCol('joint_angle')(run)?.map((v) => v * DEG) ?? null },
      { id: 'joint_angular_velocity', label: 'angular velocity ω [rad/s]', dash: DASH.dash, scale: 'y2', get: jointCol('joint_angular_velocity') },
    ],
  },
  {
    id: 'torque', what: 'Torque about the joint', joint: true, title: 'Muscle and gravity torque about the joint', yLabel: 'torque [N·m]',
    quantities: [
      { id: 'muscle_torque', label: 'muscle r·F_T', dash: DASH.solid, get: jointCol('muscle_torque') },
      { id: 'gravity_torque', label: 'gravity τ_g', dash: DASH.dash, get: jointCol('gravity_torque') },
    ],
  },
  {
    id: 'moment_arm', joint: true, title: 'Moment arm', yLabel: 'moment arm r [m]',
    quantities: [{ id: 'moment_arm', label: 'r = −dl_MT/dθ', dash: DASH.solid, get: jointCol('moment_arm') }],
  },
  {
    id: 'length', what: 'Length', title: 'Muscle length and tendon stretch', yLabel: 'length [m]',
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
    id: 'power', what: 'Normalized power', title: 'Normalized power: muscle, tendon, load', yLabel: 'power [F0max·Lo/s]',
    quantities: [
      { id: 'norm_muscle_power', label: 'muscle', dash: DASH.solid, get: col('norm_muscle_power') },
      { id: 'norm_tendon_power', label: 'tendon (recoil +)', dash: DASH.dash, get: perUnitPower('tendon_power') },
      { id: 'norm_mass_power', label: 'mass', dash: DASH.dot, get: perUnitPower('mass_power') },
      { id: 'norm_joint_power', label: 'joint τ_M·ω', dash: DASH.dot, get: (run) => (joint(run) ? perUnitPower('joint_power')(run) : null) },
    ],
  },
  {
    id: 'energy', what: 'Work and energy', title: 'Work and energy', yLabel: 'energy [J]',
    quantities: [
      { id: 'muscle_work', label: 'muscle work', dash: DASH.solid, get: col('muscle_work') },
      { id: 'ce_work', label: 'CE work', dash: DASH.dashdot, get: col('ce_work') },
      { id: 'tendon_energy', label: 'tendon elastic', dash: DASH.dash, get: col('tendon_energy') },
      { id: 'kinetic_energy', label: 'mass kinetic', dash: DASH.dot, get: massCol('kinetic_energy') },
      // only a load that gravity acts on has a height to gain (the horizontal track's column is 0)
      { id: 'potential_energy', label: 'mass potential', dash: DASH.long, get: (run) => ('gravity' in run.scenario.system ? massCol('potential_energy')(run) : null) },
      { id: 'joint_kinetic_energy', label: 'segment + load kinetic', dash: DASH.dot, get: jointCol('kinetic_energy') },
      { id: 'joint_potential_energy', label: 'segment + load potential', dash: DASH.long, get: jointCol('potential_energy') },
    ],
  },
];

/**
 * The first five are the assignment's plots (issue 2); compact embeds show only those, and for
 * a joint its angle (a chart with none of its quantities in the runs is left out).
 */
export const ASSIGNMENT_CHARTS = ['activation', 'force', 'joint_angle', 'length', 'velocity', 'power'];
