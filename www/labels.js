// The page's own words for the names the core uses. The names themselves (which presets,
// models, systems, integrators and excitation patterns exist) come from the core's schema;
// a name the page has no label for is shown as it is.

export const LABELS = {
  preset: {
    'assignment-part1': 'Assignment Part 1 — isometric',
    'assignment-part2': 'Assignment Part 2 — horizontal mass',
    'course-suspended': 'Course model — suspended mass',
    'millard-isometric': 'Millard 2013 — isometric',
    'millard-suspended': 'Millard 2013 — suspended mass',
    'elbow-flexion': 'Millard 2013 — elbow flexion (joint)',
    'course-elbow': 'Course model — elbow flexion (joint)',
    throw: 'Millard 2013 — throwing a 0.2 kg ball (joint)',
    'huxley-part1': 'Huxley 1957 — Assignment Part 1 (isometric)',
    'huxley-part2': 'Huxley 1957 — Assignment Part 2 (horizontal mass)',
  },
  model: { course: 'Course Hill model', millard: 'Millard 2013 (OpenSim)', huxley: 'Huxley 1957 (cross-bridges)' },
  system: { isometric: 'Isometric (both ends fixed)', mass: 'Horizontal mass', suspended: 'Suspended mass', hinge: 'Joint (link segment)' },
  integrator: { euler: 'Forward Euler (the course)', rk4: 'Runge–Kutta 4', dopri45: 'Dormand–Prince 5(4), adaptive' },
  excitation: { step: 'Step', ramp: 'Ramp', pulse_train: 'Pulse train' },
  experiment: { 'force-velocity': 'Force–velocity', 'force-length': 'Force–length', 'quick-release': 'Quick release', 'work-loop': 'Work loop', 'stretch-shortening': 'Stretch–shortening' },
};

/** The label of `name` of a kind ('preset', 'model', …). */
export const labelOf = (kind, name) => LABELS[kind][name] ?? name;

/** <select> options [{ value, label }] for the core's names of one kind: labelled ones in the page's order, then the rest. */
export function optionsOf(kind, names) {
  const order = Object.keys(LABELS[kind]);
  const rank = (name) => (order.includes(name) ? order.indexOf(name) : order.length);
  return [...names].sort((a, b) => rank(a) - rank(b)).map((value) => ({ value, label: labelOf(kind, value) }));
}
